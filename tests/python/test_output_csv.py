"""The trajectory CSV (``tetraj.export.write_trajectory_csv``, the CLI's ``trajectory.csv``) read back:
every column under a header written out here literally, against the ``Trajectory`` arrays and
against oracles that do not use the writer's code: finite differences over the time column, the
numpy modified-D-H product of the paper's robot, the speed of that product's tool point."""

from __future__ import annotations

import csv

import numpy as np
import oracles as O
import pytest
from tetraj.export import write_trajectory_csv

# The header of a 6-joint file, as a user reads it (docs/configuration.md, the README).
HEADER_6 = (
    ["t", "s", "sd", "sdd"]
    + ["q1", "q2", "q3", "q4", "q5", "q6"]
    + ["qd1", "qd2", "qd3", "qd4", "qd5", "qd6"]
    + ["qdd1", "qdd2", "qdd3", "qdd4", "qdd5", "qdd6"]
    + ["tau1", "tau2", "tau3", "tau4", "tau5", "tau6"]
    + ["x", "y", "z", "speed"]
)
JERK_6 = ["qddd1", "qddd2", "qddd3", "qddd4", "qddd5", "qddd6"]


def read_csv(path):
    with open(path, newline="", encoding="utf-8") as f:
        rows = list(csv.reader(f))
    return rows[0], np.array(rows[1:], dtype=float)


@pytest.fixture(scope="module")
def trajectory(paper):
    """The paper's solution sampled at 1 kHz in direct mode, as ``tetraj plan --out`` writes it."""
    return paper.sample(*O.PAPER_X, dt=1e-3, mode="direct")


@pytest.fixture(scope="module")
def table(trajectory, tmp_path_factory):
    path = tmp_path_factory.mktemp("csv") / "trajectory.csv"
    assert write_trajectory_csv(trajectory, path, 6) == path
    header, data = read_csv(path)
    assert header == HEADER_6
    return {name: data[:, i] for i, name in enumerate(header)}


def joint_block(table, name):
    return np.column_stack([table[f"{name}{j}"] for j in range(1, 7)])


def test_every_column_round_trips(trajectory, table):
    for name in ("t", "s", "sd", "sdd"):
        np.testing.assert_allclose(table[name], getattr(trajectory, name), rtol=1e-11, atol=1e-14)
    for name in ("q", "qd", "qdd", "tau"):
        np.testing.assert_allclose(
            joint_block(table, name), getattr(trajectory, name), rtol=1e-11, atol=1e-14
        )
    xyz = np.column_stack([table["x"], table["y"], table["z"]])
    np.testing.assert_allclose(xyz, trajectory.tool_position, rtol=1e-11, atol=1e-14)
    np.testing.assert_allclose(table["speed"], trajectory.tool_speed, rtol=1e-11, atol=1e-14)


def smooth_interior(trajectory):
    """Samples whose neighbours lie on the same path segment (q-double-dot jumps at boundaries)."""
    seg = np.asarray(trajectory.segment)
    keep = np.zeros(len(seg), dtype=bool)
    keep[2:-2] = (
        (seg[2:-2] == seg[1:-3]) & (seg[2:-2] == seg[3:-1]) & (seg[1:-3] == seg[:-4]) & (seg[3:-1] == seg[4:])
    )
    return keep


def test_rates_are_time_derivatives_of_the_columns_before_them(trajectory, table):
    """sd = ds/dt, sdd = dsd/dt, qd = dq/dt, qdd = dqd/dt by central differences of the file's own
    columns (1 ms steps: truncation ~1e-6 of the peak); a swapped or negated column is off by O(1)."""
    t = table["t"]
    keep = smooth_interior(trajectory)
    assert keep.sum() > 0.95 * len(t)
    pairs = [(table["s"], table["sd"]), (table["sd"], table["sdd"])]
    pairs += [(joint_block(table, a), joint_block(table, b)) for a, b in (("q", "qd"), ("qd", "qdd"))]
    for y, dy in pairs:
        fd = np.gradient(y, t, axis=0)
        scale = np.abs(dy).max()
        assert scale > 0.05
        np.testing.assert_allclose(fd[keep], dy[keep], rtol=0, atol=2e-4 * scale)


def test_tool_columns_are_the_numpy_dh_product_of_the_q_columns(table):
    robot = O.paper_robot_data()
    q = joint_block(table, "q")
    xyz = np.column_stack([table["x"], table["y"], table["z"]])
    rows = range(0, len(q), 97)
    fk = np.array([O.dh_fk(robot, q[i])[:3, 3] for i in rows])
    np.testing.assert_allclose(xyz[list(rows)], fk, rtol=0, atol=1e-10)  # q has 12 digits in the file
    # the tool speed is |J_v qd| of the oracle's Jacobian, and it follows the path speed sd
    speed = np.array(
        [np.linalg.norm(O.geometric_jacobian(robot, q[i])[:3] @ joint_block(table, "qd")[i]) for i in rows]
    )
    np.testing.assert_allclose(table["speed"][list(rows)], speed, rtol=0, atol=1e-10)
    np.testing.assert_allclose(table["speed"], table["sd"], rtol=0, atol=1e-7)


def test_torque_column_has_the_sign_of_the_holding_torque(trajectory, table):
    """tau = M qdd + C qd + G + mu qd: at the start (qd = qdd = 0) it is the gravity torque, which the
    oracle gets as dV/dq of the point masses (sign included)."""
    robot = O.paper_robot_data()
    q0 = joint_block(table, "q")[0]
    assert np.abs(joint_block(table, "qd")[0]).max() == 0.0
    G = O.gravity_torque_fd(robot, q0)
    assert np.abs(G).max() > 1.0
    np.testing.assert_allclose(joint_block(table, "tau")[0], G, rtol=0, atol=1e-6 * np.abs(G).max())


def test_jerk_columns_come_last(paper, tmp_path):
    trajectory = paper.sample(*O.PAPER_X, dt=0.02, mode="structured")
    path = write_trajectory_csv(trajectory, tmp_path / "jerk.csv", 6, jerk=True)
    header, data = read_csv(path)
    assert header == HEADER_6 + JERK_6
    np.testing.assert_allclose(data[:, len(HEADER_6) :], trajectory.qddd, rtol=1e-11, atol=1e-14)
    np.testing.assert_allclose(data[:, 4:10], trajectory.q, rtol=1e-11, atol=1e-14)


def test_cli_writes_the_same_columns(run_cli, paper_toml, tmp_path):
    """``tetraj plan --out`` writes trajectory.csv under the same header (a short swarm, no plots)."""
    out = tmp_path / "out"
    r = run_cli(
        "plan", paper_toml, "--out", out, "--no-plots", "--set", "pso.iterations=3", "pso.swarm_size=6"
    )
    assert r.returncode in (0, 3), r.stderr
    header, data = read_csv(out / "trajectory.csv")
    assert header == [*HEADER_6, "seam"]  # (the process window: 1 on the seam, the whole path here)
    assert (data[:, -1] == 1.0).all()
    cols = {name: data[:, i] for i, name in enumerate(header)}
    fd = np.gradient(joint_block(cols, "q"), cols["t"], axis=0)
    qd = joint_block(cols, "qd")
    np.testing.assert_allclose(fd[5:-5:50], qd[5:-5:50], rtol=0, atol=1e-2 * np.abs(qd).max())
