"""Contrast a fact with a foil inside one plan: per-term differences, F_exp, f_exp, MSX, measures.

Definitions (paper §2.3, §3.2): F_exp = {f : f(fact) < f(foil)}; f_exp = argmin_{f ∈ F_exp} f(fact) − f(foil).
Minimal sufficient explanations (Juozapaitis et al. 2019), on Δ_f = f(foil) − f(fact): the foil's total
advantage is d = −Σ_{Δ_f < 0} Δ_f; MSX+ is the smallest set of the fact's advantages (Δ_f > 0) whose sum
exceeds d; MSX− is the smallest set of the fact's disadvantages whose magnitude exceeds Σ MSX+ minus its
smallest element.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from colav_explain.explain.significance import DEFAULT_THRESHOLDS, Thresholds
from colav_explain.explain.views import Candidate, RuleBreak, TargetPass, candidate, violation_clause
from colav_explain.planner import cost as costs
from colav_explain.planner import encounter as enc
from colav_explain.planner.sbmpc import PlanResult


@dataclass(frozen=True, slots=True)
class TermContrast:
    """One cost term compared between fact and foil, with its semantic measure."""

    name: str
    fact_cost: float
    foil_cost: float
    significant: bool
    """Whether the measure differs by at least its threshold (and the cost differs at all)."""
    measure: dict[str, Any]
    """The semantic measure in SI units: ``kind``, the fact's and the foil's values, the target if any."""

    @property
    def difference(self) -> float:
        """f(fact) − f(foil): negative where the fact is better."""
        return self.fact_cost - self.foil_cost


@dataclass(frozen=True, slots=True)
class Feasibility:
    """Whether the foil would be acceptable at all, said before any cost comparison."""

    hazards: tuple[TargetPass, ...]
    """Every target (assessed or not) the foil is predicted to pass inside its safety distance."""
    violations: tuple[RuleBreak, ...]
    """Each COLREG duty the foil breaks or strains."""

    @property
    def collisions(self) -> tuple[TargetPass, ...]:
        """The hazards with hull contact."""
        return tuple(h for h in self.hazards if h.collision)

    @property
    def unsafe(self) -> tuple[TargetPass, ...]:
        """The hazards inside the safety distance without contact."""
        return tuple(h for h in self.hazards if not h.collision)

    @property
    def feasible(self) -> bool:
        """True when the foil neither collides nor breaks a rule."""
        return not self.collisions and not self.violations


@dataclass(frozen=True, slots=True)
class CpaTradeOff:
    """A target the foil passes significantly wider than the fact (a cost of the fact the terms may not show)."""

    target_id: str
    fact_cpa_m: float
    foil_cpa_m: float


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
    reasons: tuple[str, ...]
    """The fact's advantages in the order they are given: f_exp first, then the other significant terms of
    F_exp, largest improvement first."""
    trade_offs: tuple[str, ...]
    """The significant terms on which the foil is better (the fact's costs), largest first."""
    cpa_trade_offs: tuple[CpaTradeOff, ...]
    """Targets the foil passes significantly wider, where the fact passes within ``d_close``."""

    @property
    def practically_equal(self) -> bool:
        """Every difference is below its significance threshold."""
        return not any(t.significant for t in self.terms) and not self.cpa_trade_offs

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
        # the target that makes the term's difference, in its direction: where the candidate that costs more
        # breaks the heavier rule (colregs, summed over targets) or makes the transition
        weight = (costs.violation_weights(m, plan.encounter.situation, plan.params) if name == "colregs"
                  else (codes != 0).astype(float))
        worse, better = (k, j) if plan.costs[name][k] > plan.costs[name][j] else (j, k)
        gap = weight[worse] - weight[better] + 1e-9 * (codes[j] != codes[k])
        i = max(range(len(ids)), key=lambda t: (gap[t], bool(plan.assessed[t]), -t))
        sit = int(plan.encounter.situation[i])
        out: dict[str, Any] = {"kind": name, "target": ids[i], "rule": enc.RULES[sit] or None,
                               "situation": enc.SITUATIONS[sit],
                               "fact": labels[int(codes[k, i])] if codes[k, i] else None,
                               "foil": labels[int(codes[j, i])] if codes[j, i] else None}
        if name == "colregs":
            out["fact_clause"] = violation_clause(sit, int(codes[k, i])) if codes[k, i] else None
            out["foil_clause"] = violation_clause(sit, int(codes[j, i])) if codes[j, i] else None
        return out
    chi, u, ref = plan.course_offsets_rad, plan.speed_factors, plan.speed_ref_mps
    last = plan.memory_in
    autopilot = float(plan.course_ref_rad) % (2.0 * math.pi)
    if name == "speed_deviation":
        return {"kind": "speed_offset", "ref_mps": ref, "own_mps": float(plan.observation.own.speed_mps),
                "fact_mps": (u[k] - 1.0) * ref, "foil_mps": (u[j] - 1.0) * ref}
    if name == "course_deviation":
        return {"kind": "course_offset", "autopilot_course_rad": autopilot, "fact_rad": float(chi[k]),
                "foil_rad": float(chi[j])}
    # the changes are counted from the orders in force, or from the autopilot's references when the planner is at
    # rest (PlanResult.active False: its memory is reset, and in_force_* are the references)
    reference = "in_force" if plan.active else "autopilot"
    if name == "speed_change":
        return {"kind": "speed_change", "reference": reference, "ref_mps": ref, "in_force_mps": last.speed_factor * ref,
                "fact_mps": (u[k] - last.speed_factor) * ref, "foil_mps": (u[j] - last.speed_factor) * ref}
    return {"kind": "course_change", "reference": reference, "autopilot_course_rad": autopilot,
            "in_force_rad": float(last.course_offset_rad), "fact_rad": float(chi[k] - last.course_offset_rad),
            "foil_rad": float(chi[j] - last.course_offset_rad)}


def _significant(name: str, measure: dict[str, Any], cost_gap: float, th: Thresholds) -> bool:
    if abs(cost_gap) <= th.cost:
        return False
    if name == "collision":
        return measure["fact_m"] is not None and th.cpa_significant(measure["fact_m"], measure["foil_m"])
    if name in ("colregs", "transition"):
        return True
    if name in ("speed_deviation", "speed_change"):
        return abs(abs(measure["fact_mps"]) - abs(measure["foil_mps"])) >= th.speed_mps
    return abs(abs(measure["fact_rad"]) - abs(measure["foil_rad"])) >= math.radians(th.course_deg)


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


def _cpa_trade_offs(plan: PlanResult, fact: Candidate, foil: Candidate, th: Thresholds) -> tuple[CpaTradeOff, ...]:
    out = [CpaTradeOff(a.target_id, a.cpa_m, b.cpa_m) for a, b in zip(fact.passes, foil.passes, strict=True)
           if a.cpa_m < plan.params.d_close_m and b.cpa_m > a.cpa_m and th.cpa_significant(a.cpa_m, b.cpa_m)]
    return tuple(sorted(out, key=lambda t: t.fact_cpa_m - t.foil_cpa_m))


def contrast(plan: PlanResult, fact: int, foil: int, thresholds: Thresholds = DEFAULT_THRESHOLDS) -> Contrast:
    """Compare candidate ``fact`` with candidate ``foil`` of ``plan`` (reads only the PlanResult).

    The reasons start with the paper's f_exp whether or not its measure is significant (it is what the
    planner's choice rests on); the further reasons and the trade-offs are only significant differences.
    """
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
    by_name = {t.name: t for t in terms}
    better = sorted((t for t in terms if t.name in f_exp and t.significant and t.name != explaining),
                    key=lambda t: t.difference)
    reasons = ((explaining,) if explaining else ()) + tuple(t.name for t in better)
    # a lower collision cost of the foil is a cost of the fact only where the fact passes closer (the
    # hazard also weighs time: a wider pass sooner can cost more, and a wider pass is never a cost)
    def costs_fact(t: TermContrast) -> bool:
        wider = (t.name == "collision" and t.measure["fact_m"] is not None
                 and t.measure["fact_m"] >= t.measure["foil_m"])
        return t.difference > 0 and t.significant and not wider

    worse = tuple(t.name for t in sorted(filter(costs_fact, terms), key=lambda t: -t.difference))
    fact_view, foil_view = candidate(plan, fact), candidate(plan, foil)
    cpa_trades = _cpa_trade_offs(plan, fact_view, foil_view, thresholds) if fact != foil else ()
    if "collision" in worse:
        named = by_name["collision"].measure.get("target")
        cpa_trades = tuple(t for t in cpa_trades if t.target_id != named)
    feasibility = Feasibility(foil_view.hazards, foil_view.breaks)
    return Contrast(fact, foil, tuple(terms), f_exp, explaining, plus, minus, d, feasibility, reasons, worse,
                    cpa_trades)
