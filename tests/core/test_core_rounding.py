"""The run document's vectorised rounding against Python's own ``round``, bit for bit (the documents' bytes)."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from colav_explain.present.plan_json import rounded

DIGITS = st.sampled_from([0, 1, 2, 3, 6, 7])
"""The decimals the run and explanation documents round to."""


def expected(values: list[float], digits: int) -> list[str]:
    return [round(v, digits).hex() for v in values]


@settings(max_examples=300, deadline=None)
@given(st.lists(st.floats(width=64, allow_nan=False), max_size=40), DIGITS)
def test_any_float_rounds_as_builtin_round(values, digits):
    assert [x.hex() for x in rounded(np.array(values, dtype=float), digits)] == expected(values, digits)


@settings(max_examples=300, deadline=None)
@given(st.lists(st.integers(-10**9, 10**9), min_size=1, max_size=40), DIGITS, st.sampled_from([-1, 0, 1]))
def test_halfway_decimals_and_their_neighbours_round_as_builtin_round(ks, digits, ulps):
    """k.5 × 10^-d written as decimals (2.675, 0.125, ...): ties in decimal, rarely in binary, and one ulp off."""
    values = [float(np.nextafter(float(f"{k}5e-{digits + 1}"), ulps * np.inf)) if ulps else float(f"{k}5e-{digits + 1}")
              for k in ks]
    assert [x.hex() for x in rounded(np.array(values), digits)] == expected(values, digits)


def test_exact_binary_ties_signed_zeros_huge_and_infinite_values():
    values = [0.5, 1.5, 2.5, -0.5, -2.5, 0.25, 0.125, 0.375, -0.0, 0.0, -0.04, 1e300, -1e300, 5e-324, 2.0**52 + 1.0,
              np.inf, -np.inf]
    for digits in (0, 1, 2, 3, 6, 7):
        assert [x.hex() for x in rounded(np.array(values), digits)] == expected(values, digits)


def test_a_matrix_becomes_nested_lists_row_by_row():
    m = np.array([[1.25, 2.675, -3.14159], [0.05, 1e-9, 7.0]])
    assert rounded(m, 2) == [[round(v, 2) for v in row] for row in m.tolist()]
