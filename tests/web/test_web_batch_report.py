"""The batch report opens offline in Debian's chromium, shows its plots, and its replay commands work."""

from __future__ import annotations

import shlex
import subprocess
import sys
from pathlib import Path

import pytest

from colav_explain.batch.runner import run_batch
from colav_explain.present.batch_report import write_report

pytestmark = pytest.mark.browser
REPO = Path(__file__).resolve().parents[2]
PLOTS = ["clearance", "tcpa", "score", "safety", "changes"]


@pytest.fixture(scope="module")
def report(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("in")
    (folder / "broken.yaml").write_text("format_version: 1\nid: [broken\n", encoding="utf-8")
    result = run_batch(["trial-1-head-on", str(folder)], tmp_path_factory.mktemp("out"), workers=1, quiet=True)
    return write_report(result.rows, result.out_dir)


def test_report_opens_offline_and_shows_every_plot(browser, report):
    context = browser.new_context(viewport={"width": 1300, "height": 900}, offline=True)
    page = context.new_page()
    errors: list[str] = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.goto(report.as_uri())
    plots = page.evaluate("""[...document.querySelectorAll('img[data-plot]')].map(i => ({
        name: i.dataset.plot, complete: i.complete, width: i.naturalWidth, height: i.naturalHeight,
        shown: i.getBoundingClientRect().width}))""")
    assert [p["name"] for p in plots] == PLOTS
    for p in plots:
        assert p["complete"] and p["width"] > 200 and p["height"] > 100 and p["shown"] > 200, p
    means = page.evaluate("[...document.querySelectorAll('#scores tr')].slice(1).map(r => r.innerText.split('\\t'))")
    assert [m[:2] for m in means] == [["head-on", "1"]]                  # trial 1: one head-on target
    rows = page.evaluate("[...document.querySelectorAll('#worst tr.case')].map(r => r.innerText)")
    assert len(rows) == 2
    assert rows[0].startswith("broken") and "failed" in rows[0]          # failures first
    assert "trial-1-head-on" in rows[1] and "colav-explain explain" in rows[1]
    context.close()
    assert not errors, errors


def test_the_reported_command_replays_and_explains_the_case(browser, report):
    page = browser.new_page()
    page.goto(report.as_uri())
    commands = page.evaluate("[...document.querySelectorAll('#worst tr.case')][1].querySelectorAll('code')"
                             ".length ? [...[...document.querySelectorAll('#worst tr.case')][1]"
                             ".querySelectorAll('code')].map(c => c.innerText) : []")
    page.close()
    explain = next(c for c in commands if c.startswith("colav-explain explain"))
    args = shlex.split(explain)[1:]
    out = subprocess.run([sys.executable, "-m", "colav_explain", *args], capture_output=True, text=True, cwd=REPO,
                         timeout=120, check=False)
    assert out.returncode == 0, out.stderr
    direct = subprocess.run([sys.executable, "-m", "colav_explain", "explain", "trial-1-head-on", "--at", "10"],
                            capture_output=True, text=True, cwd=REPO, timeout=120, check=False)
    assert out.stdout.startswith("In 60 s (t = 70 s, heading 000°)")      # trial 1's first decision, 60 s ahead
    assert "the CAS will alter course 30° to starboard" in out.stdout and out.stdout == direct.stdout
