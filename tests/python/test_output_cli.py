"""What ``tetraj plan --runs N`` reports: the runs are the seeds S, S+1, ... (against Problem.optimize
in this process), and the "mean solution" is the arithmetic mean of the runs' x (against the runs'
own printed table and JSON values), re-evaluated (against Problem.evaluate)."""

from __future__ import annotations

import json
import re

import numpy as np
import pytest
import tetraj

# A short swarm: the three runs stop far apart, so a mean and a median differ by seconds.
SETS = ("pso.iterations=4", "pso.swarm_size=8")


@pytest.fixture(scope="module")
def plan3(run_cli, paper_toml, tmp_path_factory):
    path = tmp_path_factory.mktemp("plan3") / "plan.json"
    r = run_cli("plan", paper_toml, "--runs", "3", "--threads", "1", "--json", path, "--set", *SETS)
    assert r.returncode in (0, 3), r.stderr
    return r.stdout, json.loads(path.read_text(encoding="utf-8"))


def printed_runs(stdout):
    """(seed, t_f, t_u, t_a, fitness) of each row of the printed runs table."""
    rows = []
    for line in stdout.splitlines():
        m = re.match(r"^\s+(\d+)\s+(\d+)\s+([\d.]+)\s+([\d.]+)\s+([\d.]+)\s+([\d.]+)\s", line)
        if m:
            rows.append((int(m[2]), *map(float, m.groups()[2:6])))
    return rows


def test_runs_are_consecutive_seeds(plan3, paper_toml):
    _, doc = plan3
    p = tetraj.load(paper_toml, overrides=list(SETS))
    assert [r["seed"] for r in doc["runs"]] == [1, 2, 3]
    for r in doc["runs"]:
        own = p.optimize(seed=r["seed"], threads=1)
        assert r["x"] == list(own.x)  # same bits
        assert r["fitness"] == own.fitness


def test_mean_is_the_mean_of_the_runs(plan3, paper_toml):
    stdout, doc = plan3
    xs = np.array([r["x"] for r in doc["runs"]])
    assert xs.shape == (3, 3)
    mean = xs.sum(axis=0) / 3.0
    # a median (or any other statistic) would differ here by far more than the tolerance
    assert np.abs(np.median(xs, axis=0) - mean).max() > 0.1
    np.testing.assert_allclose(doc["mean"]["x"], mean, rtol=1e-15, atol=0)
    for key, v in zip(("t_f", "t_u", "t_a"), mean):
        assert doc["mean"][key] == pytest.approx(v, rel=1e-15)

    # the printed table and the printed mean, to their 4 decimals
    rows = printed_runs(stdout)
    assert [row[0] for row in rows] == [1, 2, 3]
    printed = np.array([row[1:4] for row in rows])
    np.testing.assert_allclose(printed, xs, rtol=0, atol=5.1e-5)
    line = next(ln for ln in stdout.splitlines() if ln.strip().startswith("t_f = "))
    shown = [float(v) for v in re.findall(r"t_[fua] = ([\d.]+) s", line)]
    np.testing.assert_allclose(shown, mean, rtol=0, atol=5.1e-5)

    # re-evaluated at that mean
    p = tetraj.load(paper_toml, overrides=list(SETS))
    ev = p.evaluate(*mean)
    assert doc["mean"]["J"] == ev.J and doc["mean"]["fitness"] == ev.fitness
    assert doc["feasible"] == (ev.feasible and doc["verification"]["feasible"])
