"""Loading and resolving: a parsed TOML document checked against the schema, defaults filled in."""

from __future__ import annotations

import sys
from collections.abc import Mapping
from pathlib import Path as _FsPath
from typing import Any

from .degrees import twin_value
from .errors import ConfigError, _fail, _unknown_key
from .path_fields import _resolve_radii
from .schema import _PATH_TYPE_KEYS, SCHEMA, _check_unknown, _resolve_section
from .urdf import _URDF_KEYS, _resolve_urdf_robot

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - exercised on Python < 3.11 only
    import tomli as tomllib


def load_toml(path: str | _FsPath) -> dict:
    """Read a TOML configuration file into a plain (unresolved) dict.

    Parameters
    ----------
    path : str or pathlib.Path
        The file.

    Returns
    -------
    dict
        The parsed TOML document.

    Raises
    ------
    FileNotFoundError
        If the file does not exist.
    ConfigError
        If it is not valid TOML (the message names the file and the parser's position).
    """
    path = _FsPath(path)
    with path.open("rb") as f:
        try:
            return tomllib.load(f)
        except tomllib.TOMLDecodeError as e:
            raise ConfigError(f"{path}: invalid TOML: {e}") from e


def resolve(cfg: Mapping) -> dict:
    """Validate a configuration and fill in every default.

    Parameters
    ----------
    cfg : Mapping
        A parsed TOML document (or an already resolved configuration).

    Returns
    -------
    dict
        The resolved configuration: every section and key of :data:`SCHEMA` that applies, with
        plain Python values (floats, ints, bools, strings, nested lists). Per-joint scalars are
        broadcast to one value per joint, ``ik.seed_deg`` is converted to ``ik.seed`` [rad], and
        keys that do not apply to ``path.type`` are left out. ``resolve(resolve(c)) == resolve(c)``.

    Raises
    ------
    ConfigError
        Naming the dotted key, the value and the expectation.
    """
    return resolve_loaded(cfg)[0]


def resolve_loaded(cfg: Mapping) -> tuple[dict, Any]:
    """:func:`resolve`, plus the URDF chain it read (None for a D-H robot).

    A URDF robot's defaults (joint count, limits) come from the file, so resolving reads it; handing
    the chain to :func:`build_robot` spares reading and parsing it a second time.

    Returns
    -------
    (dict, tetraj._core.UrdfChain or None)
    """
    if not isinstance(cfg, Mapping):
        raise _fail("configuration", "a table of sections", cfg)
    _check_unknown(cfg, SCHEMA, "")
    ctx: dict[str, Any] = {}
    out: dict[str, Any] = {}
    out["robot"], chain = _resolve_robot(cfg.get("robot", {}), ctx)
    out["path"] = _resolve_path(cfg.get("path", {}), ctx)
    out["ik"] = _resolve_ik(cfg.get("ik", {}), ctx)
    for section in ("cost", "pso", "output"):
        out[section] = _resolve_section(cfg.get(section, {}), SCHEMA[section], section + ".", ctx)
    out["mode"] = resolve_mode(cfg.get("mode", {}))
    return out, chain


def _resolve_robot(robot_in: Mapping, ctx: dict) -> tuple[dict, Any]:
    """The [robot] section (from robot.dh or robot.urdf) and the URDF chain, if any; sets ctx["n"]."""
    chain = None
    if "urdf" in robot_in or "urdf_package" in robot_in:
        robot, chain = _resolve_urdf_robot(robot_in, ctx)
    else:
        for name in _URDF_KEYS:
            if name in robot_in:
                raise ConfigError(
                    f"robot.{name}: only used with robot.urdf (this robot is given by robot.dh)"
                )
        if "dh" not in robot_in and "dh_deg" not in robot_in:
            raise ConfigError(
                "robot.dh: missing (expected a list of D-H rows [alpha, a, d, theta_offset], one per joint; "
                "or robot.urdf, a URDF file)"
            )
        given, dh = twin_value(robot_in, SCHEMA["robot"], "dh", "robot.", ctx)
        if not given:
            dh = SCHEMA["robot"]["dh"].convert(robot_in["dh"], "robot.dh", ctx)
        ctx["n"] = len(dh)
        robot = _resolve_section(robot_in, SCHEMA["robot"], "robot.", ctx, skip=_URDF_KEYS)
    return robot, chain  # (q_min < q_max: checked by the core, RobotSpec.joints[i].q_min/q_max)


def _resolve_path(path_in: Mapping, ctx: dict) -> dict:
    """The [path] section: only the keys of its path.type, the required ones present."""
    ptype = SCHEMA["path"]["type"].convert(path_in.get("type", "rounded_polygon"), "path.type", ctx)
    mine = _PATH_TYPE_KEYS[ptype]
    other = [k for t, keys in _PATH_TYPE_KEYS.items() if t != ptype for k in keys if k not in mine]
    for t, keys in _PATH_TYPE_KEYS.items():
        for name in keys:
            if t != ptype and name in path_in and name not in mine:
                users = " or ".join(f'"{u}"' for u, k in _PATH_TYPE_KEYS.items() if name in k)
                raise ConfigError(
                    f'path.{name}: only used with path.type = {users} (this path is "{ptype}"; remove the '
                    "key or change path.type)"
                )
    path = _resolve_section(path_in, SCHEMA["path"], "path.", ctx, skip=other)
    if ptype == "rounded_polygon":
        if path["corners"] is None:  # (corner_radius or corner_tolerance: the core decides)
            raise ConfigError(
                'path.corners: missing (required with path.type = "rounded_polygon"; '
                f"expected {SCHEMA['path']['corners'].describe(ctx)})"
            )
    elif ptype == "waypoints":
        _resolve_waypoints(path, ctx)
    elif ptype == "poses":
        return _resolve_poses(path_in, path)
    elif path["segments"] is None:
        raise ConfigError(
            'path.segments: missing (required with path.type = "segments"; expected '
            f"{SCHEMA['path']['segments'].describe(ctx)})"
        )
    _resolve_orientation(path)
    return path


def _resolve_waypoints(path: dict, ctx: dict) -> None:
    """A waypoints path in place: its points present, one of blend_radius / blend_radii kept."""
    if path["points"] is None:
        raise ConfigError(
            'path.points: missing (required with path.type = "waypoints"; expected '
            f"{SCHEMA['path']['points'].describe(ctx)})"
        )
    radii = _resolve_radii(path, "path", ctx)
    del path["blend_radius"], path["blend_radii"]
    path.update(radii)


def _resolve_poses(path_in: Mapping, path: dict) -> dict:
    """A path from a pose file: the file required (a blend radius or a tolerance: the core decides), the
    orientation is the file's."""
    if path["file"] is None:
        raise ConfigError(
            'path.file: missing (required with path.type = "poses"; expected '
            f"{SCHEMA['path']['file'].describe()}: {SCHEMA['path']['file'].doc})"
        )
    if path_in.get("orientation"):
        raise ConfigError(
            'path.orientation: not used with path.type = "poses" (the tool orientation is interpolated '
            "between the rows of path.file); remove it"
        )
    path["orientation"] = {"kind": "interpolated"}
    return path


def _resolve_ik(ik_in: Mapping, ctx: dict) -> dict:
    """The [ik] section, its seed in radians (from ik.seed or ik.seed_deg; None: chosen by ik.branch)."""
    return _resolve_section(ik_in, SCHEMA["ik"], "ik.", ctx)


def resolve_mode(mode: Mapping, overrides: Mapping[str, Any] | None = None) -> dict:
    """A resolved ``[mode]`` section: ``cruise_speed`` [m/s] and ``total_time`` [s], 0 meaning free, and
    ``uniform`` ("shares" or "seam", kept when an override sets the speed or the time).

    Parameters
    ----------
    mode : Mapping
        The ``[mode]`` table (possibly empty).
    overrides : Mapping, optional
        ``cruise_speed`` and/or ``total_time``; a value that is not ``None`` replaces the section
        (the other mode becomes free), as ``--set`` does.

    Raises
    ------
    ConfigError
        For a value that is not a number (the core checks the values: build_pso_options).
    """
    given = {k: v for k, v in (overrides or {}).items() if v is not None}
    for name in given:
        if name not in SCHEMA["mode"]:
            raise ConfigError(f"mode.{name}: unknown key (known keys in [mode]: {', '.join(SCHEMA['mode'])})")
    if given and "uniform" not in given and "uniform" in mode:  # (the speed or time replaces the other)
        given["uniform"] = mode["uniform"]
    out = _resolve_section(given if given else mode, SCHEMA["mode"], "mode.", {})
    return out


def _resolve_orientation(path: dict) -> None:
    """Check ``path.orientation`` in place: a constant one keeps rpy or matrix (only), an interpolated
    one keeps ``kind`` and ``keys``."""
    orient = path["orientation"]
    if orient["kind"] == "interpolated":
        for name in ("rpy", "matrix"):
            if orient[name] is not None:
                raise ConfigError(
                    f'path.orientation.{name}: only used with path.orientation.kind = "constant" (an '
                    "interpolated orientation takes its rotations from path.orientation.keys)"
                )
            del orient[name]
        if orient["keys"] is None:
            raise ConfigError(
                'path.orientation.keys: missing (required with path.orientation.kind = "interpolated"; '
                f"expected {SCHEMA['path']['orientation']['keys'].describe()})"
            )
        npoints = {"waypoints": "points", "rounded_polygon": "corners"}.get(path["type"])
        for i, key in enumerate(orient["keys"]):
            if "waypoint" not in key:
                continue
            if npoints is None:
                raise ConfigError(
                    f'path.orientation.keys[{i}].waypoint: only used with path.type = "waypoints" or '
                    f'"rounded_polygon" (this path is "{path["type"]}"; give s [m] or fraction instead)'
                )
            count = len(path[npoints])
            if key["waypoint"] >= count:
                raise _fail(
                    f"path.orientation.keys[{i}].waypoint",
                    f"a point index in [0, {count - 1}]",
                    key["waypoint"],
                )
        return
    if orient["keys"] is not None:
        raise ConfigError(
            'path.orientation.keys: only used with path.orientation.kind = "interpolated" (this '
            'orientation is "constant"; set path.orientation.kind = "interpolated" or remove the keys)'
        )
    del orient["keys"], orient["kind"]
    if orient["rpy"] is not None and orient["matrix"] is not None:
        raise ConfigError("path.orientation: give either rpy or matrix, not both")
    if orient["matrix"] is None:
        if orient["rpy"] is None:
            orient["rpy"] = [0.0, 0.0, 0.0]
        del orient["matrix"]
    else:
        del orient["rpy"]


def resolve_pso(pso: Mapping, overrides: Mapping[str, Any] | None = None) -> dict:
    """A resolved ``[pso]`` section with keyword overrides applied and type-checked.

    Parameters
    ----------
    pso : Mapping
        ``resolve(cfg)["pso"]``.
    overrides : Mapping, optional
        PSO field name -> value (``None`` values are ignored).

    Returns
    -------
    dict
    """
    merged = dict(pso)
    for name, value in (overrides or {}).items():
        if name not in SCHEMA["pso"]:
            raise _unknown_key(f"pso.{name}", str(name), list(SCHEMA["pso"]), "[pso]", "pso.")
        if value is not None:
            merged[name] = value
    return _resolve_section(merged, SCHEMA["pso"], "pso.", {})
