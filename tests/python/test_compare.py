"""The comparison with TOPP-RA's time-optimal timing (the optional extra tetraj[compare]).

TOPP-RA is imported at module level on purpose: without it these tests fail at collection (the
test environment installs ".[test,compare]"); they never skip.
"""

from __future__ import annotations

import json
import re
import sys

import numpy as np
import pytest
import tetraj
import toppra  # noqa: F401  (a missing extra fails here, loudly)
from tetraj import _core
from tetraj.compare import MissingDependencyError, compare, require_toppra, time_optimal

SMALL = dict(swarm_size=16, iterations=20)


@pytest.fixture(scope="module")
def topp(paper):
    return time_optimal(paper)


def _node_ratios(paper, te):
    """Per gridpoint, the largest ratio to its limit of |qd|, |qdd|, |tau| (right-side values, the
    interval's own s̈), computed here from the path coefficients: the oracle of time-optimality."""
    s, sd, sdd = te.s[:-1], te.sd[:-1], te.sdd
    pc = _core.path_coefficients(paper.core, s, "right")
    lim = paper.limits
    mu = np.asarray(paper.robot.viscous())
    dq, ddq = np.asarray(pc.dq), np.asarray(pc.ddq)
    qd = dq * sd[:, None]
    qdd = dq * sdd[:, None] + ddq * (sd**2)[:, None]
    tau = np.asarray(pc.a) * sdd[:, None] + np.asarray(pc.b) * (sd**2)[:, None] + np.asarray(pc.c) + mu * qd
    r = np.stack([np.abs(qd) / lim["qd"], np.abs(qdd) / lim["qdd"], np.abs(tau) / lim["tau"]])
    return r.max(axis=(0, 2))


def _rows_oracle(paper, grid, margin, friction, x_prev=None):
    """TOPP-RA's rows in numpy from the path coefficients (the formulas of topp.hpp, written out
    independently): the oracle of _core.canonical_rows."""
    L = _core.path_coefficients(paper.core, grid, "left")
    R = _core.path_coefficients(paper.core, grid, "right")
    M = _core.path_coefficients(paper.core, 0.5 * (grid[:-1] + grid[1:]), "right")
    lim = {k: v * (1.0 - margin) for k, v in paper.limits.items()}
    mu = np.asarray(paper.robot.viscous())

    def far(x):
        x = np.asarray(x)
        return np.vstack([x[1:], x[-1:]])

    def mid(x, last):
        return np.vstack([np.asarray(x), np.asarray(last)[-1:]])

    def bound(g1):
        with np.errstate(divide="ignore"):
            return np.minimum(np.min((lim["qd"][None, :] / np.abs(g1)) ** 2, axis=1), 1e12)

    delta = np.diff(grid)
    x_speed = bound(np.maximum(np.abs(np.asarray(L.dq)), np.abs(np.asarray(R.dq))))
    x_mid = bound(mid(M.dq, L.dq))
    pts = [
        (R.dq, R.ddq, R.a, R.b, R.c, np.zeros(len(grid)), x_speed),
        (
            mid(M.dq, L.dq),
            mid(M.ddq, L.ddq),
            mid(M.a, L.a),
            mid(M.b, L.b),
            mid(M.c, L.c),
            np.append(delta, 0),
            x_mid,
        ),
        (
            far(L.dq),
            far(L.ddq),
            far(L.a),
            far(L.b),
            far(L.c),
            np.append(2 * delta, 0),
            far(x_speed[:, None])[:, 0],
        ),
    ]
    finite = x_speed[x_speed < 1e12]
    x_floor = 1e-9 * (finite.max() if finite.size else 1.0)
    cols_a, cols_b, cols_c = [pts[1][5] / x_mid], [1.0 / x_mid], [0.0 * x_mid]
    for p, (g1, g2, A, B, C, shift, xs) in enumerate(pts):
        g1, g2, A, B, C = (np.asarray(v) for v in (g1, g2, A, B, C))
        sh = shift[:, None]
        if x_prev is None:
            ref = xs
        else:
            ref = [
                x_prev,
                np.append(0.5 * (x_prev[:-1] + x_prev[1:]), x_prev[-1]),
                far(x_prev[:, None])[:, 0],
            ][p]
        if friction == "bound":
            x0 = np.clip(ref, x_floor, xs)[:, None]
            k = mu * g1
            tb, tc, cb = k / (2 * np.sqrt(x0)), k * np.sqrt(x0) / 2, k / np.sqrt(np.maximum(xs[:, None], x0))
            b_up, c_up = np.where(k >= 0, tb, cb), np.where(k >= 0, tc, 0.0)
            b_lo, c_lo = np.where(k >= 0, cb, tb), np.where(k >= 0, 0.0, tc)
        else:
            b_up = c_up = b_lo = c_lo = np.zeros_like(g1)
        zero = np.zeros_like(g1)
        for a, b, c, lm in [
            (g1 + sh * g2, g2, zero, lim["qdd"]),
            (-(g1 + sh * g2), -g2, zero, lim["qdd"]),
            (A + sh * (B + b_up), B + b_up, C + c_up, lim["tau"]),
            (-(A + sh * (B + b_lo)), -(B + b_lo), -(C + c_lo), lim["tau"]),
        ]:
            cols_a.append(a / lm)
            cols_b.append(b / lm)
            cols_c.append(c / lm)
    stack = lambda cols: np.column_stack([c if c.ndim == 2 else c[:, None] for c in cols])  # noqa: E731
    return stack(cols_a), stack(cols_b), stack(cols_c), x_speed


@pytest.mark.parametrize("friction", ["bound", "ignore"])
def test_canonical_rows_match_the_numpy_oracle(paper, friction):
    grid = np.union1d(np.linspace(0.0, paper.path_length, 301), np.asarray(paper.path.boundaries)[1:-1])
    mode = getattr(_core.ToppFriction, friction)
    rows = _core.canonical_rows(paper.core, grid, 0.01, mode)
    a, b, c, x_speed = _rows_oracle(paper, grid, 0.01, friction)
    n = paper.dof
    assert np.asarray(rows.a).shape == (len(grid), 1 + 12 * n)
    for got, want in ((rows.a, a), (rows.b, b), (rows.c, c), (rows.x_speed, x_speed)):
        np.testing.assert_allclose(np.asarray(got), want, rtol=1e-13, atol=1e-300)
    # A second pass bounds friction around a given reference x.
    x_prev = 0.5 * np.asarray(rows.x_speed)
    again = _core.canonical_rows(paper.core, grid, 0.01, mode, x_prev)
    a2, b2, c2, _ = _rows_oracle(paper, grid, 0.01, friction, x_prev)
    for got, want in ((again.a, a2), (again.b, b2), (again.c, c2)):
        np.testing.assert_allclose(np.asarray(got), want, rtol=1e-13, atol=1e-300)
    with pytest.raises(ValueError, match="canonical_rows.limit_margin: expected 0 <= limit_margin < 1"):
        _core.canonical_rows(paper.core, grid, 1.0, mode)
    with pytest.raises(ValueError, match="canonical_rows.x_ref"):
        _core.canonical_rows(paper.core, grid, 0.0, mode, np.ones(3))


def test_toppra_is_faster_than_ours_and_respects_the_limits(paper, topp):
    ours = paper.optimize(seed=1, threads=2, **SMALL)
    assert ours.feasible
    te = topp.evaluation
    # the time-optimal bound: measured 5.578 s against ours 10.521 ... 10.532 s (seeds 1-10, 1 and 2
    # threads; TOPP-RA's is deterministic), a ratio of 0.53 whose spread is 1e-3: the bound 0.9 is
    # 0.37 above it and 0.1 below parity
    assert te.t_f < 0.9 * ours.t_f, (te.t_f, ours.t_f)
    # Checked by the core's evaluation between gridpoints too (TOPP-RA enforces them at gridpoints).
    for q in ("tau", "qd", "qdd"):
        assert te.max_ratio(q) <= 1.0 + 1e-4, (q, te.max_ratio(q))
    assert te.s[0] == 0.0 and te.s[-1] == paper.path_length
    assert te.sd[0] == 0.0 and te.sd[-1] < 1e-6


def test_our_speed_never_exceeds_the_time_optimal_one(paper, topp):
    # The time-optimal ṡ(s) is the pointwise largest feasible one, so any feasible plan stays
    # below it: ours, and in particular its cruise speed at the tightest corner.
    ours = paper.optimize(seed=1, threads=2, **SMALL)
    prof = paper.profile(*ours.x)
    states = np.asarray(prof.evaluate(np.linspace(0.0, ours.t_f, 20001)))
    te = topp.evaluation
    bound = np.sqrt(np.interp(states[:, 0], te.s, te.sd**2))  # x = ṡ² is linear in s on each interval
    assert np.all(states[:, 1] <= bound * (1 + 1e-3) + 1e-9)
    # ... and the corner arcs leave little room: TOPP-RA slows to within 2 % of our cruise speed.
    cruise = (states[:, 0] > 0.1) & (states[:, 0] < 0.85)
    assert np.min(bound[cruise]) < 1.02 * ours.best.sd_max


def test_toppra_is_time_optimal_some_limit_is_active_almost_everywhere(paper, topp):
    r = _node_ratios(paper, topp.evaluation)
    # Bang-bang: at every gridpoint ṡ or s̈ is pushed to a limit, except the few where the
    # maximum-acceleration and maximum-deceleration curves switch.
    assert np.mean(r > 0.99) > 0.97
    assert r.max() <= 1.0 + 1e-6


def test_friction_bound_is_conservative_and_costs_little(paper, topp):
    free = time_optimal(paper, friction="ignore")
    assert free.t_f <= topp.t_f * (1 + 1e-9)
    assert topp.t_f < free.t_f * 1.001  # the conservative bound costs < 0.1 % in time here
    assert topp.t_f_passes[-1] <= topp.t_f_passes[0] * (1 + 1e-12)  # refinement never slows it
    # Friction left out of TOPP-RA's constraints: the torque limit is broken (joint 1, whose friction
    # at full speed equals its torque limit); bounded, it holds.
    assert free.evaluation.max_ratio("tau") > 1.01
    assert free.evaluation.max_ratio() > 1.01  # over every quantity: the largest
    assert topp.evaluation.max_ratio("tau") <= 1.0 + 1e-4


def test_limit_margin_is_applied(paper):
    wide = time_optimal(paper, gridpoints=1001, limit_margin=0.1)
    assert wide.evaluation.max_ratio() <= 0.9 * (1 + 2e-3)
    with pytest.raises(ValueError, match="limit_margin"):
        time_optimal(paper, limit_margin=1.5)
    with pytest.raises(ValueError, match="friction = \"x\"|friction = 'x'"):
        time_optimal(paper, friction="x")
    with pytest.raises(ValueError, match=r"compare.gridpoints: expected 3 ... 1e5 gridpoints, got 2"):
        time_optimal(paper, gridpoints=2)


def test_compare_plans_ours_inside_the_box(paper):
    cmp = compare(paper, seed=1, threads=2, gridpoints=1001)
    pso = paper.pso_settings()
    t_f, t_u, t_a = cmp.ours.x
    assert pso["t_min"] <= t_f <= pso["t_max"]
    assert pso["alpha1"] * t_f <= t_u <= pso["alpha2"] * t_f
    assert 0 <= t_a <= (1 - pso["t_a_margin"]) * (t_f - t_u) / 2
    assert cmp.time_ratio == pytest.approx(cmp.ours.t_f / cmp.toppra.t_f)
    assert cmp.time_ratio > 1
    doc = json.loads(json.dumps(cmp.to_dict()))
    assert doc["toppra"]["t_f"] == cmp.toppra.t_f and len(doc["toppra"]["sd"]) == cmp.toppra.gridpoints


def test_cli_compare_prints_both_and_writes_the_figure(run_cli, tmp_path):
    run = run_cli(
        "compare",
        "examples/paper.toml",
        "--out",
        tmp_path,
        "--gridpoints",
        "1001",
        "--set",
        "pso.swarm_size=16",
        "pso.iterations=20",
        timeout=300,
    )
    assert run.returncode == 0, run.stderr
    out = run.stdout
    assert "ours: PSO, 7-phase profile" in out and "TOPP-RA time-optimal" in out
    assert "t_f(ours) / t_f(TOPP-RA) = " in out
    assert (tmp_path / "speed_comparison.png").stat().st_size > 10_000
    doc = json.loads((tmp_path / "compare.json").read_text())
    assert doc["time_ratio"] > 1
    # the feasible column: TOPP-RA with friction left out breaks the torque limit (a ratio > 1 of one
    # quantity makes the plan infeasible, whatever the others: qd stays below its limit)
    free = doc["toppra_no_friction"]
    assert free["max_ratio"] == max(max(free["ratio"][q]) for q in ("tau", "qd", "qdd")) > 1.01
    assert max(free["ratio"]["qd"]) < 1.0
    (row,) = [line for line in out.splitlines() if line.startswith("TOPP-RA, friction left out")]
    assert row.split()[-1] == "NO"


def test_without_toppra_a_one_line_error_names_the_extra(monkeypatch, paper_toml, capsys):
    from tetraj import cli

    for name in [m for m in sys.modules if m == "toppra" or m.startswith("toppra.")]:
        monkeypatch.delitem(sys.modules, name)
    monkeypatch.setitem(sys.modules, "toppra", None)  # import toppra -> ImportError
    hint = f"pip install '{paper_toml.parents[1]}[compare]'"  # the tests run tetraj from the checkout
    with pytest.raises(MissingDependencyError, match=re.escape(hint)):
        require_toppra()
    assert cli.main(["compare", str(paper_toml)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1
    assert err.startswith("tetraj: error:") and hint in err


def test_public_names():
    assert tetraj.TimingEvaluation is tetraj.results.TimingEvaluation
