"""colav_explain.jit: 512-bit vectors asked for exactly where the host has AVX-512, a kernel cache per kernel source,
and a user's settings kept."""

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
