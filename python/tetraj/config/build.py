"""Core objects from a resolved configuration: the ``build_*`` functions hand the values to the core."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

import numpy as np

from .. import _core
from .core_fields import config_error, segment_error
from .degrees import is_twin
from .errors import ConfigError
from .schema import _INF, SCHEMA
from .urdf import _load_urdf_chain, urdf_limit_hints


def _rethrow(section: str) -> Callable:
    """Decorator: a ValueError of the core while building ``section`` becomes a ConfigError, naming
    the configuration key of the core's field where there is one (else the section)."""

    def wrap(fn: Callable) -> Callable:
        def inner(*args: Any, **kwargs: Any) -> Any:
            try:
                return fn(*args, **kwargs)
            except ConfigError:
                raise
            except _core.PathError:
                raise
            except ValueError as e:
                raise (config_error(e) or ConfigError(f"{section}: {e}")) from e

        inner.__doc__ = fn.__doc__
        inner.__name__ = fn.__name__
        return inner

    return wrap


@_rethrow("robot")
def build_robot(robot: Mapping, chain: Any = None) -> _core.RobotModel:
    """The core robot model of a resolved ``[robot]`` section.

    Parameters
    ----------
    robot : Mapping
        ``resolve(cfg)["robot"]``.
    chain : tetraj._core.UrdfChain, optional
        For a URDF robot, the chain :func:`resolve_loaded` read from ``robot.urdf`` (read again when
        not given).

    Returns
    -------
    tetraj._core.RobotModel
    """
    tool = _core.Pose(R=_core.rpy(*robot["tool"]["rpy"]), p=np.asarray(robot["tool"]["xyz"], dtype=float))
    if "urdf" in robot:
        # The URDF gives the kinematics and the links; the limits come from the resolved section.
        chain = _load_urdf_chain(robot) if chain is None else chain
        dh, frames, links, n = [], list(chain.spec.frames), list(chain.spec.links), chain.spec.dof
        # robot.tool is given in the tip_link frame, after the URDF's fixed joints to it.
        tool = chain.spec.tool * tool
    else:
        chain, frames = None, []
        dh, links, n = _dh_rows(robot), _dh_links(robot), len(robot["dh"])
    spec = _core.RobotSpec(
        name=robot["name"],
        dh=dh,
        links=links,
        joints=_joint_limits(robot, n),
        gravity=np.asarray(robot["gravity"], dtype=float),
        tool=tool,
        frames=frames,
        payload=_payload(robot["payload"]),
    )
    with urdf_limit_hints(robot, chain):
        return _core.RobotModel(spec)


def _dh_rows(robot: Mapping) -> list:
    return [_core.DhRow(alpha=r[0], a=r[1], d=r[2], theta_offset=r[3]) for r in robot["dh"]]


def _dh_links(robot: Mapping) -> list:
    return [
        _core.LinkInertia(
            mass=robot["mass"][i],
            com=np.asarray(robot["com"][i], dtype=float),
            inertia=np.asarray(robot["inertia"][i], dtype=float),
        )
        for i in range(len(robot["dh"]))
    ]


def _joint_limits(robot: Mapping, n: int) -> list:
    """The core's JointLimits of the ``n`` joints (a position or jerk limit left out: none)."""
    q_min = robot["q_min"] or [-_INF] * n
    q_max = robot["q_max"] or [_INF] * n
    jerk_max = robot.get("jerk_max") or [_INF] * n
    return [
        _core.JointLimits(
            qd_max=robot["qd_max"][i],
            qdd_max=robot["qdd_max"][i],
            tau_max=robot["tau_max"][i],
            viscous=robot["viscous"][i],
            q_min=q_min[i],
            q_max=q_max[i],
            jerk_max=jerk_max[i],
        )
        for i in range(n)
    ]


def _payload(payload: Mapping) -> _core.LinkInertia:
    """The tool's payload (mass, centre of mass and inertia in the tool frame) as the core's LinkInertia."""
    return _core.LinkInertia(
        mass=payload["mass"],
        com=np.asarray(payload["com"], dtype=float),
        inertia=np.asarray(payload["inertia"], dtype=float),
    )


def _rotation(table: Mapping) -> np.ndarray:
    if "matrix" in table:
        return np.asarray(table["matrix"], dtype=float)
    return np.asarray(_core.rpy(*table["rpy"]), dtype=float)


@_rethrow("path.orientation")
def build_orientation(orientation: Mapping, path: _core.Path | None = None) -> _core.Orientation:
    """The tool orientation law of a resolved ``[path.orientation]`` table.

    Parameters
    ----------
    orientation : Mapping
        ``resolve(cfg)["path"]["orientation"]``.
    path : tetraj._core.Path, optional
        The path geometry; needed by an interpolated orientation to place keys given by ``fraction``
        (of ``path.length``) or ``waypoint`` (``path.waypoint_s``).

    Returns
    -------
    tetraj._core.ConstantOrientation or tetraj._core.InterpolatedOrientation
    """
    if orientation.get("kind", "constant") == "constant":
        return _core.ConstantOrientation(_rotation(orientation))
    if path is None:
        raise ValueError("an interpolated orientation needs the path (to place its keys)")
    s_keys = []
    for key in orientation["keys"]:
        if "s" in key:
            s_keys.append(float(key["s"]))
        elif "fraction" in key:
            s_keys.append(float(key["fraction"]) * path.length)
        else:
            s_keys.append(float(path.waypoint_s[key["waypoint"]]))
    try:
        keyed = _core.InterpolatedOrientation(s_keys, [_rotation(k) for k in orientation["keys"]])
        path.with_orientation(keyed)  # the core checks that the keys lie on the path
        return keyed
    except ValueError as e:
        mapped = config_error(e)  # a key's s or matrix: named by its own key
        if mapped is not None:
            raise mapped from e
        where = ", ".join(f"{x:.6g}" for x in s_keys)
        raise ConfigError(f"path.orientation.keys: {e} (key arc lengths s = [{where}] m)") from e


def _segment_end(segment: Any) -> np.ndarray:
    return np.asarray(segment.eval(segment.length()).p, dtype=float)


def _core_segments(entries: list, prefix: str) -> list:
    """The core segments of resolved segment tables (arc3 and waypoints entries expanded); an error of
    entry i is named ``PREFIX[i]...``."""
    segments: list = []
    for i, seg in enumerate(entries):
        kind = seg["kind"]
        try:
            if kind == "line":
                segments.append(_core.LineSegment(np.asarray(seg["start"]), np.asarray(seg["end"])))
            elif kind == "arc":
                segments.append(
                    _core.ArcSegment(
                        np.asarray(seg["centre"]),
                        np.asarray(seg["start"]),
                        np.asarray(seg["normal"]),
                        seg["angle"],
                    )
                )
            elif kind == "arc3":
                start = np.asarray(seg["start"]) if "start" in seg else _segment_end(segments[-1])
                segments.append(
                    _core.ArcSegment.through(start, np.asarray(seg["via"]), np.asarray(seg["end"]))
                )
            else:
                radii = seg["blend_radius"] if "blend_radius" in seg else seg["blend_radii"]
                segments.extend(_core.blend_waypoints(np.asarray(seg["points"], dtype=float), radii, False))
        except ValueError as e:
            raise segment_error(e, f"{prefix}[{i}]") or ConfigError(f"{prefix}[{i}] ({kind}): {e}") from e
    return segments


@_rethrow("path")
def build_segments(path: Mapping) -> list:
    """The core segments of a resolved ``[path]`` section, without building (or checking) the path.

    For ``type = "segments"`` these are the segments as given (arc3 and waypoints entries expanded),
    so that :func:`tetraj._core.tangent_continuity` can report how they meet even when
    :class:`tetraj._core.Path` would refuse them; for the other types, the segments of the path.
    """
    if path["type"] != "segments":
        return list(_build_geometry(path).segments())
    segments = _core_segments(path["segments"], "path.segments")
    # G2 transitions at the line/arc junctions (0: none; anything else, negative too, checked by the core)
    if path["junction_blend"] != 0.0:
        segments = _core.blend_line_arc_junctions(segments, path["junction_blend"])[0]
    return segments


def _lead(path: Mapping, key: str) -> float | list:
    """A lead for Path.with_leads: the length, or the core segments of its tables."""
    lead = path[key]
    return lead if isinstance(lead, float) else _core_segments(lead, f"path.{key}")


def _corner_blend(path: Mapping) -> dict:
    """The corner-blend arguments of rounded_polygon / from_waypoints (checked by the core)."""
    return {"corner_blend": path["corner_blend"], "corner_tolerance": path["corner_tolerance"]}


def _build_geometry(path: Mapping) -> _core.Path:
    """The path with a placeholder (identity) orientation."""
    placeholder = _core.ConstantOrientation(np.eye(3))
    if path["type"] == "rounded_polygon":
        corners = np.asarray(path["corners"], dtype=float)
        radius = 0.0 if path["corner_radius"] is None else path["corner_radius"]  # 0: none given
        return _core.Path.rounded_polygon(corners, radius, path["closed"], placeholder, **_corner_blend(path))
    if path["type"] == "waypoints":
        points = np.asarray(path["points"], dtype=float)
        radii = path["blend_radius"] if "blend_radius" in path else path["blend_radii"]
        return _core.Path.from_waypoints(points, radii, path["closed"], placeholder, **_corner_blend(path))
    if path["type"] == "poses":  # with its orientation, interpolated between the rows
        radius = 0.0 if path["blend_radius"] is None else path["blend_radius"]  # 0: none given
        units = {f"{k}_unit": v or "" for k, v in path["units"].items()}  # "": as the file declares
        return _core.path_from_poses(
            _core.read_pose_file(path["file"], **units),
            radius,
            **_corner_blend(path),
            join_collinear=path["join_collinear"],
        )
    return _core.Path(build_segments(path), placeholder)


@_rethrow("path")
def build_path(path: Mapping) -> _core.Path:
    """The core path of a resolved ``[path]`` section.

    Parameters
    ----------
    path : Mapping
        ``resolve(cfg)["path"]``.

    Returns
    -------
    tetraj._core.Path
    """
    geometry = _build_geometry(path)
    if path["type"] != "poses":  # (a pose file brings its orientation)
        geometry = geometry.with_orientation(build_orientation(path["orientation"], geometry))
    if path["lead_in"] == 0.0 and path["lead_out"] == 0.0:
        return geometry
    return geometry.with_leads(_lead(path, "lead_in"), _lead(path, "lead_out"))


@_rethrow("ik")
def build_ik_options(ik: Mapping) -> _core.IkOptions:
    """The core IK options of a resolved ``[ik]`` section (the seed is not part of them)."""
    names = [k for k in SCHEMA["ik"] if k != "seed" and not is_twin(SCHEMA["ik"][k])]
    return _core.IkOptions(**{k: ik[k] for k in names if ik[k] is not None})


@_rethrow("cost")
def build_problem_options(cfg: Mapping) -> _core.ProblemOptions:
    """The core problem options of a resolved configuration (``[cost]`` and ``[ik]``)."""
    cost = cfg["cost"]
    return _core.ProblemOptions(
        samples=cost["samples"],
        w1=cost["w1"],
        w2=cost["w2"],
        sigma=cost["sigma"],
        cruise=_core.CruiseMode(cost["cruise"]),
        ik=build_ik_options(cfg["ik"]),
    )


@_rethrow("pso")
def build_pso_options(
    pso: Mapping, sigma: float | None = None, mode: Mapping | None = None, path: _core.Path | None = None
) -> _core.PlanOptions:
    """The core options of optimize() from a resolved ``[pso]`` section (and ``[mode]``).

    Each ``[pso]`` key is the field of the same name of the swarm's ``PsoOptions``, of the search box
    ``TimingBox`` or of ``PlanOptions`` itself (limit_margin, verify_factor).

    Parameters
    ----------
    pso : Mapping
        ``resolve(cfg)["pso"]`` (or :func:`resolve_pso` of it).
    sigma : float, optional
        Penalty factor of eq. (11) used by the swarm (default: the problem's, ``cost.sigma``, the one
        source of sigma; a value overrides it for the swarm only).
    mode : Mapping, optional
        A resolved ``[mode]`` (``cruise_speed``, ``total_time``; 0 = free, the box's unset mode),
        checked by the core with the rest (free or positive, at most one set, a total time inside the box).
    path : tetraj._core.Path, optional
        The path: the box's ``seam_lead`` is its shorter lead, and with ``pso.t_max`` not given (None)
        t_max is the core's ``default_t_max`` for the mode on it (20 s without a path).

    Raises
    ------
    ConfigError
        For a value the core refuses (``PlanOptions.validate``), naming its key (``pso.alpha2``).
    """
    swarm, box, plan = {}, {}, {}
    for key in SCHEMA["pso"]:
        target = swarm if hasattr(_core.PsoOptions, key) else box if hasattr(_core.TimingBox, key) else plan
        target[key] = pso[key]
    swarm["bounds"] = _core.BoundHandling(swarm["bounds"])
    swarm["constraints"] = _core.ConstraintHandling(swarm["constraints"])
    if sigma is not None:
        swarm["sigma"] = sigma
    if mode is not None:
        box.update(
            cruise_speed=mode["cruise_speed"],
            total_time=mode["total_time"],
            uniform=_core.UniformMode(mode["uniform"]),
        )
    auto = box.pop("t_max") is None
    timing = _core.TimingBox(**box)
    if path is not None:
        timing.seam_lead = _core.seam_lead(path)
    if auto and path is not None:
        timing.t_max = _core.default_t_max(timing, path.length)
    elif not auto:
        timing.t_max = pso["t_max"]
    options = _core.PlanOptions(swarm=_core.PsoOptions(**swarm), box=timing, **plan)
    options.validate()
    return options
