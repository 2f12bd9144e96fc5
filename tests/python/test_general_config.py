"""Configuration of general paths ([path] type = "waypoints", arc3 / waypoints segments, interpolated
orientations), the example examples/general_path.toml and the ``tetraj check`` command."""

from __future__ import annotations

import copy
import json
import math

import numpy as np
import oracles as O
import pytest
import tetraj
from oracles import core
from tetraj.cli import main as cli_main
from tetraj.config import ConfigError, build_path, build_segments, load_toml, resolve

PI = math.pi
DOWN = [PI, 0.0, 0.0]


@pytest.fixture(scope="module")
def general_toml(repo_root):
    return repo_root / "examples" / "general_path.toml"


@pytest.fixture
def general_config(general_toml) -> dict:
    return load_toml(general_toml)


def waypoint_config(paper_config, **path) -> dict:
    cfg = copy.deepcopy(paper_config)
    cfg["path"] = dict(
        {
            "type": "waypoints",
            "points": [[0.25, -0.1, -0.05], [0.45, -0.1, -0.05], [0.45, 0.1, -0.05], [0.3, 0.12, -0.02]],
            "closed": False,
            "orientation": {"rpy": DOWN},
        },
        **path,
    )
    return cfg


# ---- [path] type = "waypoints" ---------------------------------------------------------------


def test_waypoints_blend_radius_applies_to_every_corner(paper_config):
    cfg = resolve(waypoint_config(paper_config, blend_radius=0.03))
    assert cfg["path"]["blend_radius"] == 0.03
    assert "blend_radii" not in cfg["path"] and "corners" not in cfg["path"]
    assert resolve(cfg) == cfg
    path = build_path(cfg["path"])
    expected = core.Path.from_waypoints(
        np.asarray(cfg["path"]["points"]), [0.03, 0.03], False, core.ConstantOrientation(O.PAPER_TOOL_R)
    )
    np.testing.assert_array_equal(path.boundaries, expected.boundaries)
    np.testing.assert_allclose(path.eval(0.1).R, O.PAPER_TOOL_R, atol=1e-15)


def test_waypoints_per_corner_radii_and_closed(paper_config):
    cfg = resolve(waypoint_config(paper_config, blend_radii=[0.02, 0.03, 0.01, 0.04], closed=True))
    path = build_path(cfg["path"])
    oracle = O.BlendedPolyline(np.asarray(cfg["path"]["points"]), [0.02, 0.03, 0.01, 0.04], True)
    assert path.length == pytest.approx(oracle.length, abs=1e-13)
    assert path.num_segments == 8


@pytest.mark.parametrize(
    ("path", "expected"),
    [
        # the values and the count of the radii: checked by the core, named by their key
        (
            {},
            "path.blend_radii: expected one blend radius per corner, 2 (open: one per inner point, "
            "points[1]..points[2]), got none",
        ),
        (
            {"blend_radii": [0.03]},
            "path.blend_radii: expected one blend radius per corner, 2 (open: one per inner point, "
            "points[1]..points[2]), got 1",
        ),
        (
            {"blend_radii": [0.03, 0.03], "closed": True},
            "path.blend_radii: expected one blend radius per corner, 4 (closed: one per point), got 2",
        ),
        (
            {"blend_radii": [0.03, -0.01]},
            "path.blend_radii[1]: expected a finite radius >= 0 m (corner at points[2]), got -0.01",
        ),
        ({"blend_radius": -0.01}, "path.blend_radius: expected a finite radius >= 0 m, got -0.01"),
        (
            {"blend_radius": 0.03, "closed": True, "points": [[0.3, -0.1, 0.0], [0.5, -0.1, 0.0]]},
            "path.points: expected at least 3 (closed), got 2",
        ),
        ({"blend_radii": [0.03, "a"]}, "path.blend_radii: expected a list of finite numbers [m]"),
        (
            {"blend_radius": 0.03, "blend_radii": [0.03, 0.03]},
            "path: give either blend_radius or blend_radii",
        ),
        (
            {"blend_radius": 0.03, "corner_radius": 0.03},
            'path.corner_radius: only used with path.type = "rounded_polygon"',
        ),
        ({"blend_radius": 0.03, "points": [[0, 0, 0]]}, "path.points: expected a list of at least 2"),
    ],
)
def test_waypoints_errors_name_the_key(paper_config, path, expected):
    with pytest.raises(ConfigError) as info:
        build_path(resolve(waypoint_config(paper_config, **path))["path"])
    assert str(info.value).startswith(expected), str(info.value)


def test_core_rejection_of_a_radius_names_the_waypoint(paper_config):
    cfg = waypoint_config(paper_config, blend_radii=[0.03, 0.5])
    with pytest.raises(
        ConfigError,
        match=r"^path.blend_radii\[1\]: the blend radii do not fit on the edge "
        r"points\[1\] -> points\[2\]",
    ):
        tetraj.Problem(cfg)


def test_waypoint_keys_place_the_orientation_at_the_corners(paper_config):
    tilted = [PI, 0.3, 0.0]
    cfg = waypoint_config(
        paper_config,
        blend_radius=0.03,
        orientation={
            "kind": "interpolated",
            "keys": [{"waypoint": 1, "rpy": DOWN}, {"waypoint": 2, "matrix": O.rpy(*tilted).tolist()}],
        },
    )
    r = resolve(cfg)
    assert r["path"]["orientation"] == {
        "kind": "interpolated",
        "keys": [{"waypoint": 1, "rpy": DOWN}, {"waypoint": 2, "matrix": O.rpy(*tilted).tolist()}],
    }
    assert resolve(r) == r
    path = build_path(r["path"])
    oracle = O.BlendedPolyline(np.asarray(r["path"]["points"]), [0.03, 0.03], False)
    key_s = [oracle.waypoint_s[1], oracle.waypoint_s[2]]
    np.testing.assert_allclose(path.orientation.key_s, key_s, atol=1e-13)
    for s in np.linspace(0, path.length, 23):
        np.testing.assert_allclose(
            path.eval(s).R, O.slerp_smoothstep(key_s, [O.rpy(*DOWN), O.rpy(*tilted)], s), atol=1e-13
        )


@pytest.mark.parametrize(
    ("orientation", "expected"),
    [
        (
            {"kind": "interpolated"},
            'path.orientation.keys: missing (required with path.orientation.kind = "interpolated"',
        ),
        (
            {"kind": "interpolated", "rpy": DOWN, "keys": [{"s": 0, "rpy": DOWN}]},
            'path.orientation.rpy: only used with path.orientation.kind = "constant"',
        ),
        (
            {"keys": [{"s": 0, "rpy": DOWN}]},
            'path.orientation.keys: only used with path.orientation.kind = "interpolated"',
        ),
        ({"kind": "slerp"}, "path.orientation.kind: expected one of"),
        (
            {"kind": "interpolated", "keys": [{"s": 0, "fraction": 0.5, "rpy": DOWN}]},
            "path.orientation.keys[0]: "
            "expected exactly one of s [m], fraction, waypoint (where the key is), got s, fraction",
        ),
        (
            {"kind": "interpolated", "keys": [{"s": 0}]},
            "path.orientation.keys[0]: expected exactly one of rpy [rad], matrix",
        ),
        (
            {"kind": "interpolated", "keys": [{"s": 0, "rpy": DOWN}, {"fraction": 1.5, "rpy": DOWN}]},
            "path.orientation.keys[1].fraction: expected a number in [0.0, 1.0], got 1.5",
        ),
        (
            {"kind": "interpolated", "keys": [{"waypoint": 4, "rpy": DOWN}]},
            "path.orientation.keys[0].waypoint: expected a point index in [0, 3], got 4",
        ),
        (
            {"kind": "interpolated", "keys": [{"s": 0, "rpy": DOWN}, {"s": 2.5, "rpy": DOWN}]},
            "path.orientation.keys[1].s: expected an arc length in [0, 0.",
        ),
        (
            {"kind": "interpolated", "keys": [{"s": -0.1, "rpy": DOWN}]},
            "path.orientation.keys[0].s: expected a finite arc length >= 0 m, got -0.1",
        ),
        (
            {"kind": "interpolated", "keys": [{"s": 0, "quat": [1, 0, 0, 0]}]},
            "path.orientation.keys[0].quat: unknown key",
        ),
        (
            {"kind": "interpolated", "keys": [{"s": 0.2, "rpy": DOWN}, {"s": 0.1, "rpy": DOWN}]},
            "path.orientation.keys[1]: expected an arc length > s of key 0 = 0.2 m (key arc lengths must "
            "increase), got 0.1 m",
        ),
        (
            {"kind": "interpolated", "keys": [{"s": 0.0, "rpy": DOWN}, {"s": 0.1, "rpy": [0.0, 0.0, 0.0]}]},
            "path.orientation.keys[1]: expected keys 0 and 1 less than pi - 1e-6 rad apart",
        ),
    ],
)
def test_orientation_errors_name_the_key(paper_config, orientation, expected):
    cfg = waypoint_config(paper_config, blend_radius=0.03, orientation=orientation)
    with pytest.raises(ConfigError) as info:
        tetraj.Problem(cfg)
    assert str(info.value).startswith(expected), str(info.value)


def test_closed_is_refused_for_explicit_segments(paper_config):
    cfg = copy.deepcopy(paper_config)
    cfg["path"] = {
        "type": "segments",
        "closed": False,
        "segments": [{"kind": "line", "start": [0.25, -0.1, -0.05], "end": [0.45, -0.1, -0.05]}],
    }
    with pytest.raises(
        ConfigError,
        match=r'^path.closed: only used with path.type = "rounded_polygon" or '
        r'"waypoints" \(this path is "segments"',
    ):
        resolve(cfg)


def test_waypoint_keys_need_a_waypoint_path(paper_config):
    cfg = copy.deepcopy(paper_config)
    cfg["path"] = {
        "type": "segments",
        "segments": [{"kind": "line", "start": [0.25, -0.1, -0.05], "end": [0.45, -0.1, -0.05]}],
        "orientation": {"kind": "interpolated", "keys": [{"waypoint": 0, "rpy": DOWN}]},
    }
    with pytest.raises(
        ConfigError,
        match=r"^path.orientation.keys\[0\].waypoint: only used with path.type = "
        r'"waypoints" or "rounded_polygon"',
    ):
        resolve(cfg)


# ---- segments: arc3 and waypoints ------------------------------------------------------------


def test_arc3_and_waypoint_segments(paper_config):
    cfg = copy.deepcopy(paper_config)
    cfg["path"] = {
        "type": "segments",
        "segments": [
            {
                "kind": "arc3",
                "start": [0.25, -0.05, 0.0],
                "via": [0.27, -0.09, 0.0],
                "end": [0.30, -0.10, 0.0],
            },
            {
                "kind": "waypoints",
                "points": [[0.30, -0.10, 0.0], [0.40, -0.10, 0.0], [0.40, 0.0, 0.0]],
                "blend_radius": 0.02,
            },
            {"kind": "arc3", "via": [0.38, 0.04, 0.0], "end": [0.30, 0.0, 0.0]},
        ],
        "orientation": {"rpy": DOWN},
    }
    r = resolve(cfg)
    assert r["path"]["segments"][1]["blend_radius"] == 0.02
    assert "start" not in r["path"]["segments"][2]
    assert resolve(r) == r
    path = build_path(r["path"])
    assert [path.segment(k).kind() for k in range(path.num_segments)] == ["arc", "line", "arc", "line", "arc"]
    # the first arc: quarter circle of radius 0.05 about (0.30, -0.05, 0)
    first = path.segment(0)
    np.testing.assert_allclose(first.centre, [0.30, -0.05, 0.0], atol=1e-14)
    assert first.radius == pytest.approx(0.05, abs=1e-15)
    assert first.angle == pytest.approx(PI / 2, abs=1e-13)
    # the last arc starts where the polyline ends: half circle of radius 0.05 about (0.35, 0, 0)
    last = path.segment(4)
    np.testing.assert_allclose(last.centre, [0.35, 0.0, 0.0], atol=1e-14)
    assert last.radius == pytest.approx(0.05, abs=1e-15)
    assert last.angle == pytest.approx(PI, abs=1e-12)
    expected = PI / 2 * 0.05 + (0.1 + 0.1 - 2 * 0.02 + PI / 2 * 0.02) + PI * 0.05
    assert path.length == pytest.approx(expected, abs=1e-13)


@pytest.mark.parametrize(
    ("segments", "expected"),
    [
        (
            [{"kind": "arc3", "via": [0, 0.1, 0], "end": [0.1, 0.1, 0]}],
            "path.segments[0].start: missing (the first",
        ),
        ([{"kind": "arc3", "start": [0, 0, 0], "end": [0.1, 0.1, 0]}], "path.segments[0].via: missing"),
        (
            [{"kind": "arc3", "start": [0, 0, 0], "via": [0.1, 0, 0], "end": [0.2, 0, 0]}],
            "path.segments[0].via: start [0, 0, 0], via [0.1, 0, 0] and end [0.2, 0, 0] are collinear "
            "(sin of the turn at via = 0, expected > 1e-9): no circle passes through them; use a line",
        ),
        (
            [{"kind": "waypoints", "points": [[0, 0, 0], [0.1, 0, 0], [0.1, 0.1, 0]]}],
            "path.segments[0].blend_radii: expected one blend radius per corner, 1 (open: one per inner "
            "point, points[1]..points[1]), got none",
        ),
        (
            [
                {
                    "kind": "waypoints",
                    "points": [[0, 0, 0], [0.1, 0, 0], [0.1, 0.1, 0]],
                    "blend_radii": [0.01, 0.01],
                }
            ],
            "path.segments[0].blend_radii: expected one blend radius per corner, 1 (open: one per inner "
            "point, points[1]..points[1]), got 2",
        ),
        (
            [{"kind": "waypoints", "points": [[0, 0, 0], [0.1, 0, 0], [0.1, 0.1, 0]], "blend_radius": 0.2}],
            "path.segments[0].blend_radius: 0.2 m does not fit on the edge points[0] -> points[1] "
            "(length 0.1 m, the two arcs need 0.2 m; the largest radius that fits is 0.1 m)",
        ),
        ([{"kind": "spline"}], 'path.segments[0].kind: expected "line", "arc", "arc3" or "waypoints"'),
        (
            [{"kind": "arc", "centre": [0, 0, 0], "start": [0.1, 0, 0], "normal": [0, 0, 1], "angle": -1.0}],
            "path.segments[0].angle: expected in (0, 2 pi] rad, got -1",
        ),
        (
            [{"kind": "line", "start": [0.1, 0, 0], "end": [0.1, 0, 0]}],
            "path.segments[0].end: start and end coincide at [0.1, 0, 0] (expected a length > 1e-12 m)",
        ),
    ],
)
def test_segment_errors_name_the_key(paper_config, segments, expected):
    cfg = copy.deepcopy(paper_config)
    cfg["path"] = {"type": "segments", "segments": segments, "orientation": {"rpy": DOWN}}
    with pytest.raises(ConfigError) as info:
        build_path(resolve(cfg)["path"])
    assert str(info.value).startswith(expected), str(info.value)


# ---- the example -----------------------------------------------------------------------------


def test_general_example_geometry(general_config):
    r = resolve(general_config)
    assert resolve(r) == r
    segs = build_segments(r["path"])
    kinds = [s.kind() for s in segs]
    assert kinds == ["arc", "line", "arc", "line", "arc", "line", "arc", "line", "arc"]
    for j in core.tangent_continuity(segs):
        assert j.angle < 1e-12 and j.gap < 1e-15
    path = build_path(r["path"])
    pts = np.asarray(r["path"]["segments"][1]["points"])
    poly = O.BlendedPolyline(pts, r["path"]["segments"][1]["blend_radii"], False)
    assert path.length == pytest.approx(PI / 2 * 0.05 + poly.length + PI / 2 * 0.05, abs=1e-13)
    # 3-D: points in two planes (the top face z = 0 and the side face x = 0.46)
    ends = np.array([path.eval(s).p for s in np.linspace(0, path.length, 50)])
    assert np.ptp(ends[:, 2]) > 0.1 and np.ptp(ends[:, 0]) > 0.1
    # the tool tilts by 45 degrees over the box edge, then yaws by 0.3 rad
    angle = O.rotation_angle(path.eval(0.0).R, path.eval(0.3).R)
    assert angle == pytest.approx(PI / 4, abs=1e-12)
    assert O.rotation_angle(path.eval(0.3).R, path.eval(path.length).R) == pytest.approx(0.3, abs=1e-12)


# ---- tetraj check ----------------------------------------------------------------------------


def test_check_reports_segments_joints_and_reachability(run_cli, general_toml):
    run = run_cli("check", general_toml, "--json", "-")
    assert run.returncode == 0, run.stderr
    doc = json.loads(run.stdout)
    assert doc["tangent_continuous"] is True and doc["reachable"] is True
    assert [s["kind"] for s in doc["segments"]] == [
        "arc",
        "line",
        "arc",
        "line",
        "arc",
        "line",
        "arc",
        "line",
        "arc",
    ]
    assert len(doc["joints"]) == 8 and all(j["ok"] for j in doc["joints"])
    # lines into arcs: the curvature jumps by 1/r (r = 0.05, 0.03, 0.02 m)
    assert doc["joints"][0]["curvature_jump"] == pytest.approx(1 / 0.05, rel=1e-9)
    assert doc["joints"][1]["curvature_jump"] == pytest.approx(1 / 0.03, rel=1e-9)
    assert doc["orientation"]["key_s"][1:3] == [0.19, 0.3]
    assert doc["ik"]["min_sigma"] > 0.05
    assert "Reachable: IK converged at all" in run.stderr


def _write(tmp_path, text):
    f = tmp_path / "c.toml"
    f.write_text(text)
    return f


ROBOT = """
[robot]
dh = [[0,0,0,0],[-1.5707963267948966,0.051,0,0],[0,0.295,0,0],[-1.5707963267948966,0.0973,0.3435,0],
      [1.5707963267948966,0,0,0],[-1.5707963267948966,0,0,0]]
mass = 1.0
qd_max = 1.0
qdd_max = 1.5
tau_max = 50.0
[ik]
seed_deg = [-23.5, -75.0, 70.6, 0.0, 4.4, -23.5]
[path.orientation]
rpy = [3.141592653589793, 0, 0]
"""


def test_check_names_the_joint_that_is_not_tangent_continuous(run_cli, tmp_path):
    f = _write(
        tmp_path,
        ROBOT
        + """
[path]
type = "segments"
segments = [
  { kind = "line", start = [0.25, -0.1, -0.05], end = [0.4, -0.1, -0.05] },
  { kind = "line", start = [0.4, -0.1, -0.05], end = [0.4, 0.1, -0.05] },
]
""",
    )
    run = run_cli("check", f)
    assert run.returncode == 2
    assert (
        "NOT TANGENT-CONTINUOUS: segments 1 -> 2 at s = 0.150000 m: tangent angle 1.5708 rad (90 deg)"
        in run.stdout
    )
    assert "NOT TANGENT-CONTINUOUS" in run.stderr
    plan = run_cli("plan", f)
    assert plan.returncode == 2
    assert "between segment 1 (line) and segment 2 (line) at s = 0.15 m" in plan.stderr  # as check: 1-based


def test_one_kink_among_smooth_junctions_makes_the_path_not_tangent_continuous(tmp_path, capsys):
    # line -> line straight on (smooth) -> line turning by 90 degrees (the kink): the flag needs every
    # junction smooth, and it decides the exit code
    f = _write(
        tmp_path,
        ROBOT
        + """
[path]
type = "segments"
segments = [
  { kind = "line", start = [0.25, -0.1, -0.05], end = [0.32, -0.1, -0.05] },
  { kind = "line", start = [0.32, -0.1, -0.05], end = [0.4, -0.1, -0.05] },
  { kind = "line", start = [0.4, -0.1, -0.05], end = [0.4, 0.1, -0.05] },
]
""",
    )
    assert cli_main(["check", str(f), "--json", "-"]) == 2
    doc = json.loads(capsys.readouterr().out)
    assert [j["ok"] for j in doc["joints"]] == [True, False]
    assert doc["tangent_continuous"] is False and doc["reachable"] is None  # IK not tried past a kink


def test_check_reports_the_first_unreachable_segment(run_cli, paper_toml):
    run = run_cli(
        "check",
        paper_toml,
        "--set",
        "path.corners=[[0.5,-0.1,-0.05],[0.9,-0.1,-0.05],[0.9,0.1,-0.05]]",
        "path.closed=false",
        "--json",
        "-",
    )
    assert run.returncode == 2
    doc = json.loads(run.stdout)
    f = doc["failure"]
    assert doc["reachable"] is False and f["segment"] == 0 and f["kind"] == "line"
    # the pose named is the path's point at s: on the first edge, beyond the reach of the arm
    np.testing.assert_allclose(f["p"], [0.5 + f["s"], -0.1, -0.05], atol=1e-12)
    np.testing.assert_allclose(f["rpy"], [PI, 0, 0], atol=1e-12)
    assert 0.0 < f["s"] < 0.4
    assert "IK failed at s=" in f["message"] and "(segment 1, line): pose p=" in f["message"]
    assert "UNREACHABLE: segment 1 (line) at s = " in run.stderr
