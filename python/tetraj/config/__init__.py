"""Configuration files: load, validate, override and turn into core objects.

A configuration is a TOML file with the sections ``[robot]``, ``[path]``, ``[ik]``, ``[cost]``,
``[pso]``, ``[output]`` and ``[mode]`` (see ``examples/paper.toml`` for every key, its unit and its
default). :func:`resolve` checks it against a schema and fills in the defaults; the result is a plain,
JSON-ready dict ("the resolved configuration") that :func:`resolve` accepts again unchanged.
Every problem is reported as a :class:`ConfigError` naming the dotted key, the value and what was
expected.

This package only converts plain values: kinematics, dynamics, the path geometry and the
optimiser live in :mod:`tetraj._core`, and the ``build_*`` functions just hand the values over to
it. Its modules, in dependency order: :mod:`.errors` (messages), :mod:`.fields` and
:mod:`.path_fields` (field types), :mod:`.schema`, :mod:`.urdf` (URDF lookup), :mod:`.resolve`,
:mod:`.overrides` and :mod:`.build` (core objects).
"""

from .build import (
    build_ik_options,
    build_orientation,
    build_path,
    build_problem_options,
    build_pso_options,
    build_robot,
    build_segments,
)
from .core_fields import config_error, config_key, config_keys
from .errors import ConfigError
from .overrides import apply_overrides, parse_override
from .resolve import load_toml, resolve, resolve_loaded, resolve_mode, resolve_pso
from .schema import SCHEMA, known_keys
from .urdf import URDF_PACKAGES, anchor_paths, urdf_file

__all__ = [
    "ConfigError",
    "SCHEMA",
    "load_toml",
    "resolve",
    "resolve_loaded",
    "apply_overrides",
    "parse_override",
    "known_keys",
    "build_robot",
    "build_orientation",
    "build_segments",
    "build_path",
    "build_ik_options",
    "build_problem_options",
    "build_pso_options",
    "resolve_pso",
    "anchor_paths",
    "urdf_file",
    "URDF_PACKAGES",
    "resolve_mode",
    "config_key",
    "config_error",
    "config_keys",
]
