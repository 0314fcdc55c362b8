"""Print issue 7's seamanship acceptance figures: the library plus generated encounters, defaults only.

Usage: python scripts/seamanship.py [--count 300] [--seed 7] [--jobs 1] [--no-library] [--worst 10]
``--count`` encounters are spread evenly over every kind and both own-ship models (telemetron, ferry);
the library scenarios run with their own files (``ferry-head-on`` and the others use defaults).
"""

from __future__ import annotations

import argparse
import sys
from concurrent.futures import ProcessPoolExecutor
from itertools import product

from colav_explain.pipeline import run_scenario
from colav_explain.scenario import library
from colav_explain.scenario.generate import KINDS, VESSELS, generate
from colav_explain.scenario.io import parse_scenario
from colav_explain.seamanship import RunFigures, run_figures, summarise


def _figures(doc_or_id: object) -> RunFigures:
    scenario = (library.load(doc_or_id) if isinstance(doc_or_id, str)
                else parse_scenario(doc_or_id, f"{doc_or_id['id']}.yaml"))  # type: ignore[index]
    return run_figures(run_scenario(scenario))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--count", type=int, default=300)
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--no-library", action="store_true")
    ap.add_argument("--worst", type=int, default=10, help="list this many worst encounters")
    ap.add_argument("--progress", action="store_true", help="print each run's id and per-run verdict as it ends")
    args = ap.parse_args(argv)
    combos = list(product(KINDS, sorted(VESSELS)))
    per = -(-args.count // len(combos))
    docs: list[object] = [d for kind, vessel in combos for d in generate(kind, per, args.seed, vessel)]
    items: list[object] = ([] if args.no_library else list(library.list_ids())) + docs
    figures = []
    with ProcessPoolExecutor(max_workers=args.jobs) as pool:
        for f in pool.map(_figures, items):
            figures.append(f)
            if args.progress:
                worst = min((t.clearance_m / t.required_m for t in f.targets), default=float("nan"))
                print(f"{len(figures)}/{len(items)} {f.scenario_id} worst ratio {worst:.2f} first {f.first_action_ok} "
                      f"stand-on {f.stand_on_ok} port {f.port_turns_for_port_crosser} quick {f.quick_changes} "
                      f"route {f.back_on_route} changes {[t.changes for t in f.targets]}", flush=True)
    lib = [f for f in figures if not f.scenario_id.startswith("gen-")]
    gen = [f for f in figures if f.scenario_id.startswith("gen-")]
    for name, group in (("library", lib), ("generated", gen), ("all", figures)):
        if group:
            print(f"== {name}")
            print("\n".join(summarise(group).lines()))
    worst = sorted(((t.clearance_m / t.required_m, f.scenario_id, t) for f in figures for t in f.targets),
                   key=lambda x: x[0])[:args.worst]
    print("== worst clearances (ratio, scenario, target, clearance m, required m, changes)")
    for r, sid, t in worst:
        print(f"{r:5.2f}  {sid:<42} {t.target_id:<6} {t.clearance_m:7.1f} {t.required_m:6.1f} {t.changes}")
    bad = [f.scenario_id for f in figures if f.first_action_ok is False or f.stand_on_ok is False
           or f.port_turns_for_port_crosser or f.quick_changes or f.back_on_route is False]
    print("== runs failing a per-run criterion:", " ".join(bad) if bad else "none")
    return 0


if __name__ == "__main__":
    sys.exit(main())
