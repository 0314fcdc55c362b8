"""The batch runner: same summaries on every executor, failures recorded, interrupted batches resumed."""

from __future__ import annotations

import csv
import gzip
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pyarrow.parquet as pq
import pytest
from batchtools import CROSSING, HEAD_ON, scenario_doc, write_scenario

from colav_explain.batch.outcome import summarise, summarise_run
from colav_explain.batch.runner import JOURNAL, read_journal, run_batch
from colav_explain.cli import main
from colav_explain.metrics import run_metrics
from colav_explain.pipeline import run_scenario
from colav_explain.planner.sbmpc import memory_at_rest
from colav_explain.present.serialize import run_dict
from colav_explain.scenario.generate import encounter_document
from colav_explain.scenario.io import load_scenario_file, parse_scenario
from colav_explain.scenario.library import load
from colav_explain.units import deg

REPO = Path(__file__).resolve().parents[2]
TIMING = ("planner_time_s", "run_time_s")
"""Wall-clock columns: the only ones allowed to differ between two runs of the same batch."""


def summary(out: Path) -> list[dict]:
    rows = pq.read_table(out / "summary.parquet").to_pylist()
    return [{k: v for k, v in r.items() if k not in TIMING} for r in rows]


def run_files(out: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted((out / "runs").glob("*"))}


@pytest.fixture(scope="module")
def serial(scenario_dir: Path, tmp_path_factory: pytest.TempPathFactory):
    out = tmp_path_factory.mktemp("serial")
    return run_batch([str(scenario_dir)], out, workers=1, quiet=True, document=run_dict)


def test_serial_process_pool_and_dask_give_identical_summaries(serial, scenario_dir, tmp_path):
    from distributed import LocalCluster

    pool = run_batch([str(scenario_dir)], tmp_path / "pool", workers=2, quiet=True, document=run_dict)
    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                           dashboard_address=None)
    try:
        on_dask = run_batch([str(scenario_dir)], tmp_path / "dask", workers=2, dask=cluster.scheduler_address,
                            quiet=True, document=run_dict)
    finally:
        cluster.close()
    assert pool.ran == on_dask.ran == 4
    expected = summary(serial.out_dir)
    assert [r["scenario_id"] for r in expected] == ["a-head-on", "b-crossing", "c-broken", "d-bad-speed"]
    assert summary(pool.out_dir) == expected
    assert summary(on_dask.out_dir) == expected
    assert run_files(pool.out_dir) == run_files(serial.out_dir) == run_files(on_dask.out_dir)
    manifest = json.loads((on_dask.out_dir / "manifest.json").read_text())
    assert manifest["settings"]["executor"].startswith("dask tcp://127.0.0.1:")


def test_broken_files_are_recorded_and_the_batch_goes_on(serial, scenario_dir):
    rows = {r["scenario_id"]: r for r in serial.rows}
    assert rows["a-head-on"]["status"] == rows["b-crossing"]["status"] == "ok"
    broken, bad = rows["c-broken"], rows["d-bad-speed"]
    assert broken["status"] == bad["status"] == "failed"
    assert "c-broken.yaml" in broken["error"]
    assert "d-bad-speed.yaml" in bad["error"] and "targets[0].speed_mps" in bad["error"]
    record = json.loads(gzip.decompress((serial.out_dir / broken["failure_record"]).read_bytes()))
    assert record["error"] == broken["error"]
    assert serial.failed == 2


def test_rows_agree_with_the_single_run_command(serial):
    """Minimum separation, collision and first manoeuvre as `colav-explain run` computes them (run_metrics)."""
    for row in serial.rows[:2]:
        scenario = load_scenario_file(row["path"])
        run = run_scenario(scenario)
        m = run_metrics(run)
        assert [t["min_separation_m"] for t in row["targets"]] == pytest.approx(
            [t.min_separation_m for t in m.targets], abs=1e-9)
        assert row["collision"] == m.collision is False
        assert row["first_maneuver_time_s"] == m.first_maneuver_time_s
        assert row["first_maneuver_course_offset_deg"] == pytest.approx(deg(m.first_maneuver_course_offset_rad))
        # the decision points are the plans of the run whose chosen behaviour changed to a manoeuvre
        changed = [p.time_s for prev, p in zip((None, *run.plans), run.plans, strict=False)
                   if p.maneuvers and (prev is None or (prev.chosen_index != p.chosen_index))]
        assert row["decision_times_s"] == changed
        assert row["decision_times_s"][0] == row["first_maneuver_time_s"]
        own_length = run.plans[0].observation.own.model.length_m
        for t, spec in zip(row["targets"], scenario.targets, strict=True):
            assert t["clearance_m"] == pytest.approx(t["min_separation_m"] - (own_length + spec.length_m) / 2)
        assert row["invariants_ok"] is True and all(row["inv_fact_cheapest"])


def test_csv_holds_the_same_rows_as_parquet(serial):
    with (serial.out_dir / "summary.csv").open(encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    table = pq.read_table(serial.out_dir / "summary.parquet").to_pylist()
    assert [r["scenario_id"] for r in rows] == [r["scenario_id"] for r in table]
    assert float(rows[0]["min_clearance_m"]) == table[0]["min_clearance_m"]
    assert json.loads(rows[0]["targets"])[0]["target_id"] == "TS1"
    targets = pq.read_table(serial.out_dir / "targets.parquet").to_pylist()
    assert [(t["scenario_id"], t["situation"]) for t in targets] == [("a-head-on", "head-on"),
                                                                     ("b-crossing", "crossing-give-way")]


def test_compact_run_of_trial_4_is_small_and_faithful(run_by_id):
    scenario = load("trial-4-crossing-give-way-and-stand-on")
    compact = summarise(scenario).compact
    size = len(json.dumps(compact, separators=(",", ":")).encode())
    assert size < 200_000
    run = run_by_id("trial-4-crossing-give-way-and-stand-on")
    assert compact["own_ship"]["north_m"] == pytest.approx(list(run.own_north_m), abs=0.05 + 1e-9)
    assert compact["targets"][1]["east_m"] == pytest.approx(list(run.targets_east_m[1]), abs=0.05 + 1e-9)
    assert len(compact["plans"]) == len(run.plans)
    for entry, p in zip(compact["plans"], run.plans, strict=True):
        assert entry["time_s"] == pytest.approx(p.time_s)
        assert entry["course_offset_deg"] == pytest.approx(deg(p.chosen_course_offset_rad))
        assert entry["speed_factor"] == p.chosen_speed_factor
        assert entry["active"] == p.active
        if p.active:
            assert entry["total_cost"] == float(p.total_cost[p.chosen_index])


def _journal_lines(out: Path) -> list[bytes]:
    path = out / JOURNAL
    return path.read_bytes().splitlines(keepends=True) if path.exists() else []


def test_an_interrupted_batch_resumes_without_rerunning_finished_scenarios(tmp_path, cli):
    folder = tmp_path / "in"
    folder.mkdir()
    n = 8  # a run takes ~30 ms on a quick machine: enough of them that the kill after the first lands mid-way
    for i in range(n):
        write_scenario(folder, f"case-{i}", HEAD_ON if i % 2 == 0 else CROSSING)
    out = tmp_path / "out"
    args = [sys.executable, "-m", "colav_explain", "batch", str(folder), "--out", str(out), "--workers", "1",
            "--quiet"]
    proc = subprocess.Popen(args, cwd=REPO, env=dict(os.environ), stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 120
    while len(_journal_lines(out)) < 1 and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.002)
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=30)
    before = _journal_lines(out)
    assert 1 <= len(before) < n, "the batch must really be interrupted mid-way"
    assert not (out / "summary.parquet").exists()
    done = [json.loads(line)["scenario_id"] for line in before]
    # a line cut short by a kill is dropped on resume
    with (out / JOURNAL).open("ab") as f:
        f.write(b'{"source": "half a li')
    result = cli("batch", str(folder), "--out", str(out), "--workers", "1", "--keep-runs")
    assert result.returncode == 0, result.stderr
    assert f"resuming: {len(before)} of {n} scenarios already done" in result.stderr
    after = _journal_lines(out)
    assert after[: len(before)] == before                       # finished rows untouched, not run again
    assert len(after) == n
    ids = [json.loads(line)["scenario_id"] for line in after]
    assert sorted(ids) == sorted(f"case-{i}" for i in range(n)) and ids[: len(done)] == done
    rows = pq.read_table(out / "summary.parquet").to_pylist()
    assert [r["scenario_id"] for r in rows] == sorted(f"case-{i}" for i in range(n))
    assert all(r["status"] == "ok" for r in rows)
    assert rows[0]["full_run"] is None                          # run before the interruption, without --keep-runs
    doc = json.loads(gzip.decompress((out / rows[-1]["full_run"]).read_bytes()))  # the last, run after the resume
    assert doc["scenario_id"] == f"case-{n - 1}" and len(doc["plans"]) == CROSSING["duration_s"] // 5 + 1
    assert (out / "report.html").exists()
    # once more: nothing left to do
    again = run_batch([str(folder)], out, workers=1, quiet=True)
    assert again.ran == 0 and _journal_lines(out) == after


def test_the_output_folder_inside_an_input_folder_is_not_an_input(tmp_path):
    write_scenario(tmp_path, "case", HEAD_ON)
    first = run_batch([str(tmp_path)], tmp_path / "results", workers=1, quiet=True)
    second = run_batch([str(tmp_path)], tmp_path / "results", workers=1, quiet=True)
    assert [r["scenario_id"] for r in second.rows] == ["case"] and first.ran == 1 and second.ran == 0


def test_a_changed_file_is_run_again(tmp_path):
    folder = tmp_path / "in"
    folder.mkdir()
    path = write_scenario(folder, "case", HEAD_ON)
    first = run_batch([str(folder)], tmp_path / "out", workers=1, quiet=True)
    path.write_text(path.read_text().replace("duration_s: 220", "duration_s: 200"))
    assert "duration_s: 200" in path.read_text()
    second = run_batch([str(folder)], tmp_path / "out", workers=1, quiet=True)
    assert first.ran == second.ran == 1
    assert len(read_journal(tmp_path / "out" / JOURNAL)) == 2
    assert second.rows[0]["sha256"] != first.rows[0]["sha256"]


def test_usage_errors_exit_2(tmp_path, capsys):
    assert main(["batch", str(tmp_path / "nowhere.yaml"), "--out", str(tmp_path / "o")]) == 2
    assert "nowhere.yaml: no such scenario file or folder" in capsys.readouterr().err
    empty = tmp_path / "empty"
    empty.mkdir()
    assert main(["batch", str(empty), "--out", str(tmp_path / "o")]) == 2
    assert "expected a folder holding scenario files" in capsys.readouterr().err
    assert main(["batch", "trial-1-head-on", "--out", str(tmp_path / "o"), "--workers", "0"]) == 2
    assert "--workers: expected a positive number of workers, got 0" in capsys.readouterr().err
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize("dask", [None, "local"])
def test_every_worker_computes_on_one_thread(dask):
    from colav_explain.batch.executors import ONE_THREAD, open_executor

    with open_executor(2, dask) as (executor, slots):
        assert slots == 2
        futures = [executor.submit(os.getenv, name) for name in ONE_THREAD]
        assert [f.result(timeout=60) for f in futures] == ["1"] * len(ONE_THREAD)


def test_a_collision_keeps_its_full_run_document(tmp_path):
    folder = tmp_path / "in"
    folder.mkdir()
    write_scenario(folder, "crash", {"target": (40.0, 0.0, 180.0), "duration_s": 20})   # 40 m apart, closing 16 m/s
    write_scenario(folder, "clear", {"target": (2000.0, 0.0, 180.0), "duration_s": 20})
    result = run_batch([str(folder)], tmp_path / "out", workers=1, quiet=True, document=run_dict)
    clear, crash = result.rows
    assert crash["collision"] is True and crash["min_clearance_m"] < 0 and crash["targets"][0]["safety"] == 0.0
    assert clear["collision"] is False and clear["full_run"] is None
    doc = json.loads(gzip.decompress((result.out_dir / crash["full_run"]).read_bytes()))
    assert doc["metrics"]["collision"] is True and doc["scenario_id"] == "crash"
    assert result.collisions == 1


_WARM_UP_THEN_RUN = """
import json, sys
from numba.core.registry import CPUDispatcher
from colav_explain.batch.outcome import summarise, warm_up
from colav_explain.scenario.generate import generate
from colav_explain.scenario.io import parse_scenario
def versions():
    # every kernel version this process holds, loaded from numba's cache or compiled (modules imported late too)
    return sorted(f"{name}.{attr}{sig}" for name, module in list(sys.modules.items())
                  if name.startswith("colav_explain.") for attr, kernel in vars(module).items()
                  if isinstance(kernel, CPUDispatcher) for sig in kernel.signatures)
warm_up()
after_warm_up = versions()
docs = [json.loads(a) for a in sys.argv[1:]] + [dict(generate("crossing-give-way", 1, 3, "ferry")[0], duration_s=150.0)]
for doc in docs:
    summarise(parse_scenario(doc, doc["id"]))
print(json.dumps({"after_warm_up": after_warm_up, "after_runs": versions()}))
"""


def test_warm_up_holds_every_kernel_a_task_runs():
    """After warm_up a fresh process runs tasks with no other kernel version: none loaded or compiled later.

    So a batch's warm-up, run before its workers start, compiles and writes every kernel they need on a cold cache
    (numba caches each version it compiles). The fresh process uses the suite's cache (filled before the workers
    start), so that the test compiles nothing: the versions it holds are what warm_up and the tasks ask for.
    """
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(REPO / "src"), os.environ.get("PYTHONPATH", "")])}
    docs = [json.dumps(scenario_doc(name, geometry)) for name, geometry in (("h", HEAD_ON), ("c", CROSSING))]
    done = subprocess.run([sys.executable, "-c", _WARM_UP_THEN_RUN, *docs], env=env, capture_output=True, text=True,
                          check=True)
    versions = json.loads(done.stdout)
    assert any(".sbmpc._plan_kernel(" in v for v in versions["after_warm_up"])  # the planner's step among them
    assert versions["after_runs"] == versions["after_warm_up"]


def test_back_on_route_is_judged_only_when_the_run_lasts_long_enough():
    """A run cut off just after its last active plan, the ship not back yet, is not judged (None); the whole run is."""
    from dataclasses import replace

    from colav_explain.scenario.library import load
    from colav_explain.seamanship import SETTLE_S

    scenario = load("trial-1-head-on")
    run = run_scenario(scenario)
    last_active_s = max(p.time_s for p in run.plans if p.active)
    assert last_active_s + SETTLE_S < scenario.duration_s  # the library run goes on for minutes after it
    assert summarise(scenario).row["back_on_route"] is True
    cut = replace(scenario, duration_s=last_active_s + 10.0)
    row = summarise(cut).row
    assert row["back_on_route"] is None and abs(row["final_cross_track_m"]) > 25.0  # not back yet, run too short
    assert isinstance(row["final_cross_track_m"], float) and abs(row["final_cross_track_m"]) < 1e4  # still reported


TIMINGS = ("planner_time_s", "run_time_s")


@pytest.mark.parametrize("case", [("multi", 7, 9, "ferry"), ("crossing-give-way", 7, 2, "telemetron")],
                         ids=lambda c: f"{c[0]}-{c[3]}-s{c[1]}-{c[2]:03d}")
def test_a_kept_run_is_made_once_with_the_same_digest_and_document(case):
    # --keep-runs digests the run and writes its whole document from one run (summarise_run): the digest reads only
    # the plans the digest-only loop makes, so the row and the compact run are summarise's, and the record is
    # run_scenario's (gen-multi-ferry-s7-009 skips inactive plans with passed targets in the memory)
    doc = encounter_document(*case)
    scenario = parse_scenario(doc, f"{doc['id']}.yaml")
    outcome, run = summarise_run(scenario)
    alone = summarise(scenario)
    assert {k: v for k, v in outcome.row.items() if k not in TIMINGS} == \
        {k: v for k, v in alone.row.items() if k not in TIMINGS}
    assert outcome.compact == alone.compact and outcome.collision == alone.collision
    skipped = [memory_at_rest(p.observation, run.params, before.memory) is not None
               for before, p in zip(run.states, run.plans, strict=True)]
    assert 0 < sum(skipped) < len(skipped)  # the digest read some plans of the run, not all
    assert run_dict(run) == run_dict(run_scenario(scenario))
