"""A 5 m seam at 1 mm/s ... 1 m/s with every key but the speed at its default (issue 26: "a user asking
for 1 mm/s ... 1 m/s on a 5 m seam is not refused by a default"). The KUKA KR 6 R900 of the examples
grinds a serpentine of 12 passes of 0.4 m (5.02 m) in mode seam with 5 cm leads.

Oracles: a vectorised numpy D-H product of the exported q (checked against oracles.dh_fk), the file
read back by numpy.load, the sample grid t_k = k / rate plus t_f (Problem.sample's rule, docs/modes.md).

The full 0.001 m/s export at the default 1 kHz is ~5.1 M samples, 1.4 GB and ~25 s here (measured
4.7 us per sample written): the 0.001 m/s plan is planned and its sample count checked without writing
it; the export tested at the default rate is the 0.02 m/s plan's (0.26 M samples, 68 MB, ~1.2 s to
write; the 0.01 m/s one, 0.51 M samples, took ~6 s with the checks)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import tetraj
from oracles import RobotData, dh_fk, rpy
from tetraj import _core
from tetraj.config import load_toml
from tetraj.export import stream_trajectory

REPO = Path(__file__).resolve().parents[2]
KUKA = REPO / "examples" / "kuka_kr6_r900.toml"
RATE = 1000.0  # output.rate's default [Hz]


def _serpentine() -> list[list[float]]:
    """12 passes of 0.4 m along y, 3 cm apart in x, on the table z = 0.1 m."""
    points = []
    for i in range(12):
        x, ys = 0.45 + 0.03 * i, (-0.2, 0.2) if i % 2 == 0 else (0.2, -0.2)
        points += [[x, ys[0], 0.10], [x, ys[1], 0.10]]
    return points


def _problem(v: float) -> tetraj.Problem:
    """The KUKA example's robot; the 5 m seam in mode seam at speed v; every other key at its default."""
    cfg = load_toml(KUKA)
    cfg["path"] = {
        "type": "waypoints",
        "points": _serpentine(),
        "blend_radius": 0.012,
        "closed": False,
        "lead_in": 0.05,
        "lead_out": 0.05,
        "orientation": cfg["path"]["orientation"],
    }
    cfg["mode"] = {"uniform": "seam", "cruise_speed": v}
    return tetraj.Problem.from_config(cfg)


def _fk_positions(problem: tetraj.Problem, q: np.ndarray) -> np.ndarray:
    """Tool positions of many configurations: T = prod RotX(alpha) TransX(a) RotZ(q + off) TransZ(d)
    times the tool, with the rotation held as its three columns (each (n, 3)) to keep it vectorised."""
    robot = problem.config["robot"]
    n = len(q)
    cols = [np.tile(e, (n, 1)) for e in np.eye(3)]
    p = np.zeros((n, 3))
    for (alpha, a, d, off), qi in zip(robot["dh"], q.T):
        ca, sa = math.cos(alpha), math.sin(alpha)
        p = p + a * cols[0]  # TransX(a), then RotX(alpha) on columns 1, 2
        cols = [cols[0], ca * cols[1] + sa * cols[2], -sa * cols[1] + ca * cols[2]]
        c, s = np.cos(qi + off)[:, None], np.sin(qi + off)[:, None]
        cols = [c * cols[0] + s * cols[1], -s * cols[0] + c * cols[1], cols[2]]  # RotZ(q + off)
        p = p + d * cols[2]  # TransZ(d)
    tool = np.asarray(robot["tool"]["xyz"], dtype=float)
    return p + tool[0] * cols[0] + tool[1] * cols[1] + tool[2] * cols[2]


def test_a_5_m_seam_at_1_mm_per_s_plans_with_the_default_box():
    problem = _problem(0.001)
    assert problem.path.seam_end - problem.path.seam_begin > 5.0
    result = problem.optimize()
    assert result.feasible and result.verification.sd_max == pytest.approx(0.001, rel=1e-12)
    w = problem.seam_dict(*result.x)
    assert w["share"] == pytest.approx(1.0, abs=1e-12) and w["speed"] == pytest.approx(0.001, rel=1e-12)
    # the default output.rate samples it: t_k = k / rate, plus t_f off that grid
    t_f = result.x[0]
    samples = math.floor(t_f * RATE) + 1 + (t_f * RATE % 1 > 1e-9)
    assert problem.output_rate == RATE and samples > 5_000_000
    assert _core.trajectory_samples(t_f, 1 / RATE, "output.rate", _core.MAX_EXPORT_SAMPLES) == samples


@pytest.mark.parametrize("v", [0.02])
def test_the_5_m_seam_exports_at_the_default_rate_at_constant_speed(v, tmp_path):
    """The streamed .npz at 1 kHz: every sample on the grid, the TCP speed of an independent FK of q
    v within 0.1 % at every seam row, the seam column from s_seam_begin to s_seam_end."""
    problem = _problem(v)
    result = problem.optimize()
    assert result.feasible
    f = stream_trajectory(problem, result.x, tmp_path / "trajectory.npz")
    with np.load(f) as z:
        columns, rows = list(z["columns"]), z["trajectory"]
    t_f = result.x[0]
    k = math.floor(t_f * RATE)
    assert rows.shape == (k + 1 + (t_f * RATE - k > 1e-9), len(columns))
    t = rows[:, columns.index("t")]
    np.testing.assert_allclose(t[:-1], np.arange(k + 1) / RATE, rtol=0, atol=1e-9)
    assert t[-1] == t_f
    q = rows[:, columns.index("q1") : columns.index("q6") + 1]
    robot = problem.config["robot"]
    oracle = RobotData(
        robot["dh"], robot["mass"], tool_R=rpy(*robot["tool"]["rpy"]), tool_p=robot["tool"]["xyz"]
    )
    for i in (0, len(q) // 2, len(q) - 1):  # the batched product is the oracle's
        np.testing.assert_allclose(
            _fk_positions(problem, q[i : i + 1])[0], dh_fk(oracle, q[i])[:3, 3], atol=1e-14
        )
    p = _fk_positions(problem, q)
    speed = np.linalg.norm(p[2:] - p[:-2], axis=1) / (t[2:] - t[:-2])
    s, seam = rows[1:-1, columns.index("s")], rows[1:-1, columns.index("seam")] == 1.0
    assert np.array_equal(seam, (s >= problem.path.seam_begin) & (s <= problem.path.seam_end))
    assert seam.sum() > 0.95 * len(s)
    np.testing.assert_allclose(speed[seam], v, rtol=1e-3)


def test_1_m_per_s_on_the_5_m_seam_is_an_honest_infeasible_with_what_would_work():
    """Beyond the robot's limits, not refused by a default box: planned, infeasible, and the fastest
    feasible cruise speed plans feasibly (1 % beyond it does not)."""
    problem = _problem(1.0)
    assert problem.pso_settings()["t_max"] == 20.0  # 2 s_e / (v (1 + c)) < 20 s: the paper's default
    result = problem.optimize()
    assert not result.feasible and result.verification.sd_max == pytest.approx(1.0, rel=1e-12)
    found = problem.feasible_limits()
    v = found["cruise_speed"]
    assert 0.01 < v < 1.0
    at = _problem(v).optimize()
    assert at.feasible
    assert not _problem(1.01 * v).optimize().feasible
    assert problem.seam_dict(*at.x)["share"] == pytest.approx(1.0, abs=1e-12)
