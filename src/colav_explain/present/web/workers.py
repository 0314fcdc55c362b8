"""Expensive work (parsing uploads, closed-loop runs) in worker processes with a time and memory limit.

Each job runs in a fresh process forked from a forkserver that has the package imported, with
``RLIMIT_CPU`` and ``RLIMIT_AS`` set, and a wall-clock limit enforced by the server (the process is
killed). At most ``max_running`` jobs run at once and at most ``max_waiting`` wait; beyond that a
request is refused at once with 503. The server process itself only unpickles results, so cheap
requests are never stalled behind a run.
"""

from __future__ import annotations

import multiprocessing
import os
import pickle
import resource
import threading
from collections.abc import Callable
from multiprocessing.connection import Connection
from typing import Any, TypeVar

from colav_explain.errors import InputError, Problem, RequestError

T = TypeVar("T")

TIME_LIMIT_S = 60.0
"""CPU time a job may take (``RLIMIT_CPU``; the largest valid scenario needs about a quarter of it)."""
WALL_LIMIT_S = 300.0
"""Wall-clock time after which a job is killed (a loaded machine stretches CPU time; a hang uses none)."""
MEMORY_LIMIT_BYTES = 1_500_000_000
"""Address space a job may add to what the forked process starts with."""
PRELOAD = ["colav_explain.pipeline", "colav_explain.present.serialize", "colav_explain.present.web.runs"]
"""Modules the forkserver imports once, so that each job starts in milliseconds."""


class OverloadError(RequestError):
    """Too many expensive requests at once (503; retry later)."""


class JobLimitError(RequestError):
    """A job stopped at the time or memory limit (422: the input is too expensive to run here)."""


def _set_limits(time_limit_s: float, memory_bytes: int) -> None:
    cpu = max(1, int(time_limit_s))
    resource.setrlimit(resource.RLIMIT_CPU, (cpu, cpu + 5))
    try:
        with open("/proc/self/statm", encoding="ascii") as f:
            current = int(f.read().split()[0]) * os.sysconf("SC_PAGE_SIZE")
    except (OSError, ValueError):
        return
    resource.setrlimit(resource.RLIMIT_AS, (current + memory_bytes, resource.RLIM_INFINITY))


def _child(conn: Connection, fn: Callable[..., Any], args: tuple[Any, ...], time_limit_s: float,
           memory_bytes: int) -> None:
    _set_limits(time_limit_s, memory_bytes)
    try:
        outcome: tuple[Any, ...] = ("ok", fn(*args))
    except InputError as exc:
        outcome = ("input", type(exc), exc.problems)
    except MemoryError:
        outcome = ("memory",)
    except Exception as exc:
        outcome = ("crash", f"{type(exc).__name__}: {str(exc)[:200]}")
    try:
        conn.send_bytes(pickle.dumps(outcome, protocol=pickle.HIGHEST_PROTOCOL))
    except MemoryError:
        conn.send_bytes(pickle.dumps(("memory",)))
    conn.close()


class WorkerPool:
    """Run functions in limited worker processes; ``run`` blocks its (request) thread until the result."""

    def __init__(self, max_running: int = 2, max_waiting: int = 6, time_limit_s: float = TIME_LIMIT_S,
                 memory_bytes: int = MEMORY_LIMIT_BYTES, wall_limit_s: float = WALL_LIMIT_S) -> None:
        self.max_running, self.max_waiting = max_running, max_waiting
        self.time_limit_s, self.memory_bytes, self.wall_limit_s = time_limit_s, memory_bytes, wall_limit_s
        self._slots = threading.BoundedSemaphore(max_running)
        self._admitted = 0
        self._lock = threading.Lock()
        self._context = multiprocessing.get_context("forkserver")
        self._context.set_forkserver_preload(PRELOAD)

    def run(self, fn: Callable[..., T], *args: Any) -> T:
        """``fn(*args)`` in a worker; its InputError re-raised here; OverloadError when the queue is full."""
        return self.run_sized(fn, *args)[0]

    def run_sized(self, fn: Callable[..., T], *args: Any) -> tuple[T, int]:
        """Like :meth:`run`, with the size in bytes of the pickled result (a measure of its memory)."""
        with self._lock:
            if self._admitted >= self.max_running + self.max_waiting:
                raise OverloadError(Problem("<request>", "", f"the server is busy ({self._admitted} runs running "
                                                             "or waiting); retry in a few seconds"))
            self._admitted += 1
        try:
            with self._slots:
                return self._run_one(fn, args)
        finally:
            with self._lock:
                self._admitted -= 1

    def _run_one(self, fn: Callable[..., T], args: tuple[Any, ...]) -> tuple[T, int]:
        receiver, sender = self._context.Pipe(duplex=False)
        process = self._context.Process(target=_child, args=(sender, fn, args, self.time_limit_s,
                                                             self.memory_bytes), daemon=True)
        process.start()
        sender.close()
        try:
            data = receiver.recv_bytes() if receiver.poll(self.wall_limit_s) else None
        except EOFError:
            data = None
        finally:
            receiver.close()
            if data is None:
                process.kill()
            process.join()
        if data is None:
            raise JobLimitError(Problem("<request>", "", f"the run stopped at the server's limit of "
                                                         f"{self.time_limit_s:g} s CPU, {self.wall_limit_s:g} s or "
                                                         f"{self.memory_bytes / 1e9:.1f} GB (exit code "
                                                         f"{process.exitcode}); reduce the scenario's size"))
        outcome = pickle.loads(data)
        if outcome[0] == "ok":
            return outcome[1], len(data)
        if outcome[0] == "input":
            raise outcome[1](list(outcome[2]))
        if outcome[0] == "memory":
            raise JobLimitError(Problem("<request>", "", f"the run needed more than the server's "
                                                         f"{self.memory_bytes / 1e9:.1f} GB; reduce the "
                                                         "scenario's size"))
        raise RuntimeError(f"worker failed: {outcome[1]}")
