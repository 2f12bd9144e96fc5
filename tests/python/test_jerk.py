"""The optional joint jerk limit (robot.jerk_max): configuration, the 4th quantity "qddd" of the
evaluation, its accuracy against independent finite differences, a binding limit in the optimiser,
and the CLI / CSV / JSON / plot outputs."""

from __future__ import annotations

import csv
import json
import math

import numpy as np
import pytest
import tetraj
from tetraj import _core
from tetraj.config import ConfigError, apply_overrides, load_toml, resolve
from tetraj.export import trajectory_columns, write_trajectory_csv

JERK = 5.0  # [rad/s^3]: below the ~8.9 rad/s^3 peak at the paper's timing, so it binds there


def jerk_config(paper_config, value):
    cfg = dict(paper_config)
    cfg["robot"] = dict(paper_config["robot"], jerk_max=value)
    return cfg


@pytest.fixture(scope="module")
def jerk_paper(paper_toml):
    """The paper's problem with a jerk limit on every joint but joint 4 (which does not move)."""
    cfg = jerk_config(load_toml(paper_toml), [JERK, JERK, JERK, math.inf, JERK, JERK])
    return tetraj.Problem(cfg)


# ---- configuration -------------------------------------------------------------------------


def test_jerk_limit_defaults_to_none(paper_config, paper):
    assert resolve(paper_config)["robot"]["jerk_max"] is None
    assert paper.quantities == ("tau", "qd", "qdd")
    assert not paper.has_jerk_limit
    assert "qddd" not in paper.limits
    assert np.all(np.isinf(paper.robot.jerk_max()))


def test_scalar_jerk_limit_is_broadcast(paper_config):
    robot = resolve(jerk_config(paper_config, 20.0))["robot"]
    assert robot["jerk_max"] == [20.0] * 6
    p = tetraj.Problem(jerk_config(paper_config, 20.0))
    assert p.quantities == ("tau", "qd", "qdd", "qddd")
    np.testing.assert_array_equal(p.limits["qddd"], [20.0] * 6)
    np.testing.assert_array_equal(np.asarray(p.core.limits)[18:], [20.0] * 6)


@pytest.mark.parametrize(
    "value, match",
    [
        ([1.0, 2.0], r"^robot\.jerk_max: expected 6 numbers"),
        ("fast", r"^robot\.jerk_max: expected"),
        (float("nan"), r"^robot\.jerk_max: expected"),
    ],
)
def test_bad_jerk_limits_name_the_key(paper_config, value, match):
    with pytest.raises(ConfigError, match=match):
        resolve(jerk_config(paper_config, value))


def test_core_refuses_bad_jerk_limits(paper):
    spec = paper.robot.spec
    joints = list(spec.joints)
    for bad in (0.0, -1.0, float("nan")):
        joints[4] = _core.JointLimits(qd_max=1.0, qdd_max=1.0, tau_max=1.0, jerk_max=bad)
        spec.joints = joints
        with pytest.raises(ValueError, match=r"joints\[4\]\.jerk_max: expected > 0 \[rad/s\^3\]"):
            _core.RobotModel(spec)
    # RobotModel.spec is a copy: editing it left the shared (immutable) model alone
    assert list(paper.robot.tau_max()) == [10.0, 65.0, 45.0, 25.0, 10.0, 5.0]
    assert paper.robot.spec.joints[4].tau_max == 10.0


def test_urdf_robot_takes_a_jerk_limit(repo_root):
    cfg = {
        "robot": {
            "urdf": str(repo_root / "tests" / "data" / "arm3.urdf"),
            "base_link": "base_link",
            "tip_link": "tool_link",
            "qdd_max": 4.0,
            "jerk_max": 30.0,
        },
        "path": {"corners": [[0.2, 0, 0.3], [0.3, 0, 0.3], [0.3, 0.1, 0.3]], "corner_radius": 0.02},
        "ik": {"seed": [0.0, 0.0, 0.0]},
    }
    robot = resolve(cfg)["robot"]
    assert robot["jerk_max"] == [30.0] * 3
    model = tetraj.config.build_robot(robot)
    np.testing.assert_array_equal(model.jerk_max(), [30.0] * 3)
    assert model.has_jerk_limit


# ---- accuracy ------------------------------------------------------------------------------


def test_grid_jerk_matches_finite_differences_of_ik(paper):
    """g''' on the grid against a central difference of g'' from IK solutions at s +- delta."""
    jp = paper.joint_path
    s, seg, q, d3 = (np.asarray(a) for a in (jp.s, jp.segment, jp.q, jp.dddq))
    bounds = list(paper.path.boundaries)
    solver = _core.RobotSolver(paper.robot)
    scale = np.abs(d3).max()
    assert scale > 1.0

    def ddq(k, x, seed):
        ps = paper.path.eval_on(int(k), float(x))
        ik = _core.solve_ik(solver, _core.Pose(R=ps.R, p=ps.p), seed)
        assert ik.converged
        return np.asarray(_core.joint_derivatives(solver, ik.q, ps)[1])

    delta, checked = 2e-4, 0
    for i in range(0, len(s), 11):
        k = seg[i]
        if s[i] - delta < bounds[k] or s[i] + delta > bounds[k + 1]:
            continue
        fd = (ddq(k, s[i] + delta, q[i]) - ddq(k, s[i] - delta, q[i])) / (2 * delta)
        np.testing.assert_allclose(d3[i], fd, rtol=0, atol=1e-4 * scale)
        checked += 1
    assert checked > 50


def test_grid_jerk_of_joint_1_matches_the_closed_form_on_lines(paper):
    """The paper's robot has a spherical wrist at the tool point and no shoulder offset, so
    q1 = atan2(y, x) of the tool point (checked). On a line p = p0 + u s (u constant): with
    c = x u_y - y u_x (constant), w = x u_x + y u_y, r2 = x^2 + y^2: dq1/ds = c / r2,
    d2q1/ds2 = -2 c w / r2^2, d3q1/ds3 = -2 c (|u|^2 r2 - 4 w^2) / r2^3."""
    jp = paper.joint_path
    s, seg, q, d3 = (np.asarray(a) for a in (jp.s, jp.segment, jp.q, jp.dddq))
    samples = [paper.path.eval_on(int(k), float(x)) for k, x in zip(seg, s)]
    P = np.array([ps.p for ps in samples])
    U = np.array([ps.dp for ps in samples])
    np.testing.assert_allclose(q[:, 0], np.arctan2(P[:, 1], P[:, 0]), rtol=0, atol=1e-9)
    lines = [k for k in range(paper.path.num_segments) if paper.path.segment(k).kind() == "line"]
    assert len(lines) == 4
    for k in lines:
        m = seg == k
        x, y, ux, uy = P[m, 0], P[m, 1], U[m, 0], U[m, 1]
        c, w, r2 = x * uy - y * ux, x * ux + y * uy, x * x + y * y
        closed = -2 * c * ((ux * ux + uy * uy) * r2 - 4 * w * w) / r2**3
        assert np.abs(closed).max() > 10.0
        np.testing.assert_allclose(d3[m, 0], closed, rtol=0, atol=1e-7 * np.abs(closed).max())


def test_trajectory_jerk_matches_time_difference_of_direct_qdd(paper, paper_x):
    dt = 1e-3
    tr = paper.sample(*paper_x, dt=dt, mode="direct")
    T = np.asarray(paper.profile(*paper_x).switching_times)
    fd = (tr.qdd[2:] - tr.qdd[:-2]) / (2 * dt)
    same_segment = tr.segment[:-2] == tr.segment[2:]
    straddles = np.any((T[None, :] > tr.t[:-2, None]) & (T[None, :] < tr.t[2:, None]), axis=1)
    ok = same_segment & ~straddles
    assert ok.mean() > 0.9
    scale = np.abs(tr.qddd).max()
    np.testing.assert_allclose(tr.qddd[1:-1][ok], fd[ok], rtol=0, atol=1e-4 * scale)


def test_evaluation_has_the_jerk_and_bounds_dense_samples(jerk_paper, paper_x):
    dense = jerk_paper.sample(*paper_x, dt=paper_x[0] / 100000, mode="structured")
    for mode in ("structured", "direct"):
        ev = jerk_paper.evaluate(*paper_x, mode=mode)
        assert ev.quantities == ("tau", "qd", "qdd", "qddd")
        assert ev.h.shape == (24,)
        peak = np.abs(dense.qddd).max(axis=0)
        for j in (0, 1, 2, 4, 5):
            assert peak[j] * (1 - 1e-5) <= ev.max_abs["qddd"][j] <= peak[j] * (1 + 1e-3)
            assert ev.ratio["qddd"][j] == pytest.approx(ev.max_abs["qddd"][j] / JERK, rel=1e-15)
        assert ev.ratio["qddd"][3] == 0.0  # no limit on joint 4
        assert ev.limits["qddd"][3] == math.inf
    # the limit binds at the paper's timing
    assert not ev.feasible
    assert any(b.quantity == "qddd" for b in ev.violations())


def test_no_jerk_limit_leaves_the_other_quantities_unchanged(paper, jerk_paper, paper_x):
    a = paper.evaluate(*paper_x)
    b = jerk_paper.evaluate(*paper_x)
    assert set(a.max_abs) == {"tau", "qd", "qdd"}
    assert b.J == pytest.approx(a.J, rel=1e-14)
    for q in ("tau", "qd", "qdd"):
        np.testing.assert_allclose(b.max_abs[q], a.max_abs[q], rtol=1e-13, atol=1e-12)


def test_binding_jerk_limit_slows_the_optimum(paper_config):
    small = dict(swarm_size=24, iterations=40, seed=5)
    free = tetraj.Problem(paper_config).optimize(**small)
    assert free.feasible
    x = free.x
    tr = tetraj.Problem(paper_config).sample(*x, dt=x[0] / 20000, mode="structured")
    limit = 0.5 * float(np.abs(tr.qddd).max())
    limited = tetraj.Problem(jerk_config(paper_config, limit))
    res = limited.optimize(**small)
    assert res.feasible
    v = res.verification
    assert max(v.ratio["qddd"]) <= 1.0
    assert max(v.ratio["qddd"]) > 0.9  # it binds
    assert res.t_f > free.t_f * 1.05
    dense = limited.sample(*res.x, dt=res.x[0] / 20000, mode="structured")
    assert np.abs(dense.qddd).max() <= limit * (1 + 1e-6)


# ---- outputs -------------------------------------------------------------------------------


def test_csv_has_jerk_columns_only_when_asked(paper, paper_x, tmp_path):
    tr = paper.sample(*paper_x, dt=0.5, mode="structured")
    plain = write_trajectory_csv(tr, tmp_path / "a.csv", 6)
    with_jerk = write_trajectory_csv(tr, tmp_path / "b.csv", 6, jerk=True)
    head_a = plain.read_text().splitlines()[0].split(",")
    head_b = with_jerk.read_text().splitlines()[0].split(",")
    assert head_a == trajectory_columns(6)
    assert head_b == head_a + [f"qddd{j + 1}" for j in range(6)]
    rows = list(csv.reader(with_jerk.read_text().splitlines()[1:]))
    np.testing.assert_allclose(np.array(rows, dtype=float)[:, -6:], tr.qddd, rtol=1e-11, atol=1e-12)


def table_row(stdout, title, label):
    """The numbers of row ``label`` in the first printed table whose title starts with ``title``."""
    lines = stdout.splitlines()
    start = next(i for i, ln in enumerate(lines) if ln.strip().startswith(title))
    words = label.split()

    def numbers(line):
        rest = line.split()[len(words) :] if line.split()[: len(words)] == words else []
        try:
            return [float(v) for v in rest] or None
        except ValueError:
            return None

    return next(v for v in map(numbers, lines[start:]) if v)


def test_cli_plan_reports_the_jerk(run_cli, paper_toml, tmp_path):
    out = tmp_path / "out"
    run = run_cli(
        "plan",
        paper_toml,
        "--out",
        out,
        "--set",
        "robot.jerk_max=40.0",
        "pso.swarm_size=12",
        "pso.iterations=10",
        timeout=300,
    )
    # exactly the two outcomes of a plan: 0 feasible, 3 infeasible (printed as such); 1 is a crash
    assert run.returncode in (0, 3), run.stderr
    doc = json.loads((out / "result.json").read_text())
    assert doc["feasible"] is (run.returncode == 0)
    assert ("INFEASIBLE: " in run.stderr) is (run.returncode == 3)
    assert "Traceback" not in run.stderr
    # the printed jerk row is the JSON's ratio and maximum of the mean plan, and ratio = max / limit
    ratio = table_row(run.stdout, "Max |value| / limit per joint", "qddd [rad/s^3]")
    np.testing.assert_allclose(ratio, doc["mean"]["ratio"]["qddd"], rtol=0, atol=5.1e-5)
    peak = table_row(run.stdout, "max |value|", "qddd [rad/s^3]")  # the mean's values, under the ratios
    np.testing.assert_allclose(peak, doc["mean"]["max_abs"]["qddd"], rtol=1e-3, atol=1e-9)
    np.testing.assert_allclose(
        doc["mean"]["ratio"]["qddd"], np.array(doc["mean"]["max_abs"]["qddd"]) / 40.0, rtol=1e-12
    )
    verified = table_row(run.stdout, "Verification: max |value| / limit", "qddd [rad/s^3]")
    np.testing.assert_allclose(verified, doc["verification"]["ratio"]["qddd"], rtol=0, atol=5.1e-5)
    # the CSV's jerk columns (1 kHz) reach the reported peak, and not beyond it
    rows = (out / "trajectory.csv").read_text().splitlines()
    header = rows[0].split(",")
    assert header[-7:] == [*(f"qddd{j + 1}" for j in range(6)), "seam"]
    qddd = np.array([r.split(",")[-7:-1] for r in rows[1:]], dtype=float)
    top = np.abs(qddd).max(axis=0)
    reported = np.array(doc["verification"]["max_abs"]["qddd"])
    moving = reported > 1e-6
    assert moving.sum() == 5  # joint 4 does not move
    assert np.all(top[moving] <= reported[moving] * (1 + 1e-6))
    assert np.all(top[moving] >= reported[moving] * 0.99)
    assert any(p.name.startswith("joint_states") for p in out.iterdir())


def test_overrides_set_the_jerk_limit(paper_config):
    cfg = apply_overrides(paper_config, ["robot.jerk_max=12.5"])
    assert resolve(cfg)["robot"]["jerk_max"] == [12.5] * 6


def test_evaluate_timing_keeps_three_quantities(jerk_paper):
    """A timing with piecewise-constant path acceleration has no finite jerk: not checked there."""
    s = np.linspace(0.0, jerk_paper.path_length, 50)
    te = jerk_paper.evaluate_timing(s, np.full(50, 0.05))
    assert set(te.ratio) == {"tau", "qd", "qdd"}
    assert set(te.limits) == {"tau", "qd", "qdd"}
