"""Batch planning: plan_many on a thread pool gives exactly the serial results; plan_config is the
picklable unit of work for process pools and cluster engines."""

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
    batch = tetraj.plan_many(items, workers=2, seeds=seeds, **SMALL)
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
    assert same(tetraj.plan_many([paper], threads_per_plan=2, seeds=[2], **SMALL)[0], serial[1])


def test_plan_many_forwards_modes(paper):
    (r,) = tetraj.plan_many([paper], cruise_speed=0.09, **SMALL)
    assert abs(r.best.sd_max - 0.09) < 1e-9


def test_plan_many_bad_arguments(paper):
    with pytest.raises(ValueError, match="workers = 0"):
        tetraj.plan_many([paper], workers=0)
    with pytest.raises(ValueError, match="threads_per_plan = 0"):
        tetraj.plan_many([paper], threads_per_plan=0)
    with pytest.raises(ValueError, match=r"seeds: 1 given, expected one per problem \(2\)"):
        tetraj.plan_many([paper, paper], seeds=[1])
    with pytest.raises(ConfigError, match=r"problems\[1\]: expected a tetraj.Problem"):
        tetraj.plan_many([paper, 42], **SMALL)
    with pytest.raises(ConfigError, match=r"pso\.swarm_size"):
        tetraj.plan_many([paper], swarm_size=0)
    assert tetraj.plan_many([]) == []


def test_plan_config_result_pickles_and_runs_in_a_process_pool(paper, paper_toml):
    local = tetraj.plan_config(paper_toml, ["pso.seed=5"], **SMALL)
    assert same(local, paper.optimize(seed=5, threads=1, **SMALL))
    back = pickle.loads(pickle.dumps(local))
    assert same(back, local) and back.best.binding == local.best.binding
    with ProcessPoolExecutor(max_workers=1) as pool:
        remote = pool.submit(tetraj.plan_config, str(paper_toml), ["pso.seed=5"], **SMALL).result()
    assert same(remote, local)
