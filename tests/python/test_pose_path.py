"""Paths from a CSV of tool poses (path.type = "poses", docs/cam-paths.md): the example seam rebuilt
against a numpy oracle (read with numpy, blended by oracles.BlendedPolyline: lengths, positions, tangents,
tangency at every joint, the rows' orientations at their arc lengths and the smoothstep between them),
the quaternion form and the CSV dialect, and each refusal naming the row and its line.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import oracles as O
import pytest
import tetraj
from oracles import core
from tetraj.config import ConfigError

ROOT = Path(__file__).resolve().parents[2]
CSV = ROOT / "examples" / "weld_poses.csv"
RADIUS = 0.005


def _rows():
    data = np.loadtxt(CSV, delimiter=",", comments="#", skiprows=4)
    return data[:, :3], [O.rpy(*r) for r in data[:, 3:]]


def test_the_seam_against_the_numpy_blend():
    points, rotations = _rows()
    assert len(points) >= 24
    path = core.path_from_poses(core.read_pose_csv(str(CSV)), RADIUS)
    oracle = O.BlendedPolyline(points, [RADIUS] * (len(points) - 2), False)
    kept = [L for L in oracle.lengths if L > 1e-12]
    assert path.num_segments == len(kept)
    assert abs(path.length - oracle.length) < 1e-12
    assert np.allclose(path.waypoint_s, oracle.waypoint_s, atol=1e-12)
    segs = [k for k, L in enumerate(oracle.lengths) if L > 1e-12]
    for k, ok in enumerate(segs):
        a, b = oracle.boundaries[ok], oracle.boundaries[ok + 1]
        for s in np.linspace(a, b, 5):
            ps = path.eval_on(k, s)
            p, dp, ddp = oracle.eval_on(ok, s)
            assert np.allclose(ps.p, p, atol=1e-12) and np.allclose(ps.dp, dp, atol=1e-12)
            assert np.allclose(ps.ddp, ddp, atol=1e-9)
    for k in range(path.num_segments - 1):  # tangency where segments meet
        s = path.boundaries[k + 1]
        assert np.linalg.norm(path.eval_on(k, s).dp - path.eval_on(k + 1, s).dp) < 1e-12
    for s, R in zip(oracle.waypoint_s, rotations):  # each row's orientation at its arc length
        assert O.rotation_angle(path.eval(s).R, R) < 1e-12
    for s in np.linspace(0.0, path.length, 97):  # between rows: the smoothstep between their rotations
        assert O.rotation_angle(path.eval(s).R, O.slerp_smoothstep(oracle.waypoint_s, rotations, s)) < 1e-9


def _quaternion(R):
    w = math.sqrt(max(0.0, 1.0 + np.trace(R))) / 2
    x = math.copysign(math.sqrt(max(0.0, 1 + R[0, 0] - R[1, 1] - R[2, 2])) / 2, R[2, 1] - R[1, 2])
    y = math.copysign(math.sqrt(max(0.0, 1 - R[0, 0] + R[1, 1] - R[2, 2])) / 2, R[0, 2] - R[2, 0])
    z = math.copysign(math.sqrt(max(0.0, 1 - R[0, 0] - R[1, 1] + R[2, 2])) / 2, R[1, 0] - R[0, 1])
    return w, x, y, z


def test_quaternion_columns_in_any_order_with_comments_and_crlf():
    points, rotations = _rows()
    lines = ["# exported by a CAM system", "", "id, QX, qy, qz, qw, z, y, x"]
    for i, (p, R) in enumerate(zip(points, rotations)):
        w, x, y, z = _quaternion(R)
        values = ", ".join(repr(float(v)) for v in (x, y, z, w, p[2], p[1], p[0]))
        lines.append(f"{i}, {values}")
    table = core.parse_pose_csv("\r\n".join(lines) + "\r\n", "cam.csv")
    assert table.rotation == "quaternion" and len(table.rows) == len(points)
    assert [r.line for r in table.rows[:2]] == [4, 5]
    path = core.path_from_poses(table, RADIUS)
    oracle = O.BlendedPolyline(points, [RADIUS] * (len(points) - 2), False)
    for s, R in zip(oracle.waypoint_s, rotations):
        assert O.rotation_angle(path.eval(s).R, R) < 1e-12


HEADER = "x,y,z,roll,pitch,yaw"
GOOD = ["0.30,0.00,0.0,3.14159,0,0", "0.35,0.00,0.0,3.14159,0,0", "0.35,0.05,0.0,3.14159,0,0"]


@pytest.mark.parametrize(
    ("rows", "message"),
    [
        (
            [GOOD[0], GOOD[1], GOOD[1], GOOD[2]],
            "path.file: row 3 (line 4 of {f}): points[1] and points[2] coincide",
        ),
        (
            [GOOD[0], GOOD[1], "0.31,0.00,0.0,3.14159,0,0"],
            "path.file: row 2 (line 3 of {f}): the path reverses at points[1]",
        ),
        (
            [GOOD[0], GOOD[1], "0.355,0.005,0.0,3.14159,0,0", "0.36,0.0,0.0,3.14159,0,0"],
            "path.blend_radius: row 2 (line 3 of {f}): 0.02 m does not fit on the edge points[1] -> points[2]"
            " (length 0.007071067812 m, the two arcs need 0.02828427125 m; the largest radius that fits is "
            "0.005 m)",
        ),
        (
            [GOOD[0], "0.35,abc,0.0,3.14159,0,0"],
            "path.file: row 2 (line 3 of {f}): y expected a finite number",
        ),
        ([GOOD[0], "0.35,0.0,0.0,3.14159,0"], "path.file: row 2 (line 3 of {f}): expected 6 values"),
        ([GOOD[0]], "path.file: {f}: expected at least 2 pose rows, got 1"),
        (
            [GOOD[0], GOOD[1], "0.35,0.05,0.0,-0.0000026,0,0"],
            "path.file: row 3 (line 4 of {f}): expected keys 1 and 2 less than pi - 1e-6 rad apart (the "
            "shortest rotation "
            "between them is ambiguous otherwise; insert an intermediate key), got 3.1415926 rad",
        ),
    ],
)
def test_refusals_name_the_row(tmp_path, rows, message):
    f = tmp_path / "seam.csv"
    f.write_text("\n".join([HEADER, *rows]) + "\n")
    with pytest.raises(ConfigError) as err:
        tetraj.load(
            ROOT / "examples" / "weld_cam.toml", overrides={"path.file": str(f), "path.blend_radius": 0.02}
        )
    assert str(err.value).startswith(message.format(f=f)), str(err.value)


def test_header_and_file_refusals(tmp_path):
    f = tmp_path / "seam.csv"
    f.write_text("x,y,z,qw,qx,qy,qz,roll\n0,0,0,1,0,0,0,0\n")
    with pytest.raises(
        ConfigError, match=r"^path.file: header \(line 1 of .*\): expected one rotation per row"
    ):
        tetraj.load(ROOT / "examples" / "weld_cam.toml", overrides={"path.file": str(f)})
    f.write_text("x,y,z,qw,qx,qy,qz\n0.3,0,0,1,0,0,0\n0.4,0,0,0.9,0,0,0\n")
    with pytest.raises(
        ConfigError,
        match=r"^path.file: row 2 \(line 3 of .*\): expected a unit quaternion \(norm 1 to 1e-3\), got "
        r"\(qw, qx, qy, qz\) = \(0.9, 0, 0, 0\) of norm 0.9",
    ):
        tetraj.load(ROOT / "examples" / "weld_cam.toml", overrides={"path.file": str(f)})
    with pytest.raises(ConfigError, match=r"^path.file: expected a readable pose file, got '.*nope.csv'"):
        tetraj.load(ROOT / "examples" / "weld_cam.toml", overrides={"path.file": str(tmp_path / "nope.csv")})
    with pytest.raises(ConfigError, match=r'^path.orientation: not used with path.type = "poses"'):
        tetraj.load(ROOT / "examples" / "weld_cam.toml", overrides={"path.orientation.rpy": [0, 0, 0]})


# ---- JSON pose files -------------------------------------------------------------------------------

JSON = ROOT / "examples" / "weld_poses.json"


def _same_path(a, b, tol=1e-12):
    """Two paths agree: segments, boundaries, waypoint arc lengths, positions and rotations along them."""
    assert a.num_segments == b.num_segments
    assert np.allclose(a.boundaries, b.boundaries, rtol=0, atol=tol)
    assert np.allclose(a.waypoint_s, b.waypoint_s, rtol=0, atol=tol)
    for s in np.linspace(0.0, a.length, 301):
        pa, pb = a.eval(s), b.eval(s)
        assert np.allclose(pa.p, pb.p, rtol=0, atol=tol) and np.allclose(pa.dp, pb.dp, rtol=0, atol=tol)
        assert O.rotation_angle(pa.R, pb.R) < tol


def test_the_json_example_is_the_csv_example():
    """examples/weld_poses.json holds the rows of weld_poses.csv: the same path, arcs and clothoids."""
    points, rotations = _rows()
    table = core.read_pose_file(str(JSON))
    assert table.rotation == "rpy" and len(table.rows) == len(points) == 28
    assert table.rows[2].at == f"rows[2], line 8 of {JSON}" and table.rows[2].line == 8
    for row, p, R in zip(table.rows, points, rotations):
        assert np.allclose(row.pose.p, p, rtol=0, atol=1e-15) and O.rotation_angle(row.pose.R, R) < 1e-15
    csv = core.read_pose_file(str(CSV))
    _same_path(core.path_from_poses(table, RADIUS), core.path_from_poses(csv, RADIUS))
    g2 = {"corner_blend": "g2", "corner_tolerance": 1e-4}
    _same_path(core.path_from_poses(table, **g2), core.path_from_poses(csv, **g2))


def test_json_rows_as_objects_in_mm_and_deg_and_quaternions():
    """Rows as objects (a bare list, and under "rows" with units): mm and deg converted explicitly."""
    points, rotations = _rows()
    rpy = np.loadtxt(CSV, delimiter=",", comments="#", skiprows=4)[:, 3:]
    objects = [
        {
            "id": i,
            "x": 1e3 * p[0],
            "y": 1e3 * p[1],
            "z": 1e3 * p[2],
            **dict(zip(("roll", "pitch", "yaw"), np.degrees(a))),
        }
        for i, (p, a) in enumerate(zip(points, rpy))
    ]
    text = json.dumps({"units": {"length": "mm", "angle": "deg"}, "rows": objects}, indent=1)
    table = core.parse_pose_json(text, "cam.json")
    csv = core.read_pose_file(str(CSV))
    for a, b in zip(table.rows, csv.rows):
        assert (
            np.allclose(a.pose.p, b.pose.p, rtol=0, atol=1e-15)
            and O.rotation_angle(a.pose.R, b.pose.R) < 1e-14
        )
    _same_path(core.path_from_poses(table, RADIUS), core.path_from_poses(csv, RADIUS))
    quats = [
        dict(zip(("qw", "qx", "qy", "qz", "x", "y", "z"), (*_quaternion(R), *p)))
        for p, R in zip(points, rotations)
    ]
    table = core.parse_pose_json(json.dumps(quats), "q.json")
    assert table.rotation == "quaternion"
    for row, R in zip(table.rows, rotations):
        assert O.rotation_angle(row.pose.R, R) < 1e-12


_COLS = '"columns": ["x", "y", "z", "roll", "pitch", "yaw"]'
_J = [
    "[0.30, 0.00, 0.0, 3.14159, 0, 0]",
    "[0.35, 0.00, 0.0, 3.14159, 0, 0]",
    "[0.35, 0.05, 0.0, 3.14159, 0, 0]",
]


def _doc(*rows, cols=_COLS):
    return "{" + cols + ',\n "rows": [\n' + ",\n".join(rows) + "\n]}\n"


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (
            _doc(_J[0], _J[1], _J[1], _J[2]),
            "path.file: row 3 (rows[2], line 5 of {f}): points[1] and points[2] coincide",
        ),
        (
            _doc(_J[0], _J[1], "[0.31, 0, 0, 3.14159, 0, 0]"),
            "path.file: row 2 (rows[1], line 4 of {f}): the path reverses at points[1]",
        ),
        (
            _doc(_J[0], _J[1], "[0.355, 0.005, 0, 3.14159, 0, 0]", "[0.36, 0, 0, 3.14159, 0, 0]"),
            "path.blend_radius: row 2 (rows[1], line 4 of {f}): 0.02 m does not fit on the edge "
            "points[1] -> points[2]",
        ),
        (
            _doc(_J[0], '[0.35, "abc", 0, 3.14159, 0, 0]'),
            "path.file: row 2 (rows[1], line 4 of {f}): y expected a finite number, got '\"abc\"'",
        ),
        (
            _doc(_J[0], "[0.35, 0, null, 3.14159, 0, 0]"),
            "path.file: row 2 (rows[1], line 4 of {f}): z expected a finite number, got 'null'",
        ),
        (
            _doc(_J[0], "[0.35, 0, 0, 3.14159, 0, 1e999]"),
            "path.file: row 2 (rows[1], line 4 of {f}): yaw expected a finite number, got '1e999'",
        ),
        (
            _doc(_J[0], "[0.35, 0, 0, 3.14159, 0]"),
            "path.file: row 2 (rows[1], line 4 of {f}): expected 6 values (as many as the header), got 5",
        ),
        (_doc(_J[0]), "path.file: {f}: expected at least 2 pose rows, got 1"),
        (_doc(), "path.file: {f}: expected at least 2 pose rows, got 0"),
        (
            _doc(_J[0], _J[1], "[0.35, 0.05, 0.0, -0.0000026, 0, 0]"),
            "path.file: row 3 (rows[2], line 5 of {f}): expected keys 1 and 2 less than pi - 1e-6 rad "
            "apart (the shortest "
            "rotation between them is ambiguous otherwise; insert an intermediate key), got 3.1415926 rad",
        ),
        (
            _doc(_J[0], _J[1], cols='"columns": ["x", "y", "z", "roll", "pitch"]'),
            "path.file: columns (line 1 of {f}): expected a column 'yaw', got 'x, y, z, roll, pitch'",
        ),
        (
            _doc(_J[0], _J[1], cols='"columns": ["x", "y", "z", "roll", "pitch", "yaw", "qw"]'),
            "path.file: columns (line 1 of {f}): expected one rotation per row, qw qx qy qz or roll pitch "
            "yaw, got both",
        ),
        (
            _doc(
                "[0.3, 0, 0, 1, 0, 0, 0]",
                "[0.4, 0, 0, 0.9, 0, 0, 0]",
                cols='"columns": ["x", "y", "z", "qw", "qx", "qy", "qz"]',
            ),
            "path.file: row 2 (rows[1], line 4 of {f}): expected a unit quaternion (norm 1 to 1e-3), got "
            "(qw, qx, qy, qz) = (0.9, 0, 0, 0) of norm 0.9",
        ),
        (
            _doc(_J[0], '{"x": 1}'),
            "path.file: rows[1], line 4 of {f}: expected an array of values, as rows[0], got an object",
        ),
        (
            '[{"x": 0.3, "y": 0, "z": 0, "roll": 3.1, "pitch": 0, "yaw": 0},\n'
            ' {"x": 0.35, "y": 0, "z": 0, "roll": 3.1, "pitch": 0, "yw": 0}]',
            "path.file: row 2 (rows[1], line 2 of {f}): expected the keys of rows[0] (x, y, z, roll, pitch, "
            "yaw), got (x, y, z, roll, pitch, yw)",
        ),
        (
            '{"rows": [' + _J[0] + "," + _J[1] + "]}",
            'path.file: rows[0], line 1 of {f}: expected "columns" naming the values',
        ),
        ('{"columns": [], "rows": 3}', 'path.file: rows, line 1 of {f}: expected an object with "rows"'),
        (
            '{"columns": []}',
            'path.file: {f}: expected an object with "rows" (arrays of values named by "columns", or '
            'objects), or a list of objects (no "rows")',
        ),
        ("[1, 2", "path.file: {f}: line 1: not JSON: expected ',' or ']', got the end of the text"),
        ('{"rows": [] } x', "path.file: {f}: line 1: not JSON: expected the end of the document, got 'x'"),
        (
            _doc(_J[0], _J[1], cols='"units": {"length": "m", "angle": "grad"}, ' + _COLS),
            'path.file: units, line 1 of {f}: angle expected "rad" or "deg", got "grad"',
        ),
        (
            _doc(_J[0], _J[1], cols='"units": {"length": 1}, ' + _COLS),
            'path.file: units, line 1 of {f}: length expected "m" or "mm", got 1',
        ),
        (
            _doc(_J[0], _J[1], cols='"units": {"time": "s"}, ' + _COLS),
            'path.file: units, line 1 of {f}: expected the keys "length" and "angle", got "time"',
        ),
    ],
)
def test_json_refusals_name_the_row(tmp_path, text, message):
    f = tmp_path / "seam.JSON"  # the extension in any case
    f.write_text(text)
    with pytest.raises(ConfigError) as err:
        tetraj.load(
            ROOT / "examples" / "weld_cam.toml", overrides={"path.file": str(f), "path.blend_radius": 0.02}
        )
    assert str(err.value).startswith(message.format(f=f)), str(err.value)


# ---- G2 (clothoid) blends on pose paths ----------------------------------------------------------


@pytest.mark.parametrize(
    "sizing", [{"corner_tolerance": 1e-4}, {"blend_radius": RADIUS}], ids=["tolerance", "radius"]
)
def test_g2_seam_against_the_clothoid_oracle(sizing):
    """The seam with clothoid pairs against oracles.ClothoidPolyline (scipy's Fresnel integrals): segment
    lengths, positions and curvature along every segment, tangency and curvature continuity at every
    junction, each blend's deviation from its row (the tolerance), the rows' rotations at the middle of
    their blends."""
    points, rotations = _rows()
    path = core.path_from_poses(core.read_pose_file(str(JSON)), corner_blend="g2", **sizing)
    oracle = O.ClothoidPolyline(
        points, radius=sizing.get("blend_radius"), tolerance=sizing.get("corner_tolerance")
    )
    assert path.num_segments == len(oracle.segments) == 27 + 2 * 10  # 27 edges, a pair per corner
    assert np.allclose(path.boundaries, oracle.boundaries, rtol=0, atol=1e-12)
    assert abs(path.length - oracle.length) < 1e-12
    assert np.allclose(path.waypoint_s, oracle.waypoint_s, rtol=0, atol=1e-12)
    kinds = [path.segment(k).kind() for k in range(path.num_segments)]
    assert kinds == ["line" if g[0] == "line" else "clothoid" for g in oracle.segments]
    for k in range(path.num_segments):
        for s in np.linspace(path.boundaries[k], path.boundaries[k + 1], 7):
            got = path.eval_on(k, s)
            p, ddp = oracle.eval_on(k, s)
            assert np.allclose(got.p, p, rtol=0, atol=1e-12) and np.allclose(got.ddp, ddp, rtol=0, atol=1e-9)
    for k in range(path.num_segments - 1):  # G2 at every junction, from both sides
        s = path.boundaries[k + 1]
        a, b = path.eval_on(k, s), path.eval_on(k + 1, s)
        assert np.linalg.norm(a.p - b.p) < 1e-12 and np.linalg.norm(a.dp - b.dp) < 1e-12
        assert np.linalg.norm(a.ddp - b.ddp) < 1e-9
    assert sorted(oracle.corner) == [c.waypoint for c in path.corner_blends] == list(range(7, 17))
    for c in path.corner_blends:  # the closest point of each blend to its row, sampled densely
        first, second, L = oracle.corner[c.waypoint]
        u = np.linspace(0.0, L, 20001)
        dist = np.linalg.norm(np.vstack([first(u)[0], second(u)[0]]) - points[c.waypoint], axis=1).min()
        assert abs(c.deviation - dist) < 1e-12
        if "corner_tolerance" in sizing:
            assert abs(dist - 1e-4) < 1e-12
    for s, R in zip(oracle.waypoint_s, rotations):
        assert O.rotation_angle(path.eval(s).R, R) < 1e-12


def test_radius_or_tolerance_on_a_pose_path():
    """blend_radius or corner_tolerance (the core refuses both, and a real corner with neither, naming
    the row); an override of one removes the other."""
    cam = ROOT / "examples" / "weld_cam.toml"
    both = {"path.blend_radius": 0.005, "path.corner_tolerance": 1e-4}
    cfg = tetraj.config.load_toml(cam)
    cfg["path"]["file"] = str(CSV)
    cfg["path"]["corner_tolerance"] = 1e-4
    with pytest.raises(
        ConfigError, match=r"^path.blend_radius: expected no radius with corner_tolerance = 0.0001 m"
    ):
        tetraj.Problem.from_config(cfg)
    del cfg["path"]["blend_radius"], cfg["path"]["corner_tolerance"]
    with pytest.raises(
        ConfigError,
        match=rf"^path.blend_radius: row 8 \(line 12 of {CSV}\): expected > 0 m at points\[7\] .* or no "
        r"radius and a corner_tolerance > 0 m\), got 0",
    ):
        tetraj.Problem.from_config(cfg)
    path = tetraj.load(cam, overrides=both).path  # the tolerance, set last, removes the radius
    assert all(abs(c.deviation - 1e-4) < 1e-15 for c in path.corner_blends)
    path = tetraj.load(cam, overrides={"path.corner_tolerance": 1e-4, "path.blend_radius": 0.005}).path
    assert all(abs(1 / c.max_curvature - 0.005) < 1e-15 for c in path.corner_blends)
