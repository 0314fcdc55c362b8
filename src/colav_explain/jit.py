"""numba for the compiled kernels: every kernel module imports ``njit`` from here, so the code generation is set once.

On an x86-64 processor with AVX-512, LLVM's tuning for it (``skylake-avx512`` and later) prefers 256-bit vectors
(the ``prefer-256-bit`` feature), so the kernels' vectorised loops carry 4 lanes of float64. Importing this module
turns that preference off, so they carry 8: the rollout's RK4 pass took 23–28 ns per lane and step instead of
32–41 ns (1 008 lanes × 60 steps, alternating processes). Each lane's arithmetic is the same IEEE operations
either way (numba fuses no multiply-add without ``fastmath``), so every result is the same bit for bit; only how
many lanes one instruction carries changes.

It is done through ``NUMBA_CPU_FEATURES`` (numba's documented setting, which its compiler re-reads): the host's own
features with ``-prefer-256-bit`` added, set only where the host has ``avx512f`` and only when neither
``NUMBA_CPU_FEATURES`` nor ``NUMBA_CPU_NAME`` is set already (a user's setting stays). Processes started from this
one inherit it, and they run on the same host. The features are part of the key of numba's on-disk cache, so
kernels cached with other features are compiled again, never reused.

Numba invalidates a cached kernel only when its own source file changes, not when a kernel it calls from another
file does (``sbmpc._plan_kernel`` holds the code of ``prediction.rollout_kernel`` and ``cpa.cpa_and_hazard``): after a
``git pull`` that changed only ``prediction.py``, the planner would silently run the old rollout. So this module also
sets ``NUMBA_CACHE_DIR`` (unless the user set it) to a directory named by a digest of the source of every module of
the package that defines kernels (:func:`kernel_digest`): a change to any of them starts an empty cache, which the
next plan fills (a few minutes on a 2-core machine), and no kernel is ever loaded against other sources than its
callees'. The directory is ``__pycache__/numba-<digest>`` in the package (or, where that is not writable, under the
user's cache directory); the directories of other digests there are removed once unused for an hour.

Loading a cached kernel needs none of numba's compiler set-up. numba 0.68 nevertheless refreshes its whole typing and
target context before it looks a kernel up in the cache (``FunctionCache.load_overload``): it imports some 40
implementation modules and installs their ~2 000 registrations, 0.2-0.4 s of every fresh process's first plan. This
module's :func:`njit` gives each kernel a cache (:class:`KernelCache`) that starts only numba's runtime (NRT, the
allocator the loaded machine code calls) and loads. A kernel or signature not in the cache is compiled as before: the
compiler refreshes the context itself (``numba.core.compiler.CompilerBase``), so every compile still sees every
registration. The machine code loaded is the same either way.
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import shutil
import time
from pathlib import Path
from typing import Any

import llvmlite.binding as llvm
import numba
from numba.core import config
from numba.core.caching import FunctionCache
from numba.core.runtime import rtsys

__all__ = ["KernelCache", "kernel_cache_dir", "kernel_digest", "njit", "wide_vector_features"]

PACKAGE_DIR = Path(__file__).resolve().parent
"""The ``colav_explain`` package directory."""
STALE_AFTER_S = 3600.0
"""A cache directory of another digest is removed once it is this old (s): a process still running older sources may
use it meanwhile."""


def wide_vector_features() -> str | None:
    """The host's LLVM CPU features with 512-bit vectors preferred, or None where the host has no AVX-512."""
    if not getattr(config, "ENABLE_AVX", True):  # NUMBA_ENABLE_AVX=0 (set by numba's config at run time)
        return None
    try:
        features = llvm.get_host_cpu_features()
    except RuntimeError:  # LLVM cannot tell on this host: numba's own default then
        return None
    return features.flatten() + ",-prefer-256-bit" if features.get("avx512f", False) else None


def kernel_digest(package_dir: Path = PACKAGE_DIR) -> str:
    """16 hex digits of SHA-256 over the path and source of every module under ``package_dir`` that uses ``njit``."""
    digest = hashlib.sha256()
    for path in sorted(package_dir.rglob("*.py")):
        source = path.read_bytes()
        if b"njit" in source:
            digest.update(path.relative_to(package_dir).as_posix().encode() + b"\0" + source + b"\0")
    return digest.hexdigest()[:16]


def kernel_cache_dir(package_dir: Path = PACKAGE_DIR, digest: str | None = None) -> Path:
    """The numba cache directory for these kernel sources (module docstring); not created here."""
    if os.access(package_dir, os.W_OK):
        base = package_dir / "__pycache__"
    else:
        base = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "colav-explain"
    return base / f"numba-{digest or kernel_digest(package_dir)}"


def _remove_stale(current: Path) -> None:
    """Remove the cache directories of other digests beside ``current`` unused for :data:`STALE_AFTER_S`.

    A process marks its own directory as used (its time stamp) when it starts.
    """
    if not current.parent.is_dir():
        return
    now = time.time()
    if current.is_dir():
        with contextlib.suppress(OSError):  # a directory this user may read but not write: not ours to mark
            os.utime(current)
    for other in current.parent.glob("numba-*"):
        try:
            if other != current and now - other.stat().st_mtime > STALE_AFTER_S:
                shutil.rmtree(other, ignore_errors=True)
        except OSError:  # removed meanwhile by another process
            continue


class KernelCache(FunctionCache):
    """numba's on-disk cache of one kernel, loading without refreshing the compiler's context first (module docstring).

    ``numba.core.caching.FunctionCache.load_overload`` with its ``target_context.refresh()`` replaced by the one part
    of it that loaded code needs, the runtime's initialisation (idempotent); the rest is numba's own.
    """

    def load_overload(self, sig: Any, target_context: Any) -> Any:
        """The cached compile result of ``sig``, or None (then numba compiles it, refreshing the context)."""
        rtsys.initialize(target_context)
        with self._guard_against_spurious_io_errors():
            return self._load_overload(sig, target_context)


def _with_kernel_cache(kernel: Any) -> Any:
    """``kernel`` with its numba cache made a :class:`KernelCache`.

    A kernel without a cache, or a plain function (numba's pure-Python mode, ``NUMBA_DISABLE_JIT``), is left as it is.
    """
    if type(getattr(kernel, "_cache", None)) is FunctionCache:
        kernel._cache.__class__ = KernelCache
    return kernel


def njit(*args: Any, **options: Any) -> Any:
    """``numba.njit`` with the same arguments; a cached kernel loads through :class:`KernelCache`."""
    made = numba.njit(*args, **options)
    return _with_kernel_cache(made) if args and callable(args[0]) else (lambda func: _with_kernel_cache(made(func)))


def _configure() -> None:
    """Set ``NUMBA_CPU_FEATURES`` (:func:`wide_vector_features`) and ``NUMBA_CACHE_DIR`` unless the user did."""
    changed = False
    if "NUMBA_CPU_FEATURES" not in os.environ and "NUMBA_CPU_NAME" not in os.environ:
        features = wide_vector_features()
        if features is not None:
            os.environ["NUMBA_CPU_FEATURES"] = features
            changed = True
    if "NUMBA_CACHE_DIR" not in os.environ:
        cache_dir = kernel_cache_dir()
        _remove_stale(cache_dir)
        os.environ["NUMBA_CACHE_DIR"] = str(cache_dir)
        changed = True
    if changed:
        config.reload_config()  # numba may have been imported before: it reads the settings now


_configure()
