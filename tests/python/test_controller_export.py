"""Controller exports (docs/export.md), each read back by an independent reader and compared with
Problem.sample at the same instants: the ROS 2 goal (yaml.safe_load), the rosbag2 MCAP bag (the
rosbags reader, from the file), the URScript program (a small parser here) and the stream CSV."""

from __future__ import annotations

import csv
import math
import re
import sys

import numpy as np
import pytest
import tetraj
import yaml
from scipy.spatial.transform import Rotation
from tetraj import _core, controller

#: A feasible timing of the paper's problem: its eq. (15), 10 % slower (velocity ratios / 1.1,
#: accelerations / 1.21, below 1 with a margin).
X = tuple(1.1 * v for v in (10.498, 8.394, 0.568))
NAMES = [f"joint{j}" for j in range(1, 7)]


@pytest.fixture(scope="module")
def problem(paper: tetraj.Problem) -> tetraj.Problem:
    return paper


def _sample(problem, dt):
    return problem.sample(*X, dt=dt, mode="direct")


def test_ros2_goal_yaml_reads_back(problem, tmp_path):
    report = controller.export(problem, X, "ros2", tmp_path / "goal.yaml", rate=50)
    doc = yaml.safe_load((tmp_path / "goal.yaml").read_text())
    tr = _sample(problem, 0.02)
    traj = doc["trajectory"]
    assert traj["joint_names"] == NAMES
    pts = traj["points"]
    assert len(pts) == len(tr.t) == 1 + math.ceil(X[0] / 0.02)
    t = np.array([p["time_from_start"]["sec"] + 1e-9 * p["time_from_start"]["nanosec"] for p in pts])
    assert all(0 <= p["time_from_start"]["nanosec"] < 10**9 for p in pts)
    np.testing.assert_allclose(t, tr.t, rtol=0, atol=0.6e-9)
    assert t[-1] == pytest.approx(X[0], abs=1e-9) and t[1] == pytest.approx(0.02, abs=1e-9)
    for key, ref in (("positions", tr.q), ("velocities", tr.qd), ("accelerations", tr.qdd)):
        got = np.array([p[key] for p in pts], dtype=float)
        np.testing.assert_allclose(got, ref, rtol=0, atol=1e-12)  # (written with round-trip digits)
    assert report.reverification.ok


def test_ros2_bag_reads_back_through_rosbags_reader(problem, tmp_path):
    from rosbags.rosbag2 import Reader
    from rosbags.typesys import Stores, get_typestore

    bag = tmp_path / "bag"
    controller.export(problem, X, "ros2-bag", bag, rate=20)
    assert sorted(p.suffix for p in bag.iterdir()) == [".mcap", ".yaml"]
    assert (
        yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"][
            "storage_identifier"
        ]
        == "mcap"
    )
    typestore = get_typestore(Stores.ROS2_HUMBLE)
    with Reader(bag) as reader:
        assert [(c.topic, c.msgtype) for c in reader.connections] == [
            ("/joint_trajectory_controller/joint_trajectory", "trajectory_msgs/msg/JointTrajectory")
        ]
        messages = [typestore.deserialize_cdr(raw, c.msgtype) for c, _, raw in reader.messages()]
    assert len(messages) == 1
    msg = messages[0]
    tr = _sample(problem, 0.05)
    assert list(msg.joint_names) == NAMES and len(msg.points) == len(tr.t)
    t = np.array([p.time_from_start.sec + 1e-9 * p.time_from_start.nanosec for p in msg.points])
    np.testing.assert_allclose(t, tr.t, rtol=0, atol=0.6e-9)
    np.testing.assert_array_equal(np.array([p.positions for p in msg.points]), tr.q)
    np.testing.assert_array_equal(np.array([p.velocities for p in msg.points]), tr.qd)
    np.testing.assert_array_equal(np.array([p.accelerations for p in msg.points]), tr.qdd)


_CALL = re.compile(r"^\s*(\w+)\((.*)\)\s*$")


def _parse_urscript(text):
    """(calls, lines): each statement as (name, positional list, keyword dict); the program's frame."""
    lines = [ln for ln in text.splitlines() if ln.strip() and not ln.strip().startswith("#")]
    assert lines[0] == "def tetraj_trajectory():" and lines[-1] == "end"
    calls = []
    for ln in lines[1:-1]:
        m = _CALL.match(ln)
        assert m, ln
        name, args = m.groups()
        vec = re.match(r"\[([^\]]*)\]\s*,?\s*(.*)", args)
        pos, rest = ([[float(v) for v in vec.group(1).split(",")]], vec.group(2)) if vec else ([], args)
        kw = {}
        for part in filter(None, (p.strip() for p in rest.split(","))):
            if "=" in part:
                k, v = part.split("=")
                kw[k.strip()] = float(v)
            else:
                pos.append(part)
        calls.append((name, pos, kw))
    return calls


def test_urscript_reads_back(problem, tmp_path):
    path = tmp_path / "t.script"
    controller.export(
        problem,
        X,
        "urscript",
        path,
        rate=125,
        controller_rate=125,
        lookahead_time=0.05,
        gain=500,
        digital_output=2,
    )
    calls = _parse_urscript(path.read_text())
    tr = _sample(problem, 0.008)
    names = [c[0] for c in calls]
    assert names[:3] == ["textmsg", "set_standard_digital_out", "movej"] and names[-2:] == [
        "set_standard_digital_out",
        "stopj",
    ]
    movej = calls[2]
    np.testing.assert_allclose(movej[1][0], tr.q[0], rtol=0, atol=1e-9)
    assert movej[2] == {"a": 0.5, "v": 0.25}
    servo = [c for c in calls if c[0] == "servoj"]
    assert len(servo) == len(tr.t)
    np.testing.assert_allclose([c[1][0] for c in servo], tr.q, rtol=0, atol=1e-9)
    assert all(c[2] == {"t": 0.008, "lookahead_time": 0.05, "gain": 500.0} for c in servo)
    # the output: high over the seam, here the whole path without leads: from the first target (t = 0)
    # and low from the first at or after t_f, on the 8 ms grid
    k_on, k_off = 0, math.ceil(X[0] / 0.008 - 1e-6)
    seq = []
    for c in calls:
        if c[0] == "servoj":
            seq.append("s")
        elif c[0] == "set_standard_digital_out":
            seq.append(c[1][1])
    assert seq[0] == "False" and seq[-1] == "False"
    body = seq[1:-1]
    assert body.index("True") == k_on and body.index("False") == k_off + 1
    assert body.count("True") == 1 and body.count("False") == 1


def test_stream_reads_back(problem, tmp_path):
    path = tmp_path / "s.csv"
    controller.export(problem, X, "stream", path, rate=250)
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header = rows[0]
    assert header == [
        "t [s]",
        *(f"{n} [rad]" for n in NAMES),
        "x [m]",
        "y [m]",
        "z [m]",
        "qw",
        "qx",
        "qy",
        "qz",
    ]
    data = np.array(rows[1:], dtype=float)
    tr = _sample(problem, 0.004)
    assert len(data) == len(tr.t)
    np.testing.assert_allclose(data[:, 0], 0.004 * np.arange(len(tr.t)), rtol=0, atol=1e-9)
    np.testing.assert_array_equal(data[:, 1:7], tr.q)
    np.testing.assert_array_equal(data[:, 7:10], tr.tool_position)
    solver = _core.RobotSolver(problem.robot)
    for k in (0, len(data) // 3, len(data) - 1):
        R = np.asarray(solver.fk(tr.q[k]).R)
        w, x, y, z = data[k, 10:14]
        np.testing.assert_allclose(Rotation.from_quat([x, y, z, w]).as_matrix(), R, atol=1e-12)
        assert w >= 0


def test_reverification_fails_on_a_coarse_rate(problem, tmp_path):
    fine = controller.export(problem, X, "urscript", tmp_path / "a.script", rate=500).reverification
    coarse = controller.export(problem, X, "urscript", tmp_path / "b.script", rate=125).reverification
    assert fine.ok and fine.worst["qdd"].ratio < 1
    # linear moves 4 cycles long: each target's velocity step over one 2 ms cycle, ~4 x the acceleration
    assert not coarse.ok and coarse.worst["qdd"].ratio > 3 * fine.worst["qdd"].ratio
    assert coarse.worst["qd"].ratio == pytest.approx(fine.worst["qd"].ratio, rel=0.02)
    assert coarse.suggested_rate == 500.0
    lines = controller.warning_lines("urscript", coarse)
    assert "acceleration" in lines[0] and lines[-1].endswith("--rate 500 keeps every ratio <= 1")


def test_reverification_fails_on_a_trajectory_beyond_a_limit(problem, tmp_path):
    fast = tuple(v / 1.3 for v in X)  # speeds x 1.3, accelerations x 1.69: above qdd_max = 1.5
    rv = controller.export(problem, fast, "stream", tmp_path / "s.csv", rate=250).reverification
    assert not rv.ok and rv.worst["qdd"].ratio > 1 and rv.suggested_rate is None
    assert "planned motion itself exceeds" in rv.note
    ros = controller.export(problem, fast, "ros2", tmp_path / "g.yaml").reverification
    assert not ros.ok and ros.worst["qdd"].ratio > 1


def test_check_motion_against_a_cosine():
    # q = A (1 - cos(w t)) over one period, at rest before and after: max |qd| = A w, max |qdd| = A w^2
    # (finite differences at ~1 ms: within 1e-3 relative); the second joint has no acceleration limit
    from tetraj.controller.reverify import check_motion

    A, w, N = 0.5, 2.0, 3142
    T = 2 * math.pi / w / N
    t = np.arange(N + 1) * T
    q = np.column_stack([A * (1 - np.cos(w * t)), 0.1 * t])
    worst = check_motion(q, T, {"qd": np.array([1.0, 1.0]), "qdd": np.array([4.0, math.inf])}, ["a", "b"])
    assert worst["qd"].ratio == pytest.approx(A * w / 1.0, rel=1e-3) and worst["qd"].joint == "a"
    assert worst["qdd"].ratio == pytest.approx(A * w * w / 4.0, rel=1e-3) and worst["qdd"].joint == "a"
    assert worst["qdd"].t == pytest.approx(0.0, abs=2 * T) or worst["qdd"].t == pytest.approx(
        N * T / 2, abs=2 * T
    )


def test_linear_motion_interpolates():
    from tetraj.controller.reverify import linear_motion

    q = np.array([[0.0, 1.0], [4.0, 1.0], [4.0, -3.0]])
    np.testing.assert_array_equal(linear_motion(q, 4)[:, 0], [0.0, 1.0, 2.0, 3.0, 4.0, 4.0, 4.0, 4.0, 4.0])
    np.testing.assert_array_equal(linear_motion(q, 4)[:, 1], [1.0] * 5 + [0.0, -1.0, -2.0, -3.0])


def test_quintic_motion_matches_a_quintic():
    from tetraj.controller.reverify import quintic_motion

    # a quintic polynomial is reproduced exactly by its Hermite interpolation
    c = np.array([0.3, -1.0, 0.5, 2.0, -1.5, 0.25])
    t = np.array([0.0, 0.4, 1.0])
    p = np.polynomial.Polynomial(c)
    q, qd, qdd = (np.array([f(t)]).T for f in (p, p.deriv(), p.deriv(2)))
    out = quintic_motion(t, q, qd, qdd, 0.01)
    grid = np.arange(101) * 0.01
    np.testing.assert_allclose(out[:, 0], p(grid), atol=1e-12)


@pytest.mark.parametrize(
    ("kwargs", "words"),
    [
        ({"fmt": "csv"}, ["--format", "unknown format 'csv'", "ros2, ros2-bag, urscript, stream"]),
        ({"fmt": "stream", "rate": 0}, ["--rate", "0 < rate"]),
        ({"fmt": "stream", "rate": -5.0}, ["--rate", "got -5.0"]),
        ({"fmt": "stream", "rate": math.nan}, ["--rate"]),
        ({"fmt": "stream", "rate": "fast"}, ["--rate", "'fast'"]),
        ({"fmt": "urscript", "controller_rate": 250}, ["--controller-rate", "125 (CB3) or 500 (e-Series)"]),
        ({"fmt": "urscript", "rate": 300}, ["--rate", "300 Hz does not divide", "500"]),
        ({"fmt": "urscript", "gain": 50}, ["--gain", "100 <= value <= 2000", "50"]),
        ({"fmt": "urscript", "lookahead_time": 0.5}, ["--lookahead-time", "0.5"]),
        ({"fmt": "urscript", "digital_output": 9}, ["--digital-output", "0 ... 7", "9"]),
    ],
)
def test_bad_options_name_the_option(kwargs, words):
    with pytest.raises(ValueError) as e:
        controller.resolve_options(**kwargs)
    assert isinstance(e.value, tetraj.InputError)
    for w in words:
        assert w in str(e.value)


def test_missing_rosbags_names_the_extra(problem, tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "rosbags", None)
    monkeypatch.setitem(sys.modules, "rosbags.rosbag2", None)
    with pytest.raises(
        tetraj.InputError,
        match=r"ros2-bag: needs the optional package rosbags \(pip install '.*\[ros2\]'\)",
    ):
        controller.export(problem, X, "ros2-bag", tmp_path / "bag")
    assert list(tmp_path.iterdir()) == []


def test_joint_names_key(paper_config):
    paper_config["robot"]["joint_names"] = ["a1", "a2", "a3", "a4", "a5", "a6"]
    assert controller.joint_names(tetraj.Problem(paper_config)) == ["a1", "a2", "a3", "a4", "a5", "a6"]
    paper_config["robot"]["joint_names"] = ["a1", "a1", "a3", "a4", "a5", "a6"]
    with pytest.raises(tetraj.ConfigError, match="robot.joint_names: expected a list of 6 distinct"):
        tetraj.Problem(paper_config)


def test_urdf_joint_names_and_a_mismatch(repo_root):
    ur5 = tetraj.load(repo_root / "examples" / "ur5_surface.toml")
    names = controller.joint_names(ur5)
    assert names == [
        "shoulder_pan_joint",
        "shoulder_lift_joint",
        "elbow_joint",
        "wrist_1_joint",
        "wrist_2_joint",
        "wrist_3_joint",
    ]
    swapped = [names[1], names[0], *names[2:]]
    bad = tetraj.load(repo_root / "examples" / "ur5_surface.toml", {"robot.joint_names": swapped})
    with pytest.raises(tetraj.InputError, match="robot.joint_names: .* do not match the URDF's joints"):
        controller.joint_names(bad)


def test_atomic_writes_leave_nothing_on_failure(problem, tmp_path, monkeypatch):
    from tetraj.controller import stream

    target = tmp_path / "s.csv"
    target.write_text("old\n")

    def boom(*a, **k):
        raise RuntimeError("boom")

    monkeypatch.setattr(stream.np, "savetxt", boom)
    with pytest.raises(RuntimeError):
        controller.export(problem, X, "stream", target)
    assert target.read_text() == "old\n" and [p.name for p in tmp_path.iterdir()] == ["s.csv"]


def test_bag_replaces_an_old_bag(problem, tmp_path):
    bag = tmp_path / "bag"
    controller.export(problem, X, "ros2-bag", bag, rate=10)
    controller.export(problem, X, "ros2-bag", bag, rate=20)
    assert [p.name for p in tmp_path.iterdir()] == ["bag"]
    assert len(list(bag.iterdir())) == 2


def test_ros2_rate_too_coarse_for_the_corners_is_reported_with_a_rate_that_does(repo_root, tmp_path):
    # G2 corners and a jerk limit of 6 rad/s^3: the plan keeps its jerk at 0.94 of the limit (dense
    # direct verification), but the controller's quintic spline through 50 Hz points overshoots it on
    # the corners; 100 Hz points keep it below
    smooth = tetraj.load(repo_root / "examples" / "smooth_corners.toml")
    x = [1.02 * v for v in (9.9178, 7.5916, 0.7979)]
    assert float(np.max(smooth.verify(*x).ratio["qddd"])) < 0.95
    coarse = controller.export(smooth, x, "ros2", tmp_path / "a.yaml", rate=50).reverification
    assert set(coarse.worst) == {"qd", "qdd", "qddd"}
    assert coarse.worst["qddd"].ratio > 1 and coarse.worst["qdd"].ratio < 1 and coarse.worst["qd"].ratio < 1
    assert coarse.suggested_rate == 100.0
    assert controller.export(smooth, x, "ros2", tmp_path / "b.yaml", rate=100).reverification.ok
    linear = controller.export(smooth, x, "stream", tmp_path / "s.csv", rate=250).reverification
    assert linear.ok and linear.worst["qddd"].ratio < 0.95


@pytest.mark.parametrize("v", [1e-05, -3e-20, 1e300, 0.1, -0.0, 5e-324, 2.5e16, 1.0 / 3.0])
def test_yaml_floats_read_back_exactly(v):
    from tetraj.controller.ros2 import yaml_float

    got = yaml.safe_load(f"a: [{yaml_float(v)}]")["a"][0]
    assert isinstance(got, float) and got == v and math.copysign(1.0, got) == math.copysign(1.0, v)
