"""colav_explain.jit: 512-bit vectors asked for exactly where the host has AVX-512, and a user's setting kept."""

from __future__ import annotations

import json
import os
import subprocess
import sys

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
