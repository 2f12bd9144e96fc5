"""cruise_speed_cap() where only joint 1's torque limits (10 N m; every other limit out of reach), with
its viscous friction (10 N m s/rad): the cap against the cruise torque of an independent numpy
Lagrangian (oracles.lagrange_torque, point masses of the paper's robot) plus mu qd at the nodes' q = g(s),
qd = g'(s) v, qdd = g''(s) v^2 (g, g', g'' the joint path's exported tables), searched over v here.

The rigid-body torque of a cruise is exactly C + B v^2 (gravity, and the inertia and Coriolis terms of
g'' v^2 and g' v), so two oracle calls per node give it at every v; with the friction, per node and
joint, tau(v) = B v^2 + mu g' v + C. The cap is the least over the nodes of each node's largest
admitted speed (|tau| <= tau_max): an upper bound of the speeds every node admits, equal to the largest
of them when that set is one interval [0, v*] (when each node's torque, once out of the band, does not
come back into it faster), and possibly far above it when a node's set has a gap (its torque leaves the
band at low speed and comes back into it faster)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import tetraj
from oracles import PAPER_VISCOUS, lagrange_torque, paper_robot_data
from tetraj import _core

PAPER = Path(__file__).resolve().parents[2] / "examples" / "paper.toml"
TAU_1 = 10.0  # joint 1's torque limit [N m]; the others 1e6


@pytest.fixture(scope="module")
def torque_only() -> tetraj.Problem:
    """The paper's problem with only joint 1's torque limit in reach."""
    sets = ["robot.qd_max=1e6", "robot.qdd_max=1e6", f"robot.tau_max=[{TAU_1},1e6,1e6,1e6,1e6,1e6]"]
    return tetraj.load(PAPER, sets)


def _cruise_torque(problem: tetraj.Problem, lo: float, hi: float, mu: float = PAPER_VISCOUS[0]):
    """tau(v) at the nodes of [lo, hi], joint 1, viscous coefficient mu, as a function of v (an array of
    speeds in, [v, node] out)."""
    jp = problem._core.joint_path
    s, q, dq, ddq = (np.asarray(a) for a in (jp.s, jp.q, jp.dq, jp.ddq))
    nodes = np.flatnonzero((s >= lo) & (s <= hi))
    robot, zero = paper_robot_data(), np.zeros(6)
    C = np.array([lagrange_torque(robot, q[i], zero, zero)[0] for i in nodes])
    B = np.array([lagrange_torque(robot, q[i], dq[i], ddq[i])[0] for i in nodes]) - C
    m = mu * dq[nodes, 0]
    return lambda v: B * np.asarray(v)[..., None] ** 2 + m * np.asarray(v)[..., None] + C


def _admitted(tau, v, node=slice(None)) -> np.ndarray:
    """Whether the nodes (all, or the one given) keep |tau| <= tau_max at each speed of v."""
    return (np.abs(tau(v)[..., node]) <= TAU_1).reshape(np.shape(v) + (-1,)).all(axis=-1)


def _boundary(tau, good: float, bad: float, node=slice(None)) -> float:
    """Bisection between an admitted speed and one not admitted, to 1e-12 relative."""
    while abs(bad - good) > 1e-12 * max(good, bad):
        mid = 0.5 * (good + bad)
        good, bad = (mid, bad) if _admitted(tau, mid, node) else (good, mid)
    return good


def _scan(tau, top: float):
    """A fine grid of [0, top] and whether each node admits its speeds ([v, node]; v = 0 admitted
    everywhere, top not)."""
    v = np.linspace(0.0, top, 400001)
    ok = np.abs(tau(v)) <= TAU_1
    assert ok[0].all() and not ok[-1].all()
    return v, ok


def _switches(ok: np.ndarray) -> np.ndarray:
    """Where admitted turns to not or back along the grid."""
    return np.flatnonzero(np.diff(ok.astype(int)) != 0)


def test_an_interval_the_cap_is_the_fastest_admitted_speed(torque_only):
    """On [0.25, 0.31] m the speeds every node admits are one interval from 0: the cap is its end, and
    the friction takes a large part of the torque there (without it the nodes admit > 15 % more)."""
    lo, hi = 0.25, 0.31
    tau = _cruise_torque(torque_only, lo, hi)
    v, ok = _scan(tau, 10.0)
    everywhere = ok.all(axis=1)
    assert len(_switches(everywhere)) == 1  # [0, v*] admitted, then nothing
    k = np.flatnonzero(everywhere)[-1]
    v_star = _boundary(tau, v[k], v[k + 1])
    assert 0.1 < v_star < 1.0
    assert _core.cruise_speed_cap(torque_only._core, lo, hi) == pytest.approx(v_star, rel=1e-9)
    frictionless = _cruise_torque(torque_only, lo, hi, mu=0.0)
    v, ok = _scan(frictionless, 10.0)
    k = np.flatnonzero(ok.all(axis=1))[-1]
    assert _boundary(frictionless, v[k], v[k + 1]) > 1.15 * v_star


def test_with_gaps_the_cap_is_the_least_of_the_nodes_fastest(torque_only):
    """On the paper's first 5 cm the friction lifts joint 1's torque over the limit at ~0.6 m/s, and the
    inertia term (b < 0) brings it back into the band, and through the lower limit at >100 m/s: a node
    admits [0, v1] and a second piece up to its fastest. The cap is the least of the nodes' fastest, an
    upper bound far above the fastest speed every node admits (their second pieces do not overlap)."""
    lo, hi = 0.0, 0.05
    tau = _cruise_torque(torque_only, lo, hi)
    v, ok = _scan(tau, 1000.0)
    assert max(len(_switches(ok[:, i])) for i in range(ok.shape[1])) == 3  # in, out, in, out
    everywhere = ok.all(axis=1)
    assert len(_switches(everywhere)) == 1
    k = np.flatnonzero(everywhere)[-1]
    v_first = _boundary(tau, v[k], v[k + 1])
    last = np.array([np.flatnonzero(ok[:, i])[-1] for i in range(ok.shape[1])])
    node = int(np.argmin(last))
    assert last[node] < len(v) - 1
    fastest = _boundary(tau, v[last[node]], v[last[node] + 1], node)
    cap = _core.cruise_speed_cap(torque_only._core, lo, hi)
    assert 0.1 < v_first < 1.0 and fastest > 100.0 * v_first
    assert cap >= v_first
    assert cap == pytest.approx(fastest, rel=1e-7)
