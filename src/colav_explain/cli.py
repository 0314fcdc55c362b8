"""The ``colav-explain`` command: argparse → public API → text or JSON. No logic of its own.

Exit codes: 0 success, 2 bad input or usage (with the file, key path and what was expected), 1 an
unexpected internal error (reported in one line, never a traceback, unless ``COLAV_EXPLAIN_DEBUG`` is set).
"""

from __future__ import annotations

import argparse
import atexit
import gc
import os
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, NoReturn

from colav_explain.errors import ColavError, InputError, Problem

if TYPE_CHECKING:
    from colav_explain.scenario.picture import PictureOptions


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
    from colav_explain.run_setup import build_params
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
    from colav_explain.scenario.library import load
    from colav_explain.summary import run_summary

    run = run_scenario(load(args.scenario))
    if args.json:
        from colav_explain.present.serialize import dumps, run_dict

        _write(dumps(run_dict(run)), args.json)
    if args.json != "-":
        print(run_summary(run))
    return 0


def _cmd_generate(args: argparse.Namespace) -> int:
    from colav_explain.scenario.generate import generate, write

    paths = write(generate(args.kind, args.count, args.seed, args.vessel), args.out)
    print(f"wrote {len(paths)} {args.kind} encounters (seed {args.seed}, {args.vessel}) to {args.out}")
    return 0


def _cmd_bench(args: argparse.Namespace) -> int:
    from colav_explain.bench import format_report, run_benchmarks

    if args.repeats < 1 or args.cold_repeats < 0 or args.pairs < 1:
        raise InputError("bench: expected --repeats >= 1, --cold-repeats >= 0 and --pairs >= 1")
    if args.baseline is not None:
        from colav_explain.bench_compare import compare, format_comparison

        comparison = compare(args.baseline, pairs=args.pairs)
        return _emit(format_comparison(comparison), comparison, args.json)
    report = run_benchmarks(repeats=args.repeats, cold_repeats=args.cold_repeats)
    return _emit(format_report(report), report, args.json)


def _cmd_batch(args: argparse.Namespace) -> int:
    from colav_explain.batch.runner import run_batch
    from colav_explain.present.batch_report import write_report
    from colav_explain.present.serialize import run_dict

    result = run_batch(args.inputs, args.out, workers=args.workers, dask=args.dask, keep_runs=args.keep_runs,
                       quiet=args.quiet, document=run_dict)
    report = write_report(result.rows, result.out_dir)
    if not args.quiet:
        print(f"{len(result.rows)} scenarios ({result.ran} run now): {len(result.rows) - result.failed} ok, "
              f"{result.failed} failed, {result.collisions} with a collision")
        print(f"summary: {result.out_dir / 'summary.parquet'} (and .csv); report: {report}")
    return 0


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

    udp = None
    if args.nmea_udp is not None:
        from colav_explain.present.web.live import parse_address

        udp = parse_address(args.nmea_udp, args.nmea_allow_remote)
    if args.live_period <= 0:
        raise InputError(Problem("--live-period", "", f"expected a period > 0 s, got {args.live_period:g}"))
    serve(host=args.host, port=args.port, db_path=args.db, scenario=args.scenario, nmea_udp=udp,
          nmea_own_mmsi=args.nmea_own_mmsi, live_period_s=args.live_period,
          allow_hosts=tuple(args.allow_host))
    return 0


def _cmd_render(args: argparse.Namespace) -> int:
    from colav_explain.present.render import render_command

    print(render_command(args.scenario, args.out, at_time_s=args.at, palette=args.palette))
    return 0


def _iso_time(text: str | None, option: str) -> float | None:
    """An ISO 8601 time (UTC unless it says otherwise) as UNIX seconds."""
    if text is None:
        return None
    from datetime import UTC, datetime

    try:
        when = datetime.fromisoformat(text)
    except ValueError:
        raise InputError(Problem(option, "", f"expected an ISO 8601 time such as 2025-01-01T00:00:00Z, "
                                             f"got {text!r}")) from None
    return (when if when.tzinfo else when.replace(tzinfo=UTC)).timestamp()


def _planner_overrides(path: str | None) -> dict[str, object]:
    if path is None:
        return {}
    import yaml

    try:
        data = yaml.safe_load(Path(path).read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, yaml.YAMLError) as exc:
        raise InputError(Problem(path, "", f"cannot read the planner settings: {exc}")) from None
    if not isinstance(data, dict):
        raise InputError(Problem(path, "", "expected a mapping of planner parameters (as under a scenario's planner)"))
    return data


def _picture_options(args: argparse.Namespace) -> PictureOptions:
    from colav_explain.scenario.picture import PictureOptions
    from colav_explain.units import knots_to_mps

    stem = Path(args.out).stem
    return PictureOptions(own_mmsi=args.own_mmsi, at_unix_s=_iso_time(args.at, "--at"), duration_s=args.duration,
                          max_age_s=args.max_age, model=args.model, planner=_planner_overrides(args.planner),
                          route_speed_mps=None if args.route_speed_kn is None else knots_to_mps(args.route_speed_kn),
                          scenario_id=stem, title=f"AIS picture from {Path(args.file).name}")


def _finish_import(document: dict[str, object], out: str, read: str, skipped: dict[str, int],
                   notes: list[str]) -> int:
    """Validate the imported document as a scenario file named ``out``, write it and report what was left out."""
    from colav_explain.run_setup import build_params
    from colav_explain.scenario.io import dump_document, parse_scenario

    scenario = parse_scenario(document, out)
    build_params(scenario)
    _write(dump_document(document).rstrip("\n"), out)
    print(f"{out}: own ship and {len(scenario.targets)} targets, {scenario.duration_s:g} s (read {read})")
    for why, n in sorted(skipped.items(), key=lambda kv: (-kv[1], kv[0])):
        print(f"  skipped {n}: {why}")
    for note in notes:
        print(f"  note: {note}")
    return 0


def _cmd_import_nmea(args: argparse.Namespace) -> int:
    from colav_explain.scenario.nmea import import_nmea

    picture, sentences = import_nmea(args.file, _picture_options(args))
    return _finish_import(picture.document, args.out, f"{sentences} sentences", picture.skipped, picture.notes)


def _cmd_import_ais_csv(args: argparse.Namespace) -> int:
    from colav_explain.scenario.ais_csv import read_ais_csv
    from colav_explain.scenario.picture import build_picture

    reports, statics, skipped, rows = read_ais_csv(args.file, args.own_mmsi)
    if not reports:
        raise InputError(Problem(args.file, "", f"no usable AIS position report in {rows} rows"))
    picture = build_picture(reports, statics, [], _picture_options(args))
    picture.skipped.update(skipped)
    return _finish_import(picture.document, args.out, f"{rows} rows", picture.skipped, picture.notes)


def _cmd_import_trafficgen(args: argparse.Namespace) -> int:
    from colav_explain.scenario.trafficgen import import_trafficgen

    picture = import_trafficgen(args.file, Path(args.out).stem, model=args.model, duration_s=args.duration)
    return _finish_import(picture.document, args.out, "1 traffic situation", picture.skipped, picture.notes)


def _cmd_export_nmea(args: argparse.Namespace) -> int:
    from colav_explain.present.nmea_export import ExportOptions, export_nmea, run_document
    from colav_explain.scenario.model import GeoOrigin

    options = ExportOptions(interval_s=args.interval, own_mmsi=args.own_mmsi)
    start = _iso_time(args.start, "--start")
    if start is not None:
        options = ExportOptions(args.interval, round(start), args.own_mmsi)
    if args.origin is not None:
        try:
            lat, lon = (float(v) for v in args.origin.split(","))
        except ValueError:
            raise InputError(Problem("--origin", "", f"expected LAT,LON in degrees, got {args.origin!r}")) from None
        if not (-90 <= lat <= 90 and -180 <= lon <= 180):
            raise InputError(Problem("--origin", "", f"expected latitude −90…90 and longitude −180…180, got "
                                                     f"{args.origin!r}"))
        options = ExportOptions(options.interval_s, options.start_unix_s, options.own_mmsi, GeoOrigin(lat, lon))
    lines = export_nmea(run_document(args.source), options)
    _write("\n".join(lines), args.out)
    print(f"{args.out}: {len(lines)} NMEA sentences")
    return 0


def _import_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("--out", required=True, help="scenario file to write (.yaml); its name is the scenario id")
    p.add_argument("--at", metavar="ISO_TIME", help="scenario start (default: the own ship's first report)")
    p.add_argument("--duration", type=float, metavar="SECONDS", help="default: up to the own ship's last report")
    p.add_argument("--max-age", type=float, default=180.0, metavar="SECONDS",
                   help="ships whose last report before the start is older are stale and left out (default 180)")
    p.add_argument("--model", help="own-ship vessel model (default: nearest the own ship's AIS length)")
    p.add_argument("--planner", metavar="FILE", help="YAML mapping of planner settings (not carried by AIS)")
    p.add_argument("--route-speed-kn", type=float, metavar="KNOTS",
                   help="the own ship's planned speed (not carried by AIS; default: its SOG at the start)")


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
    p.add_argument("--nmea-udp", metavar="HOST:PORT",
                   help="keep a live picture from NMEA arriving on this UDP address, e.g. 127.0.0.1:10110")
    p.add_argument("--nmea-own-mmsi", type=int, help="the own ship in the live feed (default: the AIVDO reports)")
    p.add_argument("--nmea-allow-remote", action="store_true", help="allow a non-loopback --nmea-udp address")
    p.add_argument("--live-period", type=float, default=5.0, metavar="SECONDS",
                   help="how often the live picture is planned and explained (default 5 s, the planner period)")
    p.set_defaults(func=_cmd_serve)
    p = sub.add_parser("render", help="export a PNG snapshot or a GIF of a run")
    p.add_argument("scenario")
    p.add_argument("--out", required=True, help="output .png (snapshot) or .gif (animation)")
    p.add_argument("--at", type=float, default=None, metavar="SECONDS",
                   help="PNG: snapshot time (default: the first decision point); GIF: start time (default 0)")
    p.add_argument("--palette", default="dusk", choices=["day", "dusk", "night"])
    p.set_defaults(func=_cmd_render)
    from colav_explain.scenario.generate import KINDS, VESSELS

    p = sub.add_parser("generate", help="write random collision-course encounters as scenario files")
    p.add_argument("--kind", required=True, choices=KINDS)
    p.add_argument("--count", type=int, default=10, metavar="N")
    p.add_argument("--seed", type=int, default=0, metavar="S")
    p.add_argument("--vessel", default="telemetron", choices=sorted(VESSELS), help="own-ship model")
    p.add_argument("--out", required=True, metavar="DIR", help="folder for the scenario files")
    p.set_defaults(func=_cmd_generate)
    p = sub.add_parser("batch", help="run many scenarios (files, folders, ids): summary table, COLREG scores, report")
    p.add_argument("inputs", nargs="+", metavar="SCENARIOS_OR_DIRS")
    p.add_argument("--out", required=True, metavar="DIR", help="batch folder (an interrupted batch resumes in it)")
    p.add_argument("--workers", type=int, default=None, metavar="N",
                   help="parallel runs (default: the cores; 1: serial, in this process)")
    p.add_argument("--dask", default=None, metavar="ADDRESS|local",
                   help="run on a Dask cluster (scheduler address) or a local one; needs the [dask] extra")
    p.add_argument("--keep-runs", action="store_true", help="keep every full run document (gzip), not only collisions")
    p.add_argument("--quiet", action="store_true", help="no progress bar and no summary lines")
    p.set_defaults(func=_cmd_batch)
    p = sub.add_parser("import", help="make a scenario from recorded traffic (NMEA/AIS)")
    imports = p.add_subparsers(dest="format", required=True, parser_class=_Parser)
    q = imports.add_parser("nmea", help="AIVDM/AIVDO sentences (types 1/2/3, 5, 18, 19, 24) with tag-block times")
    q.add_argument("file")
    q.add_argument("--own-mmsi", type=int, help="the own ship (default: the AIVDO reports' MMSI)")
    _import_args(q)
    q.set_defaults(func=_cmd_import_nmea)
    q = imports.add_parser("ais-csv", help="AIS CSV (MarineCadastre, Danish Maritime Authority, generic columns)")
    q.add_argument("file")
    q.add_argument("--own-mmsi", type=int, required=True, help="the own ship")
    _import_args(q)
    q.set_defaults(func=_cmd_import_ais_csv)
    q = imports.add_parser("trafficgen", help="a DNV maritime-schema TrafficSituation (JSON, lat/lon, knots)")
    q.add_argument("file")
    q.add_argument("--out", required=True, help="scenario file to write (.yaml); its name is the scenario id")
    q.add_argument("--model", help="own-ship vessel model (default: nearest the own ship's length)")
    q.add_argument("--duration", type=float, metavar="SECONDS",
                   help="default: the own ship's time along its route, at most 3600 s")
    q.set_defaults(func=_cmd_import_trafficgen)
    p = sub.add_parser("export", help="write a run as NMEA for a chart plotter")
    exports = p.add_subparsers(dest="format", required=True, parser_class=_Parser)
    q = exports.add_parser("nmea", help="own ship as AIVDO, targets as AIVDM (types 1 and 5), route as WPL/RTE")
    q.add_argument("source", metavar="RUN_OR_SCENARIO", help="a run document (.json) or a scenario id or file")
    q.add_argument("--out", required=True)
    q.add_argument("--interval", type=int, default=5, metavar="SECONDS", help="position report interval (default 5)")
    q.add_argument("--start", metavar="ISO_TIME", help="time of the run's t = 0 (default 2025-01-01T00:00:00Z)")
    q.add_argument("--own-mmsi", type=int, default=257_999_000, help="targets get the following MMSIs")
    q.add_argument("--origin", metavar="LAT,LON", help="where a run in plain metres is placed (default 63.44,10.40)")
    q.set_defaults(func=_cmd_export_nmea)
    p = sub.add_parser("bench", help="time the planner, a whole trial run, an explanation and the cold start")
    p.add_argument("--repeats", type=int, default=50, help="calls per planner case (default 50; fewer for the rest)")
    p.add_argument("--cold-repeats", type=int, default=3, metavar="N",
                   help="fresh processes per cold-start figure (default 3; 0 skips the cold start)")
    p.add_argument("--baseline", metavar="SRC", help="instead, compare the planner with the checkout whose src/ "
                   "directory is SRC: alternating fresh processes, ratios per pair")
    p.add_argument("--pairs", type=int, default=10, help="with --baseline: pairs of processes (default 10)")
    p.add_argument("--json", metavar="OUT", help="also write the report as JSON to OUT ('-' for stdout only)")
    p.set_defaults(func=_cmd_bench)
    return parser


def _joined_foil(argv: Sequence[str]) -> list[str]:
    """``--foil -30,1`` as ``--foil=-30,1``: argparse takes a value starting with '-' (a port turn) for an option."""
    out: list[str] = []
    for token in argv:
        if out and out[-1] == "--foil" and token[:1] == "-" and token[1:2].isdigit():
            out[-1] = f"--foil={token}"
        else:
            out.append(token)
    return out


_LONG_RUNNING = frozenset({"serve", "batch", "bench"})
"""Commands that run for long or time the library in-process: their process keeps Python's cyclic garbage collector
on. Every other command does one job bounded by its input (a run by the run-cost budget of ``scenario.limits``)."""


def start_as_program() -> None:
    """Settings of a process that *is* the command (not of a program calling :func:`main`); no result changes.

    - BLAS (OpenBLAS behind numpy) with one thread unless ``OPENBLAS_NUM_THREADS`` is set: its pool, started by
      ``import numpy``, spins ~0.14 s of CPU time on another core; no command multiplies large matrices.
    - No cyclic garbage collection (:func:`main` turns it back on for :data:`_LONG_RUNNING` commands): the
      imports and numba's set-up make ~110 000 long-lived objects that every full collection walks (~0.15 s in
      a ``run``), and a whole run leaves only ~2 000 unreachable ones.
    - At exit, :func:`gc.freeze` before the interpreter shuts down, so that its final collections do not walk and
      free those objects one by one (~0.3 s): the operating system takes the memory back; the command's files are
      closed by then and standard output is flushed as usual.
    """
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    gc.disable()
    atexit.register(gc.freeze)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``colav-explain`` command; ``argv`` None: this process is the command (``sys.argv``)."""
    if argv is None:
        start_as_program()
    args = build_parser().parse_args(_joined_foil(sys.argv[1:] if argv is None else argv))
    if argv is None and args.command in _LONG_RUNNING:
        gc.enable()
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
