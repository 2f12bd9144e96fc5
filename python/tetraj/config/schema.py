"""The schema: every section and key of a configuration, its field type, default and doc."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

from .degrees import add_deg_twins, is_twin, twin_value
from .errors import ConfigError, _fail, _unknown_key
from .fields import (
    _REQUIRED,
    _UINT64_MAX,
    _AutoFloat,
    _Bool,
    _Enum,
    _Float,
    _Inertia,
    _JointVec,
    _Matrix3,
    _Names,
    _OptionalVec3,
    _PerLinkInertia,
    _PerLinkVec3,
    _Rows,
    _Str,
    _Vec,
)
from .mirror import mirror
from .path_fields import _Lead, _OrientationKeys, _Radii, _Segments

_INF = math.inf

SCHEMA: dict[str, Any] = {
    "robot": {
        "name": _Str("robot", "name of the robot"),
        "gravity": _Vec([0.0, 0.0, -9.81], "gravity acceleration in the base frame [m/s^2]"),
        "dh": _Rows(
            _REQUIRED,
            "modified D-H rows [alpha_{i-1} (rad), a_{i-1} (m), d_i (m), theta_offset (rad)]",
            width=4,
            min_rows=1,
            what="D-H rows [alpha, a, d, theta_offset]",
        ),
        "mass": _JointVec(_REQUIRED, "link masses [kg]"),
        "com": _PerLinkVec3(None, "centre of mass of each link in its frame [m] (default: frame origin)"),
        "inertia": _PerLinkInertia(None, "inertia about the centre of mass [kg m^2] (default: zero)"),
        "qd_max": _JointVec(_REQUIRED, "joint speed limits [rad/s]", allow_inf=True),
        "qdd_max": _JointVec(_REQUIRED, "joint acceleration limits [rad/s^2]", allow_inf=True),
        "tau_max": _JointVec(_REQUIRED, "joint torque limits [N m]", allow_inf=True),
        "jerk_max": _JointVec(
            None,
            "joint jerk limits |q'''| [rad/s^3] (default: none; inf for one joint: none on that joint)",
            allow_inf=True,
            nullable=True,
        ),
        "viscous": _JointVec(0.0, "viscous friction coefficients mu_i [N m s/rad]"),
        "q_min": _JointVec(
            None, "joint position lower limits [rad] (default: none)", allow_inf=True, nullable=True
        ),
        "q_max": _JointVec(
            None, "joint position upper limits [rad] (default: none)", allow_inf=True, nullable=True
        ),
        # A robot from a URDF file instead of dh/mass/com/inertia (see "Real robots" in the README).
        "urdf": _Str(None, "URDF file (relative to the configuration file, or to urdf_package's data)"),
        "urdf_package": _Str(
            None,
            "PyPI package holding robot.urdf (default: none, a plain file)",
            choices=("example-robot-data",),
        ),
        "base_link": _Str(None, "URDF link that becomes the base frame"),
        "tip_link": _Str(None, "URDF link whose frame is the last link frame (robot.tool is given in it)"),
        "ignore_coulomb_friction": _Bool(
            False, "drop a nonzero URDF <dynamics friction> (Coulomb, not modelled) instead of refusing it"
        ),
        # Names of the joints in controller exports (docs/export.md); a URDF robot's must be the URDF's.
        "joint_names": _Names(None, "joint names (default: the URDF's, or joint1 ... jointN for D-H)"),
        "tool": {
            "xyz": _Vec([0.0, 0.0, 0.0], "tool point in the last link frame [m]"),
            "rpy": _Vec(
                [0.0, 0.0, 0.0], "tool frame orientation in the last link frame, roll-pitch-yaw [rad]"
            ),
        },
        # A payload carried by the tool (docs/payload.md); its value rules are the core's (RobotSpec.payload).
        "payload": {
            "mass": _Float(0.0, "payload mass [kg] (0: none)"),
            "com": _Vec([0.0, 0.0, 0.0], "payload centre of mass in the tool frame [m]"),
            "inertia": _Inertia(0.0, "payload inertia about its centre of mass, tool frame axes [kg m^2]"),
        },
    },
    "path": {
        "type": _Str(
            "rounded_polygon", "kind of path", choices=("rounded_polygon", "segments", "waypoints", "poses")
        ),
        "file": _Str(
            None,
            "CSV or JSON (.json) file of tool poses, one per row (docs/cam-paths.md; relative to this file)",
        ),
        # The pose file's units by the names of a JSON file's "units" (values checked by the core: PoseUnits).
        "units": {
            "length": _Str(
                None, 'unit of the pose file\'s x, y, z: "m" or "mm" (default: as the file declares, else m)'
            ),
            "angle": _Str(
                None,
                'unit of the pose file\'s roll, pitch, yaw: "rad" or "deg" (default: as the file declares, '
                "else rad)",
            ),
        },
        "corners": _Rows(None, "polygon corners [m]", width=3, min_rows=2, what="points [x, y, z]"),
        "corner_radius": _Float(None, "radius of the arcs rounding the corners [m] (or corner_tolerance)"),
        "closed": _Bool(True, "closed polygon (back to the start) or open polyline"),
        "segments": _Segments(None, "explicit line / arc / arc3 / waypoints segments"),
        "points": _Rows(
            None, "waypoints of a 3-D polyline [m]", width=3, min_rows=2, what="points [x, y, z]"
        ),
        "blend_radius": _Float(None, "radius of the arc at every corner [m]"),
        "blend_radii": _Radii(None, "radius of the arc at each corner [m] (0 only at straight corners)"),
        # Values checked by the core (CornerBlend.kind, CornerBlend.tolerance): docs/smooth-corners.md.
        "corner_blend": _Enum(
            "CornerBlendKind", "arc", 'corner blend: "arc" (tangent arcs) or "g2" (clothoid pairs, G2)'
        ),
        "corner_tolerance": _Float(0.0, "deviation of every corner blend from its corner [m] (0: radii)"),
        "join_collinear": _Bool(
            False, "pose rows on one line with one orientation as one line segment (docs/cam-paths.md)"
        ),
        "junction_blend": _Float(
            0.0, "line replaced by a G2 transition at each line/arc junction [m] (0: none)"
        ),
        # Values checked by the core (Path.with_leads): docs/modes.md, "The process window".
        "lead_in": _Lead(
            0.0,
            "lead-in: a length [m] (a line ending at the seam's start, tangent to it; 0: none) or segments "
            "ending there, tangent; orientation held",
        ),
        "lead_out": _Lead(
            0.0,
            "lead-out: a length [m] (a line starting at the seam's end, tangent to it; 0: none) or segments "
            "starting there, tangent; orientation held",
        ),
        "orientation": {
            "kind": _Str("constant", "orientation law", choices=("constant", "interpolated")),
            "rpy": _OptionalVec3(None, "constant tool orientation, roll-pitch-yaw [rad]"),
            "matrix": _Matrix3(None, "constant tool orientation as a rotation matrix"),
            "keys": _OrientationKeys(None, "key orientations of an interpolated orientation"),
        },
    },
    "ik": {
        "seed": _JointVec(
            None,
            "IK seed at the start of the path [rad] (default: the branch chosen by ik.branch)",
            nullable=True,
        ),
        # The rest mirrors IkOptions (type, default and doc from the core: tetraj.config.mirror).
        **mirror(
            "IkOptions",
            "ds",
            "min_nodes_per_segment",
            "tolerance",
            "max_iterations",
            "singular_tol",
            "ill_conditioned_tol",
            "max_step",
            "threads",
            "task",
            "redundancy",
            "redundancy_gain",
        ),
        "rest_posture": _JointVec(None, "rest posture [rad] (default: the start)", nullable=True),
        # With no ik.seed the core finds the branches at the start and keeps one (docs/robots.md).
        **mirror("IkOptions", "branch"),
    },
    # [cost] and [pso] mirror ProblemOptions, PsoOptions, TimingBox and PlanOptions (tetraj.config.mirror);
    # their value rules are the core's (validate(), called when the Problem and the plan options are
    # built), only types are checked here (seed: lo=0 because the core's field is unsigned).
    "cost": mirror("ProblemOptions", "w1", "w2", "sigma", "samples", "cruise"),
    "pso": {
        **mirror("PsoOptions", "swarm_size", "iterations", "inertia", "c1", "c2", "pseudo_time"),
        # Not given (None): the core's default_t_max for the path and the mode (20 s, raised for a slow
        # required speed or a long total time; docs/modes.md).
        "t_max": _AutoFloat(
            None,
            "largest motion time [s]; not given: 20 s, raised to fit mode.total_time and mode.cruise_speed",
        ),
        **mirror("TimingBox", "t_min", "alpha1", "alpha2", "t_a_margin", "t_b_min"),
        **mirror("PlanOptions", "limit_margin", "verify_factor"),
        **mirror(
            "PsoOptions", "bounds", "constraints", "seed", "threads", seed={"lo": 0, "type_max": _UINT64_MAX}
        ),
    },
    "output": {
        "rate": _Float(1000.0, "sample rate of the exported trajectory [Hz]", sign="positive"),
        "format": _Str(
            "csv", "file of the exported trajectory: trajectory.csv or .npz", choices=("csv", "npz")
        ),
    },
    # 0 is the core's unset TimingBox mode (None), as the binding takes it.
    "mode": mirror("TimingBox", "cruise_speed", "total_time", "uniform"),
}

#: Keys of which at most one may be given, each with the keys it excludes; an override of one removes
#: the others (a corner blend is sized by a radius or by path.corner_tolerance: the core refuses both).
_RADII = (("path", "corner_radius"), ("path", "blend_radius"), ("path", "blend_radii"))
_ALTERNATIVES = {
    ("path", "orientation", "rpy"): (("path", "orientation", "matrix"),),
    ("path", "orientation", "matrix"): (("path", "orientation", "rpy"),),
    ("mode", "cruise_speed"): (("mode", "total_time"),),
    ("mode", "total_time"): (("mode", "cruise_speed"),),
    ("path", "corner_tolerance"): _RADII,
    **{radius: (("path", "corner_tolerance"),) for radius in _RADII},
}

add_deg_twins(SCHEMA, _ALTERNATIVES)  # every angle K also as K_deg (degrees.py)

#: Keys that only apply to one path type.
_PATH_TYPE_KEYS = {
    "rounded_polygon": ("corners", "corner_radius", "closed", "corner_blend", "corner_tolerance"),
    "segments": ("segments", "junction_blend"),
    "waypoints": ("points", "blend_radius", "blend_radii", "closed", "corner_blend", "corner_tolerance"),
    "poses": ("file", "units", "blend_radius", "corner_blend", "corner_tolerance", "join_collinear"),
}


def known_keys(schema: Mapping | None = None, prefix: str = "") -> list[str]:
    """All dotted leaf keys of the schema, e.g. ``"pso.swarm_size"``."""
    schema = SCHEMA if schema is None else schema
    keys: list[str] = []
    for name, item in schema.items():
        dotted = f"{prefix}{name}"
        if isinstance(item, Mapping):
            keys.extend(known_keys(item, dotted + "."))
        else:
            keys.append(dotted)
    return keys


def _check_unknown(data: Mapping, schema: Mapping, prefix: str) -> None:
    for name, value in data.items():
        dotted = f"{prefix}{name}"
        if not isinstance(name, str) or name not in schema:
            where = f"[{prefix[:-1]}]" if prefix else "the top level"
            raise _unknown_key(dotted, str(name), list(schema), where, prefix)
        sub = schema[name]
        if isinstance(sub, Mapping):
            if not isinstance(value, Mapping):
                raise _fail(dotted, f"a table with keys {', '.join(sub)}", value)
            _check_unknown(value, sub, dotted + ".")


def _resolve_section(
    data: Mapping, schema: Mapping, prefix: str, ctx: dict, skip: Sequence[str] = ()
) -> dict:
    out: dict[str, Any] = {}
    for name, field in schema.items():
        dotted = f"{prefix}{name}"
        if name in skip or is_twin(field):
            continue
        if isinstance(field, Mapping):
            out[name] = _resolve_section(data.get(name, {}), field, dotted + ".", ctx)
            continue
        given, radians = twin_value(data, schema, name, prefix, ctx)
        if given:
            out[name] = radians
        elif name in data:
            out[name] = field.convert(data[name], dotted, ctx)
        elif field.default is _REQUIRED:
            raise ConfigError(f"{dotted}: missing (expected {field.describe(ctx)}; {field.doc})")
        else:
            default = field.default_value(ctx)
            out[name] = (
                None if default is None and not field.fills_none else field.convert(default, dotted, ctx)
            )
    return out
