"""Batches on every engine (threads, processes, a real Dask LocalCluster, a local Ray): 20 problems, one
of them bad and one infeasible, each row compared bit for bit with the problem planned alone; the
results table (literal header), resume after an interruption (Ctrl-C and a real SIGINT), the progress
bar on a terminal, and the time-energy front of the paper's example.

Dask and Ray are extras of the test job (scripts/run.sh): without them these tests fail, they never skip.
"""

from __future__ import annotations

import csv
import json
import os
import pty
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import tetraj
from dask.distributed import LocalCluster
from tetraj.batch.cli import front_points
from tetraj.cli import main as cli_main
from tetraj.plots import front_figure

#: Tiny problems: a coarse IK grid, few samples, a small swarm (each plan takes a few ms).
TINY = ["ik.ds=0.004", "cost.samples=200", "pso.verify_factor=1", "pso.swarm_size=6", "pso.iterations=4"]

#: 20 cases: 18 good ones, one bad configuration (index 7), one infeasible (index 13).
CASES: list[dict] = [
    {"path.corner_radius": r, "cost.w2": w, "pso.seed": 10 * i + j}
    for i, r in enumerate((0.02, 0.025, 0.03, 0.035, 0.04, 0.045))
    for j, w in enumerate((1e-4, 2e-4, 4e-4))
]
CASES.insert(7, {"pso.bounds": "sideways"})
CASES.insert(13, {"robot.qd_max": 0.01})
BAD, INFEASIBLE = 7, 13

#: The columns of this spec's table, written out.
HEADER = [
    "index",
    "problem",
    "file",
    "path.corner_radius",
    "cost.w2",
    "pso.seed",
    "pso.bounds",
    "robot.qd_max",
    "seed",
    "t_f",
    "t_u",
    "t_a",
    "J",
    "J_e",
    "feasible",
    "binding",
    "binding_ratio",
    "wall_time",
    "status",
    "error_type",
    "error",
    "digest",
]


def _toml(value) -> str:
    return json.dumps(value)  # numbers and strings read the same in TOML


@pytest.fixture(scope="module")
def spec(tmp_path_factory, paper_toml) -> Path:
    """The spec file of the 20 cases (docs/batch.md format)."""
    lines = [f"base = {_toml(str(paper_toml))}", "set = [" + ", ".join(_toml(s) for s in TINY) + "]", ""]
    for case in CASES:
        lines.append("[[cases]]")
        lines += [f"{k} = {_toml(v)}" for k, v in case.items()]
    path = tmp_path_factory.mktemp("spec") / "sweep.toml"
    path.write_text("\n".join(lines) + "\n")
    return path


@pytest.fixture(scope="module")
def alone(paper_toml) -> list:
    """Each case planned alone, one after the other: its Result, or the exception it raised."""
    out = []
    for case in CASES:
        overrides = TINY + [f"{k}={_toml(v)}" for k, v in case.items()]
        try:
            out.append(tetraj.load(paper_toml, overrides).optimize(threads=1))
        except Exception as e:  # noqa: BLE001
            out.append(e)
    return out


def _check_rows(rows: list[dict], alone: list) -> None:
    """Every row against the problem planned alone (values, not the code's own output)."""
    assert [r["index"] for r in rows] == list(range(len(CASES)))
    for row, ref in zip(rows, alone):
        if isinstance(ref, Exception):
            assert row["status"] == "error" and row["error_type"] == type(ref).__name__
            assert row["error"] == str(ref) and row["t_f"] is None
            continue
        assert (row["t_f"], row["t_u"], row["t_a"]) == (ref.t_f, ref.t_u, ref.t_a)
        assert (row["J"], row["J_e"], row["seed"]) == (ref.J, ref.J_e, ref.seed)
        assert row["feasible"] == ref.feasible
        assert row["binding"] == ref.verification.binding.label
        assert row["binding_ratio"] == ref.verification.binding.ratio
        assert row["status"] == ("feasible" if ref.feasible else "INFEASIBLE")


def test_the_cases_are_what_the_batch_needs(alone):
    assert len(CASES) >= 20
    assert isinstance(alone[BAD], tetraj.ConfigError) and "pso.bounds" in str(alone[BAD])
    assert not alone[INFEASIBLE].feasible
    good = [r for i, r in enumerate(alone) if i not in (BAD, INFEASIBLE)]
    assert all(r.feasible for r in good)
    assert len({r.t_f for r in good}) > 5  # the cases are different problems


@pytest.mark.parametrize(
    ("engine", "workers"), [("threads", 1), ("threads", 3), ("processes", 2), ("dask", 2), ("ray", 2)]
)
def test_batch_on_every_engine_equals_each_problem_alone(engine, workers, spec, alone, tmp_path, paper_toml):
    batch = tetraj.plan_batch(spec, engine=engine, workers=workers, out=tmp_path)
    assert not batch.interrupted and batch.total == len(CASES) and batch.resumed == 0
    _check_rows(batch.rows, alone)
    for o, ref in zip(batch.outcomes, alone):
        if o.ok:
            assert (o.result.x == ref.x).all() and (o.result.history == ref.history).all()
    bad = batch.outcomes[BAD]
    assert bad.result is None and bad.error_type == "ConfigError" and bad.file == str(paper_toml)
    assert bad.keys == {"pso.bounds": "sideways"} and bad.name == "paper pso.bounds=sideways"
    assert "INFEASIBLE: worst constraint qd of joint" in batch.outcomes[INFEASIBLE].error
    # The table on disk: the literal header, and every value back bit for bit.
    with open(tmp_path / "results.csv", newline="") as f:
        table = list(csv.reader(f))
    assert table[0] == HEADER
    assert len(table) == len(CASES) + 1
    for line, ref in zip(table[1:], alone):
        row = dict(zip(HEADER, line))
        if isinstance(ref, Exception):
            assert row["status"] == "error" and row["t_f"] == ""
        else:
            assert float(row["t_f"]) == ref.t_f and float(row["J_e"]) == ref.J_e
            assert row["feasible"] == ("yes" if ref.feasible else "no")
    doc = json.loads((tmp_path / "results.json").read_text())
    assert doc["header"] == HEADER and doc["interrupted"] is False
    _check_rows(doc["rows"], alone)


def test_bad_items_name_their_index_and_file(paper_toml, tmp_path):
    missing = tmp_path / "missing.toml"
    items = [str(paper_toml), str(missing), 42]
    outcomes = tetraj.plan_many(items, swarm_size=6, iterations=4)
    assert [o.index for o in outcomes] == [0, 1, 2]
    assert outcomes[0].ok and outcomes[0].result.feasible
    assert outcomes[1].error_type == "FileNotFoundError" and outcomes[1].file == str(missing)
    assert str(missing) in outcomes[1].error
    assert outcomes[2].error_type == "ConfigError" and "got int" in outcomes[2].error
    with pytest.raises(tetraj.BatchItemError, match=r"problems\[1\] \(.*missing\.toml\): FileNotFoundError"):
        outcomes[1].unwrap()


@pytest.mark.parametrize("engine", ["threads", "processes"])
def test_interrupted_batch_keeps_what_finished_and_resumes(engine, spec, alone, tmp_path):
    seen = []

    def stop_after_five(outcome, finished, total):
        seen.append(outcome.index)
        if finished == 5:
            raise KeyboardInterrupt  # as a Ctrl-C during the batch

    batch = tetraj.plan_batch(spec, engine=engine, workers=2, out=tmp_path, on_outcome=stop_after_five)
    assert batch.interrupted and len(batch.outcomes) == 5
    kept = json.loads((tmp_path / "results.json").read_text())["rows"]
    assert sorted(r["index"] for r in kept) == sorted(seen)
    resumed = tetraj.plan_batch(spec, workers=2, out=tmp_path)
    assert resumed.resumed == 5 and not resumed.interrupted
    assert all(o.result is None for o in resumed.outcomes if o.index in seen)  # read back, not replanned
    _check_rows(resumed.rows, alone)
    # A changed setting replans the rows it changes (the digest differs).
    again = tetraj.plan_batch(spec, workers=2, out=tmp_path, iterations=3)
    assert again.resumed == 0


@pytest.mark.parametrize("engine", ["threads", "processes"])
def test_cli_sigint_stops_cleanly_and_the_rerun_resumes(engine, spec, alone, tmp_path, cli_env):
    out = tmp_path / "out"
    base = [sys.executable, "-m", "tetraj", "batch", str(spec), "--engine", engine, "--out", str(out)]
    cmd = base + ["--workers", "1"]
    slow = ["--set", "pso.swarm_size=20", "pso.iterations=300"]  # ~0.12 s a plan: time to interrupt
    # A new session: the Ctrl-C goes to the whole process group, as from a terminal.
    proc = subprocess.Popen(
        cmd + slow,
        env=cli_env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
    )
    csv_path = out / "results.csv"
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and (
        not csv_path.exists() or len(csv_path.read_text().splitlines()) < 3
    ):
        time.sleep(0.05)
    sent = time.monotonic()
    os.killpg(proc.pid, signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    print(
        f"{engine}: exit {proc.returncode} {time.monotonic() - sent:.2f} s after Ctrl-C"
    )  # measured, not asserted
    assert proc.returncode == 130, err
    assert "tetraj: interrupted:" in err and "run the same command to resume" in err
    before = json.loads((out / "results.json").read_text())
    kept = len(before["rows"])
    assert 2 <= kept < len(CASES) and before["interrupted"] is True
    assert len(csv_path.read_text().splitlines()) == kept + 1
    rerun = subprocess.run(
        base + ["--workers", "2"] + slow,
        env=cli_env,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert rerun.returncode == 3  # the bad and the infeasible problem
    assert (
        f"{len(CASES)} of {len(CASES)} problem(s): " in rerun.stdout and f"; {kept} read back" in rerun.stdout
    )
    after = json.loads((out / "results.json").read_text())["rows"]
    assert [r["index"] for r in after] == list(range(len(CASES)))
    assert [r for r in after if r["index"] in {k["index"] for k in before["rows"]}] == before["rows"]


def test_progress_bar_on_a_terminal_and_quiet_otherwise(spec, cli_env, tmp_path):
    cmd = [sys.executable, "-m", "tetraj", "batch", str(spec), "--workers", "2"]
    master, slave = pty.openpty()
    env = dict(cli_env, COLUMNS="120", TERM="xterm")
    proc = subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=slave, text=True)
    os.close(slave)
    stdout, _ = proc.communicate(timeout=120)
    chunks = []
    while True:
        try:
            data = os.read(master, 65536)
        except OSError:
            break
        if not data:
            break
        chunks.append(data)
    os.close(master)
    shown = b"".join(chunks).decode(errors="replace")
    assert proc.returncode == 3
    assert "batch" in shown and f"{len(CASES)}/{len(CASES)}" in shown and "1 infeasible, 1 error(s)" in shown
    bar = next(line for line in re.sub(r"\x1b\[[0-9;?]*[A-Za-z]", "", shown).splitlines() if "20/20" in line)
    print(f"progress output: {bar.strip()}")  # for the record (pytest -s)
    quiet = subprocess.run(cmd, env=cli_env, capture_output=True, text=True, timeout=120)
    assert quiet.returncode == 3 and quiet.stderr == ""
    assert quiet.stdout.splitlines()[0].split() == ["#", "t_f", "[s]", "J", "J_e", "status", "problem"]


def test_front_of_the_paper_example(paper_toml, tmp_path, cli_env):
    out = tmp_path / "front"
    args = ["front", str(paper_toml), "--w2", "5e-5", "1e-3", "--out", str(out), "--set", *TINY]
    args += ["pso.iterations=30", "pso.swarm_size=12"]
    assert cli_main(args) == 0
    assert (out / "front.png").stat().st_size > 10_000
    with open(out / "results.csv", newline="") as f:
        table = list(csv.DictReader(f))
    assert list(table[0]) == HEADER[:3] + ["cost.w2"] + HEADER[8:]
    # The paper's weight (w2 = 2e-4, Table III) is added to the sweep.
    assert sorted(float(r["cost.w2"]) for r in table) == [5e-5, 2e-4, 1e-3]
    # Each row is the problem planned alone with that weight.
    for r in table:
        ref = tetraj.load(
            paper_toml, TINY + ["pso.iterations=30", "pso.swarm_size=12", f"cost.w2={r['cost.w2']}"]
        )
        res = ref.optimize(threads=1)
        assert float(r["t_f"]) == res.t_f and float(r["J_e"]) == res.J_e
    by_w2 = sorted(table, key=lambda r: float(r["cost.w2"]))
    # The plotted line is the table; the marked point is the paper's weights.
    rows = json.loads((out / "results.json").read_text())["rows"]
    ax = front_figure(front_points(rows), 2e-4).axes[0]
    line, mark = ax.lines[0], ax.lines[1]
    assert list(line.get_xdata()) == [float(r["J_e"]) for r in by_w2]
    assert list(line.get_ydata()) == [float(r["t_f"]) for r in by_w2]
    paper_row = next(r for r in table if float(r["cost.w2"]) == 2e-4)
    assert list(mark.get_xdata()) == [float(paper_row["J_e"])] and list(mark.get_ydata()) == [
        float(paper_row["t_f"])
    ]


def test_cli_batch_on_a_running_dask_scheduler(paper_toml, tmp_path, capsys):
    """--engine dask --scheduler ADDRESS: the tasks go to an existing cluster (here a LocalCluster
    started by the test, as `dask scheduler` + `dask worker` would be)."""
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        argv = ["batch", str(paper_toml), "--grid", "pso.seed=[3, 4, 5]", "--engine", "dask"]
        argv += ["--scheduler", cluster.scheduler_address, "--out", str(tmp_path), "--set", *TINY]
        assert cli_main(argv) == 0
    assert "3 of 3 problem(s): 3 feasible" in capsys.readouterr().out
    rows = json.loads((tmp_path / "results.json").read_text())["rows"]
    for row, seed in zip(rows, (3, 4, 5)):
        alone = tetraj.load(paper_toml, TINY).optimize(seed=seed, threads=1)
        assert (row["seed"], row["t_f"], row["J_e"]) == (seed, alone.t_f, alone.J_e)
