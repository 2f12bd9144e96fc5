"""The core's field names in configuration terms: one table from C++ fields to configuration keys.

The core validates every value; its ``tetraj.InputError`` carries the field it is about as a
structured path in C++ names (``.field``, e.g. ``"RobotSpec.links[2].inertia"``, ``"TimingBox.alpha2"``)
and what was given and expected (``.detail``, ``"expected ..., got ..."``). :func:`config_error` turns
such an error into a :class:`ConfigError` naming the configuration key (``robot.inertia[2]``,
``pso.alpha2``), so that the configuration layer need not repeat the core's checks to name the key.
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator
from typing import Any

from .. import _core
from .errors import ConfigError
from .schema import SCHEMA

__all__ = ["config_key", "config_error", "config_keys", "segment_error"]

#: C++ option structs whose fields are the keys of the same name of one configuration section.
_STRUCT_SECTIONS = {
    "PsoOptions": "pso",
    "TimingBox": "pso",
    "PlanOptions": "pso",
    "IkOptions": "ik",
    "ProblemOptions": "cost",
    "ProblemOptions.ik": "ik",
}

#: Fields whose key is not ``<section>.<same name>``; "[]" stands for an index, carried over in order.
_CORE_FIELDS = {
    "PsoOptions.sigma": "cost.sigma",
    "TimingBox.cruise_speed": "mode.cruise_speed",
    "TimingBox.total_time": "mode.total_time",
    "TimingBox.uniform": "mode.uniform",
    "TimingBox.seam_lead": "path.lead_in",
    "Path.lead_in": "path.lead_in",
    "Path.lead_out": "path.lead_out",
    "Path.lead_in[]": "path.lead_in[]",
    "Path.lead_out[]": "path.lead_out[]",
    "RobotSpec.dh[].alpha": "robot.dh[]",
    "RobotSpec.dh[].a": "robot.dh[]",
    "RobotSpec.dh[].d": "robot.dh[]",
    "RobotSpec.dh[].theta_offset": "robot.dh[]",
    "RobotSpec.links[].mass": "robot.mass[]",
    "RobotSpec.links[].com": "robot.com[]",
    "RobotSpec.links[].inertia": "robot.inertia[]",
    "RobotSpec.joints[].qd_max": "robot.qd_max[]",
    "RobotSpec.joints[].qdd_max": "robot.qdd_max[]",
    "RobotSpec.joints[].tau_max": "robot.tau_max[]",
    "RobotSpec.joints[].jerk_max": "robot.jerk_max[]",
    "RobotSpec.joints[].viscous": "robot.viscous[]",
    "RobotSpec.joints[].q_min": "robot.q_min[]",
    "RobotSpec.joints[].q_max": "robot.q_max[]",
    "RobotSpec.joints[].q_min/q_max": "robot.q_min[]",
    "RobotSpec.gravity": "robot.gravity",
    "RobotSpec.payload.mass": "robot.payload.mass",
    "RobotSpec.payload.com": "robot.payload.com",
    "RobotSpec.payload.inertia": "robot.payload.inertia",
    "rounded_polygon.corners": "path.corners",
    "rounded_polygon.corner_radius": "path.corner_radius",
    "from_waypoints.points": "path.points",
    "from_waypoints.radius": "path.blend_radius",
    "from_waypoints.radii": "path.blend_radii",
    "from_waypoints.radii[]": "path.blend_radii[]",
    "ConstantOrientation.R": "path.orientation.matrix",
    "InterpolatedOrientation.keys[]": "path.orientation.keys[]",
    "InterpolatedOrientation.keys[].s": "path.orientation.keys[].s",
    "InterpolatedOrientation.keys[].R": "path.orientation.keys[].matrix",
    "CornerBlend.kind": "path.corner_blend",
    "CornerBlend.tolerance": "path.corner_tolerance",
    "JunctionBlend.length": "path.junction_blend",
    "PoseFile.path": "path.file",
    "PoseFile.header": "path.file",
    "PoseFile.rows": "path.file",
    "PoseFile.json": "path.file",
    "PoseFile.units": "path.file",
    "PoseUnits.length": "path.units.length",
    "PoseUnits.angle": "path.units.angle",
    "UrdfOptions.base_link": "robot.base_link",
    "UrdfOptions.tip_link": "robot.tip_link",
}


#: Fields of the core's segment constructors, as keys of one ``[[path.segments]]`` table.
_SEGMENT_FIELDS = {
    "LineSegment.start": "start",
    "LineSegment.end": "end",
    "ArcSegment.centre": "centre",
    "ArcSegment.start": "start",
    "ArcSegment.normal": "normal",
    "ArcSegment.angle": "angle",
    "ArcSegment.through.start": "start",
    "ArcSegment.through.via": "via",
    "ArcSegment.through.end": "end",
    "blend_waypoints.points": "points",
    "blend_waypoints.radius": "blend_radius",
    "blend_waypoints.radii": "blend_radii",
    "blend_waypoints.radii[]": "blend_radii[]",
}


def _split_indices(field: str) -> tuple[str, list[str]]:
    """``"RobotSpec.links[2].inertia"`` -> (``"RobotSpec.links[].inertia"``, ``["2"]``)."""
    pattern, indices, rest = "", [], field
    while "[" in rest and "]" in rest[rest.index("[") :]:
        head, _, tail = rest.partition("[")
        index, _, rest = tail.partition("]")
        pattern += head + "[]"
        indices.append(index)
    return pattern + rest, indices


def config_key(field: str | None) -> str | None:
    """The configuration key of a core field path, or None when no key corresponds to it.

    Examples
    --------
    >>> config_key("RobotSpec.links[2].inertia")
    'robot.inertia[2]'
    >>> config_key("TimingBox.cruise_speed")
    'mode.cruise_speed'
    """
    if not field:
        return None
    pattern, indices = _split_indices(field)
    key = _CORE_FIELDS.get(pattern)
    if key is None:
        struct, _, name = pattern.rpartition(".")
        section = _STRUCT_SECTIONS.get(struct)
        if section is None or name not in SCHEMA[section]:
            return None
        key = f"{section}.{name}"
    for index in indices:
        key = key.replace("[]", f"[{index}]", 1)
    return key


def config_error(error: Any) -> ConfigError | None:
    """The :class:`ConfigError` ``KEY: expected ..., got ...`` of a core InputError about one field
    that has a configuration key (None for any other error)."""
    key = config_key(getattr(error, "field", None))
    detail = getattr(error, "detail", None)
    if key is None or not detail:
        return None
    return ConfigError(f"{key}: {detail}")


def segment_error(error: Any, prefix: str) -> ConfigError | None:
    """The :class:`ConfigError` ``PREFIX.KEY: expected ..., got ...`` of a core InputError raised while
    building one entry of ``[[path.segments]]`` (``prefix``, e.g. ``"path.segments[2]"``), None for any
    other error."""
    field, detail = getattr(error, "field", None), getattr(error, "detail", None)
    if not field or not detail:
        return None
    pattern, indices = _split_indices(field)
    key = _SEGMENT_FIELDS.get(pattern)
    if key is None:
        return None
    for index in indices:
        key = key.replace("[]", f"[{index}]", 1)
    return ConfigError(f"{prefix}.{key}: {detail}")


@contextlib.contextmanager
def config_keys() -> Iterator[None]:
    """Inside: a core InputError about a field that has a configuration key is re-raised as the
    :class:`ConfigError` of :func:`config_error`; any other error passes unchanged."""
    try:
        yield
    except _core.InputError as e:
        mapped = config_error(e)
        if mapped is None:
            raise
        raise mapped from e
