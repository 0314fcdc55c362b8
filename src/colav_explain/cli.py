"""The ``colav-explain`` command: argparse → public API → text or JSON. No logic of its own.

Exit codes: 0 success, 2 bad input or usage (with the file, key path and what was expected), 1 an
unexpected internal error (reported in one line, never a traceback, unless ``COLAV_EXPLAIN_DEBUG`` is set).
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import NoReturn

from colav_explain.errors import ColavError, InputError


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:
        self.print_usage(sys.stderr)
        self.exit(2, f"{self.prog}: error: {message}\n")


def _write(text: str, out: str) -> None:
    if out == "-":
        sys.stdout.write(text + "\n")
    else:
        try:
            Path(out).write_text(text + "\n", encoding="utf-8")
        except OSError as exc:
            raise InputError(f"cannot write {out}: {exc.strerror}") from None


def _cmd_validate(args: argparse.Namespace) -> int:
    from colav_explain.errors import ScenarioError
    from colav_explain.pipeline import build_params
    from colav_explain.scenario.io import load_scenario_file

    bad = 0
    for f in args.files:
        try:
            build_params(load_scenario_file(f))
            print(f"{f}: ok")
        except ScenarioError as exc:
            bad += 1
            for p in exc.problems:
                print(str(p), file=sys.stderr)
    return 2 if bad else 0


def _cmd_list(_: argparse.Namespace) -> int:
    from colav_explain.scenario import library

    for sid in library.list_ids():
        print(f"{sid:<45} {library.load(sid).title}")
    return 0


def _cmd_run(args: argparse.Namespace) -> int:
    from colav_explain.pipeline import run_scenario
    from colav_explain.present.serialize import dumps, run_dict
    from colav_explain.scenario.library import load
    from colav_explain.summary import run_summary

    run = run_scenario(load(args.scenario))
    if args.json:
        _write(dumps(run_dict(run)), args.json)
    if args.json != "-":
        print(run_summary(run))
    return 0


def _cmd_bench(args: argparse.Namespace) -> int:
    from colav_explain.bench import format_report, run_benchmarks

    if args.repeats < 1 or args.cold_repeats < 0:
        raise InputError("bench: expected --repeats >= 1 and --cold-repeats >= 0")
    report = run_benchmarks(repeats=args.repeats, cold_repeats=args.cold_repeats)
    return _emit(format_report(report), report, args.json)


def _explain_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("scenario", help="library id or scenario file")
    p.add_argument("--at", type=float, default=0.0, metavar="SECONDS",
                   help="time of the run from which to look ahead for the next decision point (default 0)")
    p.add_argument("--json", metavar="OUT", help="write the explanation document to OUT ('-' for stdout)")


def _emit(text: str, doc: dict[str, object], json_out: str | None) -> int:
    """Write the JSON document if asked, and print the text unless the JSON goes to standard output."""
    if json_out:
        from colav_explain.present.serialize import dumps

        _write(dumps(doc), json_out)
    if json_out != "-":
        print(text)
    return 0


def _cmd_explain(args: argparse.Namespace) -> int:
    from colav_explain.present.commands import explain_command

    return _emit(*explain_command(args.scenario, at_time_s=args.at, alternative=args.alternative, foil=args.foil,
                                  horizon_s=args.limit), args.json)


def _cmd_ask(args: argparse.Namespace) -> int:
    from colav_explain.present.commands import ask_command

    return _emit(*ask_command(args.scenario, args.question, at_time_s=args.at), args.json)


def _cmd_serve(args: argparse.Namespace) -> int:
    from colav_explain.present.web.server import serve

    serve(host=args.host, port=args.port, db_path=args.db, scenario=args.scenario, allow_hosts=tuple(args.allow_host))
    return 0


def _cmd_render(args: argparse.Namespace) -> int:
    from colav_explain.present.render import render_command

    print(render_command(args.scenario, args.out, at_time_s=args.at, palette=args.palette))
    return 0


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of every sub-command."""
    parser = _Parser(prog="colav-explain", description="Contrastive explanations for an SB-MPC collision "
                                                       "avoidance system: simulate, explain, supervise.")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    p = sub.add_parser("validate", help="check scenario files; exit 2 with every problem if any")
    p.add_argument("files", nargs="+", metavar="FILE")
    p.set_defaults(func=_cmd_validate)
    p = sub.add_parser("list", help="list the built-in scenario library")
    p.set_defaults(func=_cmd_list)
    p = sub.add_parser("run", help="run a scenario's closed loop and summarise it")
    p.add_argument("scenario", help="library id or scenario file")
    p.add_argument("--json", metavar="OUT", help="write the run document to OUT ('-' for stdout)")
    p.set_defaults(func=_cmd_run)
    p = sub.add_parser("explain", help="explain the next decision point contrastively")
    _explain_args(p)
    p.add_argument("--alternative", metavar="CHARACTERISTIC",
                   help="characteristic of the alternative foil (reduced-speed, port-turn, starboard-turn, "
                        "closer-to-route, farther-from-route); default: suggested per situation")
    p.add_argument("--foil", metavar="COURSE_DEG,SPEED_FACTOR", help="a specific candidate as the requested foil")
    p.add_argument("--limit", type=float, default=120.0, metavar="SECONDS",
                   help="how far ahead to look for the decision point (default 120 s)")
    p.set_defaults(func=_cmd_explain)
    p = sub.add_parser("ask", help="ask a question in words, e.g. \"why not turn to port?\"")
    _explain_args(p)
    p.add_argument("question")
    p.set_defaults(func=_cmd_ask)
    p = sub.add_parser("serve", help="serve the supervisor interface (default http://127.0.0.1:8765)")
    p.add_argument("--host", default="127.0.0.1")
    p.add_argument("--port", type=int, default=8765)
    p.add_argument("--db", default=None, help="SQLite file for decisions and study records")
    p.add_argument("--scenario", default="trial-1-head-on", help="scenario the page opens on")
    p.add_argument("--allow-host", action="append", default=[], metavar="NAME",
                   help="also answer requests whose Host header names NAME (default: loopback names and --host)")
    p.set_defaults(func=_cmd_serve)
    p = sub.add_parser("render", help="export a PNG snapshot or a GIF of a run")
    p.add_argument("scenario")
    p.add_argument("--out", required=True, help="output .png (snapshot) or .gif (animation)")
    p.add_argument("--at", type=float, default=None, metavar="SECONDS",
                   help="PNG: snapshot time (default: the first decision point); GIF: start time (default 0)")
    p.add_argument("--palette", default="dusk", choices=["day", "dusk", "night"])
    p.set_defaults(func=_cmd_render)
    p = sub.add_parser("bench", help="time the planner, a whole trial run, an explanation and the cold start")
    p.add_argument("--repeats", type=int, default=50, help="calls per planner case (default 50; fewer for the rest)")
    p.add_argument("--cold-repeats", type=int, default=3, metavar="N",
                   help="fresh processes per cold-start figure (default 3; 0 skips the cold start)")
    p.add_argument("--json", metavar="OUT", help="also write the report as JSON to OUT ('-' for stdout only)")
    p.set_defaults(func=_cmd_bench)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``colav-explain`` command."""
    args = build_parser().parse_args(argv)
    try:
        return int(args.func(args))
    except InputError as exc:
        for p in exc.problems:
            print(f"error: {p}", file=sys.stderr)
        return 2
    except ColavError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        return 130
    except BrokenPipeError:  # output piped into e.g. `head`: not an error of ours
        sys.stderr.close()
        return 0
    except Exception as exc:  # an internal defect: one line, never a traceback (unless debugging)
        if os.environ.get("COLAV_EXPLAIN_DEBUG"):
            raise
        print(f"internal error: {type(exc).__name__}: {exc} (set COLAV_EXPLAIN_DEBUG=1 for a traceback)",
              file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
