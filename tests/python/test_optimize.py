"""The planner on the paper's example and on its variants.

Oracles: the paper's Table IV (t_f = 10.498 s, t_u/t_f at the alpha2 bound), the limits themselves
(re-checked on a dense direct-mode trajectory), and the determinism contract (a seed gives the same
result whatever the thread count). No assertion compares the code with its own earlier output.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import tetraj

PAPER = Path(__file__).resolve().parents[2] / "examples" / "paper.toml"


@pytest.fixture(scope="module")
def paper():
    return tetraj.load(PAPER)


@pytest.fixture(scope="module")
def paper_runs(paper):
    # The paper's experiment: three runs with the Table III settings (m = 50, N = 100).
    return [paper.optimize(seed=seed) for seed in (1, 2, 3)]


def test_paper_experiment_reproduces_table_iv(paper, paper_runs):
    alpha2 = paper.config["pso"]["alpha2"]
    fitness = np.array([r.fitness for r in paper_runs])
    for r in paper_runs:
        assert r.feasible and r.penalty == 0.0
        # The dense direct-mode re-check of the optimiser's answer respects every limit.
        assert r.verification.mode == "direct"
        factor = paper.config["pso"]["verify_factor"]
        assert r.verification.samples >= factor * paper.config["cost"]["samples"]
        assert r.verification.feasible
        assert max(r.verification.ratio[q].max() for q in ("tau", "qd", "qdd")) <= 1.0
        # The binding limit is active at the optimum: nothing is left on the table.
        assert r.verification.max_ratio() > 0.999
        assert r.t_u / r.t_f == pytest.approx(alpha2, abs=1e-4)
        assert abs(r.t_f / 10.498 - 1.0) < 0.005
    assert fitness.max() - fitness.min() <= 1e-4 * fitness.min()


def test_averaged_solution_is_feasible_and_between_the_runs(paper, paper_runs):
    x = np.mean([r.x for r in paper_runs], axis=0)
    ev = paper.evaluate(*x, mode="direct", samples=10 * paper.config["cost"]["samples"])
    assert ev.feasible
    assert min(r.t_f for r in paper_runs) <= ev.t_f <= max(r.t_f for r in paper_runs)


def test_history_is_monotone_and_ends_at_the_result(paper_runs):
    for r in paper_runs:
        h = np.asarray(r.history)
        assert h.shape == (101,)
        # With feasibility-first ranking the global best never gets worse once it is feasible.
        feasible_from = int(np.argmax(np.asarray(r.history_violation) == 0.0))
        assert np.all(np.diff(h[feasible_from:]) <= 1e-12)
        assert h[-1] == pytest.approx(r.fitness, rel=1e-12)
        assert np.allclose(r.history_x[-1], r.x)


SMALL = {"swarm_size": 16, "iterations": 20}


def test_same_seed_same_result_for_any_thread_count(paper):
    a = paper.optimize(seed=7, threads=1, **SMALL)
    b = paper.optimize(seed=7, threads=2, **SMALL)
    c = paper.optimize(seed=7, threads=3, **SMALL)
    for other in (b, c):
        assert np.array_equal(a.x, other.x)
        assert a.fitness == other.fitness
        assert np.array_equal(a.history, other.history)
    d = paper.optimize(seed=8, threads=2, **SMALL)
    assert not np.array_equal(a.x, d.x)


@pytest.mark.parametrize("bounds", ["clamp", "reflect", "fraction"])
def test_every_bound_handling_lands_on_a_feasible_plan(paper, bounds):
    r = paper.optimize(seed=3, bounds=bounds, swarm_size=30, iterations=60)
    assert r.feasible and r.verification.feasible
    t_f, t_u, t_a = r.x
    alpha1, alpha2 = paper.config["pso"]["alpha1"], paper.config["pso"]["alpha2"]
    assert 0 < t_f <= paper.config["pso"]["t_max"]
    assert alpha1 * t_f - 1e-12 <= t_u <= alpha2 * t_f + 1e-12
    assert 0 <= t_a < (t_f - t_u) / 2
    assert abs(t_f / 10.498 - 1.0) < 0.02


def test_paper_penalty_with_sigma_1_is_reported_infeasible_not_hidden(paper):
    # With sigma = 1 the paper's penalty is too weak for this problem: the swarm settles where the
    # limits are broken. Whatever it returns must say so.
    r = paper.optimize(seed=1, constraints="paper", sigma=1.0)
    if not r.feasible:
        assert r.penalty > 0 and r.violation > 0
        assert not r.verification.feasible
        assert r.verification.max_ratio() > 1.0
    else:  # if it does land on a feasible plan, the dense check must agree
        assert r.verification.feasible


def test_infeasible_problem_is_reported_as_such():
    # Torque limits no timing can meet: the gravity torque alone exceeds them.
    p = tetraj.load(PAPER, overrides=["robot.tau_max=[0.1, 0.1, 0.1, 0.1, 0.1, 0.1]"])
    r = p.optimize(seed=1, swarm_size=10, iterations=5)
    assert not r.feasible
    assert r.violation > 0 and r.penalty > 0
    assert not r.verification.feasible
    assert r.verification.binding.quantity == "tau"
    assert r.verification.binding.ratio > 1.0


def test_bad_pso_settings_raise_value_errors_naming_the_field(paper):
    with pytest.raises(ValueError, match="swarm_size"):
        paper.optimize(seed=1, swarm_size=0)
    with pytest.raises(ValueError, match="alpha"):
        paper.optimize(seed=1, alpha1=0.9, alpha2=0.8)
    with pytest.raises(ValueError, match="bounds"):
        paper.optimize(seed=1, bounds="bounce")


#: The optima of the examples (default settings: Table III, the configured seed) as the sampled cruise
#: gave them before the closed-form cruise existed (commit ddfcf48, on the development VM).
OPTIMA = {
    "paper.toml": (10.51779426872645, 8.41423541498116, 0.39884835006582564),
    "weld_seam.toml": (3.117099082634481, 2.3887544738830537, 0.2641723043757137),
}


@pytest.mark.parametrize("example", sorted(OPTIMA))
@pytest.mark.parametrize("cruise", ["closed_form", "sampled"])
def test_the_cruise_evaluation_keeps_the_examples_optimum(example, cruise):
    p = tetraj.load(Path(__file__).resolve().parents[2] / "examples" / example, {"cost.cruise": cruise})
    r = p.optimize(threads=2)
    np.testing.assert_allclose(r.x, OPTIMA[example], rtol=0, atol=1e-6)
    assert r.feasible and r.verification.feasible
