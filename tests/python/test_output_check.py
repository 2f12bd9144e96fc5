"""``tetraj check`` (``tetraj.check.check_path`` and its ``--json`` document) against oracles, with a
tilted tool: the pose of the first failing point (position from the numpy path oracle, rpy against a
numpy rotation), the segments, the per-segment conditioning from the numpy D-H Jacobian, the joint
ranges; and the joint-position-limit PathError that the check reports."""

from __future__ import annotations

import copy
import json
import math

import numpy as np
import oracles as O
import pytest
import tetraj
from tetraj.check import check_path
from tetraj.config import load_toml

# A tool tilted off the paper's RotX(pi): roll, pitch and yaw all non-zero, pitch inside (-pi/2, pi/2)
# so that the triple is the unique one of R = Rz(yaw) Ry(pitch) Rx(roll).
TILT = (3.0, 0.3, 0.2)
Q1_MAX = 0.3  # [rad]: joint 1 swings from -0.42 to 0.42 rad on the paper path, so this cuts it


def tilted_config(paper_toml, q1_max=None):
    cfg = load_toml(paper_toml)
    cfg["path"]["orientation"] = {"rpy": list(TILT)}
    if q1_max is not None:
        cfg["robot"]["q_min"] = [-10.0] * 6
        cfg["robot"]["q_max"] = [q1_max] + [10.0] * 5
    return cfg


def toml_text(cfg):
    """The little TOML a test needs (numbers, lists of numbers, strings, booleans, nested tables)."""

    def value(v):
        if isinstance(v, bool):
            return "true" if v else "false"
        if isinstance(v, str):
            return json.dumps(v)
        if isinstance(v, (list, tuple)):
            return "[" + ", ".join(value(x) for x in v) + "]"
        return repr(float(v)) if isinstance(v, float) else str(v)

    lines = []

    def table(name, d):
        scalars = {k: v for k, v in d.items() if not isinstance(v, dict)}
        if name:
            lines.append(f"[{name}]")
        lines.extend(f"{k} = {value(v)}" for k, v in scalars.items())
        for k, v in d.items():
            if isinstance(v, dict):
                table(f"{name}.{k}" if name else k, v)

    table("", cfg)
    return "\n".join(lines) + "\n"


@pytest.fixture(scope="module")
def unlimited(paper_toml):
    """The tilted-tool problem without position limits: its IK grid locates where q1 crosses Q1_MAX."""
    return tetraj.Problem(tilted_config(paper_toml))


def test_failure_pose_matches_the_oracles(paper_toml, unlimited, run_cli, tmp_path):
    cfg_file = tmp_path / "tilted.toml"
    cfg_file.write_text(toml_text(tilted_config(paper_toml, Q1_MAX)), encoding="utf-8")
    r = run_cli("check", cfg_file, "--json", "-")
    assert r.returncode == 2, r.stderr
    # with --json -, the report goes to stderr and the JSON alone to stdout
    # a position limit is reported as one (issue 26), not as an unreachable pose
    lines = r.stderr.splitlines()
    assert any(line.startswith("JOINT LIMIT: joint 1 at segment 5 (line), s = ") for line in lines)
    assert not any(line.startswith("UNREACHABLE") for line in lines)
    doc = json.loads(r.stdout)
    assert doc["reachable"] is False and doc["ik"] is None
    f = doc["failure"]
    # where: the first IK node past the limit
    jp = unlimited.joint_path
    s, q = np.asarray(jp.s), np.asarray(jp.q)
    first = int(np.argmax(q[:, 0] > Q1_MAX))
    assert first > 0
    assert f["s"] == pytest.approx(s[first], abs=1e-12)
    assert f["joint"] == 0
    path = O.paper_path_oracle()
    k = int(np.searchsorted(path.boundaries, f["s"], side="right") - 1)
    assert (f["segment"], f["kind"]) == (k, path.segments[k][0]) == (4, "line")
    np.testing.assert_allclose(f["p"], path.eval_on(k, f["s"])[0], rtol=0, atol=1e-12)
    # the pose's orientation: the configured tilt, as roll, pitch, yaw
    np.testing.assert_allclose(f["rpy"], TILT, rtol=0, atol=1e-12)
    np.testing.assert_allclose(O.rpy(*f["rpy"]), O.rot_z(0.2) @ O.rot_y(0.3) @ O.rot_x(3.0), atol=1e-12)
    assert f["message"].startswith("joint 1 position q=") and "leaves its limits [-10, 0.3]" in f["message"]


def test_failure_rpy_of_a_negative_pitch(paper_toml):
    cfg = tilted_config(paper_toml, Q1_MAX)
    cfg["path"]["orientation"] = {"rpy": [-2.9, -0.25, 0.1]}
    f = check_path(cfg)["failure"]
    np.testing.assert_allclose(f["rpy"], [-2.9, -0.25, 0.1], rtol=0, atol=1e-12)


def test_reachable_report_matches_the_oracles(paper_toml, unlimited):
    report = check_path(tilted_config(paper_toml))
    assert report["reachable"] is True and report["failure"] is None
    path = O.paper_path_oracle()
    assert report["length"] == pytest.approx(path.length, abs=1e-12)
    assert [g["kind"] for g in report["segments"]] == [g[0] for g in path.segments]
    np.testing.assert_allclose([g["length"] for g in report["segments"]], path.lengths, rtol=0, atol=1e-12)
    np.testing.assert_allclose([g["s"] for g in report["segments"]], path.boundaries[:-1], rtol=0, atol=1e-12)
    for g in report["segments"]:
        if g["kind"] == "arc":
            assert g["radius"] == pytest.approx(0.03, abs=1e-12)
            assert g["angle"] == pytest.approx(math.pi / 2, abs=1e-12)

    ik = report["ik"]
    jp = unlimited.joint_path
    seg, q = np.asarray(jp.segment), np.asarray(jp.q)
    assert ik["nodes"] == len(seg)
    # every node's IK solution holds the tilted tool (numpy D-H product), so the conditioning below is
    # that of the tilted pose
    robot = O.paper_robot_data()
    R_tilt = O.rpy(*TILT)
    for i in range(0, len(q), 37):
        assert O.rotation_angle(O.dh_fk(robot, q[i])[:3, :3], R_tilt) < 1e-9
    sigma = np.array([np.linalg.svd(O.geometric_jacobian(robot, qi), compute_uv=False)[-1] for qi in q])
    expected = [sigma[seg == k].min() for k in range(len(path.segments))]
    np.testing.assert_allclose(ik["segment_min_sigma"], expected, rtol=1e-9)
    # the segments differ, so a maximum instead of a minimum shows
    assert any(sigma[seg == k].max() > 1.01 * sigma[seg == k].min() for k in range(len(path.segments)))
    assert ik["min_sigma"] == pytest.approx(min(expected), rel=1e-9)
    assert ik["min_sigma_segment"] == int(np.argmin(expected))
    np.testing.assert_allclose(ik["q_min"], q.min(axis=0), atol=1e-12)
    np.testing.assert_allclose(ik["q_max"], q.max(axis=0), atol=1e-12)


@pytest.mark.parametrize("side, joint, limit", [("q_max", 0, 0.35), ("q_min", 2, 0.85)])
def test_a_path_across_a_position_limit_raises_path_error(paper_toml, paper, side, joint, limit):
    """Joint 1 swings over [-0.42, 0.42] rad and joint 3 over [0.30, 1.40] rad, both starting outside
    the limit set here; a limit inside that range stops the path at the first IK node past it,
    naming s, the joint and the limit."""
    jp = paper.joint_path
    s, q = np.asarray(jp.s), np.asarray(jp.q)
    cfg = load_toml(paper_toml)
    cfg["robot"]["q_min"], cfg["robot"]["q_max"] = [-10.0] * 6, [10.0] * 6
    cfg["robot"][side][joint] = limit
    past = q[:, joint] > limit if side == "q_max" else q[:, joint] < limit
    first = int(np.argmax(past))
    assert first > 0 and not past[:first].any()
    with pytest.raises(tetraj.PathError) as info:
        tetraj.Problem(copy.deepcopy(cfg))
    e = info.value
    assert isinstance(e, ValueError)
    assert e.joint == joint
    assert e.s == pytest.approx(s[first], abs=1e-12)
    assert e.segment == int(np.asarray(jp.segment)[first])
    msg = str(e)
    assert msg.startswith(f"joint {joint + 1} position q={q[first, joint]:.8f} rad leaves its limits [")
    bounds = "[-10, 0.35]" if side == "q_max" else "[0.85, 10]"
    assert bounds in msg and f"s={s[first]:.8g} m" in msg


def test_check_names_the_failing_segment_alike_in_both_lines(paper_toml):
    """`tetraj check` prints 'JOINT LIMIT: joint 1 at segment 5 ...' and then the core's message: both lines
    should name the same segment (the printed labels are 1-based, like 'joint 1')."""
    f = check_path(tilted_config(paper_toml, Q1_MAX))["failure"]
    assert f["segment"] == 4  # 0-based: the 5th segment, the line P32 -> P41
    assert f"(segment {f['segment'] + 1}, line)" in f["message"]


def test_segment_table_puts_each_value_under_its_header(paper_toml):
    from tetraj.report import check_lines

    report = check_path(paper_toml)
    segs = report["segments"]
    lines = check_lines(report)
    total = sum(s["length"] for s in segs)
    assert lines[0] == f"Path (rounded_polygon): {len(segs)} segments, length {total:.6f} m"
    assert math.isclose(total, report["length"], rel_tol=1e-12)
    assert lines[1].split() == ["seg", "kind", "s", "[m]", "length", "[m]", "details"]
    s = 0.0
    for k, (seg, line) in enumerate(zip(segs, lines[3 : 3 + len(segs)])):
        assert line.split()[:4] == [str(k + 1), seg["kind"], f"{s:.5f}", f"{seg['length']:.6f}"]
        s += seg["length"]  # each segment starts where the one before it ends
