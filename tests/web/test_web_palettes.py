"""The colour table (static/palettes.json) in every palette: contrast (WCAG 2 relative luminance) of text
≥ 4.5:1 and of symbols ≥ 3:1, and target colours never (nearly) equal to a trajectory role's colour."""

from __future__ import annotations

import math

import pytest

from colav_explain.present.web.palettes import palettes

TEXT_ON = ("panel", "panel_alt", "sea", "tint_fact", "tint_nominal", "tint_alternative", "tint_requested")
ROLES = ("fact", "alternative", "nominal", "requested", "own", "alarm", "candidate", "route")
MIN_DELTA_E = 15.0
"""Smallest CIE76 colour difference between a target colour and a role's (or another target's)."""


def _linear(c: float) -> float:
    return c / 12.92 if c <= 0.03928 else ((c + 0.055) / 1.055) ** 2.4


def _rgb(hex_colour: str) -> list[float]:
    return [int(hex_colour[i:i + 2], 16) / 255 for i in (1, 3, 5)]


def _luminance(hex_colour: str) -> float:
    r, g, b = (_linear(c) for c in _rgb(hex_colour))
    return 0.2126 * r + 0.7152 * g + 0.0722 * b


def contrast(a: str, b: str) -> float:
    """WCAG 2 contrast ratio of two sRGB colours."""
    la, lb = sorted((_luminance(a), _luminance(b)), reverse=True)
    return (la + 0.05) / (lb + 0.05)


def _lab(hex_colour: str) -> tuple[float, float, float]:
    r, g, b = (_linear(c) for c in _rgb(hex_colour))
    x = (0.4124 * r + 0.3576 * g + 0.1805 * b) / 0.95047
    y = 0.2126 * r + 0.7152 * g + 0.0722 * b
    z = (0.0193 * r + 0.1192 * g + 0.9505 * b) / 1.08883

    def f(t: float) -> float:
        return t ** (1 / 3) if t > 0.008856 else 7.787 * t + 16 / 116

    return 116 * f(y) - 16, 500 * (f(x) - f(y)), 200 * (f(y) - f(z))


def delta_e(a: str, b: str) -> float:
    """CIE76 colour difference."""
    return math.dist(_lab(a), _lab(b))


def test_contrast_formula_against_known_ratios() -> None:
    assert contrast("#000000", "#ffffff") == pytest.approx(21.0)
    assert contrast("#777777", "#ffffff") == pytest.approx(4.48, abs=0.01)  # the WCAG textbook grey
    assert delta_e("#ff0000", "#ff0000") == 0.0


@pytest.mark.parametrize("name", ["day", "dusk", "night"])
def test_text_has_at_least_4_5_to_1(name: str) -> None:
    p = palettes()["palettes"][name]
    for background in TEXT_ON:
        assert contrast(p["text"], p[background]) >= 4.5, background
    for background in ("panel", "panel_alt", "sea", "tint_fact"):
        assert contrast(p["muted"], p[background]) >= 4.5, f"muted on {background}"
    assert contrast(p["accent_text"], p["accent"]) >= 4.5, "Accept button"
    assert contrast(p["alarm_text"], p["alarm"]) >= 4.5, "alarm flag and indicator"
    for i, colour in enumerate(p["targets"]):
        assert contrast(colour, p["sea"]) >= 4.5, f"target {i} label on the sea"


@pytest.mark.parametrize("name", ["day", "dusk", "night"])
def test_symbols_have_at_least_3_to_1(name: str) -> None:
    p = palettes()["palettes"][name]
    for token in ("fact", "alternative", "nominal", "requested", "own", "alarm", "route", "accent"):
        assert contrast(p[token], p["sea"]) >= 3.0, token
    assert contrast(p["accent"], p["panel"]) >= 3.0, "focus outline"
    for i, colour in enumerate(p["targets"]):
        assert contrast(colour, p["panel"]) >= 3.0, f"target {i} chip"


@pytest.mark.parametrize("name", ["day", "dusk", "night"])
def test_target_colours_differ_from_roles_and_each_other(name: str) -> None:
    p = palettes()["palettes"][name]
    for i, colour in enumerate(p["targets"]):
        for role in ROLES:
            assert delta_e(colour, p[role]) >= MIN_DELTA_E, (i, role)
        for j, other in enumerate(p["targets"][:i]):
            assert delta_e(colour, other) >= MIN_DELTA_E, (i, j)
    for a in ("fact", "alternative", "nominal", "requested"):
        for b in ("fact", "alternative", "nominal", "requested"):
            assert a == b or delta_e(p[a], p[b]) >= MIN_DELTA_E, (a, b)
