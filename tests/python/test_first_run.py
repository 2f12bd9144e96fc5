"""The first run, as a newcomer meets it: the README's quick start and Python snippet run as written,
and the terminal output says what it means (INFEASIBLE once and why, the tables' headings, the Table IV
citation only for the paper's robot, tetraj check's wording, --set before CONFIG, the exit codes in
the help, the batch's remaining time, every written file counted)."""

from __future__ import annotations

import io
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import tetraj
from tetraj.batch.cli import _Progress

X_PAPER = ("10.498", "8.394", "0.568")  # the paper's own x (Table IV's mean)
FAST = ["--threads", "2", "--set", "pso.swarm_size=20", "pso.iterations=20"]


REPO_ROOT = Path(__file__).resolve().parents[2]


def _readme_block(heading: str) -> str:
    """The README's first fenced block after the line ``heading``."""
    text = (REPO_ROOT / "README.md").read_text(encoding="utf-8")
    return re.search(rf"{re.escape(heading)}\n.*?```\w*\n(.*?)```", text, re.S).group(1)


def test_the_readme_python_snippet_runs_as_written(monkeypatch):
    monkeypatch.chdir(REPO_ROOT)
    names: dict = {}
    exec(compile(_readme_block("### In Python"), "README.md", "exec"), names)  # noqa: S102 (the README's own code)
    te, p = names["te"], names["p"]
    # the timing the snippet builds: sd = 0.05 sin(pi s / L) from rest to rest, t = integral ds / sd
    s = np.linspace(0.0, p.path_length, 201)
    sd = 0.05 * np.sin(np.pi * s / p.path_length)
    t = np.sum(2 * np.diff(s) / (sd[1:] + sd[:-1]))  # constant path acceleration between gridpoints
    assert te.t_f == pytest.approx(t, rel=1e-9)


def test_the_readme_quick_start_evaluate_says_why_it_is_infeasible_once(run_cli, cli_env):
    line = next(
        ln for ln in _readme_block("### On the command line").splitlines() if ln.startswith("tetraj evaluate")
    )
    args = line.split("#")[0].split()[1:]
    assert args == ["evaluate", "examples/paper.toml", *X_PAPER, "--json", "-"]
    assert "exit 3, INFEASIBLE" in line  # the README says what to expect
    for argv in (args, args[:-2]):  # as written (the text on stderr), and the text on stdout
        run = subprocess.run(  # stdout and stderr on one stream, as on a terminal
            [sys.executable, "-m", "tetraj", *argv],
            cwd=REPO_ROOT,
            env=cli_env,
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
            timeout=120,
        )
        assert run.returncode == 3
        infeasible = [ln for ln in run.stdout.splitlines() if ln.startswith("INFEASIBLE")]
        assert len(infeasible) == 1, run.stdout
        assert "worst constraint qdd of joint 1 reaches" in infeasible[0] and "x its limit" in infeasible[0]
    # on two streams (a pipe each), it is on both: a redirected stdout still leaves it on the terminal
    split = run_cli("evaluate", "examples/paper.toml", *X_PAPER)
    assert split.returncode == 3
    assert [ln for ln in split.stdout.splitlines() if ln.startswith("INFEASIBLE")] == infeasible
    assert [ln for ln in split.stderr.splitlines() if ln.startswith("INFEASIBLE")] == infeasible


def test_the_readme_says_how_to_reach_the_cli_and_the_extras_of_a_checkout():
    text = (REPO_ROOT / "README.md").read_text(encoding="utf-8")
    assert "source .venv/bin/activate" in text and ".venv/bin/tetraj" in text
    assert 'pip install "tetraj[' not in text  # the quick start runs in a checkout
    assert ".venv/bin/pip install '.[robots]'" in text


def test_the_max_value_block_has_joint_columns_and_units(run_cli, paper):
    run = run_cli("evaluate", "examples/paper.toml", "10.5178", "8.4142", "0.7503")
    lines = run.stdout.splitlines()
    i = next(k for k, ln in enumerate(lines) if ln.strip().startswith("max |value|"))
    assert lines[i].split() == ["max", "|value|", *(f"{w}" for j in range(6) for w in ("joint", str(j + 1)))]
    ev = paper.evaluate(10.5178, 8.4142, 0.7503)
    units = {"q": "rad", "qd": "rad/s", "qdd": "rad/s^2", "tau": "N m"}
    for k, q in enumerate(ev.quantities):
        label, *cells = lines[i + 1 + k].rsplit(None, 6)
        assert label.strip() == f"{q} [{units[q]}]"
        np.testing.assert_allclose([float(c) for c in cells], ev.max_abs[q], rtol=5e-3, atol=1e-12)


def test_the_runs_table_cites_table_iv_for_the_paper_robot_only(run_cli, paper_toml):
    cite = "Runs (cf. the paper's Table IV; structured evaluation on the optimiser's grid)"
    run = run_cli("plan", paper_toml, *FAST)
    assert run.returncode == 0 and cite in run.stdout.splitlines()
    other = run_cli("plan", paper_toml, *FAST, "robot.mass=[1.5,3.5,1.5,3.0,2.5,0.6]")  # not Table I
    assert other.returncode == 0, other.stderr
    assert "Runs (structured evaluation on the optimiser's grid)" in other.stdout.splitlines()
    assert "Table IV" not in other.stdout


def test_check_numbers_the_corners_names_junctions_and_redundancy_only_when_there_is_some(
    run_cli, paper_toml
):
    run = run_cli("check", paper_toml)
    assert run.returncode == 0, run.stderr
    out = run.stdout
    # the paper's closed polygon P1..P4: corners 1..4 along the path, at points 2, 3, 4 and 1
    corners = re.findall(r"corner +(\d+) \(point +(\d+)\)", out)
    assert corners == [("1", "2"), ("2", "3"), ("3", "4"), ("4", "1")]
    assert re.search(r"^ +junction +s \[m\]", out, re.M) and "at every joint" not in out
    assert "Task: pose (6-D); 6 joints: not redundant" in out and "spare" not in out
    free_axis = run_cli("check", paper_toml, "--set", "ik.task=tool_axis")  # 6 joints, 5-D task
    assert "Task: position and tool z axis (5-D); 6 joints, 1 spare, resolved by the flow" in free_axis.stdout


@pytest.mark.parametrize("where", ["before", "after"])
def test_set_before_or_after_config(run_cli, paper_toml, where):
    sets = ["--set", "cost.w2=0", "pso.seed=3"]
    args = [*sets, str(paper_toml), *X_PAPER] if where == "before" else [str(paper_toml), *X_PAPER, *sets]
    run = run_cli("evaluate", *args, "--json", "-")
    assert run.returncode == 3, run.stderr
    doc = __import__("json").loads(run.stdout)
    assert doc["config"]["cost"]["w2"] == 0 and doc["config"]["pso"]["seed"] == 3
    assert doc["J"] == pytest.approx(doc["config"]["cost"]["w1"] * float(X_PAPER[0]), rel=1e-12)  # J = w1 t_f


def test_help_names_every_exit_code(run_cli):
    run = run_cli("--help")
    assert run.returncode == 0
    assert "Exit codes: 0 ok, 2 user error, 3 infeasible plan, 130 interrupted (Ctrl-C)." in run.stdout


class _Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_the_batch_progress_labels_the_remaining_time():
    stream = _Terminal()
    bar = _Progress(stream, "batch")
    bar.update(tetraj.Outcome(index=0, name="a", file=None, keys={}, row={"status": "feasible"}), 1, 4)
    bar.close()
    text = re.sub(r"\x1b\[[0-9;?]*[A-Za-z]", "", stream.getvalue())  # without the colours
    assert re.search(r"1/4 0 infeasible, 0 error\(s\), (-|\d+):[-\d]{2}:[-\d]{2} remaining", text), text


def test_wrote_n_files_counts_every_file_written(run_cli, paper_toml, tmp_path):
    out = tmp_path / "out"
    run = run_cli("plan", paper_toml, "--out", out, "--export", "urscript,ros2", "--report", *FAST)
    assert run.returncode == 0, run.stderr
    line = next(ln for ln in run.stdout.splitlines() if ln.startswith("Wrote "))
    n, names = re.fullmatch(r"Wrote (\d+) file\(s\) to .*?: (.*)", line).groups()
    listed = names.split(", ")
    assert int(n) == len(listed) and sorted(listed) == sorted(p.name for p in out.iterdir())
    assert {"trajectory.script", "trajectory_goal.yaml", "report.html", "result.json"} <= set(listed)


def test_install_hints_name_the_checkout_or_pypi(monkeypatch, tmp_path):
    from tetraj import install_hint as ih

    assert ih.install_hint("robots") == f"pip install '{REPO_ROOT}[robots]'"  # the tests run in the checkout
    # installed elsewhere (no pyproject.toml two folders up): pip's direct_url.json says where from
    monkeypatch.setattr(ih, "__file__", str(tmp_path / "site" / "tetraj" / "install_hint.py"))

    class Dist:
        def __init__(self, text):
            self.text = text

        def read_text(self, name):
            assert name == "direct_url.json"
            return self.text

    import importlib.metadata as metadata

    url = '{"url": "file:///home/me/tetraj%20src", "dir_info": {}}'
    monkeypatch.setattr(metadata, "distribution", lambda name: Dist(url))
    assert ih.install_hint("ros2") == "pip install '/home/me/tetraj src[ros2]'"
    monkeypatch.setattr(metadata, "distribution", lambda name: Dist(None))  # from an index: no file
    assert ih.install_hint("ros2") == "pip install 'tetraj[ros2]'"
    # a wheel built in a checkout (the test command installs build/wheel/*.whl): that checkout
    checkout = tmp_path / "src"
    (checkout / "python" / "tetraj").mkdir(parents=True)
    (checkout / "pyproject.toml").write_text("[project]\nname = 'tetraj'\n")
    wheel = f"file://{checkout}/build/wheel/tetraj-0.1.0-cp311-cp311-linux_x86_64.whl"
    monkeypatch.setattr(
        metadata, "distribution", lambda name: Dist(f'{{"url": "{wheel}", "archive_info": {{}}}}')
    )
    assert ih.install_hint("ros2") == f"pip install '{checkout}[ros2]'"
    stray = '{"url": "file:///tmp/tetraj-0.1.0-cp311-cp311-linux_x86_64.whl", "archive_info": {}}'
    monkeypatch.setattr(metadata, "distribution", lambda name: Dist(stray))  # a wheel outside a checkout
    assert ih.install_hint("ros2") == "pip install 'tetraj[ros2]'"


def test_import_tetraj_leaves_out_what_it_does_not_need(cli_env):
    # no timing asserted (docs/performance.md has the figures): what `import tetraj` loads. The batch
    # engines import multiprocessing, concurrent.futures, socket, logging and their libraries when they
    # run; the figures import matplotlib when the first one is drawn.
    code = (
        "import sys, tetraj, tetraj.plots; heavy = ('multiprocessing', 'concurrent.futures', 'socket', "
        "'logging', 'matplotlib', 'importlib.metadata', 'dask', 'ray'); "
        "print(','.join(m for m in heavy if m in sys.modules)); print(tetraj.plan_many.__module__)"
    )
    run = subprocess.run(
        [sys.executable, "-c", code], env=cli_env, capture_output=True, text=True, timeout=60
    )
    assert run.returncode == 0, run.stderr
    assert run.stdout.splitlines() == ["", "tetraj.batch.run"]  # nothing heavy
