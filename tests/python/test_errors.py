"""Every bad input listed in docs/errors.md produces exactly the message the table shows.

Each case below feeds one mistake to tetraj (a configuration, an argument, a command line) and
records what comes out: the exception class and its message, or the CLI's exit status and its one
stderr line. The test compares them with the table in docs/errors.md, row by row ("…" in the table
stands for numbers that depend on the machine's last digits or on a path), and checks that every
case has a row and every row a case, so the table cannot rot.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
import tetraj
from tetraj import _core
from tetraj.cli import main
from tetraj.config import ConfigError, apply_overrides, load_toml, resolve

REPO = Path(__file__).resolve().parents[2]
DOC = REPO / "docs" / "errors.md"
PAPER = REPO / "examples" / "paper.toml"
X = (10.498, 8.394, 0.568)

#: id -> (what goes wrong, function(tmp_dir) that raises or returns (kind, message))
CASES: dict[str, tuple[str, Callable[[Path], tuple[str, str] | None]]] = {}


def case(name: str, what: str):
    def register(fn):
        CASES[name] = (what, fn)
        return fn

    return register


def _cfg() -> dict:
    return load_toml(PAPER)


def _build(overrides: dict) -> None:
    tetraj.Problem.from_config(_cfg(), overrides)


def _build_general(overrides: dict) -> None:
    tetraj.Problem.from_config(load_toml(REPO / "examples" / "general_path.toml"), overrides)


def _segments(*segments: dict) -> dict:
    cfg = _cfg()
    cfg["path"] = {"type": "segments", "segments": list(segments), "orientation": cfg["path"]["orientation"]}
    return cfg


def _cli(tmp: Path, *args: str, capsys=None) -> tuple[str, str]:
    import contextlib
    import io

    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        code = main([a.format(toml=PAPER, tmp=tmp) for a in args])
    lines = [line for line in err.getvalue().splitlines() if line.strip()]
    return f"exit {code}", lines[-1] if lines else ""


# ---- configuration files ------------------------------------------------------------------------


@case("malformed-toml", "a TOML syntax error")
def _(tmp):
    (tmp / "bad.toml").write_text("[robot\nname = 1\n")
    tetraj.load("bad.toml")


@case("unknown-key", "a misspelt key (the closest valid one is suggested)")
def _(tmp):
    _build({"pso.swarm": 30})


@case("unknown-section", "an unknown section")
def _(tmp):
    cfg = _cfg()
    cfg["solver"] = {"x": 1}
    resolve(cfg)


@case("missing-key", "a required key left out")
def _(tmp):
    cfg = _cfg()
    del cfg["robot"]["tau_max"]
    resolve(cfg)


@case("wrong-type", "a string where a number is expected")
def _(tmp):
    _build({"pso.swarm_size": "fifty"})


@case("wrong-type-table", "a number where a table is expected")
def _(tmp):
    cfg = _cfg()
    cfg["pso"] = 3
    resolve(cfg)


@case("nan", "NaN (TOML nan)")
def _(tmp):
    _build({"robot.qd_max": math.nan})


@case("infinite", "an infinite number where a finite one is expected (TOML inf)")
def _(tmp):
    _build({"cost.w2": math.inf})


@case("negative-mass", "a negative mass (0, a massless link, is accepted)")
def _(tmp):
    _build({"robot.mass": [1.5, -3.5, 1.5, 3.0, 2.5, 0.5]})


@case("zero-limit", "a zero torque limit (speed and acceleration limits alike; inf = no limit)")
def _(tmp):
    _build({"robot.tau_max": [10, 0, 45, 25, 10, 5]})


@case("negative-friction", "a negative viscous friction coefficient (0 is the default)")
def _(tmp):
    _build({"robot.viscous": -0.1})


@case("zero-swarm", "swarm size 0")
def _(tmp):
    _build({"pso.swarm_size": 0})


@case("huge-swarm", "a swarm that would exhaust memory")
def _(tmp):
    _build({"pso.swarm_size": 10**7})


@case("int-overflow", "an integer larger than the core's field can hold (found by the property tests)")
def _(tmp):
    _build({"pso.seed": 2**64})


@case("negative-iterations", "a negative iteration count (0: only the initial swarm)")
def _(tmp):
    _build({"pso.iterations": -1})


@case("negative-threads", "a negative thread count (0: all cores)")
def _(tmp):
    _build({"pso.threads": -2})


@case("inertia-asymmetric", "an inertia matrix that is not symmetric (checked by the core)")
def _(tmp):
    _build({"robot.inertia": [[[1, 2, 3], [4, 5, 6], [7, 8, 9]]] + [0.0] * 5})


@case("inertia-indefinite", "a symmetric inertia that is not positive semi-definite (checked by the core)")
def _(tmp):
    _build({"robot.inertia": [[[1, 2, 0], [2, 1, 0], [0, 0, 1]]] + [0.0] * 5})


@case("inertia-unphysical", "principal moments that break the triangle inequality (checked by the core)")
def _(tmp):
    _build({"robot.inertia": [[0.1, 0.1, 0.5]] + [0.0] * 5})


@case("position-limits", "a lower position limit above the upper one (checked by the core)")
def _(tmp):
    _build({"robot.q_min": -1.0, "robot.q_max": [1.0, 1.0, 1.0, 1.0, 1.0, -2.0]})


@case("payload-mass", "a negative payload mass (checked by the core)")
def _(tmp):
    _build({"robot.payload.mass": -1.2})


@case("payload-inertia", "a payload inertia that breaks the triangle inequality (checked by the core)")
def _(tmp):
    _build({"robot.payload.mass": 1.0, "robot.payload.inertia": [0.1, 0.1, 0.5]})


def _poses(tmp: Path, *rows: str, header: str = "x,y,z,roll,pitch,yaw") -> None:
    (tmp / "seam.csv").write_text("\n".join([header, *rows]) + "\n")
    cfg = _cfg()
    cfg["path"] = {"type": "poses", "file": str(tmp / "seam.csv"), "blend_radius": 0.02}
    tetraj.Problem.from_config(cfg)


_ROW = ["0.30,0.00,0.0,3.14159,0,0", "0.35,0.00,0.0,3.14159,0,0", "0.35,0.05,0.0,3.14159,0,0"]


@case("poses-duplicate", "a pose file with the same point on two rows in a row")
def _(tmp):
    _poses(tmp, _ROW[0], _ROW[1], _ROW[1], _ROW[2])


@case("poses-reversal", "a pose file whose path turns back on itself")
def _(tmp):
    _poses(tmp, _ROW[0], _ROW[1], "0.31,0.00,0.0,3.14159,0,0")


@case("poses-overlap", "a pose file whose corner blends overlap on an edge")
def _(tmp):
    _poses(tmp, _ROW[0], _ROW[1], "0.355,0.005,0.0,3.14159,0,0", "0.36,0.0,0.0,3.14159,0,0")


@case("poses-number", "a pose file with a value that is not a number")
def _(tmp):
    _poses(tmp, _ROW[0], "0.35,abc,0.0,3.14159,0,0")


@case("poses-header", "a pose file whose header lacks a column")
def _(tmp):
    _poses(tmp, "0.3,0,0,1,0,0", "0.4,0,0,1,0,0", header="x,y,z,qw,qx,qy")


@case("poses-directory", "a directory given as the pose file")
def _(tmp):
    cfg = _cfg()
    cfg["path"] = {"type": "poses", "file": str(tmp), "blend_radius": 0.02}
    tetraj.Problem.from_config(cfg)


@case("poses-utf16", 'a pose file saved as UTF-16 (a spreadsheet\'s "Unicode text")')
def _(tmp):
    (tmp / "seam.csv").write_text("\n".join(["x,y,z,roll,pitch,yaw", *_ROW]), encoding="utf-16")
    cfg = _cfg()
    cfg["path"] = {"type": "poses", "file": str(tmp / "seam.csv"), "blend_radius": 0.02}
    tetraj.Problem.from_config(cfg)


@case("poses-nul", "a pose file with a NUL byte (UTF-16 without a byte-order mark, or not text)")
def _(tmp):
    (tmp / "seam.csv").write_bytes("\n".join(["x,y,z,roll,pitch,yaw", *_ROW]).encode("utf-16-le"))
    cfg = _cfg()
    cfg["path"] = {"type": "poses", "file": str(tmp / "seam.csv"), "blend_radius": 0.02}
    tetraj.Problem.from_config(cfg)


@case("poses-long-cell", "a pose file with an oversized cell (quoted cut, with its length)")
def _(tmp):
    _poses(tmp, _ROW[0], "0.35," + "1" * 100000 + "x,0.0,3.14159,0,0")


@case(
    "poses-separator", "a pose file saved with semicolons between the cells (a spreadsheet's list separator)"
)
def _(tmp):
    _poses(tmp, *(r.replace(",", ";") for r in _ROW), header="x;y;z;roll;pitch;yaw")


@case("poses-column-twice", "a pose file naming a column twice, in two cases")
def _(tmp):
    _poses(tmp, *(r + ",0.1" for r in _ROW), header="x,y,z,roll,pitch,yaw,X")


@case("poses-millimetres", "a pose file in millimetres read as metres (a point > 10 m from the base)")
def _(tmp):
    _poses(tmp, "300,0,0,3.14159,0,0", "350,0,0,3.14159,0,0")


@case("poses-units-conflict", "path.units different from the units the pose file declares")
def _(tmp):
    (tmp / "seam.csv").write_text("\n".join(["# units: length = mm", "x,y,z,roll,pitch,yaw", *_ROW]))
    cfg = _cfg()
    path = {"type": "poses", "file": str(tmp / "seam.csv"), "blend_radius": 0.02, "units": {"length": "m"}}
    cfg["path"] = path
    tetraj.Problem.from_config(cfg)


@case("poses-units-key", "a path.units value other than m / mm, rad / deg (checked by the core)")
def _(tmp):
    (tmp / "seam.csv").write_text("\n".join(["x,y,z,roll,pitch,yaw", *_ROW]))
    cfg = _cfg()
    path = {"type": "poses", "file": str(tmp / "seam.csv"), "blend_radius": 0.02, "units": {"angle": "grad"}}
    cfg["path"] = path
    tetraj.Problem.from_config(cfg)


@case("poses-units-twice", "a CSV pose file declaring its length unit twice")
def _(tmp):
    _poses(tmp, *_ROW, header="# units: mm\n# units: length = m\nx,y,z,roll,pitch,yaw")


def _json_poses(tmp: Path, text: str, **path: object) -> None:
    (tmp / "seam.json").write_text(text)
    cfg = _cfg()
    path = {"type": "poses", "file": str(tmp / "seam.json"), "blend_radius": 0.02, **path}
    cfg["path"] = {k: v for k, v in path.items() if v is not None}
    tetraj.Problem.from_config(cfg)


_JSON_ROWS = (
    "[[0.30, 0.0, 0.0, 3.14159, 0, 0],\n  [0.35, 0.0, 0.0, 3.14159, 0, 0],\n"
    "  [0.35, 0.05, 0.0, 3.14159, 0, 0]]"
)


@case("poses-json", "a JSON pose file that is not JSON (a trailing comma)")
def _(tmp):
    _json_poses(
        tmp, '{"columns": ["x", "y", "z", "roll", "pitch", "yaw"],\n "rows": [[0.3, 0, 0, 3.1, 0, 0],]}'
    )


@case("poses-json-columns", "a JSON pose file with rows of values but no columns naming them")
def _(tmp):
    _json_poses(tmp, '{"rows": ' + _JSON_ROWS + "}")


@case("poses-json-keys", "a JSON pose file whose row objects do not all have the same keys")
def _(tmp):
    rows = (
        '[{"x": 0.3, "y": 0, "z": 0, "roll": 3.1, "pitch": 0, "yaw": 0},\n'
        ' {"x": 0.35, "y": 0, "z": 0, "roll": 3.1}]'
    )
    _json_poses(tmp, rows)


@case("poses-units", "a JSON pose file declaring a unit other than m / mm and rad / deg")
def _(tmp):
    _json_poses(
        tmp,
        '{"units": {"length": "in", "angle": "rad"}, "columns": ["x", "y", "z", "roll", "pitch", "yaw"],\n'
        ' "rows": ' + _JSON_ROWS + "}",
    )


@case("poses-tolerance", "a corner tolerance too large for the edges of a pose file (names the row)")
def _(tmp):
    _json_poses(
        tmp,
        '{"columns": ["x", "y", "z", "roll", "pitch", "yaw"],\n "rows": ' + _JSON_ROWS + "}",
        blend_radius=None,
        corner_blend="g2",
        corner_tolerance=0.05,
    )


@case("ik-task", "an unknown ik.task (checked by the core)")
def _(tmp):
    _build({"ik.task": "axis"})


@case("ik-redundancy", "an unknown secondary objective of a redundant robot (checked by the core)")
def _(tmp):
    _build({"ik.task": "tool_axis", "ik.redundancy": "manip"})


@case("ik-joint-limits", "the joint-limit objective on a robot without position limits (checked by the core)")
def _(tmp):
    _build({"ik.task": "tool_axis", "ik.redundancy": "joint_limits"})


@case("rotation-matrix", "a tool orientation matrix that is not a rotation (checked by the core)")
def _(tmp):
    _build({"path.orientation.matrix": [[1, 0, 0], [0, 1, 0], [0, 0, 2]]})


@case("samples-range", "too few quadrature intervals (an option checked by the core: [ik] and [cost] values)")
def _(tmp):
    _build({"cost.samples": 5})


@case("dh-length", "a D-H table of 5 rows with limits for 6 joints")
def _(tmp):
    cfg = _cfg()
    cfg["robot"]["dh"] = cfg["robot"]["dh"][:5]
    resolve(cfg)


@case("zero-length-segment", "a line segment of zero length")
def _(tmp):
    tetraj.Problem.from_config(_segments({"kind": "line", "start": [0.3, 0, 0], "end": [0.3, 0, 0]}))


@case("repeated-corner", "the same corner twice in a row")
def _(tmp):
    corners = _cfg()["path"]["corners"]
    _build({"path.corners": [corners[0], corners[1], corners[1], corners[2], corners[3]]})


@case("collinear-corner", "a corner on the straight line through its neighbours")
def _(tmp):
    corners = _cfg()["path"]["corners"]
    _build({"path.corners": [corners[0], [0.35, -0.1, -0.05], corners[1], corners[2], corners[3]]})


@case("corner-radius", "a corner radius too large for its corner")
def _(tmp):
    _build({"path.corner_radius": 0.15})


@case("corner-radius-negative", "a negative corner radius (checked by the core)")
def _(tmp):
    _build({"path.corner_radius": -0.01})


@case(
    "corner-radius-and-tolerance", "a corner radius and a corner tolerance both given (checked by the core)"
)
def _(tmp):
    cfg = _cfg()
    cfg["path"]["corner_tolerance"] = 0.01
    tetraj.Problem.from_config(cfg)


@case("corner-radius-or-tolerance", "neither a corner radius nor a corner tolerance (checked by the core)")
def _(tmp):
    cfg = _cfg()
    del cfg["path"]["corner_radius"]
    tetraj.Problem.from_config(cfg)


@case("blend-radii-and-tolerance", "blend radii and a corner tolerance both given on a waypoint path")
def _(tmp):
    cfg = load_toml(REPO / "examples" / "smooth_corners.toml")
    cfg["path"]["blend_radii"] = [0.03] * 5
    tetraj.Problem.from_config(cfg)


@case("corner-blend", "an unknown corner blend (checked by the core)")
def _(tmp):
    _build({"path.corner_blend": "spline"})


@case("corner-tolerance", "a corner tolerance too large for the edges")
def _(tmp):
    _build({"path.corner_blend": "g2", "path.corner_tolerance": 0.2})  # (the override drops corner_radius)


@case("junction-blend", "a line/arc transition longer than its line")
def _(tmp):
    _build_general({"path.junction_blend": 0.1})


@case("junction-blend-negative", "a negative line/arc transition length (0: none; checked by the core)")
def _(tmp):
    _build_general({"path.junction_blend": -0.01})


@case(
    "blend-radius-negative", "a negative blend radius at one corner of a waypoint path (checked by the core)"
)
def _(tmp):
    cfg = _cfg()
    orientation = cfg["path"]["orientation"]
    points = [[0.3, -0.1, -0.05], [0.5, -0.1, -0.05], [0.5, 0.1, -0.05], [0.3, 0.1, -0.05]]
    cfg["path"] = {"type": "waypoints", "points": points, "blend_radii": [0.03, -0.01], "closed": False}
    cfg["path"]["orientation"] = orientation
    tetraj.Problem.from_config(cfg)


@case(
    "orientation-key-past-end", "an orientation key placed beyond the end of the path (checked by the core)"
)
def _(tmp):
    cfg = _cfg()
    rpy = cfg["path"]["orientation"]["rpy"]
    cfg["path"]["orientation"] = {
        "kind": "interpolated",
        "keys": [{"s": 0.0, "rpy": rpy}, {"s": 5.0, "rpy": rpy}],
    }
    tetraj.Problem.from_config(cfg)


@case("unreachable", "a path point outside the workspace (IK fails at the start)")
def _(tmp):
    corners = np.array(_cfg()["path"]["corners"]) + [1.0, 0.0, 0.0]
    _build({"path.corners": corners.tolist()})


@case("unreachable-partway", "a path that leaves the workspace partway (IK fails at s > 0)")
def _(tmp):
    line = {"kind": "line", "start": [0.15, 0, -0.05], "end": [-0.15, 0, -0.05]}
    tetraj.Problem.from_config(_segments(line))


@case("unreachable-no-seed", "a start pose outside the workspace, no ik.seed (no branch found)")
def _(tmp):
    cfg = _cfg()
    del cfg["ik"]["seed_deg"]
    cfg["path"]["corners"] = (np.array(cfg["path"]["corners"]) + [1.0, 0.0, 0.0]).tolist()
    tetraj.Problem.from_config(cfg)


@case(
    "no-ik-branch",
    "no IK branch followed inside the joint limits (no ik.seed; every branch listed, A5 limited to ±1°)",
)
def _(tmp):
    cfg = load_toml(REPO / "examples" / "kuka_kr6_r900.toml")
    cfg["robot"]["q_min_deg"][4], cfg["robot"]["q_max_deg"][4] = -1.0, 1.0
    cfg["path"].update(lead_in=0.0, lead_out=0.0)  # the rectangle alone, the paper's time shares
    cfg["mode"]["uniform"] = "shares"
    tetraj.Problem.from_config(cfg)


@case("ik-branch-with-seed", 'ik.branch other than "auto" with ik.seed (the seed selects the branch)')
def _(tmp):
    _build({"ik.branch": "elbow_up"})


@case("deg-twin-both", "an angle given in radians and in degrees (K and K_deg)")
def _(tmp):
    cfg = _cfg()  # (not by --set: an override of one twin removes the other)
    cfg["robot"].update(q_min=-3.0, q_min_deg=-170.0)
    resolve(cfg)


@case("singular", "a path through a singular configuration (wrist centre on the axis of joint 1)")
def _(tmp):
    tetraj.Problem.from_config(_segments({"kind": "line", "start": [0.15, 0, 0.1], "end": [-0.15, 0, 0.1]}))


@case("alpha-order", "alpha1 >= alpha2 (checked by the core)")
def _(tmp):
    _build({"pso.alpha1": 0.9, "pso.alpha2": 0.8})


@case("alpha-range", "alpha1 outside (0, 1) (checked by the core)")
def _(tmp):
    _build({"pso.alpha1": 0.0})


@case("alpha-range-core", "alpha2 outside (0, 1) given to the core's TimingBox")
def _(tmp):
    p = tetraj.load(PAPER)
    _core.optimize(p.core, _core.PlanOptions(box=_core.TimingBox(alpha2=1.0)))


@case("total-time-box", "a fixed total time outside the optimiser's box (checked by the core)")
def _(tmp):
    tetraj.load(PAPER).optimize(total_time=25.0)


@case("lead-negative", "a negative lead-in length (checked by the core)")
def _(tmp):
    _build({"path.lead_in": -0.01})


@case("lead-gap", "a lead-in given as segments that does not end at the seam's start (checked by the core)")
def _(tmp):
    lead = [{"kind": "line", "start": [0.2, -0.12, -0.02], "end": [0.25, -0.12, -0.019]}]
    tetraj.load(REPO / "examples" / "weld_seam.toml", {"path.lead_in": lead})


@case("lead-kink", "a lead-in given as segments that meets the seam with a kink (checked by the core)")
def _(tmp):
    lead = [{"kind": "line", "start": [0.25, -0.15, -0.02], "end": [0.25, -0.12, -0.02]}]
    tetraj.load(REPO / "examples" / "weld_seam.toml", {"path.lead_in": lead})


@case("seam-without-leads", 'mode.uniform = "seam" on a path without leads')
def _(tmp):
    tetraj.load(PAPER, ["mode.uniform=seam"]).optimize()


@case("uniform-unknown", "an unknown mode.uniform")
def _(tmp):
    _build({"mode.uniform": "whole"})


@case("cruise-speed-box", "a required cruise speed the given pso.t_max cannot reach")
def _(tmp):
    tetraj.load(PAPER, ["mode.cruise_speed=0.01"]).optimize()


@case("override-format", "a --set without '='")
def _(tmp):
    tetraj.load(PAPER, overrides=["pso.seed"])


@case(
    "ik-grid-size", "an IK node spacing that would need more than 1e6 nodes (refused before any allocation)"
)
def _(tmp):
    _build({"ik.ds": 1e-9})


@case("pso-evaluations", "more swarm evaluations than the bound, swarm_size x (iterations + 1) > 1e8")
def _(tmp):
    tetraj.load(PAPER).optimize(swarm_size=1000, iterations=10**6)


@case("urdf-joint-count", "a per-joint list of the wrong length for a robot from a URDF")
def _(tmp):
    tetraj.load(REPO / "examples" / "ur5_surface.toml", overrides=["robot.tau_max=[1, 2]"])


@case("tangent-kink", "two segments meeting at an angle (labels 1-based, as `tetraj check` prints them)")
def _(tmp):
    a = {"kind": "line", "start": [0.3, -0.1, -0.05], "end": [0.4, -0.1, -0.05]}
    b = {"kind": "line", "start": [0.4, -0.1, -0.05], "end": [0.4, 0.0, -0.05]}
    tetraj.Problem.from_config(_segments(a, b))


@case("overrides-str", "overrides given as one str instead of a list of them")
def _(tmp):
    tetraj.load(PAPER, overrides="pso.seed=3")


# ---- arguments from Python ----------------------------------------------------------------------


@case("x-invalid", "x = [t_f, t_u, t_a] with t_u + 2 t_a >= t_f (no room for the transitions)")
def _(tmp):
    tetraj.load(PAPER).evaluate(1.0, 0.9, 0.2)


@case("x-negative", "a negative t_u")
def _(tmp):
    tetraj.load(PAPER).evaluate(10.0, -1.0, 0.5)


@case("x-nan", "t_f = NaN")
def _(tmp):
    tetraj.load(PAPER).evaluate(math.nan, 8.0, 0.5)


@case(
    "x-outside-box",
    'an x outside the optimiser\'s box, with box="error" (default "report": evaluated, noted)',
)
def _(tmp):
    tetraj.load(PAPER).evaluate(10.0, 9.0, 0.2, box="error")


@case("x-type", "a string for t_f")
def _(tmp):
    tetraj.load(PAPER).evaluate("ten", 8.0, 0.5)


@case("x-array", "an array for t_f")
def _(tmp):
    tetraj.load(PAPER).evaluate(np.array([10.0, 11.0]), 8.0, 0.5)


@case("trajectory-size", "a sample step giving more than 2e6 samples")
def _(tmp):
    tetraj.load(PAPER).sample(*X, dt=1e-9)


@case("substeps-float", "a float for an integer argument (never truncated)")
def _(tmp):
    p = tetraj.load(PAPER)
    p.evaluate_timing(np.linspace(0.0, p.path_length, 11), np.full(11, 0.1), substeps=2.7)


@case("verify-factor", "verify(factor=0) (the verification grid is factor x cost.samples)")
def _(tmp):
    tetraj.load(PAPER).verify(*X, factor=0)


@case("option-type", "a value of the wrong type for a field of a core option struct")
def _(tmp):
    _core.PsoOptions(swarm_size="fifty")


@case("argument-type", "a wrong argument type for a core function (no multi-line pybind11 TypeError)")
def _(tmp):
    tetraj.load(PAPER).core.evaluate(10.0, 8.0, 0.5, mode=3)


@case("array-shape", "a (2,) array where a point (3,) is expected")
def _(tmp):
    _core.LineSegment(np.array([0.0, 0.0]), np.array([1.0, 0.0, 0.0]))


@case("array-dtype", "an array of strings")
def _(tmp):
    _core.LineSegment(np.array(["0", "0", "0"]), np.array([1.0, 0.0, 0.0]))


@case("array-complex", "a complex matrix")
def _(tmp):
    _core.ConstantOrientation(np.eye(3, dtype=complex))


@case("array-2d", "a (6, 1) column where a vector (6,) is expected")
def _(tmp):
    p = tetraj.load(PAPER)
    _core.RobotSolver(p.robot).fk(np.zeros((6, 1)))


@case("array-length", "a joint vector of 5 values for a 6-joint robot")
def _(tmp):
    p = tetraj.load(PAPER)
    _core.RobotSolver(p.robot).fk(np.zeros(5))


@case("array-ragged", "a ragged list of corners")
def _(tmp):
    ori = _core.ConstantOrientation(np.eye(3))
    _core.Path.rounded_polygon([[0, 0, 0], [1, 0]], 0.01, True, ori)


# ---- the command line ---------------------------------------------------------------------------


@case("cli-missing-file", "a configuration file that does not exist")
def _(tmp):
    return _cli(tmp, "evaluate", "missing.toml", "10", "8", "0.5")


@case("cli-runs", "--runs 0")
def _(tmp):
    return _cli(tmp, "plan", "{toml}", "--runs", "0")


@case("cli-runs-max", "--runs above its bound")
def _(tmp):
    return _cli(tmp, "plan", "{toml}", "--runs", "100000")


@case(
    "cli-output-rate", "an output.rate giving more than 2e7 samples up to pso.t_max (refused before planning)"
)
def _(tmp):
    return _cli(tmp, "plan", "{toml}", "--out", "{tmp}/out", "--set", "output.rate=1e9")


@case("cli-json-dir", "--json naming a directory (refused before any work)")
def _(tmp):
    (tmp / "d").mkdir()
    return _cli(tmp, "evaluate", "{toml}", "10", "8", "0.5", "--json", "d")


@case("cli-config", "any configuration error, from the CLI")
def _(tmp):
    return _cli(tmp, "plan", "{toml}", "--set", "pso.swarm=30")


@case("cli-outside-box", "tetraj evaluate --box error with an x outside the box")
def _(tmp):
    return _cli(tmp, "evaluate", "{toml}", "10", "9", "0.2", "--box", "error")


@case(
    "cli-infeasible",
    "pso.t_max too small for any feasible plan (not an error: exit 3; the last stderr line: what works)",
)
def _(tmp):
    return _cli(tmp, "plan", "{toml}", "--set", "pso.t_max=5", "pso.swarm_size=12", "pso.iterations=10")


@case("cli-export-format", "an unknown controller export format (refused before planning)")
def _(tmp):
    return _cli(tmp, "plan", "{toml}", "--out", "{tmp}/out", "--export", "urscript,mcap")


@case("cli-export-no-out", "--export without --out (refused before planning)")
def _(tmp):
    return _cli(tmp, "plan", "{toml}", "--export", "urscript")


@case("cli-export-names", "robot.joint_names that do not name every joint once")
def _(tmp):
    return _cli(tmp, "plan", "{toml}", "--set", 'robot.joint_names=["j1", "j2", "j3"]')


# ---- batches ------------------------------------------------------------------------------------


@case("batch-size", "a batch of more than 1e5 problems (refused before any job is built)")
def _(tmp):
    grid = f'[grid]\n"pso.seed" = {list(range(1000))}\n"cost.w2" = {[2e-4] * 1000}\n'
    (tmp / "sweep.toml").write_text(f"base = {str(PAPER)!r}\n{grid}")
    return _cli(tmp, "batch", "sweep.toml")


@case("batch-table", "a results table to resume that was cut inside a row")
def _(tmp):
    (tmp / "out").mkdir()
    (tmp / "out" / "results.csv").write_text("index,problem,file,seed,t_f\n0,paper,paper.toml,3,10.4")
    return _cli(tmp, "batch", "{toml}", "--out", "out")


@case("batch-address", "an engine address where nothing listens (fails within --connect-timeout)")
def _(tmp):
    import socket

    with socket.socket() as s:  # a port nobody listens on
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    return _cli(tmp, "batch", "{toml}", "--engine", "ray", "--address", f"127.0.0.1:{port}")


@case("batch-not-dask", "a Dask --scheduler address that accepts connections but never answers as Dask")
def _(tmp):
    import socket

    with socket.socket() as s:  # listening (the kernel accepts), never speaking
        s.bind(("127.0.0.1", 0))
        s.listen(8)
        address = f"tcp://127.0.0.1:{s.getsockname()[1]}"
        return _cli(
            tmp, "batch", "{toml}", "--engine", "dask", "--scheduler", address, "--connect-timeout", "0.5"
        )


@case("batch-timeout", "a connection timeout that is not a positive time <= 600 s")
def _(tmp):
    return _cli(
        tmp, "batch", "{toml}", "--engine", "dask", "--scheduler", "tcp://h:1", "--connect-timeout", "0"
    )


# ---- the test -----------------------------------------------------------------------------------


def _outcome(fn: Callable, tmp: Path) -> tuple[str, str]:
    try:
        got = fn(tmp)
    except Exception as e:  # noqa: BLE001 - recorded and compared with the table
        return type(e).__name__, str(e)
    assert got is not None, "the case raised nothing"
    return got


def _table() -> dict[str, tuple[str, str, str]]:
    rows = {}
    for line in DOC.read_text(encoding="utf-8").splitlines():
        m = re.match(r"^\| `([a-z0-9-]+)` \| (.*?) \| `?([^|`]+)`? \| `(.*)` \|$", line)
        if m:
            assert m.group(1) not in rows, f"duplicate row {m.group(1)}"
            rows[m.group(1)] = (m.group(2), m.group(3).strip(), m.group(4).replace("\\|", "|"))
    return rows


def _matches(pattern: str, message: str) -> bool:
    regex = ".*?".join(re.escape(part) for part in pattern.split("…"))
    return re.fullmatch(regex, message, flags=re.DOTALL) is not None


def test_every_case_has_a_row_and_every_row_a_case():
    rows = _table()
    assert sorted(rows) == sorted(CASES)


@pytest.mark.parametrize("name", list(CASES))
def test_message_matches_the_table(name, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    kind, message = _outcome(CASES[name][1], tmp_path)
    _, table_kind, table_message = _table()[name]
    assert kind == table_kind, message
    assert _matches(table_message, message), f"\n table: {table_message}\n   got: {message}"
    assert "\n" not in message and "Traceback" not in message
    if not kind.startswith("exit"):
        exc_type = getattr(tetraj, kind)
        assert issubclass(exc_type, ValueError) and issubclass(exc_type, tetraj.TetrajError)


def test_cli_prints_the_same_messages_on_one_line(tmp_path, monkeypatch, capsys):
    # Every configuration mistake reaches the CLI as 'tetraj: error: <the message>' and exit 2.
    monkeypatch.chdir(tmp_path)
    for key, value in [("pso.swarm", 30), ("robot.mass", [1, -1, 1, 1, 1, 1]), ("pso.alpha1", 0.0)]:
        try:  # (resolve checks keys and types; the core's values are checked when the problem is built)
            tetraj.Problem.from_config(apply_overrides(_cfg(), {key: value}))
        except ConfigError as e:
            expected = str(e)
        else:
            raise AssertionError(f"{key} = {value!r} was accepted")
        literal = str(value).replace(" ", "")
        assert main(["evaluate", str(PAPER), *map(str, X), "--set", f"{key}={literal}"]) == 2
        err = capsys.readouterr().err
        assert err == f"tetraj: error: {expected}\n"


def generate_table() -> str:  # pragma: no cover - run by hand to refresh docs/errors.md
    import tempfile

    lines = ["| id | bad input | raises / exit | message |", "|---|---|---|---|"]
    for name, (what, fn) in CASES.items():
        with tempfile.TemporaryDirectory() as d:
            import os

            old = os.getcwd()
            os.chdir(d)
            try:
                kind, message = _outcome(fn, Path(d))
            finally:
                os.chdir(old)
        lines.append(f"| `{name}` | {what} | `{kind}` | `{message.replace('|', chr(92) + '|')}` |")
    return "\n".join(lines)


if __name__ == "__main__":  # pragma: no cover
    print(generate_table())
