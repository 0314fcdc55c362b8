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
"""

from __future__ import annotations

import os

import llvmlite.binding as llvm
from numba import njit
from numba.core import config

__all__ = ["njit", "wide_vector_features"]


def wide_vector_features() -> str | None:
    """The host's LLVM CPU features with 512-bit vectors preferred, or None where the host has no AVX-512."""
    if not getattr(config, "ENABLE_AVX", True):  # NUMBA_ENABLE_AVX=0 (set by numba's config at run time)
        return None
    try:
        features = llvm.get_host_cpu_features()
    except RuntimeError:  # LLVM cannot tell on this host: numba's own default then
        return None
    return features.flatten() + ",-prefer-256-bit" if features.get("avx512f", False) else None


def _configure() -> None:
    """Set ``NUMBA_CPU_FEATURES`` to :func:`wide_vector_features` unless the user chose the target."""
    if "NUMBA_CPU_FEATURES" in os.environ or "NUMBA_CPU_NAME" in os.environ:
        return
    features = wide_vector_features()
    if features is not None:
        os.environ["NUMBA_CPU_FEATURES"] = features
        config.reload_config()  # numba may have been imported before: it reads the setting now


_configure()
