"""Robots from URDF files: where the file is, and the [robot] section a URDF robot resolves to."""

from __future__ import annotations

import contextlib
import copy
import math
from collections.abc import Iterator, Mapping
from pathlib import Path as _FsPath
from typing import Any

from .. import _core
from ..install_hint import install_hint
from .core_fields import config_error, config_key
from .errors import ConfigError, _fail
from .fields import _REQUIRED, _JointVec, _Str
from .schema import SCHEMA, _resolve_section

#: Keys of [robot] that only apply to a URDF robot, and keys that only apply to a D-H robot.
_URDF_KEYS = ("urdf", "urdf_package", "base_link", "tip_link", "ignore_coulomb_friction")
_DH_ONLY_KEYS = ("dh", "mass", "com", "inertia")

#: Packages that ``robot.urdf_package`` may name, with the folder of their installed data that
#: ``robot.urdf`` is relative to, and the extra that installs them.
URDF_PACKAGES = {
    "example-robot-data": ("cmeel.prefix/share/example-robot-data", "robots"),
}


def urdf_file(urdf: str, package: str | None = None) -> _FsPath:
    """The URDF file named by ``robot.urdf`` (and ``robot.urdf_package``).

    Parameters
    ----------
    urdf : str
        A path; relative paths are taken as they are (relative to the working directory) unless
        ``package`` is given. :func:`tetraj.load` makes them relative to the configuration file first
        (see :func:`anchor_paths`).
    package : str, optional
        A key of :data:`URDF_PACKAGES`: ``urdf`` is then relative to that installed package's data folder,
        found from the package's installation record (the package is not imported).

    Raises
    ------
    ConfigError
        If the package is not installed or the file does not exist (naming the key).
    """
    if package is None:
        path = _FsPath(urdf)
        if not path.is_file():
            raise ConfigError(f"robot.urdf: expected an existing URDF file, got {urdf!r} (no such file)")
        return path
    if package not in URDF_PACKAGES:
        raise _fail("robot.urdf_package", "one of " + ", ".join(f'"{p}"' for p in URDF_PACKAGES), package)
    import importlib.metadata as metadata  # here: it takes longer to import than the rest of tetraj.config

    folder, extra = URDF_PACKAGES[package]
    try:
        dist = metadata.distribution(package)
    except metadata.PackageNotFoundError:
        raise ConfigError(
            f'robot.urdf_package: "{package}" is not installed (expected the PyPI package; '
            f"install it with: {install_hint(extra)})"
        ) from None
    root = _FsPath(str(dist.locate_file(folder)))
    path = root / urdf
    if not path.is_file():
        raise ConfigError(
            f'robot.urdf: expected a file of the package "{package}" (relative to {root}), got {urdf!r} '
            "(no such file)"
        )
    return path


def anchor_paths(cfg: Mapping, base_dir: str | _FsPath) -> dict:
    """A copy of a parsed configuration with its relative file paths made relative to ``base_dir``.

    The file paths are ``robot.urdf`` (when ``robot.urdf_package`` is not set) and ``path.file``.
    :func:`tetraj.load` calls this with the configuration file's folder before applying ``--set``
    overrides, so that a path in the file is relative to the file and a path on the command line to the
    working directory.
    """
    out = copy.deepcopy(dict(cfg))
    robot = out.get("robot")
    if isinstance(robot, dict) and isinstance(robot.get("urdf"), str) and robot.get("urdf_package") is None:
        path = _FsPath(robot["urdf"])
        if not path.is_absolute():
            robot["urdf"] = str(_FsPath(base_dir) / path)
    path_table = out.get("path")
    if isinstance(path_table, dict) and isinstance(path_table.get("file"), str):
        if not _FsPath(path_table["file"]).is_absolute():
            path_table["file"] = str(_FsPath(base_dir) / path_table["file"])
    return out


def _load_urdf_chain(robot: Mapping) -> Any:
    """The core UrdfChain of a [robot] table that has urdf, base_link and tip_link (ConfigError if not)."""
    urdf = SCHEMA["robot"]["urdf"].convert(robot.get("urdf"), "robot.urdf", {})
    package = robot.get("urdf_package")
    if package is not None:
        package = SCHEMA["robot"]["urdf_package"].convert(package, "robot.urdf_package", {})
    links = {}
    for name in ("base_link", "tip_link"):
        if robot.get(name) is None:
            doc = SCHEMA["robot"][name].doc
            raise ConfigError(f"robot.{name}: missing (required with robot.urdf; {doc})")
        links[name] = SCHEMA["robot"][name].convert(robot[name], f"robot.{name}", {})
    ignore = SCHEMA["robot"]["ignore_coulomb_friction"].convert(
        robot.get("ignore_coulomb_friction", False), "robot.ignore_coulomb_friction", {}
    )
    path = urdf_file(urdf, package)
    options = _core.UrdfOptions(
        base_link=links["base_link"], tip_link=links["tip_link"], ignore_coulomb_friction=ignore
    )
    try:
        return _core.robot_from_urdf_file(str(path), options)
    except ValueError as e:
        # (a URDF element's field, urdf.joints[j1].dynamics.friction, has no key: robot.urdf and the detail)
        raise (config_error(e) or ConfigError(f"robot.urdf: {getattr(e, 'detail', None) or e}")) from e


#: The joint limits a URDF gives (and their element), which a [robot] section may override.
_URDF_LIMITS = {"qd_max": "<limit velocity>", "tau_max": "<limit effort>"}


@contextlib.contextmanager
def urdf_limit_hints(robot: Mapping, chain: Any) -> Iterator[None]:
    """Inside: the core's refusal of a joint limit that is the URDF's own value (the key was left out of
    the configuration) is re-raised naming the URDF element and joint, and the key that overrides it.
    Nothing changes for a D-H robot (``chain`` None) or a limit the configuration gave."""
    try:
        yield
    except _core.InputError as e:
        key = config_key(getattr(e, "field", None)) or ""
        name, _, index = key.removeprefix("robot.").partition("[")
        if chain is None or name not in _URDF_LIMITS or not index:
            raise
        i = int(index.rstrip("]"))
        urdf_value = getattr(chain.spec.joints[i], name)
        if robot[name][i] != urdf_value:
            raise
        raise ConfigError(
            f"{key}: {e.detail} (the URDF gives {_URDF_LIMITS[name]} = {urdf_value:g} for joint "
            f"'{chain.joint_names[i]}'; set robot.{name} in the configuration)"
        ) from e


def _resolve_urdf_robot(robot_in: Mapping, ctx: dict) -> tuple[dict, Any]:
    """Resolve a [robot] section given by a URDF file (limits default to the URDF's), and its chain."""
    for name in _DH_ONLY_KEYS:
        if name in robot_in:
            raise ConfigError(
                f"robot.{name}: not used with robot.urdf (the URDF gives the kinematics and the link masses, "
                "centres of mass and inertias); remove it"
            )
    if "urdf" not in robot_in:
        raise ConfigError("robot.urdf: missing (robot.urdf_package names where robot.urdf is, not the file)")
    chain = _load_urdf_chain(robot_in)
    spec = chain.spec
    n = spec.dof
    ctx["n"] = n
    ctx["n_source"] = f"the URDF chain has {n} joints"
    joints = list(spec.joints)
    from_urdf = {key: (what, [getattr(j, key) for j in joints]) for key, what in _URDF_LIMITS.items()}
    q_min = [j.q_min for j in joints]
    q_max = [j.q_max for j in joints]
    schema = dict(SCHEMA["robot"])
    schema["name"] = _Str(spec.name, "name of the robot (default: the URDF's robot name)")
    schema["qd_max"] = _JointVec(
        from_urdf["qd_max"][1], "joint speed limits [rad/s] (default: URDF)", allow_inf=True
    )
    schema["tau_max"] = _JointVec(
        from_urdf["tau_max"][1], "joint torque limits [N m] (default: URDF)", allow_inf=True
    )
    schema["viscous"] = _JointVec(
        [j.viscous for j in joints], "viscous friction [N m s/rad] (default: URDF damping)"
    )
    all_free = all(math.isinf(v) for v in q_min + q_max)
    schema["q_min"] = _JointVec(
        None if all_free else q_min,
        "lower position limits [rad] (default: URDF)",
        allow_inf=True,
        nullable=True,
    )
    schema["q_max"] = _JointVec(
        None if all_free else q_max,
        "upper position limits [rad] (default: URDF)",
        allow_inf=True,
        nullable=True,
    )
    schema["qdd_max"] = _JointVec(
        _REQUIRED,
        "joint acceleration limits [rad/s^2] (URDF has none: required)",
        allow_inf=True,
    )
    robot = _resolve_section(robot_in, schema, "robot.", ctx, skip=_DH_ONLY_KEYS)
    if robot["urdf_package"] is None:
        del robot["urdf_package"]
    return robot, chain
