"""Evaluation of a timing x on the paper example: cost, statistics, constraints, penalty, modes."""

import numpy as np
import oracles as O
import pytest
import tetraj
from oracles import core

X = O.PAPER_X  # (t_f, t_u, t_a) of eq. (15)
X_BAD = (2.0, 1.2, 0.2)  # t_b = 0.1 s, 0.95 m in 2 s: far beyond the limits
DT = 1e-3
QUANTITIES = ["tau", "qd", "qdd"]


@pytest.fixture(scope="module")
def problem():
    return O.paper_problem()


@pytest.fixture(scope="module")
def structured(problem):
    return problem.evaluate(*X, "structured")


@pytest.fixture(scope="module")
def direct(problem):
    return problem.evaluate(*X, "direct")


@pytest.fixture(scope="module")
def dense(problem):
    return problem.sample(*X, DT, "direct")


@pytest.fixture(scope="module")
def infeasible(problem):
    return problem.evaluate(*X_BAD, "structured")


def _limits(problem):
    return np.asarray(problem.limits).reshape(3, 6)


def _assert_entries_close(a, b, rtol, floor):
    """|a - b| <= rtol |b| + floor, entry by entry (floor may be an array)."""
    a, b = np.asarray(a), np.asarray(b)
    bad = np.abs(a - b) > rtol * np.abs(b) + floor
    assert not bad.any(), (np.argwhere(bad), a[bad], b[bad])


def test_limits_order(problem):
    expected = np.concatenate([O.PAPER_TAU_MAX, O.PAPER_QD_MAX, O.PAPER_QDD_MAX])
    np.testing.assert_array_equal(problem.limits, expected)
    assert problem.path_length == pytest.approx(O.paper_path_oracle().length, abs=1e-14)


def test_timing_fields_follow_eq7_eq8(structured):
    s_e = O.paper_path_oracle().length
    t_f, t_u, t_a = X
    assert (structured.t_f, structured.t_u, structured.t_a) == X
    assert structured.t_b == pytest.approx(O.t_b_eq7(t_f, t_u, t_a), rel=1e-14)
    assert structured.sdd_max == pytest.approx(O.sdd_max_eq8(t_f, t_u, t_a, s_e), rel=1e-13)
    assert structured.sd_max == pytest.approx(O.ProfileOracle(t_f, t_u, t_a, s_e).v_cruise, rel=1e-13)


@pytest.mark.parametrize("mode", ["structured", "direct"])
def test_cost_composition(problem, mode, structured, direct):
    ev = structured if mode == "structured" else direct
    assert ev.mode == mode
    assert ev.J_t == X[0]
    w1, w2 = problem.options.w1, problem.options.w2
    assert (w1, w2) == (1.0, 2e-4)
    assert ev.J == pytest.approx(w1 * ev.J_t + w2 * ev.J_e, rel=1e-14)
    assert ev.fitness == pytest.approx(ev.J + ev.penalty, rel=1e-14)
    assert ev.J_e > 0
    if mode == "direct":
        assert ev.samples >= problem.options.samples
    else:  # the closed-form cruise (the default) holds no samples: only the ramps are sampled
        assert problem.options.cruise == core.CruiseMode.closed_form
        assert 0 < ev.samples < problem.options.samples


def test_structured_and_direct_agree(problem, structured, direct):
    assert direct.J_e == pytest.approx(structured.J_e, rel=1e-6)
    # joint 4 does not move on this path (max ~1e-14): an absolute floor far below the limits
    _assert_entries_close(direct.max_abs, structured.max_abs, 1e-6, 1e-9 * _limits(problem))
    assert direct.feasible == structured.feasible
    assert (direct.binding.quantity, direct.binding.joint) == (
        structured.binding.quantity,
        structured.binding.joint,
    )


def test_energy_matches_trapezoid_of_dense_direct_samples(structured, dense):
    tau = np.asarray(dense.tau)
    J_e = O.trapezoid(np.sum(tau * tau, axis=1), dense.t)
    assert structured.J_e == pytest.approx(J_e, rel=1e-5)  # O(dt^2) of the trapezoid, kinks included


def test_quadrature_converges(problem):
    coarse = problem.evaluate(*X, "structured", 1000)
    fine = problem.evaluate(*X, "structured", 8000)
    assert fine.samples > coarse.samples
    assert coarse.J_e == pytest.approx(fine.J_e, rel=1e-7)
    # the maxima are taken on the grid: they converge too, more slowly than the integral
    _assert_entries_close(coarse.max_abs, fine.max_abs, 1e-5, 1e-9 * _limits(problem))


@pytest.mark.parametrize("mode", ["structured", "direct"])
def test_max_abs_bounds_the_dense_samples(mode, structured, direct, dense):
    ev = structured if mode == "structured" else direct
    sampled_max = np.array([np.abs(np.asarray(getattr(dense, name))).max(axis=0) for name in QUANTITIES])
    assert ev.max_abs.shape == (3, 6)
    # the evaluation finds the maxima at least as well as a 10x denser uniform grid ...
    assert np.all(ev.max_abs >= sampled_max * (1 - 1e-6) - 1e-12), ev.max_abs - sampled_max
    # ... and does not overstate them (the dense grid misses a jump by at most ~dt |d/dt|)
    np.testing.assert_allclose(ev.max_abs, sampled_max, rtol=1e-2, atol=1e-9)


def test_max_abs_bounds_the_quadrature_grid(problem, structured, direct):
    traj = problem.sample_quadrature(*X, "structured")
    assert len(traj.t) == direct.samples  # every sample, the cruise's too
    grid_max = np.array([np.abs(np.asarray(getattr(traj, name))).max(axis=0) for name in QUANTITIES])
    assert np.all(structured.max_abs >= grid_max - 1e-12 * np.maximum(1.0, grid_max))


def test_location_of_maxima(structured):
    orc = O.ProfileOracle(*X, O.paper_path_oracle().length)
    path = O.paper_path_oracle()
    for i in range(3):
        for j in range(6):
            t, s, seg = structured.at_t[i, j], structured.at_s[i, j], int(structured.at_segment[i, j])
            assert 0.0 <= t <= X[0]
            assert s == pytest.approx(orc.state(t)[0], abs=1e-9)
            b = path.boundaries
            assert b[seg] - 1e-9 <= s <= b[seg + 1] + 1e-9, (i, j, s, seg)


def _check_constraint_fields(problem, ev):
    limits = _limits(problem)
    np.testing.assert_allclose(ev.ratio, ev.max_abs / limits, rtol=1e-14, atol=0)
    np.testing.assert_allclose(ev.h, ev.max_abs.reshape(-1) - problem.limits, rtol=0, atol=1e-12)
    assert ev.feasible == bool(np.all(ev.h <= 0))
    i, j = np.unravel_index(int(np.argmax(ev.ratio)), ev.ratio.shape)
    assert ev.binding.quantity == QUANTITIES[i]
    assert ev.binding.joint == j
    assert ev.binding.ratio == pytest.approx(ev.ratio[i, j], rel=1e-14)
    assert ev.binding.t == pytest.approx(ev.at_t[i, j], abs=1e-14)
    assert ev.binding.s == pytest.approx(ev.at_s[i, j], abs=1e-14)
    p = np.maximum(0.0, np.asarray(ev.h))
    assert ev.violation == pytest.approx(np.sum(p / problem.limits), rel=1e-12, abs=1e-300)
    # eq. (11) with W_k = p_k / sum p_k over this one evaluation
    expected_penalty = problem.options.sigma * (np.sum(p * p) / np.sum(p) if np.sum(p) > 0 else 0.0)
    assert ev.penalty == pytest.approx(expected_penalty, rel=1e-12, abs=1e-300)


@pytest.mark.parametrize("mode", ["structured", "direct"])
def test_constraint_fields_at_paper_optimum(problem, mode, structured, direct):
    ev = structured if mode == "structured" else direct
    _check_constraint_fields(problem, ev)
    if ev.feasible:
        assert ev.penalty == 0.0 and ev.violation == 0.0
        assert ev.binding.ratio <= 1.0
    else:
        assert ev.penalty > 0 and ev.binding.ratio > 1.0


def test_obviously_infeasible_timing(problem, infeasible):
    assert not infeasible.feasible
    assert infeasible.penalty > 0
    assert infeasible.violation > 0
    assert infeasible.binding.ratio > 1.0
    assert infeasible.fitness == pytest.approx(infeasible.J + infeasible.penalty, rel=1e-14)
    _check_constraint_fields(problem, infeasible)
    direct = problem.evaluate(*X_BAD, "direct")
    assert not direct.feasible
    _assert_entries_close(direct.max_abs, infeasible.max_abs, 1e-6, 1e-9 * _limits(problem))


def test_structured_trajectory_matches_direct(problem, dense):
    fast = problem.sample(*X, DT, "structured")
    np.testing.assert_array_equal(fast.t, dense.t)
    for name in ("q", "qd", "qdd", "tau"):
        a, b = np.asarray(getattr(fast, name)), np.asarray(getattr(dense, name))
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-6 * max(1.0, np.abs(b).max()), err_msg=name)


@pytest.mark.parametrize(
    "x", [(10.0, 8.0, 1.0), (10.0, 8.0, -0.1), (float("nan"), 8.0, 0.5), (-1.0, 0.0, 0.0)]
)
def test_invalid_x_raises(problem, x):
    with pytest.raises(ValueError):
        problem.evaluate(*x, "structured")
    with pytest.raises(ValueError):
        problem.sample(*x, DT, "direct")


def test_bad_mode_raises(problem):
    with pytest.raises(ValueError):
        problem.evaluate(*X, "fast")


# ---- errors on construction --------------------------------------------------------------------


def test_unreachable_path_raises_path_error():
    assert issubclass(core.PathError, core.Error)
    assert issubclass(core.Error, RuntimeError)
    far = O.PAPER_CORNERS + np.array([2.0, 0.0, 0.0])
    path = core.Path.rounded_polygon(far, O.PAPER_RADIUS, True, core.ConstantOrientation(O.PAPER_TOOL_R))
    with pytest.raises(core.PathError) as info:
        core.Problem(O.paper_robot_data().model(), path, O.PAPER_SEED.copy())
    msg = str(info.value)
    assert "s=" in msg and "segment" in msg, msg
    assert isinstance(info.value, RuntimeError)


def test_wrong_length_seed_raises():
    with pytest.raises(ValueError, match="seed"):
        core.Problem(O.paper_robot_data().model(), O.paper_path(), O.PAPER_SEED[:5].copy())


def test_bad_options_raise():
    with pytest.raises(ValueError, match="samples"):
        core.Problem(
            O.paper_robot_data().model(), O.paper_path(), O.PAPER_SEED.copy(), core.ProblemOptions(samples=3)
        )


def test_cost_cruise_reaches_the_core(paper_toml):
    closed = tetraj.load(paper_toml)
    sampled = tetraj.load(paper_toml, {"cost.cruise": "sampled"})
    assert (str(closed.core.options.cruise), str(sampled.core.options.cruise)) == ("closed_form", "sampled")
    a, b = closed.core.evaluate(*X), sampled.core.evaluate(*X)
    # The sampled cruise holds ~80 % of the samples; the closed form none, and the same J_e and maxima
    # (to the sampled mode's quadrature error, ~1e-11 here; tests/cpp/test_cruise.cpp goes further).
    assert b.samples >= 1000 > 4 * a.samples
    assert a.J_e == pytest.approx(b.J_e, rel=1e-9)
    np.testing.assert_allclose(a.max_abs, b.max_abs, rtol=1e-8, atol=1e-9)
