"""Run the real CLI in a subprocess under resource limits and report its exit code, CPU time and peak memory."""

from __future__ import annotations

import os
import resource
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

CPU_LIMIT_S = 30
"""CPU seconds a call may use (the acceptance bound; CPU time does not depend on the machine's load)."""
MEMORY_LIMIT_BYTES = 1_000_000_000
"""Peak resident memory a call may use."""
WALL_LIMIT_S = 300.0
"""Wall-clock time after which a call counts as hung (a blocked read uses no CPU)."""
ADDRESS_SPACE_BYTES = 4_000_000_000
"""Hard address-space cap of the child, a safety net for the machine (the RSS bound is the assertion)."""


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


def _limits() -> None:
    resource.setrlimit(resource.RLIMIT_CPU, (CPU_LIMIT_S + 5, CPU_LIMIT_S + 10))
    resource.setrlimit(resource.RLIMIT_AS, (ADDRESS_SPACE_BYTES, ADDRESS_SPACE_BYTES))


def run_cli(*args: str, cwd: Path) -> Outcome:
    """``python -m colav_explain ARGS`` with CPU, memory and wall-clock limits; its rusage from ``wait4``."""
    env = {k: v for k, v in os.environ.items() if k != "COLAV_EXPLAIN_DEBUG"}
    env["OPENBLAS_NUM_THREADS"] = "1"
    with tempfile.TemporaryFile() as out, tempfile.TemporaryFile() as err:
        proc = subprocess.Popen([sys.executable, "-m", "colav_explain", *args], cwd=cwd, env=env, stdout=out,
                                stderr=err, stdin=subprocess.DEVNULL, preexec_fn=_limits)
        deadline = time.monotonic() + WALL_LIMIT_S
        while True:
            pid, status, usage = os.wait4(proc.pid, os.WNOHANG)
            if pid:
                code: int | None = os.waitstatus_to_exitcode(status)
                break
            if time.monotonic() > deadline:
                proc.kill()
                _, status, usage = os.wait4(proc.pid, 0)
                code = None
                break
            time.sleep(0.02)
        proc.returncode = -1  # reaped here; keeps Popen from waiting again
        out.seek(0)
        err.seek(0)
        return Outcome(tuple(args), code, usage.ru_utime + usage.ru_stime, usage.ru_maxrss * 1024,
                       out.read().decode(errors="replace"), err.read().decode(errors="replace"))


def assert_bounded(outcome: Outcome, allowed: tuple[int, ...] = (0, 2)) -> None:
    """The call ended by itself with an allowed exit code, within the CPU and memory bounds, no traceback."""
    assert outcome.returncode in allowed, outcome.describe()
    assert outcome.cpu_s <= CPU_LIMIT_S, outcome.describe()
    assert outcome.max_rss_bytes <= MEMORY_LIMIT_BYTES, outcome.describe()
    assert "Traceback" not in outcome.stderr and "internal error" not in outcome.stderr, outcome.describe()
    assert max((len(line) for line in outcome.stderr.splitlines()), default=0) <= 2_000, outcome.describe()
