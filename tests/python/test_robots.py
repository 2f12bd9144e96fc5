"""Robots from a datasheet (docs/robots.md): ``tetraj fk``, ``check --robot``, the automatic IK branch
and the KUKA KR 6 R900 example, each against an independent numpy modified-D-H product (Craig)."""

from __future__ import annotations

import copy
import csv
import json
import math
import sys

import numpy as np
import pytest
import tetraj
from tetraj.config import ConfigError, load_toml

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

from conftest import REPO_ROOT

KUKA = REPO_ROOT / "examples" / "kuka_kr6_r900.toml"


def _raw() -> dict:
    with KUKA.open("rb") as f:
        return tomllib.load(f)


def _rx(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1.0]])


def _rz(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])


def _tr(x=0.0, y=0.0, z=0.0):
    T = np.eye(4)
    T[:3, 3] = [x, y, z]
    return T


def _rpy(r, p, y):
    return (_rz(y) @ _rz(0) @ np.array(_ry(p)) @ _rx(r))[:3, :3]


def _ry(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s, 0], [0, 1, 0, 0], [-s, 0, c, 0], [0, 0, 0, 1.0]])


def numpy_frames(raw: dict, q_rad) -> list[np.ndarray]:
    """Frames 0..6 and the tool of the example's robot: T_i = T_{i-1} Rx(alpha) Tx(a) Rz(q + off) Tz(d),
    from the TOML's rows in degrees converted here."""
    T, out = np.eye(4), [np.eye(4)]
    for (alpha, a, d, off), qi in zip(raw["robot"]["dh_deg"], q_rad):
        T = T @ _rx(math.radians(alpha)) @ _tr(x=a) @ _rz(qi + math.radians(off)) @ _tr(z=d)
        out.append(T)
    tool = np.eye(4)
    tool[:3, :3] = _rpy(*np.radians(raw["robot"]["tool"]["rpy_deg"]))
    tool[:3, 3] = raw["robot"]["tool"]["xyz"]
    out.append(T @ tool)
    return out


CONFIGS_DEG = [
    [0.0] * 6,
    [0.0, -90.0, 90.0, 0.0, 90.0, 0.0],
    [30.0, -60.0, 100.0, 45.0, -30.0, 120.0],
    [-150.0, 20.0, -100.0, -170.0, 110.0, -300.0],
]


@pytest.mark.parametrize("q_deg", CONFIGS_DEG)
def test_fk_prints_the_numpy_dh_pose(run_cli, q_deg):
    r = run_cli("fk", KUKA, *map(str, q_deg), "--deg")
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    T = numpy_frames(_raw(), np.radians(q_deg))[-1]
    pos = [float(x) for x in lines[1].split("(")[1].split(")")[0].split(",")]
    np.testing.assert_allclose(pos, T[:3, 3], atol=2e-6)
    R = np.array([[float(x) for x in line.strip(" []").split(",")] for line in lines[3:6]])
    np.testing.assert_allclose(R, T[:3, :3], atol=2e-6)
    rpy = [float(x) for x in lines[6].split("(")[1].split(")")[0].split(",")]
    np.testing.assert_allclose(_rpy(*rpy), T[:3, :3], atol=1e-5)
    w, x, y, z = (float(v) for v in lines[7].split("(")[-1].rstrip(")").split(","))
    Rq = np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )
    np.testing.assert_allclose(Rq, T[:3, :3], atol=1e-5)


def test_fk_with_the_wrong_joint_count_names_the_argument(run_cli):
    r = run_cli("fk", KUKA, "0", "1", "--deg")
    assert r.returncode == 2
    assert r.stderr.strip() == "tetraj: error: Q: expected 6 values (one per joint), got 2"


def test_fk_in_radians_is_the_same_pose(run_cli):
    q = [0.3, -1.2, 1.9, 0.4, -0.7, 2.0]
    r = run_cli("fk", KUKA, *map(str, q))
    assert r.returncode == 0, r.stderr
    pos = [float(v) for v in r.stdout.splitlines()[1].split("(")[1].split(")")[0].split(",")]
    np.testing.assert_allclose(pos, numpy_frames(_raw(), q)[-1][:3, 3], atol=2e-6)


def test_datasheet_reach_is_901_mm():
    """The wrist centre (frame 5's origin) of the stretched arm is 901.5 mm from A1's axis: the
    datasheet's maximum reach, 901 mm."""
    # stretched: the wrist centre on the upper arm's line (A3 > 0 turns the 35 mm offset down into it)
    a3 = math.degrees(math.atan2(0.035, 0.420))
    frames = numpy_frames(_raw(), np.radians([0, 0, a3, 0, 0, 0]))
    wrist = frames[5][:3, 3]
    assert wrist[2] == pytest.approx(0.400, abs=1e-12)  # at A2's height: on the upper arm's line
    assert math.hypot(wrist[0], wrist[1]) == pytest.approx(
        0.025 + 0.455 + math.hypot(0.420, 0.035), abs=1e-12
    )
    assert math.hypot(wrist[0], wrist[1]) == pytest.approx(0.901, abs=0.001)


@pytest.mark.parametrize("q_deg", CONFIGS_DEG[:3])
def test_drawn_frames_are_the_numpy_frames(q_deg):
    from tetraj.robot_view import draw_robot, load_robot

    robot = load_robot(KUKA)
    fig = draw_robot(robot, np.radians(q_deg))
    ax = fig.axes[0]
    links = next(line for line in ax.get_lines() if line.get_gid() == "links")
    drawn = np.array(links.get_data_3d()).T
    frames = numpy_frames(_raw(), np.radians(q_deg))
    np.testing.assert_allclose(drawn, [T[:3, 3] for T in frames], atol=1e-9)
    # each frame's three axes start at its origin, along its x, y, z columns, in red, green, blue
    for i, T in enumerate(frames):
        name = "tool" if i == len(frames) - 1 else str(i)
        axes = [line for line in ax.get_lines() if line.get_gid() == f"frame {name}"]
        assert [line.get_color() for line in axes] == ["red", "green", "blue"]
        for k, line in enumerate(axes):
            start, end = np.array(line.get_data_3d()).T
            np.testing.assert_allclose(start, T[:3, 3], atol=1e-9)
            direction = (end - start) / np.linalg.norm(end - start)
            np.testing.assert_allclose(direction, T[:3, k], atol=1e-9)
    assert (ax.get_xlabel(), ax.get_ylabel(), ax.get_zlabel()) == ("x [m]", "y [m]", "z [m]")


def test_check_robot_writes_a_png(run_cli, tmp_path):
    png = tmp_path / "arm.png"
    r = run_cli("check", KUKA, "--robot", "--q", "0", "-90", "90", "0", "90", "0", "--deg", "--png", png)
    assert r.returncode == 0, r.stderr
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert f"wrote {png}" in r.stdout


# ---- the automatic IK branch ----------------------------------------------------------------------


@pytest.fixture(scope="module")
def kuka():
    return tetraj.load(KUKA)


def _start_pose(problem):
    sample = problem.path.eval_on(0, 0.0)
    return np.asarray(sample.p), np.asarray(sample.R)


def test_every_branch_reaches_the_start_and_the_chosen_has_the_best_margin(kuka):
    choice = kuka.ik_branch
    assert choice is not None and choice.starts == 216
    p0, R0 = _start_pose(kuka)
    qs = [np.asarray(c.q_start) for c in choice.candidates]
    assert len(qs) >= 2
    for q in qs:  # each is an IK solution of the start pose (numpy FK)
        T = numpy_frames(_raw(), q)[-1]
        np.testing.assert_allclose(T[:3, 3], p0, atol=1e-8)
        np.testing.assert_allclose(T[:3, :3], R0, atol=1e-8)
    for i in range(len(qs)):  # distinct
        for j in range(i):
            assert np.abs(qs[i] - qs[j]).max() > 1e-4
    lo, hi = np.radians(_raw()["robot"]["q_min_deg"]), np.radians(_raw()["robot"]["q_max_deg"])
    q_path = np.asarray(kuka.joint_path.q)
    margin = min((q_path - lo).min(), (hi - q_path).min())
    chosen = choice.candidates[choice.chosen]
    assert chosen.feasible and chosen.rejected == ""
    assert chosen.margin == pytest.approx(margin, abs=1e-12)
    np.testing.assert_array_equal(np.asarray(kuka.joint_path.q_start), np.asarray(chosen.q_start))
    tol = kuka.config["ik"]["ill_conditioned_tol"]
    assert chosen.min_sigma == pytest.approx(float(np.min(kuka.joint_path.sigma_min)), abs=0)
    for i, c in enumerate(choice.candidates):
        if i != choice.chosen and c.feasible:  # well-conditioned first, then the larger margin
            if c.min_sigma < tol <= chosen.min_sigma:
                assert c.rejected.startswith("passes near a singularity")
            else:
                assert c.margin <= chosen.margin and c.rejected.startswith("smaller joint-limit margin")
        elif not c.feasible:
            assert c.rejected and math.isnan(c.margin)


def test_branch_choice_does_not_depend_on_the_thread_count():
    one = tetraj.load(KUKA, overrides=["ik.threads=1"])
    two = tetraj.load(KUKA, overrides=["ik.threads=2"])
    a, b = one.ik_branch, two.ik_branch
    assert a.chosen == b.chosen and len(a.candidates) == len(b.candidates)
    for x, y in zip(a.candidates, b.candidates):
        np.testing.assert_array_equal(np.asarray(x.q_start), np.asarray(y.q_start))
        assert x.rejected == y.rejected and (x.margin == y.margin or math.isnan(x.margin))
    np.testing.assert_array_equal(np.asarray(one.joint_path.q), np.asarray(two.joint_path.q))


def _elbow_up(q) -> bool:
    """Elbow above the shoulder-wrist line along base z (numpy frames 2, 3, 5)."""
    f = numpy_frames(_raw(), q)
    o2, o3, o5 = f[2][:3, 3], f[3][:3, 3], f[5][:3, 3]
    d, e = o5 - o2, o3 - o2
    return float((e - e.dot(d) / d.dot(d) * d)[2]) > 0


def test_named_preference_elbow_up():
    p = tetraj.load(KUKA, overrides=['ik.branch="elbow_up"'])
    c = p.ik_branch.candidates[p.ik_branch.chosen]
    assert c.elbow_up and _elbow_up(np.asarray(c.q_start))
    for other in p.ik_branch.candidates:  # the core's labels are the numpy frames' geometry
        assert other.elbow_up == _elbow_up(np.asarray(other.q_start))


def test_named_preference_without_a_feasible_branch_lists_why():
    """On this seam every elbow-down branch leaves A2's range (+45/-190 deg): refused, each reason given."""
    with pytest.raises(tetraj.PathError) as info:
        tetraj.load(KUKA, overrides=['ik.branch="elbow_down"'])
    msg = str(info.value)
    assert "is feasible and elbow_down" in msg
    for part in msg.split("; branch ")[1:]:
        assert ("(elbow up" in part and part.endswith("not elbow_down")) or "leaves its limits" in part


def test_branch_with_a_seed_is_refused():
    cfg = load_toml(KUKA)
    cfg["ik"] = {"seed_deg": [0, -90, 90, 0, 90, 0], "branch": "elbow_up"}
    with pytest.raises(ConfigError) as info:
        tetraj.Problem(cfg)
    assert str(info.value).startswith('ik.branch: expected "auto" with a seed given')


def test_joint_limit_on_every_branch_names_the_joint():
    cfg = load_toml(KUKA)
    cfg["robot"]["q_max_deg"] = [170.0, 45.0, 156.0, 185.0, 1.0, 350.0]  # A5 <= 1 deg: the seam needs ~90
    cfg["robot"]["q_min_deg"] = [-170.0, -190.0, -120.0, -185.0, -1.0, -350.0]
    with pytest.raises(tetraj.PathError) as info:
        tetraj.Problem(copy.deepcopy(cfg))
    msg = str(info.value)
    assert msg.startswith("no IK branch at the start of the path from 216 starts")
    assert "joint 5 position q=" in msg and "configuration q=" in msg
    # the error's s, segment and joint: those of the branch that got farthest, a joint limit too
    e = info.value
    assert e.joint >= 0 and f"joint {e.joint + 1} position q=" in msg and f"at s={e.s:.8g} m" in msg


# ---- the example: planned with defaults, the TCP speed constant over the uniform section ----------


def test_example_plans_at_constant_tcp_speed(run_cli, tmp_path):
    r = run_cli("plan", KUKA, "--out", tmp_path, "--no-plots", timeout=600)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "IK branch (auto, no ik.seed):" in r.stdout
    doc = json.loads((tmp_path / "result.json").read_text())
    with (tmp_path / "trajectory.csv").open() as f:
        rows = list(csv.DictReader(f))
    t = np.array([float(row["t"]) for row in rows])
    q = np.array([[float(row[f"q{j}"]) for j in range(1, 7)] for row in rows])
    on_seam = np.array([row["seam"] == "1" for row in rows])
    raw = _raw()
    p = np.array([numpy_frames(raw, qi)[-1][:3, 3] for qi in q])
    speed = np.linalg.norm(p[2:] - p[:-2], axis=1) / (t[2:] - t[:-2])  # central differences
    seam = on_seam[1:-1] & on_seam[:-2] & on_seam[2:]  # every sample of the seam (both neighbours on it)
    assert seam.sum() > 0.9 * on_seam.sum() > 1000
    assert doc["seam"]["share"] > 1 - 1e-9  # mode.uniform = "seam": the whole seam at the speed
    v = raw["mode"]["cruise_speed"]
    assert np.abs(speed[seam] / v - 1).max() < 1e-3
