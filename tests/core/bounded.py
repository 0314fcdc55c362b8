"""Run the real CLI in a subprocess under resource limits and report its exit code, CPU time and peak memory."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

CPU_LIMIT_S = 30
"""CPU seconds a call may use (the acceptance bound; CPU time does not depend on the machine's load)."""
MEMORY_LIMIT_BYTES = 1_000_000_000
"""Peak resident memory a call may use."""
WALL_LIMIT_S = 300.0
"""Wall-clock time after which a call counts as hung (a blocked read uses no CPU)."""
ADDRESS_SPACE_BYTES = 4_000_000_000
"""Hard address-space cap of the CLI process, a safety net for the machine (the RSS bound is the assertion)."""

_WRAPPER = f"""
import json, os, resource, subprocess, sys
def limits():
    resource.setrlimit(resource.RLIMIT_CPU, ({CPU_LIMIT_S + 5}, {CPU_LIMIT_S + 10}))
    resource.setrlimit(resource.RLIMIT_AS, ({ADDRESS_SPACE_BYTES}, {ADDRESS_SPACE_BYTES}))
child = subprocess.Popen([sys.executable, "-m", "colav_explain", *sys.argv[2:]], preexec_fn=limits)
_, status, usage = os.wait4(child.pid, 0)
child.returncode = 0
with open(sys.argv[1], "w") as f:
    json.dump({{"code": os.waitstatus_to_exitcode(status), "cpu_s": usage.ru_utime + usage.ru_stime,
               "rss": usage.ru_maxrss * 1024}}, f)
"""
"""A small process between the tests and the CLI: Linux counts the resident size a child had before
``exec`` in its peak, so the CLI is started from this small wrapper, not from the large test process."""


@dataclass(frozen=True)
class Outcome:
    """What one bounded CLI call did."""

    args: tuple[str, ...]
    returncode: int | None
    """None when it was killed at the wall-clock limit."""
    cpu_s: float
    max_rss_bytes: int
    stdout: str
    stderr: str

    def describe(self) -> str:
        return (f"{' '.join(self.args)}: exit {self.returncode}, {self.cpu_s:.1f} s CPU, "
                f"{self.max_rss_bytes / 1e6:.0f} MB; stderr: {self.stderr[-600:]}")


def run_cli(*args: str, cwd: Path) -> Outcome:
    """``colav-explain ARGS`` (``python -m``) with CPU, memory and wall-clock limits; its rusage from ``wait4``."""
    env = {k: v for k, v in os.environ.items() if k != "COLAV_EXPLAIN_DEBUG"}
    env["OPENBLAS_NUM_THREADS"] = "1"
    with tempfile.TemporaryDirectory() as tmp:
        report, out_path, err_path = Path(tmp, "report.json"), Path(tmp, "out"), Path(tmp, "err")
        with out_path.open("wb") as out, err_path.open("wb") as err:
            proc = subprocess.Popen([sys.executable, "-c", _WRAPPER, str(report), *args], cwd=cwd, env=env,
                                    stdout=out, stderr=err, stdin=subprocess.DEVNULL, start_new_session=True)
            try:
                proc.wait(timeout=WALL_LIMIT_S)
            except subprocess.TimeoutExpired:
                os.killpg(proc.pid, signal.SIGKILL)
                proc.wait()
        stdout, stderr = out_path.read_text(errors="replace"), err_path.read_text(errors="replace")
        if not report.exists():
            return Outcome(tuple(args), None, float("nan"), 0, stdout, stderr)
        usage = json.loads(report.read_text())
        return Outcome(tuple(args), usage["code"], usage["cpu_s"], usage["rss"], stdout, stderr)


def assert_bounded(outcome: Outcome, allowed: tuple[int, ...] = (0, 2)) -> None:
    """The call ended by itself with an allowed exit code, within the CPU and memory bounds, no traceback."""
    assert outcome.returncode in allowed, outcome.describe()
    assert outcome.cpu_s <= CPU_LIMIT_S, outcome.describe()
    assert outcome.max_rss_bytes <= MEMORY_LIMIT_BYTES, outcome.describe()
    assert "Traceback" not in outcome.stderr and "internal error" not in outcome.stderr, outcome.describe()
    assert max((len(line) for line in outcome.stderr.splitlines()), default=0) <= 2_000, outcome.describe()
