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
        ("[1, 2", "path.file: {f}: line 1, column 6: not JSON: expected ',' or ']', got the end of the text"),
        (
            '{"rows": [] } x',
            "path.file: {f}: line 1, column 15: not JSON: expected the end of the document, got 'x'",
        ),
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


# ---- pose files as people save them (spreadsheets, other units, mistakes) ------------------------

WELD = ROOT / "examples" / "weld_cam.toml"


def _refusal(f: Path, **overrides) -> str:
    with pytest.raises(ConfigError) as err:
        tetraj.load(WELD, overrides={"path.file": str(f), **overrides})
    message = str(err.value)
    assert "\n" not in message and len(message) < 400, message
    return message


def _path_of(f: Path, **overrides) -> tetraj._core.Path:
    from tetraj.config import apply_overrides, build_path, load_toml, resolve

    cfg = apply_overrides(load_toml(WELD), {"path.file": str(f), **overrides})
    return build_path(resolve(cfg)["path"])


def _spreadsheet_lines(scale: float = 1.0, deg: bool = False) -> list[str]:
    """The example's rows as a spreadsheet saves them: text cells quoted, an id column with a comma."""
    rpy = np.loadtxt(CSV, delimiter=",", comments="#", skiprows=4)[:, 3:]
    points, _ = _rows()
    lines = ['"id","x","y","z","roll","pitch","yaw"']
    for i, (p, a) in enumerate(zip(points, np.degrees(rpy) if deg else rpy)):
        lines.append(f'"seam 1, pose {i}",' + ",".join(repr(float(v)) for v in (*(scale * p), *a)))
    return lines


def test_a_spreadsheet_csv_utf8_export_reads_as_the_plain_file(tmp_path):
    # Excel / LibreOffice "CSV UTF-8": a byte-order mark, CRLF line ends, text cells in double quotes
    # (one holding a comma). The rows are the example's, to the last bit (oracle: numpy's reading).
    f = tmp_path / "seam.csv"
    f.write_bytes(b"\xef\xbb\xbf" + "\r\n".join(_spreadsheet_lines()).encode() + b"\r\n")
    table = core.read_pose_file(str(f))
    points, rotations = _rows()
    assert table.rotation == "rpy" and len(table.rows) == len(points)
    for row, p, R in zip(table.rows, points, rotations):
        assert np.array_equal(row.pose.p, p) and O.rotation_angle(row.pose.R, R) < 1e-15
    _same_path(
        core.path_from_poses(table, RADIUS), core.path_from_poses(core.read_pose_file(str(CSV)), RADIUS)
    )
    j = tmp_path / "seam.json"  # a byte-order mark before JSON too
    j.write_bytes(b"\xef\xbb\xbf" + JSON.read_bytes())
    assert len(core.read_pose_file(str(j)).rows) == len(points)


def test_text_that_is_not_utf8_and_a_directory_are_named(tmp_path):
    f = tmp_path / "seam.csv"
    f.write_bytes("\r\n".join(_spreadsheet_lines()).encode("utf-16"))  # Excel's "Unicode text"
    assert _refusal(f) == (
        f"path.file: {f}: expected UTF-8 text, got UTF-16 (the byte-order mark FF FE): save it as UTF-8 "
        '(a spreadsheet\'s "CSV UTF-8") or plain text'
    )
    f.write_bytes("\n".join(_spreadsheet_lines()).encode("utf-16-be"))  # no byte-order mark
    assert _refusal(f) == (
        f"path.file: {f}: expected UTF-8 text, got a NUL byte on line 1 (UTF-16, UTF-32 or not text): save "
        'it as UTF-8 (a spreadsheet\'s "CSV UTF-8") or plain text'
    )
    assert _refusal(tmp_path) == (
        f"path.file: '{tmp_path}' is a directory; expected a pose file (CSV, or JSON by its .json extension)"
    )
    assert _refusal(tmp_path / "nope.csv") == (
        f"path.file: expected a readable pose file, got '{tmp_path / 'nope.csv'}' (no such file)"
    )


def test_an_oversized_or_unprintable_cell_is_cut_and_escaped(tmp_path):
    f = tmp_path / "seam.csv"
    f.write_text(f"{HEADER}\n{GOOD[0]}\n0.35,{'7' * 10**6}x,0.0,3.14159,0,0\n")
    assert _refusal(f) == (
        f"path.file: row 2 (line 3 of {f}): y expected a finite number, got '{'7' * 40}... (1000001 "
        "characters)'"
    )
    f.write_bytes(f"{HEADER}\n{GOOD[0]}\n0.35,0.0,0.0,3.14159\xb0,0,0\n".encode("latin-1"))  # a Latin-1 °
    assert (
        _refusal(f) == f"path.file: row 2 (line 3 of {f}): roll expected a finite number, got '3.14159\\xB0'"
    )
    f.write_text("a" * 10**5 + "\n1\n")
    assert _refusal(f) == (
        f"path.file: header (line 1 of {f}): expected columns x, y, z and qw, qx, qy, qz (or roll, pitch, "
        f"yaw), got '{'a' * 120}... (100000 characters)'"
    )
    j = tmp_path / "seam.json"
    j.write_text(_doc(_J[0], '[0.35, "' + "y" * 10**6 + '", 0, 3.14159, 0, 0]'))
    assert _refusal(j) == (
        f"path.file: row 2 (rows[1], line 4 of {j}): y expected a finite number, got '\"{'y' * 39}... "
        "(1000002 characters)'"
    )


def test_a_json_syntax_error_is_one_line_with_its_line_and_column(tmp_path):
    j = tmp_path / "seam.json"
    j.write_text(
        '{"columns": ["x", "y", "z", "roll", "pitch", "yaw"],\n "rows": [[0.3, 0, 0, 3.1, 0, 0] x\n]}'
    )
    assert _refusal(j) == (f"path.file: {j}: line 2, column 34: not JSON: expected ',' or ']', got 'x'")
    j.write_text('{"rows": [\n  [0.3, 0, 0, 3.1, 0, 0],\n  [0.35, 0, 0, 3.1, 0, 0],\n  ]}')
    assert _refusal(j) == (
        f"path.file: {j}: line 4, column 3: not JSON: expected a value (an object, an array, a number, a "
        "string, true, false or null), got ']}'"
    )
    j.write_text('{"rows": [{"x": 0.3,\n "y": 0}, [1,\n 2]]}')  # a value quoted across lines: escaped
    assert _refusal(j) == (
        f"path.file: rows[1], line 2 of {j}: expected an object, as rows[0], got an array '[1,\\n 2]'"
    )
    j.write_text('{"rows": [{"x": "é", "y": 1 2}]}')  # columns count characters, not bytes
    assert _refusal(j).startswith(f"path.file: {j}: line 1, column 29: not JSON: expected ',' or '}}'")


def test_a_spreadsheet_export_in_semicolons_or_tabs_is_told_to_use_commas(tmp_path):
    f = tmp_path / "seam.csv"
    for sep, name in ((";", "';'"), ("\t", "tabs")):
        f.write_text(
            "\n".join(line.replace(",", sep) for line in [HEADER, *GOOD]) + "\n"
        )  # (German Excel: ';')
        shown = HEADER.replace(",", sep.replace("\t", "\\t"))
        assert _refusal(f) == (
            f"path.file: header (line 1 of {f}): expected columns x, y, z and qw, qx, qy, qz (or roll, "
            f"pitch, yaw), got '{shown}' (one cell: separated by {name}? expected commas; save the file as "
            "CSV with commas)"
        )


def test_a_column_under_two_cases_is_refused_naming_both(tmp_path):
    f = tmp_path / "seam.csv"
    f.write_text("X,y,z,roll,pitch,yaw,x\n" + "\n".join(r + ",9" for r in GOOD) + "\n")
    assert _refusal(f) == (
        f"path.file: header (line 1 of {f}): expected each column once (names are case-insensitive), got "
        "'X' (column 1) and 'x' (column 7)"
    )
    j = tmp_path / "seam.json"
    j.write_text('[{"x": 0.3, "y": 0, "z": 0, "roll": 3.1, "pitch": 0, "yaw": 0, "Yaw": 1}]')
    assert _refusal(j) == (
        f"path.file: the keys of rows[0] (line 1 of {j}): expected each column once (names are "
        "case-insensitive), got 'yaw' (column 6) and 'Yaw' (column 7)"
    )
    f.write_text("id,ID,x,y,z,roll,pitch,yaw\n" + "\n".join("1,2," + r for r in GOOD) + "\n")
    assert len(core.read_pose_file(str(f)).rows) == 3  # (columns that are not read may repeat)


# ---- units of pose files ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    "declaration",
    ["# units: length = mm, angle = deg", "# Units: mm, deg", "# units: angle=deg\n# units: length=mm"],
)
def test_a_csv_declares_its_units_as_json_does(tmp_path, declaration):
    f = tmp_path / "seam.csv"
    f.write_text(declaration + "\n" + "\n".join(_spreadsheet_lines(1e3, deg=True)) + "\n")
    plain = core.read_pose_file(str(CSV))
    table = core.read_pose_file(str(f))
    for a, b in zip(table.rows, plain.rows):  # (x 1e-3 and x pi/180 of numbers written from x 1e3, degrees)
        assert (
            np.allclose(a.pose.p, b.pose.p, rtol=0, atol=1e-15)
            and O.rotation_angle(a.pose.R, b.pose.R) < 1e-14
        )
    _same_path(_path_of(f), core.path_from_poses(plain, RADIUS))


def test_path_units_gives_the_units_of_a_file_that_does_not(tmp_path):
    f = tmp_path / "seam.csv"
    f.write_text("\n".join(_spreadsheet_lines(1e3, deg=True)) + "\n")
    plain = core.path_from_poses(core.read_pose_file(str(CSV)), RADIUS)
    _same_path(_path_of(f, **{"path.units.length": "mm", "path.units.angle": "deg"}), plain)
    j = tmp_path / "seam.json"
    rows = [[300.0, 0, 0, 3.14159, 0, 0], [350.0, 0, 0, 3.14159, 0, 0], [350.0, 50, 0, 3.14159, 0, 0]]
    j.write_text(json.dumps({"columns": ["x", "y", "z", "roll", "pitch", "yaw"], "rows": rows}))
    table = core.read_pose_file(str(j), length_unit="mm")
    assert np.array_equal(table.rows[2].pose.p, [350.0 * 1e-3, 50.0 * 1e-3, 0.0])  # (x 1e-3, documented)


def test_coordinates_in_millimetres_read_as_metres_are_refused(tmp_path):
    f = tmp_path / "seam.csv"
    f.write_text("\n".join(_spreadsheet_lines(1e3)) + "\n")
    assert _refusal(f) == (
        f"path.file: row 1 (line 2 of {f}): the point [360, -100, 100] is 386.782 m from the base "
        '(expected at most 10 m: millimetres? set path.units.length = "mm" (PoseUnits), or write '
        '"# units: length = mm" above the header)'
    )
    j = tmp_path / "seam.json"
    j.write_text(_doc("[300, 0, 0, 3.14159, 0, 0]", "[350, 0, 0, 3.14159, 0, 0]"))
    assert _refusal(j) == (
        f"path.file: row 1 (rows[0], line 3 of {j}): the point [300, 0, 0] is 300 m from the base "
        '(expected at most 10 m: millimetres? set path.units.length = "mm" (PoseUnits), or add '
        '"units": {"length": "mm"} to the file)'
    )
    f.write_text("# units: mm\n" + "\n".join(_spreadsheet_lines(1e6)) + "\n")  # declared, still too far
    assert _refusal(f) == (
        f"path.file: row 1 (line 3 of {f}): the point [360, -100, 100] is 386.782 m from the base (expected "
        "at most 10 m: the lengths are read in mm)"
    )
    farthest = max(np.linalg.norm(p) for p in _rows()[0])
    f.write_text("\n".join(_spreadsheet_lines(9.99 / farthest)) + "\n")  # 9.99 m at most: accepted
    assert len(core.read_pose_file(str(f)).rows) == 28


def test_unit_refusals_name_the_key_or_the_line(tmp_path):
    f = tmp_path / "seam.csv"
    f.write_text("# units: length = mm\n" + "\n".join(_spreadsheet_lines(1e3)) + "\n")
    assert _refusal(f, **{"path.units.length": "m"}) == (
        'path.units.length: expected the unit the file declares ("mm", units (line 1 of '
        f'{f})) or none, got "m"'
    )
    assert _refusal(f, **{"path.units.angle": "grad"}) == (
        'path.units.angle: expected "rad" or "deg" (or "": as the file declares), got "grad"'
    )
    f.write_text("# units: length = in\n" + "\n".join(_spreadsheet_lines()) + "\n")
    assert _refusal(f) == f'path.file: units (line 1 of {f}): length expected "m" or "mm", got "in"'
    f.write_text("# units: mm\n# units: length = m\n" + "\n".join(_spreadsheet_lines()) + "\n")
    assert _refusal(f) == (
        f'path.file: units (line 2 of {f}): expected one length unit, got a second: "mm", then "m"'
    )
    with pytest.raises(ConfigError) as err:
        tetraj.load(ROOT / "examples" / "paper.toml", overrides={"path.units.length": "mm"})
    assert str(err.value).startswith('path.units: only used with path.type = "poses"'), str(err.value)


def _raster_csv(tmp_path, turn_row=None):
    """Two 6-row passes along x at 1 mm (an L-shaped zig-zag: x out, a 3 mm step in y, x back), tool
    down; with ``turn_row`` that row's yaw is 0.1 rad (its run is then not one orientation)."""
    rows = [(0.3 + 1e-3 * i, 0.0) for i in range(6)] + [(0.305 - 1e-3 * i, 3e-3) for i in range(6)]
    text = "x,y,z,roll,pitch,yaw\n" + "".join(
        f"{x!r},{y!r},0.1,3.141592653589793,0.0,{0.1 if k == turn_row else 0.0}\n"
        for k, (x, y) in enumerate(rows)
    )
    path = tmp_path / "raster.csv"
    path.write_text(text)
    return core.read_pose_csv(str(path))


def test_join_collinear_makes_each_pass_one_line_of_the_same_path(tmp_path):
    table = _raster_csv(tmp_path)
    given = core.path_from_poses(table, 4e-4)
    joined = core.path_from_poses(table, 4e-4, join_collinear=True)
    # as given: 5 + 1 + 5 edges, two of them shortened by the arcs at the two corners; joined: 3 lines
    assert (given.num_segments, joined.num_segments) == (13, 5)
    assert abs(joined.length - given.length) < 1e-14
    for s in np.linspace(0.0, given.length, 401):
        a, b = given.eval(s), joined.eval(s)
        assert np.linalg.norm(a.p - b.p) < 1e-14 and O.rotation_angle(a.R, b.R) < 1e-12


def test_join_collinear_keeps_a_row_whose_orientation_differs(tmp_path):
    # row 3 turns: rows 2-4 stay waypoints (their orientations are keys), rows 5 and 8-11 are joined
    joined = core.path_from_poses(_raster_csv(tmp_path, turn_row=2), 4e-4, join_collinear=True)
    assert joined.num_segments == 8


def test_path_join_collinear_in_a_configuration():
    # weld_cam.toml's seam: 8 rows along x (7 edges) and 12 along y (11 edges), 20 mm apart with one
    # orientation each, and the tessellated arc between; joined, each run is one line (the chords stay)
    toml = ROOT / "examples" / "weld_cam.toml"
    given, joined = tetraj.load(toml), tetraj.load(toml, ["path.join_collinear=true"])
    assert given.path.num_segments == 37 and joined.path.num_segments == 37 - 6 - 10
    assert abs(joined.path.length - given.path.length) < 1e-12
    with pytest.raises(ConfigError, match=r'path.join_collinear: only used with path.type = "poses"'):
        tetraj.load(ROOT / "examples" / "paper.toml", ["path.join_collinear=true"])


def _raster_rows_csv(tmp_path, passes, per_pass):
    """A raster as a CAM program exports it: ``passes`` zig-zag passes along x of ``per_pass`` rows 1 mm
    apart, 10 mm between passes, on the paper's plane z = -0.05 m with the tool down."""
    rows = []
    for k in range(passes):
        xs = [0.25 + 1e-3 * i for i in range(per_pass)]
        rows += [(x, -0.05 + 0.01 * k) for x in (xs[::-1] if k % 2 else xs)]
    path = tmp_path / f"raster_{passes}x{per_pass}.csv"
    path.write_text(
        "x,y,z,roll,pitch,yaw\n" + "".join(f"{x!r},{y!r},-0.05,3.141592653589793,0.0,0.0\n" for x, y in rows)
    )
    return path


def _raster_problem(csv, ds):
    options = core.ProblemOptions(samples=1000)
    ik = options.ik
    ik.ds = ds
    options.ik = ik
    path = core.path_from_poses(core.read_pose_csv(str(csv)), 4e-4)
    return core.Problem(O.paper_robot_data().model(), path, O.PAPER_SEED.copy(), options)


def test_raster_rows_at_three_grid_intervals_plan_as_a_fine_grid(tmp_path):
    """1 mm rows that neither curve nor turn the tool get ik.ds (1 mm) spacing, at least 3 intervals,
    instead of ik.min_nodes_per_segment (8): against a grid 10 intervals a row (ik.ds = 0.1 mm; the
    0.4 mm corner arcs keep their 8 in both), J_e and every maximum of the evaluation agree to 1e-9
    (measured: 2.5e-11 and 3.7e-12)."""
    csv = _raster_rows_csv(tmp_path, 3, 101)
    grid, fine = _raster_problem(csv, 1e-3), _raster_problem(csv, 1e-4)
    offsets = np.bincount(np.asarray(grid.joint_path.table.segment).ravel()) - 1  # intervals a segment
    segments = [grid.path.segment(k) for k in range(grid.path.num_segments)]
    rows = [int(m) for m, sg in zip(offsets, segments) if sg.kind() == "line" and sg.length() < 1e-3 + 1e-12]
    assert set(rows) == {3} and len(rows) == 3 * 100
    steps = [int(m) for m, sg in zip(offsets, segments) if sg.kind() == "line" and sg.length() > 1e-3 + 1e-12]
    assert steps == [10, 10]  # the 9.2 mm steps between passes: ceil(9.2 mm / ds)
    assert {int(m) for m, sg in zip(offsets, segments) if sg.kind() != "line"} == {8}
    for x in ([3.5, 2.9, 0.2], [3.0, 2.0, 0.2], [2.0, 1.0, 0.2]):
        a, b = grid.evaluate(*x, "structured"), fine.evaluate(*x, "structured")
        assert a.J_e == pytest.approx(b.J_e, rel=1e-9)
        top = np.asarray(b.max_abs).max(axis=1, keepdims=True)
        assert np.all(np.abs(np.asarray(a.max_abs) - np.asarray(b.max_abs)) <= 1e-9 * top)


_PLAN_IN_A_PROCESS = """
import sys
import oracles as O
from oracles import core

def status_mb(field):
    with open("/proc/self/status") as f:
        return next(int(line.split()[1]) for line in f if line.startswith(field)) / 1024

before = status_mb("VmRSS")
table = core.read_pose_csv(sys.argv[1])
path = core.path_from_poses(table, 4e-4)
problem = core.Problem(O.paper_robot_data().model(), path, O.PAPER_SEED.copy(), core.ProblemOptions())
swarm = core.PsoOptions(swarm_size=8, iterations=4, threads=2)
options = core.PlanOptions(swarm=swarm, box=core.TimingBox(t_max=path.length / 0.005))
result = core.optimize(problem, options)
peak = status_mb("VmHWM")
print(len(table.rows), path.num_segments, before, peak, result.feasible)
"""


def test_a_long_raster_plans_in_bounded_memory(tmp_path, cli_env):
    """A 5,000-row raster of 1 mm rows, each row a segment, planned (a small swarm) in a fresh process:
    its peak resident memory above the interpreter's stays under 16 kB a row (measured 9.6 kB; 12.7 kB
    while every evaluation held all its samples, which this small swarm does not stress; 38 kB with 8
    grid intervals a row). A bound on memory only, no time. The peak is the process's VmHWM, not
    getrusage's ru_maxrss, which Linux carries over from the forked parent (the test session, hundreds of
    MB) across the exec."""
    import os
    import subprocess
    import sys

    csv = _raster_rows_csv(tmp_path, 17, 301)
    # the package this session imports (an in-place build, or the installed wheel in the test command)
    env = dict(cli_env, PYTHONPATH=os.pathsep.join([cli_env["PYTHONPATH"], str(ROOT / "tests" / "python")]))
    out = subprocess.run(
        [sys.executable, "-c", _PLAN_IN_A_PROCESS, str(csv)],
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert out.returncode == 0, out.stderr
    rows, segments, before, peak, feasible = out.stdout.split()
    assert int(rows) == 17 * 301 and int(segments) > int(rows)
    assert (float(peak) - float(before)) * 1024 / int(rows) < 16.0, out.stdout


def test_rows_where_the_tool_turns_keep_the_minimum_grid(tmp_path):
    """Row 3 of the 1 mm raster turns the tool by 0.1 rad: the two rows into and out of it keep
    ik.min_nodes_per_segment (8) grid intervals (the tool turns along them, fastest in their middle),
    and so does the row before them (at its end the orientation law gives the turning row's one-sided
    angular jerk, not 0); the rows that hold the orientation get 3, the corner arcs 8."""
    path = core.path_from_poses(_raster_csv(tmp_path, turn_row=2), 4e-4)
    problem = core.Problem(O.paper_robot_data().model(), path, O.PAPER_SEED.copy(), core.ProblemOptions())
    intervals = np.bincount(np.asarray(problem.joint_path.table.segment).ravel()) - 1
    kinds = [path.segment(k).kind() for k in range(path.num_segments)]
    assert kinds[:4] == ["line"] * 4 and list(intervals[:4]) == [8, 8, 8, 3]
    assert {int(m) for m, kind in zip(intervals, kinds) if kind == "arc"} == {8}
    assert {int(m) for m, kind in zip(intervals[4:], kinds[4:]) if kind == "line"} == {3}
