"""Problem.evaluate_timing: the core's cost and limits of a timing given on an s-grid, against an
independent numpy computation on the joint-path table and against Problem.evaluate."""

from __future__ import annotations

import numpy as np
import pytest
from tetraj import _core


def _speed_grid(paper, N=3001, v=0.12):
    """A rest-to-rest speed profile sd(s) = v sin(pi s / s_e)^(1/2), on a uniform s-grid."""
    s = np.linspace(0.0, paper.path_length, N)
    sd = v * np.sqrt(np.sin(np.pi * s / paper.path_length).clip(0.0))
    sd[0] = sd[-1] = 0.0
    return s, sd


def _oracle(paper, s, sd, sub=8):
    """Independent: linear interpolation of the IK node table, midpoint sampling in s, tau by the
    structured formula with friction, J_e = sum tau^T tau dt with dt from the constant-acceleration
    timing of each interval."""
    jp = paper.joint_path
    S, seg = np.asarray(jp.s), np.asarray(jp.segment)
    tables = {k: np.asarray(getattr(jp, k)) for k in ("dq", "ddq", "a", "b", "c")}
    mu = np.asarray(paper.robot.viscous())
    bounds = np.asarray(paper.path.boundaries)

    def coeff(x):
        k = min(np.searchsorted(bounds, x, side="right") - 1, len(bounds) - 2)
        rows = seg == k
        return {
            name: np.array([np.interp(x, S[rows], t[rows, j]) for j in range(t.shape[1])])
            for name, t in tables.items()
        }

    Je, qd_max, qdd_max, t_total = 0.0, np.zeros(6), np.zeros(6), 0.0
    for i in range(len(s) - 1):
        ds = s[i + 1] - s[i]
        u = (sd[i + 1] ** 2 - sd[i] ** 2) / (2 * ds)
        dt = 2 * ds / (sd[i] + sd[i + 1])
        for j in range(sub):  # composite midpoint rule in time
            tj = (j + 0.5) * dt / sub
            x = s[i] + sd[i] * tj + 0.5 * u * tj * tj
            v = sd[i] + u * tj
            c = coeff(x)
            tau = c["a"] * u + c["b"] * v * v + c["c"] + mu * c["dq"] * v
            qd_max = np.maximum(qd_max, np.abs(c["dq"] * v))
            qdd_max = np.maximum(qdd_max, np.abs(c["dq"] * u + c["ddq"] * v * v))
            Je += tau @ tau * dt / sub
        t_total += dt
    return t_total, Je, qd_max, qdd_max


def test_evaluate_timing_matches_an_independent_computation(paper):
    s, sd = _speed_grid(paper, N=401)
    te = paper.evaluate_timing(s, sd)
    t_f, Je, qd_max, qdd_max = _oracle(paper, s, sd)
    assert te.t_f == pytest.approx(t_f, rel=1e-12)
    assert np.allclose(te.t[-1], t_f) and te.t[0] == 0.0
    # Midpoint rule and linear interpolation against Simpson and cubic interpolation.
    assert te.J_e == pytest.approx(Je, rel=1e-4)
    assert np.allclose(te.max_abs["qd"], qd_max, rtol=2e-3)
    assert np.allclose(te.max_abs["qdd"], qdd_max, rtol=2e-2)
    assert te.J == pytest.approx(paper.config["cost"]["w1"] * te.t_f + paper.config["cost"]["w2"] * te.J_e)
    assert te.sdd.shape == (len(s) - 1,)
    assert np.allclose(te.sdd, np.diff(sd**2) / (2 * np.diff(s)))


def test_evaluate_timing_of_our_profile_matches_evaluate(paper):
    x = (10.5178, 8.4142, 0.75)
    prof = paper.profile(*x)
    states = np.asarray(prof.evaluate(np.linspace(0.0, x[0], 30001)))
    s, sd = states[:, 0].copy(), states[:, 1].clip(0.0)
    s[-1], sd[-1] = paper.path_length, 0.0
    te = paper.evaluate_timing(s, sd, substeps=2)
    ev = paper.evaluate(*x, samples=30000)
    h = x[0] / 30000
    # Constant acceleration per interval times the first and last few intervals (s ~ t^4) short.
    assert 0 < x[0] - te.t_f < 2 * h
    assert te.J_e == pytest.approx(ev.J_e, rel=2 * h / x[0])
    for q in ("tau", "qd", "qdd"):
        assert np.allclose(te.ratio[q], ev.ratio[q], atol=2e-3)


def test_path_coefficients_at_nodes(paper):
    jp = paper.joint_path
    idx = [3, 100, 500]
    pc = _core.path_coefficients(paper.core, np.asarray(jp.s)[idx])
    assert np.allclose(pc.q, np.asarray(jp.q)[idx], atol=1e-12)
    assert np.allclose(pc.c, np.asarray(jp.c)[idx], atol=1e-9)
    with pytest.raises(ValueError, match='side = "middle"'):
        _core.path_coefficients(paper.core, np.asarray([0.1]), "middle")


@pytest.mark.parametrize(
    "mutate, match",
    [
        (lambda s, sd: (s[:-1], sd), r"sd has 3 entries: expected one per gridpoint \(2\)"),
        (lambda s, sd: (s, np.array([0.0, -0.1, 0.0])), r"sd\[1\] = -0\.1: expected a finite path speed"),
        (lambda s, sd: (s, np.array([0.0, np.nan, 0.0])), r"sd\[1\] = nan"),
        (lambda s, sd: (s, np.zeros(3)), r"sd\[0\] = sd\[1\] = 0: the interval would take infinite time"),
        (
            lambda s, sd: (np.array([0.0, 0.0, s[2]]), sd),
            r"s\[1\] = 0: expected finite and strictly increasing",
        ),
        (lambda s, sd: (s * 0.5, sd), r"s\[2\] = .*: expected the path length"),
    ],
)
def test_bad_grids_raise_value_errors(paper, mutate, match):
    s = np.array([0.0, 0.5, 1.0]) * paper.path_length
    sd = np.array([0.0, 0.1, 0.0])
    with pytest.raises(ValueError, match=match):
        paper.evaluate_timing(*mutate(s, sd))
