"""Contrast a fact with a foil inside one plan: per-term differences, F_exp, f_exp, MSX, measures.

Definitions (paper §2.3, §3.2): F_exp = {f : f(fact) < f(foil)}; f_exp = argmin_{f ∈ F_exp} f(fact) − f(foil).
Minimal sufficient explanations (Juozapaitis et al. 2019), on Δ_f = f(foil) − f(fact): the foil's total
advantage is d = −Σ_{Δ_f < 0} Δ_f; MSX+ is the smallest set of the fact's advantages (Δ_f > 0) whose sum
exceeds d; MSX− is the smallest set of the fact's disadvantages whose magnitude exceeds Σ MSX+ minus its
smallest element.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from colav_explain.explain.significance import DEFAULT_THRESHOLDS, Thresholds
from colav_explain.planner import cost as costs
from colav_explain.planner import encounter as enc
from colav_explain.planner.sbmpc import PlanResult
from colav_explain.units import deg


@dataclass(frozen=True, slots=True)
class TermContrast:
    """One cost term compared between fact and foil, with its semantic measure."""

    name: str
    fact_cost: float
    foil_cost: float
    significant: bool
    """Whether the measure differs by at least its threshold (and the cost differs at all)."""
    measure: dict[str, Any]
    """The semantic measure (JSON-ready): ``kind``, the fact's and the foil's values, the target if any."""

    @property
    def difference(self) -> float:
        """f(fact) − f(foil): negative where the fact is better."""
        return self.fact_cost - self.foil_cost


@dataclass(frozen=True, slots=True)
class Feasibility:
    """Whether the foil would be acceptable at all, said before any cost comparison."""

    collisions: tuple[tuple[str, float], ...]
    """(target id, predicted CPA m) for targets the foil would hit (hull circles overlap)."""
    unsafe: tuple[tuple[str, float, float], ...]
    """(target id, predicted CPA m, d_safe,i m) for targets the foil passes inside the safety distance."""
    violations: tuple[tuple[str, int, str, str], ...]
    """(target id, rule, situation, violation) for each COLREG rule the foil breaks."""

    @property
    def feasible(self) -> bool:
        """True when the foil neither collides nor breaks a rule."""
        return not self.collisions and not self.violations


@dataclass(frozen=True, slots=True)
class Contrast:
    """The comparison of fact and foil within one plan."""

    fact_index: int
    foil_index: int
    terms: tuple[TermContrast, ...]
    f_exp: tuple[str, ...]
    """F_exp, in cost-name order."""
    explaining_cost: str | None
    """f_exp (None when F_exp is empty or foil = fact)."""
    msx_plus: tuple[str, ...]
    msx_minus: tuple[str, ...]
    foil_advantage: float
    """d: the sum of the foil's advantages."""
    feasibility: Feasibility

    @property
    def same(self) -> bool:
        """True when fact and foil are the same candidate."""
        return self.fact_index == self.foil_index

    def term(self, name: str) -> TermContrast:
        """The contrast of one named term."""
        return next(t for t in self.terms if t.name == name)


def _target_with_largest(values: np.ndarray, plan: PlanResult) -> int:
    order = np.argsort(-values, kind="stable")
    relevant = [int(i) for i in order if plan.assessed[i]]
    return relevant[0] if relevant else int(order[0])


def _measure(plan: PlanResult, name: str, k: int, j: int) -> dict[str, Any]:
    m, ids = plan.measures, plan.observation.targets.ids
    if name == "collision":
        if not ids:
            return {"kind": "cpa", "target": None, "fact_m": None, "foil_m": None}
        i = _target_with_largest(np.abs(m.hazard[j] - m.hazard[k]) + 1e-12 * -m.cpa_m[j], plan)
        return {"kind": "cpa", "target": ids[i], "fact_m": float(m.cpa_m[k, i]), "foil_m": float(m.cpa_m[j, i]),
                "fact_tcpa_s": float(m.tcpa_s[k, i]), "foil_tcpa_s": float(m.tcpa_s[j, i])}
    if name in ("colregs", "transition"):
        codes = m.violation if name == "colregs" else m.transition
        labels = costs.VIOLATIONS if name == "colregs" else costs.TRANSITIONS
        if not ids:
            return {"kind": name, "target": None}
        i = _target_with_largest((codes[j] != 0).astype(float) - (codes[k] != 0) + 2.0 * (codes[j] != codes[k]), plan)
        sit = int(plan.encounter.situation[i])
        return {"kind": name, "target": ids[i], "rule": enc.RULES[sit] or None, "situation": enc.SITUATIONS[sit],
                "fact": labels[int(codes[k, i])] if codes[k, i] else None,
                "foil": labels[int(codes[j, i])] if codes[j, i] else None}
    chi, u, ref = plan.course_offsets_rad, plan.speed_factors, plan.speed_ref_mps
    last = plan.memory_in
    if name == "speed_deviation":
        return {"kind": "speed_offset", "ref_mps": ref, "fact_mps": (u[k] - 1.0) * ref, "foil_mps": (u[j] - 1.0) * ref}
    if name == "course_deviation":
        return {"kind": "course_offset", "fact_deg": deg(chi[k]), "foil_deg": deg(chi[j])}
    if name == "speed_change":
        return {"kind": "speed_change", "ref_mps": ref, "fact_mps": (u[k] - last.speed_factor) * ref,
                "foil_mps": (u[j] - last.speed_factor) * ref}
    return {"kind": "course_change", "fact_deg": deg(chi[k] - last.course_offset_rad),
            "foil_deg": deg(chi[j] - last.course_offset_rad)}


def _significant(name: str, measure: dict[str, Any], cost_gap: float, th: Thresholds) -> bool:
    if abs(cost_gap) <= th.cost:
        return False
    if name == "collision":
        return measure["fact_m"] is not None and th.cpa_significant(measure["fact_m"], measure["foil_m"])
    if name in ("colregs", "transition"):
        return True
    if name in ("speed_deviation", "speed_change"):
        return abs(abs(measure["fact_mps"]) - abs(measure["foil_mps"])) >= th.speed_mps
    return abs(abs(measure["fact_deg"]) - abs(measure["foil_deg"])) >= th.course_deg


def minimal_sufficient(advantages: dict[str, float]) -> tuple[tuple[str, ...], tuple[str, ...], float]:
    """MSX+ and MSX− from per-term advantages Δ_f = f(foil) − f(fact); returns (MSX+, MSX−, d)."""
    pos = sorted(((v, n) for n, v in advantages.items() if v > 0), key=lambda x: (-x[0], x[1]))
    neg = sorted(((-v, n) for n, v in advantages.items() if v < 0), key=lambda x: (-x[0], x[1]))
    d = sum(v for v, _ in neg)
    plus: list[tuple[float, str]] = []
    total = 0.0
    for v, n in pos:
        if total > d:
            break
        plus.append((v, n))
        total += v
    if not plus:
        return (), (), d
    v_bound = total - plus[-1][0]
    minus: list[str] = []
    acc = 0.0
    for v, n in neg:
        if acc > v_bound:
            break
        minus.append(n)
        acc += v
    if acc <= v_bound:
        minus = []
    return tuple(n for _, n in plus), tuple(minus), d


def _feasibility(plan: PlanResult, j: int) -> Feasibility:
    m, ids = plan.measures, plan.observation.targets.ids
    own_len = plan.observation.own.model.length_m
    lengths = plan.observation.targets.length_m
    collisions, unsafe, violations = [], [], []
    for i, tid in enumerate(ids):
        if not plan.assessed[i]:
            continue
        cpa = float(m.cpa_m[j, i])
        if cpa < 0.5 * (own_len + lengths[i]):
            collisions.append((tid, cpa))
        elif cpa < plan.safe_distance_m[i]:
            unsafe.append((tid, cpa, float(plan.safe_distance_m[i])))
        if m.violation[j, i]:
            sit = int(plan.encounter.situation[i])
            violations.append((tid, enc.RULES[sit], enc.SITUATIONS[sit], costs.VIOLATIONS[int(m.violation[j, i])]))
    return Feasibility(tuple(collisions), tuple(unsafe), tuple(violations))


def contrast(plan: PlanResult, fact: int, foil: int, thresholds: Thresholds = DEFAULT_THRESHOLDS) -> Contrast:
    """Compare candidate ``fact`` with candidate ``foil`` of ``plan`` (reads only the PlanResult)."""
    terms = []
    for name in costs.COST_NAMES:
        a, b = float(plan.costs[name][fact]), float(plan.costs[name][foil])
        measure = _measure(plan, name, fact, foil)
        terms.append(TermContrast(name, a, b, bool(_significant(name, measure, a - b, thresholds)), measure))
    if fact == foil:
        f_exp: tuple[str, ...] = ()
    else:
        f_exp = tuple(t.name for t in terms if t.fact_cost < t.foil_cost)
    explaining = min(f_exp, key=lambda n: next(t.difference for t in terms if t.name == n)) if f_exp else None
    plus, minus, d = minimal_sufficient({t.name: t.foil_cost - t.fact_cost for t in terms}) if fact != foil \
        else ((), (), 0.0)
    return Contrast(fact, foil, tuple(terms), f_exp, explaining, plus, minus, d, _feasibility(plan, foil))
