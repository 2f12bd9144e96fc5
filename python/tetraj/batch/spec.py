"""What a batch plans: a spec (a folder of TOML files, a list of configurations, or one configuration
with a sweep) expanded into jobs, each a plain dict that any engine can ship to a worker.

A job is ``{"index", "name", "file", "keys", "config", "overrides"}``: the configuration as parsed
(relative file paths anchored to its file), the ``--set``-style overrides of this problem (a dotted-key
dict) and, in ``keys``, the swept values that name it in the results table. The spec file format is in
docs/batch.md.
"""

from __future__ import annotations

import itertools
import json
import math
import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from ..config import ConfigError, anchor_paths, load_toml, parse_override
from ..problem import Problem
from ..results import to_plain

__all__ = ["SPEC_KEYS", "MAX_BATCH_PROBLEMS", "expand", "load_spec", "flatten", "count_problems"]

#: The top-level keys of a spec file; exactly one of base, configs, folder.
SPEC_KEYS = ("base", "configs", "folder", "set", "cases", "grid")
_SOURCES = ("base", "configs", "folder")

#: The most problems one batch may hold (sources x cases x grid combinations), counted before any job
#: is built: each job holds its configuration and digest in memory (~1 KB) and a row of the table.
MAX_BATCH_PROBLEMS = 100_000


def flatten(table: Mapping, prefix: str = "") -> dict[str, Any]:
    """Nested tables as dotted keys: ``{"path": {"corner_radius": 0.02}}`` -> ``{"path.corner_radius": 0.02}``
    (TOML reads ``path.corner_radius = 0.02`` as the nested form)."""
    out: dict[str, Any] = {}
    for key, value in table.items():
        dotted = f"{prefix}{key}"
        if isinstance(value, Mapping):
            out.update(flatten(value, dotted + "."))
        else:
            out[dotted] = value
    return out


def load_spec(path: str | os.PathLike) -> dict:
    """A spec file or folder as a spec dict (``base``/``configs``/``folder`` anchored to the file).

    A folder is ``{"folder": path}``; a TOML file with none of ``base``, ``configs``, ``folder`` is a
    configuration, planned as ``{"base": path}`` (with the caller's sweep, if any).
    """
    path = Path(path)
    if path.is_dir():
        return {"folder": str(path)}
    doc = load_toml(path)
    if not any(k in doc for k in _SOURCES):
        return {"base": str(path)}
    here = path.parent
    spec = dict(doc)
    for key in ("base", "folder"):
        if isinstance(spec.get(key), str):
            spec[key] = str(here / spec[key])
    if isinstance(spec.get("configs"), list):
        spec["configs"] = [str(here / c) if isinstance(c, str) else c for c in spec["configs"]]
    spec["_spec_file"] = str(path)
    return spec


def _check_spec(spec: Mapping) -> str:
    """The spec's source key, or ConfigError naming what is wrong."""
    where = f"batch spec {spec['_spec_file']}" if "_spec_file" in spec else "batch spec"
    unknown = [k for k in spec if k not in SPEC_KEYS and k != "_spec_file"]
    if unknown:
        raise ConfigError(f"{where}: unknown key {unknown[0]!r} (expected {', '.join(SPEC_KEYS)})")
    given = [k for k in _SOURCES if k in spec]
    if len(given) != 1:
        raise ConfigError(f"{where}: expected exactly one of base, configs, folder, got {given or 'none'}")
    if "grid" in spec:
        grid = spec["grid"]
        if not isinstance(grid, Mapping):
            raise ConfigError(f"{where}: grid: expected a table of KEY = [values], got {grid!r}")
        for key, values in flatten(grid).items():
            if not isinstance(values, list) or not values:
                raise ConfigError(f"{where}: grid.{key}: expected a non-empty list of values, got {values!r}")
    cases = spec.get("cases", [])
    if not isinstance(cases, list) or not all(isinstance(c, Mapping) for c in cases):
        raise ConfigError(f"{where}: cases: expected a list of tables of overrides, got {cases!r}")
    overrides = spec.get("set", [])
    if not isinstance(overrides, list) or not all(isinstance(s, str) for s in overrides):
        raise ConfigError(f"{where}: set: expected a list of KEY=VALUE strings, got {overrides!r}")
    return given[0]


def _sources(spec: Mapping, key: str) -> list[Any]:
    """The configurations of the spec: files (str), dicts or Problems, in order."""
    if key == "base":
        return [spec["base"]]
    if key == "configs":
        configs = spec["configs"]
        if isinstance(configs, (str, bytes)) or not isinstance(configs, Sequence):
            raise ConfigError(f"configs: expected a list of TOML files or configurations, got {configs!r}")
        return list(configs)
    folder = Path(spec["folder"])
    if not folder.is_dir():
        raise ConfigError(f"folder: {folder}: not a directory")
    files = sorted(str(p) for p in folder.glob("*.toml"))
    if not files:
        raise ConfigError(f"folder: {folder}: no *.toml file in it")
    return files


def _variants(spec: Mapping) -> list[dict[str, Any]]:
    """The per-problem overrides: every case times every grid combination (at least one, empty)."""
    cases = [flatten(c) for c in spec.get("cases", [])] or [{}]
    grid = flatten(spec.get("grid", {}))
    combos = [dict(zip(grid, values)) for values in itertools.product(*grid.values())] or [{}]
    return [dict(case, **combo) for case in cases for combo in combos]


def count_problems(spec: Mapping, source_key: str, sources: int) -> int:
    """The number of problems of a checked spec with ``sources`` configurations (from its key
    ``source_key``: base, configs or folder), or ConfigError when
    it is above :data:`MAX_BATCH_PROBLEMS` (naming the count and the key that multiplies it most)."""
    grid = flatten(spec.get("grid", {}))
    factors = {source_key: sources, "cases": max(1, len(spec.get("cases", [])))}
    factors.update({f"grid.{key}": len(values) for key, values in grid.items()})
    count = math.prod(factors.values())
    if count > MAX_BATCH_PROBLEMS:
        where = f"batch spec {spec['_spec_file']}: " if "_spec_file" in spec else ""
        largest = max(factors, key=lambda k: factors[k])
        terms = " x ".join(f"{k} ({n})" for k, n in factors.items())
        raise ConfigError(
            f"{where}{largest}: expected at most {MAX_BATCH_PROBLEMS} problems in a batch, got {count} "
            f"({terms}); split the batch or sweep fewer values"
        )
    return count


def _cell(value: Any) -> str:
    """A swept value as text in a problem's name."""
    return value if isinstance(value, str) else json.dumps(to_plain(value))


def _parse(source: Any) -> tuple[Any, str | None, str]:
    """(configuration or Problem, file, base name) of one source; a file is read here (its
    errors are the job's)."""
    if isinstance(source, Problem):
        return source, source.source, Path(source.source).stem if source.source else "problem"
    if isinstance(source, (str, os.PathLike)):
        return anchor_paths(load_toml(source), Path(source).parent), str(source), Path(source).stem
    if isinstance(source, Mapping):
        return dict(source), None, "config"
    raise ConfigError(
        f"expected a tetraj.Problem, a TOML file path or a configuration dict, got {type(source).__name__}"
    )


def expand(spec: Mapping) -> list[dict]:
    """The jobs of a spec dict (see the module docstring), in order: sources x cases x grid.

    A source that cannot be read becomes a job with an ``"error"`` (and no configuration), so that
    it is a row of the table and not the end of the batch; a malformed spec raises ConfigError.
    """
    source_key = _check_spec(spec)
    common = dict(parse_override(s) for s in spec.get("set", []))
    sources = _sources(spec, source_key)
    count_problems(spec, source_key, len(sources))
    variants = _variants(spec)
    jobs: list[dict] = []
    for s, source in enumerate(sources):
        try:
            config, file, stem, error = (*_parse(source), None)
        except (ConfigError, OSError, ValueError) as e:
            file = _file_of(source)
            config, stem, error = None, Path(file).stem if file else f"problems[{s}]", _error_text(e)
        label = stem if source_key != "configs" or file else f"problems[{s}]"
        for keys in variants:
            name = label + "".join(f" {k}={_cell(v)}" for k, v in keys.items())
            job = {"index": len(jobs), "name": name, "file": file, "keys": keys}
            job.update(config=config, overrides=dict(common, **keys))
            if error is not None:
                job["error"] = error
            jobs.append(job)
    return jobs


def _file_of(source: Any) -> str | None:
    return str(source) if isinstance(source, (str, os.PathLike)) else None


def _error_text(e: BaseException) -> tuple[str, str]:
    """(exception type name, message) of a failed item; an OSError names its file."""
    if isinstance(e, OSError) and e.filename:
        return type(e).__name__, f"{e.filename}: {e.strerror}"
    return type(e).__name__, str(e)
