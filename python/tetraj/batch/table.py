"""The results table of a batch: ``results.csv`` and ``results.json`` (one row per problem), and the
per-problem result files.

Columns: ``index``, ``problem`` (its name), ``file``, one column per swept key (e.g.
``path.corner_radius``), then :data:`TABLE_NAMES`. Both files are rewritten atomically after every
finished problem, so a Ctrl-C or a crash leaves the rows finished so far; they are also what a resumed
batch reads back (the JSON file). Floats are written with every digit (``repr``), so a value read back
is the value planned, bit for bit.
"""

from __future__ import annotations

import csv
import json
import math
import re
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from .._core import __version__
from ..export import atomic_write, stream_trajectory, to_jsonable, write_json
from ..results import to_plain

__all__ = ["LEAD_NAMES", "TABLE_NAMES", "header", "write_table", "read_rows", "write_problem_files"]

#: The first columns of every results table.
LEAD_NAMES = ("index", "problem", "file")

#: The last columns of every results table: the plan (structured evaluation of the best x), its binding
#: constraint (dense verification), the time, and what went wrong.
TABLE_NAMES = (
    "seed",
    "t_f",
    "t_u",
    "t_a",
    "J",
    "J_e",
    "feasible",
    "binding",
    "binding_ratio",
    "wall_time",
    "status",
    "error_type",
    "error",
    "digest",
)

CSV_NAME = "results.csv"
JSON_NAME = "results.json"


def header(keys: Sequence[str]) -> list[str]:
    """The columns of a table sweeping ``keys``."""
    return [*LEAD_NAMES, *keys, *TABLE_NAMES]


def _cell(value: Any) -> str:
    if value is None:
        return ""
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        return repr(value) if math.isfinite(value) else ""
    if isinstance(value, (int, str)):
        return str(value)
    return json.dumps(to_plain(value))


def write_table(rows: Sequence[dict], keys: Sequence[str], out_dir: Path, interrupted: bool) -> list[Path]:
    """Write ``results.csv`` and ``results.json`` into ``out_dir`` (created); returns both paths."""
    out_dir.mkdir(parents=True, exist_ok=True)
    names = header(keys)
    csv_path = out_dir / CSV_NAME
    with atomic_write(csv_path) as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(names)
        for row in rows:
            w.writerow([_cell(row.get(n)) for n in names])
    doc = {
        "version": __version__,
        "header": names,
        "interrupted": interrupted,
        "rows": [{n: row.get(n) for n in names} for row in rows],
    }
    return [csv_path, write_json(to_jsonable(doc), out_dir / JSON_NAME)]


def read_rows(out_dir: Path) -> list[dict]:
    """The rows of ``out_dir/results.json``; none when there is no table yet."""
    path = out_dir / JSON_NAME
    if not path.is_file():
        return []
    with open(path, encoding="utf-8") as f:
        doc = json.load(f)
    rows = doc.get("rows") if isinstance(doc, dict) else None
    if not isinstance(rows, list):
        raise ValueError(f"{path}: not a tetraj results table (no 'rows' list)")
    return [r for r in rows if isinstance(r, dict)]


def _slug(name: str) -> str:
    return re.sub(r"[^A-Za-z0-9._=-]+", "_", name).strip("_")[:80] or "problem"


def write_problem_files(outcome: Any, problem: Any, out_dir: Path) -> Path:
    """``problems/NNNN-NAME/result.json`` (the result and configuration) and ``trajectory.csv`` (or
    .npz, ``output.format``; at ``output.rate``, streamed) of one planned problem; returns the folder."""
    folder = out_dir / "problems" / f"{outcome.index:04d}-{_slug(outcome.name)}"
    folder.mkdir(parents=True, exist_ok=True)
    r = outcome.result
    stream_trajectory(problem, r.x, folder / f"trajectory.{problem.config['output']['format']}")
    doc = {"version": __version__, "problem": outcome.name, "file": outcome.file, "keys": outcome.keys}
    doc.update(result=r.to_dict(), config=problem.config)
    write_json(doc, folder / "result.json")
    return folder
