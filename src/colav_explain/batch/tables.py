"""The batch summary as tables: one row per run (``summary``) and one row per run and target (``targets``).

Both are written as Parquet (pyarrow; list and struct columns kept) and as CSV (lists and structs as JSON
text). Column meanings: ``docs/batch.md``.
"""

from __future__ import annotations

import csv
import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import pyarrow as pa
import pyarrow.parquet as pq

RUN_KEYS = ("source", "scenario_id", "kind", "own_vessel", "status")
"""Columns of a run repeated on each of its target rows."""


def target_rows(rows: Sequence[dict[str, Any]]) -> list[dict[str, Any]]:
    """One row per (run, target), with the run's identifying columns first."""
    return [{**{k: r.get(k) for k in RUN_KEYS}, **t} for r in rows for t in r.get("targets") or []]


def _columns(rows: Sequence[dict[str, Any]]) -> list[str]:
    names: dict[str, None] = {}
    for r in rows:
        names.update(dict.fromkeys(r))
    return list(names)


def _write(rows: Sequence[dict[str, Any]], stem: Path) -> None:
    columns = _columns(rows)
    full = [{c: r.get(c) for c in columns} for r in rows]
    pq.write_table(pa.Table.from_pylist(full), stem.with_suffix(".parquet"))
    with stem.with_suffix(".csv").open("w", newline="", encoding="utf-8") as f:
        writer = csv.writer(f)
        writer.writerow(columns)
        for r in full:
            writer.writerow(["" if v is None else json.dumps(v, separators=(",", ":")) if isinstance(v, list | dict)
                             else v for v in r.values()])


def write_tables(rows: Sequence[dict[str, Any]], out: Path) -> None:
    """``summary.{parquet,csv}`` and ``targets.{parquet,csv}`` in ``out``."""
    _write(rows, out / "summary")
    _write(target_rows(rows), out / "targets")
