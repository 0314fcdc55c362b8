"""``guidance.atan_kernel`` (Cephes' rational atan, branch-free) against the C library's ``atan`` (Python's ``math``).

Independent truth: ``math.atan``, correctly rounded or within 1 ulp in glibc; the kernel must stay within 1 ulp of it
(so within 2 ulp of the true value), keep atan odd, exact at 0 (both signs) and ±∞, and be monotonic.
"""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from colav_explain.sim.guidance import atan_kernel

_EDGES = (0.0, 5e-324, 1e-300, 1e-17, 1e-8, 0.5, 0.66, 1.0, 2.41421356237309504880, 1e8, 1e300, 1.7976931348623157e308)


def _ulps(got: float, want: float) -> float:
    return abs(got - want) / math.ulp(want) if want != 0.0 else abs(got - want) / 5e-324


@settings(max_examples=2000, deadline=None)
@given(st.floats(allow_nan=False, allow_infinity=True))
def test_within_one_ulp_of_the_c_library_and_odd(x: float) -> None:
    got = atan_kernel(x)
    assert _ulps(got, math.atan(x)) <= 1.0, (x, got, math.atan(x))
    assert atan_kernel(-x) == -got


def test_edges_of_the_range_reduction_and_special_values() -> None:
    for x in _EDGES:
        for v in (x, math.nextafter(x, 0.0), math.nextafter(x, math.inf)):
            assert _ulps(atan_kernel(float(v)), math.atan(float(v))) <= 1.0, v
    assert atan_kernel(math.inf) == math.pi / 2 and atan_kernel(-math.inf) == -math.pi / 2
    assert math.copysign(1.0, atan_kernel(0.0)) == 1.0 and math.copysign(1.0, atan_kernel(-0.0)) == -1.0
    assert math.isnan(atan_kernel(math.nan))


def test_dense_grid_is_monotonic_and_mostly_exact() -> None:
    xs = np.concatenate([np.linspace(-5.0, 5.0, 200_001), np.geomspace(1e-6, 1e6, 20_001)])
    got = np.array([atan_kernel(float(x)) for x in xs])
    want = np.array([math.atan(float(x)) for x in xs])
    order = np.argsort(xs, kind="stable")
    assert np.all(np.diff(got[order]) >= 0.0)
    assert np.max(np.abs(got - want) / np.spacing(np.abs(want))) <= 1.0
    assert np.mean(got == want) > 0.9  # the rational function is Cephes' full-precision one, not a coarse fit
