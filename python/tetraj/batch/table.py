"""The results table of a batch: ``results.csv`` and ``results.json`` (one row per problem), and the
per-problem result files.

Columns: ``index``, ``problem`` (its name), ``file``, one column per swept key (e.g.
``path.corner_radius``), then :data:`TABLE_NAMES`. ``results.csv`` is the journal of a batch: written
when it starts (the header and the rows kept from the table being resumed, atomically), then one row
appended as each problem finishes, with a single ``write`` of the whole line, so a Ctrl-C or a crash
leaves whole rows; it is what a resumed batch reads back (:func:`read_rows`). When the batch ends (also
at a Ctrl-C) both files are written whole, in index order: ``results.csv`` again and ``results.json``.
Floats are written with every digit (``repr``), so a value read back is the value planned, bit for bit.
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
import re
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from .._core import __version__
from ..config import ConfigError
from ..export import atomic_write, to_jsonable, write_json, write_trajectory_csv
from ..results import to_plain

__all__ = [
    "LEAD_NAMES",
    "TABLE_NAMES",
    "header",
    "start_table",
    "append_row",
    "write_table",
    "read_rows",
    "write_problem_files",
]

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


def _line(row: dict, names: Sequence[str]) -> str:
    buf = io.StringIO()
    csv.writer(buf, lineterminator="\n").writerow([_cell(row.get(n)) for n in names])
    return buf.getvalue()


def _write_csv(rows: Sequence[dict], names: Sequence[str], path: Path) -> None:
    with atomic_write(path) as f:
        f.write(_line({n: n for n in names}, names))
        for row in rows:
            f.write(_line(row, names))


def start_table(rows: Sequence[dict], keys: Sequence[str], out_dir: Path) -> Path:
    """A batch starts: ``out_dir/results.csv`` (created) holds the header and ``rows`` (atomically);
    a ``results.json`` of an earlier run is removed (it is written when this batch ends)."""
    out_dir.mkdir(parents=True, exist_ok=True)
    path = out_dir / CSV_NAME
    _write_csv(rows, header(keys), path)
    (out_dir / JSON_NAME).unlink(missing_ok=True)
    return path


def append_row(row: dict, keys: Sequence[str], out_dir: Path) -> None:
    """Append one row to ``out_dir/results.csv`` with one ``write`` of the whole line (O_APPEND)."""
    data = _line(row, header(keys)).encode("utf-8")
    fd = os.open(out_dir / CSV_NAME, os.O_WRONLY | os.O_APPEND)
    try:
        written = os.write(fd, data)
        if written != len(data):  # a full disk: say so rather than leave a torn row unremarked
            raise OSError(f"{out_dir / CSV_NAME}: wrote {written} of {len(data)} bytes of a row")
    finally:
        os.close(fd)


def write_table(rows: Sequence[dict], keys: Sequence[str], out_dir: Path, interrupted: bool) -> list[Path]:
    """Write ``results.csv`` and ``results.json`` into ``out_dir`` (created) whole; returns both paths."""
    out_dir.mkdir(parents=True, exist_ok=True)
    names = header(keys)
    csv_path = out_dir / CSV_NAME
    _write_csv(rows, names, csv_path)
    doc = {
        "version": __version__,
        "header": names,
        "interrupted": interrupted,
        "rows": [{n: row.get(n) for n in names} for row in rows],
    }
    return [csv_path, write_json(to_jsonable(doc), out_dir / JSON_NAME)]


#: How each column of a table is read back (the key columns are the job's own values).
_INTS = ("index", "seed")
_FLOATS = ("t_f", "t_u", "t_a", "J", "J_e", "binding_ratio", "wall_time")
_OPTIONAL = ("file", "binding")


def _damaged(path: Path, detail: str) -> ConfigError:
    return ConfigError(
        f"--out: {path}: the results table being resumed is damaged ({detail}); plan everything again "
        "with --restart (resume=False), or delete the file"
    )


def _typed(name: str, text: str) -> Any:
    if name in _INTS:
        return int(text) if text else None
    if name in _FLOATS:
        return float(text) if text else None
    if name == "feasible":
        return {"yes": True, "no": False, "": None}[text]
    return None if name in _OPTIONAL and not text else text


def read_rows(out_dir: Path) -> list[dict]:
    """The rows of ``out_dir/results.csv`` (without the swept keys' values), none when there is no
    table yet; a table that is not whole (a torn or foreign file) is a ConfigError naming it."""
    path = out_dir / CSV_NAME
    if not path.is_file():
        return []
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError as e:
        raise _damaged(path, f"not UTF-8 text at byte {e.start}") from None
    if text and not text.endswith("\n"):
        raise _damaged(path, f"its last line, line {text.count(chr(10)) + 1}, is incomplete")
    lines = list(csv.reader(io.StringIO(text)))
    names = lines[0] if lines else []
    if not {"index", "problem", "digest"} <= set(names) or not set(TABLE_NAMES) <= set(names):
        raise _damaged(path, "its first line is not the header of a tetraj results table")
    rows = []
    for number, cells in enumerate(lines[1:], start=2):
        if len(cells) != len(names):
            raise _damaged(path, f"row {number - 1} has {len(cells)} cells, the header {len(names)}")
        try:
            rows.append(
                {n: _typed(n, c) for n, c in zip(names, cells) if n in LEAD_NAMES or n in TABLE_NAMES}
            )
        except (ValueError, KeyError):
            raise _damaged(path, f"row {number - 1} has a cell that is not a tetraj value") from None
    return rows


def _slug(name: str) -> str:
    return re.sub(r"[^A-Za-z0-9._=-]+", "_", name).strip("_")[:80] or "problem"


def write_problem_files(outcome: Any, problem: Any, out_dir: Path) -> Path:
    """``problems/NNNN-NAME/result.json`` (the result and configuration) and ``trajectory.csv`` (at
    ``output.rate``) of one planned problem; returns the folder."""
    folder = out_dir / "problems" / f"{outcome.index:04d}-{_slug(outcome.name)}"
    folder.mkdir(parents=True, exist_ok=True)
    r = outcome.result
    traj = problem.sample(*r.x, dt=1.0 / problem.output_rate, mode="direct")
    write_trajectory_csv(traj, folder / "trajectory.csv", problem.dof, jerk=problem.has_jerk_limit)
    doc = {"version": __version__, "problem": outcome.name, "file": outcome.file, "keys": outcome.keys}
    doc.update(result=r.to_dict(), config=problem.config)
    write_json(doc, folder / "result.json")
    return folder
