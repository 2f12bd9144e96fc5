"""Batch planning: plan_many on a thread pool gives exactly the serial results, one outcome per item
(issue #11, section 5: a bad item is its own error, never the batch's end); plan_config is the
picklable unit of work for a pool of one's own. The engines and the results table:
test_batch_engines.py."""

from __future__ import annotations

import csv
import json
import pickle
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pytest
import tetraj
from tetraj.batch.spec import expand, load_spec
from tetraj.cli import main as cli_main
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


TINY = ["ik.ds=0.004", "cost.samples=200", "pso.verify_factor=1", "pso.swarm_size=6", "pso.iterations=4"]


def test_example_sweep_spec_expands_to_cases_times_grid(repo_root):
    spec = repo_root / "examples" / "sweep.toml"
    batch = tetraj.plan_batch(spec, overrides=TINY, workers=2)
    assert batch.keys == ["mode.cruise_speed", "path.corner_radius", "cost.w2", "mode.total_time"]
    names = [o.name for o in batch.outcomes]
    assert (
        len(names) == 12 and names[0] == "paper mode.cruise_speed=0.08 path.corner_radius=0.02 cost.w2=0.0001"
    )
    assert names[-1] == "paper mode.total_time=12.0 path.corner_radius=0.04 cost.w2=0.0002"
    paper_toml = repo_root / "examples" / "paper.toml"
    for o in batch.outcomes:
        sets = ["pso.iterations=50", *TINY] + [f"{k}={v}" for k, v in o.keys.items()]
        alone = tetraj.load(paper_toml, sets).optimize(threads=1)
        assert same(o.result, alone)
    assert {round(o.result.best.sd_max, 12) for o in batch.outcomes[:6]} == {0.08}
    assert {o.result.t_f for o in batch.outcomes[6:]} == {12.0}


def test_cli_batch_of_a_folder_with_a_grid_and_problem_files(repo_root, tmp_path, capsys):
    folder = tmp_path / "cells"
    folder.mkdir()
    for name in ("a_paper.toml", "b_weld.toml"):
        src = "paper.toml" if name == "a_paper.toml" else "weld_seam.toml"
        (folder / name).write_text((repo_root / "examples" / src).read_text())
    (folder / "c_broken.toml").write_text("[robot\n")
    out = tmp_path / "out"
    argv = ["batch", str(folder), "--grid", "pso.seed=[1, 2]", "--out", str(out), "--problem-files"]
    code = cli_main(argv + ["--set", *TINY])
    printed = capsys.readouterr().out
    assert code == 3  # the broken file is an error row
    with open(out / "results.csv", newline="") as f:
        table = list(csv.reader(f))
    assert table[0] == [
        "index", "problem", "file", "pso.seed", "seed", "t_f", "t_u", "t_a", "J", "J_e", "feasible",
        "binding", "binding_ratio", "wall_time", "status", "error_type", "error", "digest",
    ]  # fmt: skip
    rows = [dict(zip(table[0], r)) for r in table[1:]]
    assert [r["problem"] for r in rows] == [
        "a_paper pso.seed=1", "a_paper pso.seed=2", "b_weld pso.seed=1", "b_weld pso.seed=2",
        "c_broken pso.seed=1", "c_broken pso.seed=2",
    ]  # fmt: skip
    assert [r["status"] for r in rows] == ["feasible"] * 4 + ["error"] * 2
    assert rows[4]["error_type"] == "ConfigError" and rows[4]["file"] == str(folder / "c_broken.toml")
    assert "6 of 6 problem(s): 4 feasible, 0 infeasible, 2 error(s)" in printed
    weld = tetraj.load(folder / "b_weld.toml", TINY).optimize(seed=2, threads=1)
    assert float(rows[3]["t_f"]) == weld.t_f and rows[3]["seed"] == "2"
    files = sorted(p.name for p in (out / "problems").iterdir())
    assert files == [
        "0000-a_paper_pso.seed=1",
        "0001-a_paper_pso.seed=2",
        "0002-b_weld_pso.seed=1",
        "0003-b_weld_pso.seed=2",
    ]
    doc = json.loads((out / "problems" / "0003-b_weld_pso.seed=2" / "result.json").read_text())
    assert doc["result"]["t_f"] == weld.t_f and doc["keys"] == {"pso.seed": 2}
    with open(out / "problems" / "0003-b_weld_pso.seed=2" / "trajectory.csv") as f:
        assert f.readline().startswith("t,s,sd,sdd,q1,")


@pytest.mark.parametrize(
    ("spec_text", "argv", "message"),
    [
        (
            'base = "x.toml"\nfolder = "y"\n',
            [],
            "expected exactly one of base, configs, folder, got ['base', 'folder']",
        ),
        (
            'base = "x.toml"\nsweep = 1\n',
            [],
            "unknown key 'sweep' (expected base, configs, folder, set, cases, grid)",
        ),
        (
            'base = "x.toml"\n[grid]\ncost.w2 = 1e-4\n',
            [],
            "grid.cost.w2: expected a non-empty list of values, got 0.0001",
        ),
        (
            'base = "x.toml"\n',
            ["--engine", "threads", "--scheduler", "tcp://h:1"],
            "--scheduler: only with --engine dask",
        ),
        ('base = "x.toml"\n', ["--grid", "cost.w2=1e-4"], "--grid cost.w2=1e-4: expected KEY=[V1, V2, ...]"),
    ],
)
def test_cli_batch_bad_spec_is_exit_2_with_one_line(tmp_path, capsys, spec_text, argv, message):
    spec = tmp_path / "spec.toml"
    spec.write_text(spec_text)
    assert cli_main(["batch", str(spec), *argv]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err, err


def test_spec_with_a_list_of_configs_is_anchored_to_the_spec_file(repo_root, tmp_path):
    sub = tmp_path / "cells"
    sub.mkdir()
    (sub / "seam.toml").write_text((repo_root / "examples" / "weld_seam.toml").read_text())
    spec = tmp_path / "spec.toml"
    spec.write_text('configs = ["cells/seam.toml", "cells/none.toml"]\n[grid]\ncost.w2 = [1e-4, 2e-4]\n')
    jobs = expand(load_spec(spec))
    assert [(j["index"], j["name"], j["file"]) for j in jobs] == [
        (0, "seam cost.w2=0.0001", str(sub / "seam.toml")),
        (1, "seam cost.w2=0.0002", str(sub / "seam.toml")),
        (2, "none cost.w2=0.0001", str(sub / "none.toml")),
        (3, "none cost.w2=0.0002", str(sub / "none.toml")),
    ]
    assert jobs[1]["overrides"] == {"cost.w2": 2e-4} and jobs[1]["config"]["path"]["type"] == "segments"
    assert jobs[2]["error"] == ("FileNotFoundError", f"{sub / 'none.toml'}: No such file or directory")
