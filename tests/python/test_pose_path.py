"""Paths from a CSV of tool poses (path.type = "poses", docs/cam-paths.md): the example seam rebuilt
against a numpy oracle (read with numpy, blended by oracles.BlendedPolyline: lengths, positions, tangents,
tangency at every joint, the rows' orientations at their arc lengths and the smoothstep between them),
the quaternion form and the CSV dialect, and each refusal naming the row and its line.
"""

from __future__ import annotations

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
            "path.file: row 3 (line 4 of {f}): keys 1 and 2 are 3.1415926 rad apart",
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
        ConfigError, match=r"^path.file: row 2 \(line 3 of .*\): the quaternion .* has norm 0.9"
    ):
        tetraj.load(ROOT / "examples" / "weld_cam.toml", overrides={"path.file": str(f)})
    with pytest.raises(ConfigError, match=r"^path.file: expected a readable pose file, got '.*nope.csv'"):
        tetraj.load(ROOT / "examples" / "weld_cam.toml", overrides={"path.file": str(tmp_path / "nope.csv")})
    with pytest.raises(ConfigError, match=r'^path.orientation: not used with path.type = "poses"'):
        tetraj.load(ROOT / "examples" / "weld_cam.toml", overrides={"path.orientation.rpy": [0, 0, 0]})
