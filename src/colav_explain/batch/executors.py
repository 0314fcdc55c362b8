"""Where the tasks run: in this process, a stdlib process pool, or a Dask cluster, all as ``concurrent.futures``.

Every worker does its numerics on one thread: the variables of :data:`ONE_THREAD` are set to 1 in this
process's environment before any worker starts (process-pool workers are spawned, so they inherit them;
a Dask ``LocalCluster``'s nannies pass them on through ``distributed.nanny.pre-spawn-environ``).
"""

from __future__ import annotations

import multiprocessing
import os
from collections.abc import Callable, Iterator
from concurrent.futures import Executor, Future, ProcessPoolExecutor
from contextlib import contextmanager
from typing import Any

from colav_explain.errors import InputError, Problem

ONE_THREAD = {name: "1" for name in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS",
                                      "NUMBA_NUM_THREADS")}
"""Thread counts of the numeric libraries in every worker."""
TASKS_PER_WORKER_PROCESS = 500
"""A pool worker process is replaced after this many scenarios, so its memory cannot creep."""


class SerialExecutor(Executor):
    """Runs each task when it is submitted, in this process (``--workers 1``)."""

    def submit(self, fn: Callable[..., Any], /, *args: Any, **kwargs: Any) -> Future[Any]:
        """Run ``fn(*args, **kwargs)`` now; the future is already done."""
        future: Future[Any] = Future()
        try:
            future.set_result(fn(*args, **kwargs))
        except BaseException as exc:  # the future carries it, as a pool's would
            if isinstance(exc, KeyboardInterrupt | SystemExit):
                raise
            future.set_exception(exc)
        return future


def describe(workers: int, dask: str | None) -> str:
    """The executor's name for the manifest."""
    if dask is not None:
        return f"dask {dask}"
    return "serial" if workers == 1 else f"process pool ({workers} workers)"


@contextmanager
def open_executor(workers: int, dask: str | None = None) -> Iterator[tuple[Executor, int]]:
    """An executor and how many tasks it runs at once; ``dask`` is ``local`` or a scheduler address."""
    os.environ.update(ONE_THREAD)
    if dask is not None:
        with _dask_executor(workers, dask) as pair:
            yield pair
    elif workers == 1:
        yield SerialExecutor(), 1
    else:
        pool = ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn"),
                                   max_tasks_per_child=TASKS_PER_WORKER_PROCESS)
        try:
            yield pool, workers
        finally:
            pool.shutdown(wait=True, cancel_futures=True)


@contextmanager
def _dask_executor(workers: int, address: str) -> Iterator[tuple[Executor, int]]:
    try:
        import dask
        from distributed import Client, LocalCluster
    except ImportError:
        raise InputError(Problem("--dask", "", "the Dask extra is not installed; expected "
                                               "`pip install colav-explain[dask]`")) from None
    cluster = None
    environ = {**dask.config.get("distributed.nanny.pre-spawn-environ", {}), **ONE_THREAD}
    with dask.config.set({"distributed.nanny.pre-spawn-environ": environ}):
        try:
            if address == "local":
                cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, host="127.0.0.1",
                                       dashboard_address=None)
                client = Client(cluster)
            else:
                client = Client(address, timeout=30)
        except OSError as exc:
            raise InputError(Problem("--dask", "", f"cannot reach the Dask scheduler {address!r}: {exc}")) from None
    try:
        threads = sum(client.nthreads().values()) or workers
        yield client.get_executor(pure=False), threads
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
