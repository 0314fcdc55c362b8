"""``DIR/report.html``: a batch's results on one offline page (plots embedded as PNG, no scripts, no network).

Plots are drawn with matplotlib's object API (``matplotlib.figure.Figure`` on the Agg canvas: no pyplot
state, no display needed). Histograms are per COLREG situation of the target (the own ship's role in it).
"""

from __future__ import annotations

import base64
import html
import io
import json
import math
import shlex
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from matplotlib.figure import Figure

from colav_explain.batch.manifest import MANIFEST
from colav_explain.batch.scores import RULE_COLUMNS
from colav_explain.batch.tables import target_rows
from colav_explain.planner import encounter as enc

REPORT = "report.html"
WORST_CASES = 25
"""Rows of the worst-case table."""
LOOK_AHEAD_LEAD_S = 60.0
"""The replay command explains the first decision point from this long before it."""
_SITUATION_ORDER = [s for s in enc.SITUATIONS if s != "none"] + ["none"]
_CSS = """
body{font:14px/1.4 system-ui,sans-serif;margin:24px;color:#1b2631;background:#fdfefe}
h1{font-size:22px}h2{font-size:17px;margin-top:28px}
table{border-collapse:collapse;margin:8px 0}td,th{border:1px solid #ccd1d1;padding:3px 7px;text-align:left;
vertical-align:top}th{background:#eaf2f8}code{font-size:12px;white-space:nowrap}
figure{display:inline-block;margin:6px 12px 6px 0}figcaption{font-size:12px;color:#566573}
.bad{color:#b03a2e;font-weight:600}
"""


def _png(fig: Figure) -> str:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=96, bbox_inches="tight")
    return base64.b64encode(buf.getvalue()).decode("ascii")


def _histogram(groups: dict[str, list[float]], xlabel: str, title: str, bins: int = 20) -> Figure:
    """Step histograms of each group's values over common bins."""
    fig = Figure(figsize=(5.6, 3.4))
    ax = fig.add_subplot()
    values = [v for vs in groups.values() for v in vs]
    if values:
        lo, hi = min(values), max(values)
        edges = [lo + (hi - lo) * i / bins for i in range(bins + 1)] if hi > lo else [lo - 0.5, lo + 0.5]
        for name, vs in groups.items():
            if vs:
                ax.hist(vs, bins=edges, histtype="step", linewidth=1.6, label=f"{name} ({len(vs)})")
        ax.legend(fontsize=8)
    else:
        ax.text(0.5, 0.5, "no data", ha="center", va="center", transform=ax.transAxes)
    ax.set_xlabel(xlabel)
    ax.set_ylabel("count")
    ax.set_title(title, fontsize=11)
    return fig


def _by_situation(targets: Sequence[dict[str, Any]], key: str) -> dict[str, list[float]]:
    out: dict[str, list[float]] = {}
    for s in _SITUATION_ORDER:
        values = [float(t[key]) for t in targets if t["situation"] == s and t.get(key) is not None]
        if values:
            out[s] = values
    return out


def _changes_figure(rows: Sequence[dict[str, Any]]) -> Figure:
    fig = Figure(figsize=(5.6, 3.4))
    ax = fig.add_subplot()
    counts: dict[int, int] = {}
    for r in rows:
        if r["status"] == "ok":
            counts[int(r["maneuver_changes"])] = counts.get(int(r["maneuver_changes"]), 0) + 1
    if counts:
        ax.bar(list(counts), list(counts.values()), color="#2e86c1")
    ax.set_xlabel("maneuver changes per run")
    ax.set_ylabel("runs")
    ax.set_title("Maneuver changes", fontsize=11)
    return fig


def replay_commands(row: dict[str, Any]) -> list[str]:
    """The exact commands that replay a run and explain its first decision point."""
    path = shlex.quote(str(row.get("path") or row["source"]))
    if row["status"] != "ok":
        return [f"colav-explain validate {path}", f"colav-explain run {path}"]
    first = row.get("first_maneuver_time_s")
    explain = f"colav-explain explain {path}"
    if first is not None:
        explain += f" --at {max(0.0, float(first) - LOOK_AHEAD_LEAD_S):g}"
    return [f"colav-explain run {path}", explain]


def _badness(row: dict[str, Any]) -> tuple[float, ...]:
    """Sort key, worst first: failures, collisions, broken invariants, then the smallest clearance and score."""
    if row["status"] != "ok":
        return (0.0,)
    clearance = row["min_clearance_m"] if row["min_clearance_m"] is not None else math.inf
    scores = [t["rule_score"] for t in row["targets"] if t.get("rule_score") is not None]
    return (1.0, 0.0 if row["collision"] else 1.0, 0.0 if not row["invariants_ok"] else 1.0, clearance,
            min(scores, default=1.0))


def _fmt(value: Any, digits: int = 0) -> str:
    if value is None:
        return "–"
    if isinstance(value, float):
        return f"{value:.{digits}f}"
    return html.escape(str(value))


def _worst_table(rows: Sequence[dict[str, Any]]) -> str:
    head = ("<tr><th>scenario</th><th>kind</th><th>own ship</th><th>outcome</th><th>min clearance (m)</th>"
            "<th>worst rule score</th><th>first maneuver</th><th>invariants</th><th>replay and explain</th></tr>")
    body = []
    for r in sorted(rows, key=_badness)[:WORST_CASES]:
        cmds = "<br>".join(f"<code>{html.escape(c)}</code>" for c in replay_commands(r))
        if r["status"] != "ok":
            body.append(f"<tr class='case'><td>{_fmt(r['scenario_id'])}</td><td>–</td><td>–</td>"
                        f"<td class='bad'>failed: {_fmt(r['error'])}</td><td>–</td><td>–</td><td>–</td><td>–</td>"
                        f"<td>{cmds}</td></tr>")
            continue
        scores = [t["rule_score"] for t in r["targets"] if t.get("rule_score") is not None]
        first = (f"t = {r['first_maneuver_time_s']:g} s, {r['first_maneuver_direction']}"
                 f" (TCPA {_fmt(r['first_maneuver_tcpa_s'])} s)") if r["first_maneuver_time_s"] is not None else "none"
        outcome = "<span class='bad'>collision</span>" if r["collision"] else "clear"
        inv = "ok" if r["invariants_ok"] else "<span class='bad'>broken</span>"
        body.append(f"<tr class='case'><td>{_fmt(r['scenario_id'])}</td><td>{_fmt(r['kind'])}</td>"
                    f"<td>{_fmt(r['own_vessel'])}</td><td>{outcome}</td><td>{_fmt(r['min_clearance_m'])}</td>"
                    f"<td>{_fmt(min(scores) if scores else None, 2)}</td><td>{html.escape(first)}</td>"
                    f"<td>{inv}</td><td>{cmds}</td></tr>")
    return f"<table id='worst'>{head}{''.join(body)}</table>"


def _score_table(targets: Sequence[dict[str, Any]]) -> str:
    """Mean of each score, and the smallest clearance, per situation."""
    head = "".join(f"<th>{html.escape(c)}</th>" for c in ("situation", "targets", "min clearance (m)", *RULE_COLUMNS))
    body = []
    for s in _SITUATION_ORDER:
        group = [t for t in targets if t["situation"] == s]
        if not group:
            continue
        cells = [s, len(group), min(t["clearance_m"] for t in group)]
        for name in RULE_COLUMNS:
            values = [float(t[name]) for t in group if t.get(name) is not None]
            cells.append(sum(values) / len(values) if values else None)
        body.append("<tr>" + "".join(f"<td>{_fmt(v, 2 if i > 2 else 0)}</td>" for i, v in enumerate(cells)) + "</tr>")
    return f"<table id='scores'><tr>{head}</tr>{''.join(body)}</table>"


def _figure_html(name: str, fig: Figure, caption: str) -> str:
    return (f"<figure><img data-plot='{name}' alt='{html.escape(caption)}' src='data:image/png;base64,{_png(fig)}'>"
            f"<figcaption>{html.escape(caption)}</figcaption></figure>")


def report_html(rows: Sequence[dict[str, Any]], manifest: dict[str, Any]) -> str:
    """The whole report page."""
    ok = [r for r in rows if r["status"] == "ok"]
    targets = target_rows(ok)
    planner = sum(float(r["planner_time_s"]) for r in ok)
    facts = [("scenarios", len(rows)), ("run", len(ok)), ("failed", len(rows) - len(ok)),
             ("collisions", sum(bool(r["collision"]) for r in ok)),
             ("runs with a broken explanation invariant", sum(not r["invariants_ok"] for r in ok)),
             ("back on route at the end", sum(r["back_on_route"] is True for r in ok)),
             ("runs too short to judge the return to the route", sum(r["back_on_route"] is None for r in ok)),
             ("planner time, all runs (s)", f"{planner:.1f}"),
             ("package version", manifest.get("package_version")), ("git commit", manifest.get("git_commit")),
             ("executor", manifest.get("settings", {}).get("executor"))]
    facts_html = "".join(f"<tr><th>{html.escape(k)}</th><td>{_fmt(v)}</td></tr>" for k, v in facts)
    figures = [
        _figure_html("clearance", _histogram(_by_situation(targets, "clearance_m"), "clearance (m)",
                                             "Clearance by situation"),
                     "Minimum separation minus the two half-lengths, per target, by the target's situation"),
        _figure_html("tcpa", _histogram(_by_situation(targets, "first_action_tcpa_s"), "TCPA at first action (s)",
                                        "First-action TCPA by situation"),
                     "Time to CPA of each relevant target when the own ship first manoeuvred"),
        _figure_html("score", _histogram(_by_situation(targets, "rule_score"), "score (0–1)",
                                         "COLREG score of the governing rule"),
                     "Rule 13, 14, 15 or 17 score (Woerner 2019 / Hagen 2023) per target, by situation"),
        _figure_html("safety", _histogram(_by_situation(targets, "safety"), "score (0–1)", "Safety score"),
                     "Safety score at CPA (Hagen 2023 Eq. 2) per target, by situation"),
        _figure_html("changes", _changes_figure(rows), "Number of changes of the chosen maneuver per run"),
    ]
    failures = [r for r in rows if r["status"] != "ok"]
    failures_html = ("<p>None.</p>" if not failures else "<table id='failures'><tr><th>source</th><th>error</th></tr>"
                     + "".join(f"<tr><td>{_fmt(r['source'])}</td><td>{_fmt(r['error'])}</td></tr>" for r in failures)
                     + "</table>")
    settings = html.escape(json.dumps(manifest.get("settings", {}), indent=1))
    return (f"<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'><title>colav-explain batch report</title>"
            f"<style>{_CSS}</style></head><body><h1>colav-explain batch report</h1>"
            f"<table id='facts'>{facts_html}</table><h2>Distributions</h2>{''.join(figures)}"
            f"<h2>Mean scores by situation</h2>{_score_table(targets)}"
            f"<h2>Worst cases</h2><p>Failures first, then collisions, broken explanation invariants, the smallest "
            f"clearance and the lowest rule score. Each command runs from the folder the batch was started in.</p>"
            f"{_worst_table(rows)}<h2>Failures</h2>{failures_html}"
            f"<h2>Settings</h2><pre>{settings}</pre></body></html>\n")


def write_report(rows: Sequence[dict[str, Any]], out_dir: Path) -> Path:
    """Write ``report.html`` into the batch folder (reads its manifest)."""
    manifest_path = out_dir / MANIFEST
    manifest = json.loads(manifest_path.read_text(encoding="utf-8")) if manifest_path.exists() else {}
    path = out_dir / REPORT
    path.write_text(report_html(rows, manifest), encoding="utf-8")
    return path
