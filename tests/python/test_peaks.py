"""Limits are checked on the trajectory, not only on its samples.

At an optimum the binding peak sits between samples (and on the weld seam right after a switching
time, inside the first interval of a phase). Oracle: a dense uniform direct-mode sampling of the same
trajectory (IK at every sample), whose maximum can only be below the continuous maximum.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import tetraj

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
CASES = [
    ("paper.toml", (10.498, 8.394, 0.568)),
    ("weld_seam.toml", (3.1171, 2.3888, 0.2642)),  # t_b = 0.05 s: the peak is 0.2 ms after t_2
]


@pytest.mark.parametrize("mode", ["structured", "direct"])
@pytest.mark.parametrize("config, x", CASES)
def test_maxima_match_a_dense_direct_sampling(config, x, mode):
    p = tetraj.load(EXAMPLES / config)
    ev = p.evaluate(*x, mode=mode)  # 1000 samples
    dense = p.sample(*x, dt=x[0] / 40000, mode="direct")
    for name, arr in (("tau", dense.tau), ("qd", dense.qd), ("qdd", dense.qdd)):
        y = np.abs(arr)
        sampled = y.max(axis=0)
        limit = p.limits[name]
        # Never below what the trajectory reaches on a 40x denser grid (structured mode: up to its
        # interpolation error, measured <= 4e-8 relative) ...
        assert np.all(ev.max_abs[name] >= sampled - 1e-7 * limit), name
        # ... and above it only by what that grid can miss: the change over one of its steps (at a
        # segment boundary q'' jumps and the one-sided limit is reached only at the boundary itself).
        step = np.abs(np.diff(y, axis=0)).max(axis=0)
        assert np.all(ev.max_abs[name] <= sampled + step + 1e-7 * limit), name


@pytest.mark.parametrize("config, x", CASES)
def test_maxima_do_not_depend_on_the_grid(config, x):
    p = tetraj.load(EXAMPLES / config)
    for mode, rtol in (("direct", 1e-9), ("structured", 1e-7)):  # structured: + interpolation error
        coarse = p.evaluate(*x, samples=1000, mode=mode)
        fine = p.evaluate(*x, samples=16000, mode="direct")
        for name in ("tau", "qd", "qdd"):
            gap = np.abs(coarse.max_abs[name] - fine.max_abs[name])
            assert np.all(gap <= rtol * np.abs(fine.max_abs[name]) + 1e-9 * p.limits[name]), (mode, name)
    assert coarse.binding.quantity == fine.binding.quantity
    assert coarse.binding.t == pytest.approx(fine.binding.t, abs=1e-5)


def test_weld_seam_plan_keeps_the_minimum_transition():
    p = tetraj.load(EXAMPLES / "weld_seam.toml")
    t_b_min = p.config["pso"]["t_b_min"]
    r = p.optimize(seed=1)
    assert r.feasible and r.verification.feasible
    assert r.best.t_b >= t_b_min - 1e-12
    # Shorter transitions would lower J here, so the bound is active.
    assert r.best.t_b == pytest.approx(t_b_min, rel=1e-2)


@pytest.mark.parametrize(
    "x",
    [
        (9.215037765922606, 7.304703230536784, 0.16864569057803766),
        (9.215004066547785, 7.304728208722063, 0.7716787043208232),
    ],
)
def test_direct_peak_refinement_stays_on_the_paths_branch(x):
    """Regression: the peaks of a direct evaluation are refined at times far apart; each IK there
    must start from the grid (the path's branch), not from the previous refinement's solution, which
    once converged to another IK branch and reported qdd of joint 3 at 1.15 x its limit (the
    structured evaluation and a dense direct sampling: 0.84)."""
    p = tetraj.load(EXAMPLES / "paper.toml", ["path.corner_radius=0.04"])
    fast = p.evaluate(*x, mode="structured", samples=2000)
    ref = p.evaluate(*x, mode="direct", samples=2000)
    for q in ("tau", "qd", "qdd"):
        np.testing.assert_allclose(ref.max_abs[q], fast.max_abs[q], rtol=1e-6, atol=1e-9)
    dense = p.sample(*x, dt=x[0] / 20000, mode="direct")
    sampled = np.abs(np.asarray(dense.qdd)).max(axis=0)
    # the dense grid reaches the located peaks to within its spacing, never above them
    assert np.all(sampled <= ref.max_abs["qdd"] * (1 + 1e-9) + 1e-12)
    # (joint 4 does not move on this path: its qdd, ~6e-14, is round-off, hence the floor of 1e-12)
    assert np.all(sampled >= ref.max_abs["qdd"] * (1 - 1e-3) - 1e-12)


def test_a_peak_the_coarse_ramp_samples_underestimate_is_still_located():
    # A batch variant of the paper (bench/bench_batch.py, problem 45) at the x its swarm ended on: a qdd
    # peak of joint 6 58 ms into the deceleration's hold, between Gauss-Lobatto nodes 51 ms apart, whose
    # parabola through the samples falls 1.2e-3 short of it. It is above the limit (1.000189 x), which
    # the closed form must see: it once reported 0.99999 x, feasible, and the direct verification refused
    # the plan.
    p = tetraj.load(
        EXAMPLES / "paper.toml",
        {
            "path.corner_radius": 0.0443459,
            "pso.alpha2": 0.791889,
            "path.corners": [
                [0.2, -0.1319815, -0.05],
                [0.531153, -0.1319815, -0.05],
                [0.531153, 0.1319815, -0.05],
                [0.2, 0.1319815, -0.05],
            ],
        },
    )
    x = (10.169236612177235, 7.981269098762941, 1.0928897729504397)
    closed = p.evaluate(*x)  # the closed-form cruise at the default density
    dense = p.evaluate(*x, samples=20000, mode="direct")
    assert dense.max_abs["qdd"][5] / p.limits["qdd"][5] == pytest.approx(1.000189, abs=2e-6)
    for name in ("tau", "qd", "qdd"):
        gap = np.abs(closed.max_abs[name] - dense.max_abs[name])  # structured: + interpolation error
        assert np.all(gap <= 1e-7 * np.abs(dense.max_abs[name]) + 1e-9 * p.limits[name]), name
    assert not closed.feasible
    # joints 1 and 6 turn together here (the tool holds its orientation): their qdd peaks tie to
    # round-off (~5e-15), and either is the binding one
    ratio = closed.max_abs["qdd"] / p.limits["qdd"]
    assert abs(ratio[0] - ratio[5]) < 1e-12
    assert closed.binding.quantity == "qdd" and closed.binding.joint in (0, 5)
