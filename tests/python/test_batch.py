"""Batch planning: plan_many on a thread pool gives exactly the serial results, one outcome per item
(issue #11, section 5: a bad item is its own error, never the batch's end); plan_config is the
picklable unit of work for a pool of one's own. The engines and the results table:
test_batch_engines.py."""

from __future__ import annotations

import pickle
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pytest
import tetraj
from tetraj.config import ConfigError, apply_overrides

SMALL = dict(swarm_size=10, iterations=10)


def same(a: tetraj.Result, b: tetraj.Result) -> bool:
    return (
        np.array_equal(a.x, b.x)
        and a.fitness == b.fitness
        and np.array_equal(a.history, b.history)
        and a.verification.J_e == b.verification.J_e
    )


def test_plan_many_equals_serial_runs_for_mixed_items(paper, paper_toml, paper_config):
    radius = apply_overrides(paper_config, {"path.corner_radius": 0.04})
    items = [paper, str(paper_toml), radius, paper]
    seeds = [1, 2, 3, 4]
    batch = [o.unwrap() for o in tetraj.plan_many(items, workers=2, seeds=seeds, **SMALL)]
    other = tetraj.load(paper_toml, {"path.corner_radius": 0.04})
    serial = [
        paper.optimize(seed=1, threads=1, **SMALL),
        paper.optimize(seed=2, threads=1, **SMALL),
        other.optimize(seed=3, threads=1, **SMALL),
        paper.optimize(seed=4, threads=1, **SMALL),
    ]
    assert len(batch) == 4
    for b, s in zip(batch, serial):
        assert same(b, s)
    assert batch[2].t_f != batch[0].t_f  # the radius changed the problem
    # More PSO threads per plan: still identical (the seed fixes the result).
    assert same(tetraj.plan_many([paper], threads_per_plan=2, seeds=[2], **SMALL)[0].result, serial[1])


def test_plan_many_forwards_modes(paper):
    (r,) = tetraj.plan_many([paper], cruise_speed=0.09, **SMALL)
    assert abs(r.result.best.sd_max - 0.09) < 1e-9


def test_plan_many_bad_arguments(paper):
    with pytest.raises(ValueError, match="workers = 0"):
        tetraj.plan_many([paper], workers=0)
    with pytest.raises(ValueError, match="threads_per_plan = 0"):
        tetraj.plan_many([paper], threads_per_plan=0)
    with pytest.raises(ValueError, match=r"seeds: 1 given, expected one per problem \(2\)"):
        tetraj.plan_many([paper, paper], seeds=[1])
    with pytest.raises(ConfigError, match=r"problems: expected a list of Problems.*got str"):
        tetraj.plan_many("examples/paper.toml")
    assert tetraj.plan_many([]) == []


def test_plan_many_one_bad_item_does_not_sink_the_others(paper, paper_toml):
    """#11 section 5: [good, bad, good] gives two results and one error naming the item."""
    outcomes = tetraj.plan_many([paper, 42, str(paper_toml)], seeds=[1, 2, 3], **SMALL)
    assert [o.index for o in outcomes] == [0, 1, 2]
    assert same(outcomes[0].result, paper.optimize(seed=1, threads=1, **SMALL))
    assert same(outcomes[2].result, paper.optimize(seed=3, threads=1, **SMALL))
    assert outcomes[2].file == str(paper_toml)
    bad = outcomes[1]
    assert bad.result is None and bad.error_type == "ConfigError"
    assert bad.error == "expected a tetraj.Problem, a TOML file path or a configuration dict, got int"
    with pytest.raises(
        tetraj.BatchItemError, match=r"^problems\[1\]: ConfigError: expected a tetraj.Problem"
    ):
        bad.unwrap()
    # A bad optimiser setting is every item's error, each named
    (only,) = tetraj.plan_many([paper], swarm_size=0)
    assert only.error_type == "ConfigError" and "pso.swarm_size" in only.error


def test_plan_config_result_pickles_and_runs_in_a_process_pool(paper, paper_toml):
    local = tetraj.plan_config(paper_toml, ["pso.seed=5"], **SMALL)
    assert same(local, paper.optimize(seed=5, threads=1, **SMALL))
    back = pickle.loads(pickle.dumps(local))
    assert same(back, local) and back.best.binding == local.best.binding
    with ProcessPoolExecutor(max_workers=1) as pool:
        remote = pool.submit(tetraj.plan_config, str(paper_toml), ["pso.seed=5"], **SMALL).result()
    assert same(remote, local)
