"""colav_explain.jit: 512-bit vectors asked for exactly where the host has AVX-512, a kernel cache per kernel source,
cached kernels loaded without numba's compiler set-up, and a user's settings kept."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest
from numba.core import config

from colav_explain import jit


class _Features(dict[str, bool]):
    """llvmlite's feature map: a dict of feature → enabled, flattened as "+name,-name"."""

    def flatten(self) -> str:
        return ",".join(("+" if on else "-") + name for name, on in self.items())


def _host(features: dict[str, bool]) -> object:
    return lambda: _Features(features)


def test_wide_vectors_are_asked_for_only_on_a_host_with_avx512(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(jit.llvm, "get_host_cpu_features", _host({"avx2": True, "avx512f": True, "fma": True}))
    assert jit.wide_vector_features() == "+avx2,+avx512f,+fma,-prefer-256-bit"
    monkeypatch.setattr(jit.llvm, "get_host_cpu_features", _host({"avx2": True, "avx512f": False}))
    assert jit.wide_vector_features() is None
    monkeypatch.setattr(jit.llvm, "get_host_cpu_features", _host({"neon": True}))  # not x86: no such feature
    assert jit.wide_vector_features() is None


def test_no_setting_where_llvm_cannot_tell_or_avx_is_disabled(monkeypatch: pytest.MonkeyPatch) -> None:
    def unknown() -> None:
        raise RuntimeError("failed to get host cpu features")

    monkeypatch.setattr(jit.llvm, "get_host_cpu_features", unknown)
    assert jit.wide_vector_features() is None
    monkeypatch.setattr(jit.llvm, "get_host_cpu_features", _host({"avx512f": True}))
    monkeypatch.setattr(config, "ENABLE_AVX", False)  # NUMBA_ENABLE_AVX=0: numba drops every avx feature itself
    assert jit.wide_vector_features() is None


_REPORT = """
import json, os
import colav_explain.jit as jit
from numba.core import config
from numba.core.registry import cpu_target
print(json.dumps({"env": os.environ.get("NUMBA_CPU_FEATURES"), "config": config.CPU_FEATURES,
                  "codegen": cpu_target.target_context.codegen().magic_tuple()[2],
                  "wide": jit.wide_vector_features()}))
"""


def _fresh(numba_first: bool = False, **settings: str) -> dict[str, str | None]:
    """What a fresh process that imports colav_explain.jit (after numba if ``numba_first``) sets and compiles for."""
    env = {k: v for k, v in os.environ.items() if k not in ("NUMBA_CPU_FEATURES", "NUMBA_CPU_NAME")} | settings
    code = ("import numba\n" if numba_first else "") + _REPORT
    done = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    return json.loads(done.stdout)


@pytest.mark.parametrize("numba_first", [False, True])
def test_a_fresh_process_compiles_for_the_wide_vector_features(numba_first: bool) -> None:
    """Imported before or after numba, the module's setting is the one the compiler uses (None: numba's default)."""
    seen = _fresh(numba_first)
    assert seen["env"] == seen["config"] == seen["wide"]
    if seen["wide"] is not None:
        assert seen["codegen"] == seen["wide"] and seen["wide"].endswith(",-prefer-256-bit")


def test_a_users_target_setting_is_kept() -> None:
    assert _fresh(NUMBA_CPU_FEATURES="+sse2")["env"] == "+sse2"
    named = _fresh(NUMBA_CPU_NAME="generic")
    assert named["env"] is None and named["config"] == ""  # numba's own features for the generic CPU: none


def test_the_kernel_digest_follows_the_kernel_modules_only(tmp_path: Path) -> None:
    # numba invalidates a cached kernel only when its own file changes; the digest names the cache after every
    # kernel module's source, so that a change to a callee's file (prediction.py under sbmpc._plan_kernel) starts
    # an empty cache; a module without kernels does not
    (tmp_path / "planner").mkdir()
    kernels, caller, plain = tmp_path / "planner" / "prediction.py", tmp_path / "sbmpc.py", tmp_path / "cli.py"
    kernels.write_text("from x import njit\n@njit\ndef roll(x):\n    return x + 1.0\n")
    caller.write_text("from x import njit\n@njit\ndef plan(x):\n    return roll(x)\n")
    plain.write_text("print('no kernel')\n")
    first = jit.kernel_digest(tmp_path)
    assert len(first) == 16 and int(first, 16) >= 0
    plain.write_text("print('still no kernel')\n")
    assert jit.kernel_digest(tmp_path) == first
    kernels.write_text("from x import njit\n@njit\ndef roll(x):\n    return x + 2.0\n")
    assert jit.kernel_digest(tmp_path) != first
    assert jit.kernel_cache_dir(tmp_path).name == f"numba-{jit.kernel_digest(tmp_path)}"
    assert jit.kernel_cache_dir(tmp_path).parent == tmp_path / "__pycache__"


def test_a_read_only_package_caches_under_the_users_cache_directory(tmp_path: Path,
                                                                     monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(jit.os, "access", lambda path, mode: False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    assert jit.kernel_cache_dir(tmp_path, "0123456789abcdef") == tmp_path / "cache" / "colav-explain" / \
        "numba-0123456789abcdef"


def test_directories_of_other_digests_go_once_unused_for_an_hour(tmp_path: Path) -> None:
    old, recent, other, current = (tmp_path / f"numba-{name}" for name in ("old", "recent", "other", "current"))
    for d in (old, recent, current):
        d.mkdir()
    (other := tmp_path / "other").mkdir()  # not a cache directory: kept whatever its age
    hours_ago = time.time() - 2 * jit.STALE_AFTER_S
    for d in (old, other, current):
        os.utime(d, (hours_ago, hours_ago))
    jit._remove_stale(current)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["numba-current", "numba-recent", "other"]
    assert time.time() - current.stat().st_mtime < jit.STALE_AFTER_S  # marked as used by this process


_CACHE_REPORT = """
import json, os
import colav_explain.jit as jit
from numba.core import config
print(json.dumps({"env": os.environ.get("NUMBA_CACHE_DIR"), "config": config.CACHE_DIR,
                  "expected": str(jit.kernel_cache_dir())}))
"""


def test_a_fresh_process_caches_its_kernels_by_the_digest_unless_the_user_chose_a_directory(tmp_path: Path) -> None:
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    done = subprocess.run([sys.executable, "-c", _CACHE_REPORT], env=env, capture_output=True, text=True, check=True)
    seen = json.loads(done.stdout)
    assert seen["env"] == seen["config"] == seen["expected"]
    assert Path(seen["expected"]).name == f"numba-{jit.kernel_digest()}"
    done = subprocess.run([sys.executable, "-c", _CACHE_REPORT], env=env | {"NUMBA_CACHE_DIR": str(tmp_path)},
                          capture_output=True, text=True, check=True)
    assert json.loads(done.stdout)["env"] == json.loads(done.stdout)["config"] == str(tmp_path)


_KERNELS = """
import numpy as np
from colav_explain.jit import njit

@njit(cache=True)
def cumulative(x):
    out = np.empty_like(x)
    total = 0.0
    for j in range(x.shape[0]):
        total += x[j]
        out[j] = total
    return out
"""
_LOADER = """
import json, sys
import numpy as np
from numba.core.base import BaseContext
refreshes = []
refresh = BaseContext.refresh
BaseContext.refresh = lambda self: refreshes.append(1) or refresh(self)
sys.path.insert(0, sys.argv[1])
import kernels
from colav_explain.jit import KernelCache, njit
first = kernels.cumulative(np.arange(5.0)).tolist()
loaded = (sum(kernels.cumulative.stats.cache_hits.values()), len(refreshes))
@njit
def fresh(n):  # compiled in this process, after the load: numba's full set-up is still there for it
    return np.cumsum(np.arange(n) * 0.5).sum()
value = fresh(4)
print(json.dumps({"first": first, "loaded": loaded, "refreshed_by_compile": len(refreshes) > loaded[1],
                  "fresh": value, "cache": type(kernels.cumulative._cache).__name__,
                  "uncached": type(fresh._cache).__name__}))
"""


def test_a_cached_kernel_loads_without_numbas_compiler_set_up_and_a_compile_after_it_has_it(tmp_path: Path) -> None:
    # numba refreshes its whole typing and target context before every cache look-up (0.2-0.4 s of a first plan);
    # the package's kernels load without it. The first process compiles and saves (refreshing, as every compile
    # does), the second loads the same kernel from the cache with no refresh at all, and then compiles a new one,
    # which gets the refresh and works
    (tmp_path / "kernels.py").write_text(_KERNELS)
    env = os.environ | {"NUMBA_CACHE_DIR": str(tmp_path / "cache")}
    seen = [json.loads(subprocess.run([sys.executable, "-c", _LOADER, str(tmp_path)], env=env, capture_output=True,
                                      text=True, check=True).stdout) for _ in range(2)]
    for process in seen:
        assert process["first"] == [0.0, 1.0, 3.0, 6.0, 10.0]
        assert process["fresh"] == 0.5 * (0 + 1 + 3 + 6)
        assert process["cache"] == "KernelCache" and process["uncached"] == "NullCache"
        assert process["refreshed_by_compile"]
    assert seen[0]["loaded"][0] == 0 and seen[0]["loaded"][1] >= 1  # compiled: the compiler refreshed the context
    assert seen[1]["loaded"] == [1, 0]  # loaded from the cache, no refresh


def test_njit_keeps_numbas_forms_and_leaves_a_pure_python_function_as_it_is() -> None:
    def double(x: float) -> float:
        return 2.0 * x

    bare, called, cached = jit.njit(double), jit.njit()(double), jit.njit(cache=True)(double)
    assert bare(1.5) == called(1.5) == cached(1.5) == 3.0
    assert type(bare._cache).__name__ == type(called._cache).__name__ == "NullCache"
    assert type(cached._cache) is jit.KernelCache
    assert jit._with_kernel_cache(double) is double  # NUMBA_DISABLE_JIT: numba hands back the function itself
