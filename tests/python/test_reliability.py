"""Reliability: infeasible problems are reported as such, output files are atomic, configuration
files are data only, Ctrl-C stops a long plan from the CLI, and a seed gives bit-identical results
for 1, 2 and 4 threads."""

from __future__ import annotations

import json
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import tetraj
from tetraj import export
from tetraj.cli import main
from tetraj.config import ConfigError

REPO = Path(__file__).resolve().parents[2]
PAPER = REPO / "examples" / "paper.toml"


# ---- t_max too small for any feasible plan ------------------------------------------------------


@pytest.fixture(scope="module")
def short_box():
    """The paper's problem with pso.t_max = 5 s, about half the feasible optimum t_f = 10.52 s."""
    p = tetraj.load(PAPER, overrides=["pso.t_max=5"])
    return p, p.optimize(seed=1, swarm_size=12, iterations=15, threads=2)


def test_t_max_too_small_is_reported_infeasible_with_what_where_and_how_much(short_box):
    p, r = short_box
    assert not r.feasible and not r.verification.feasible
    assert r.t_f == pytest.approx(5.0, abs=1e-12)  # pressed against the box's upper bound
    bad = r.violations()
    assert bad and bad == sorted(bad, key=lambda b: -b.ratio)
    worst = bad[0]
    assert worst.quantity in ("tau", "qd", "qdd") and 0 <= worst.joint < p.dof and worst.ratio > 1.0
    # Oracle: the trajectory itself, sampled densely in direct mode (IK + RNEA at every sample),
    # reaches the reported value at the reported time and place.
    tr = p.sample(*r.x, dt=1e-3, mode="direct")
    series = {"tau": tr.tau, "qd": tr.qd, "qdd": tr.qdd}[worst.quantity][:, worst.joint]
    limit = p.limits[worst.quantity][worst.joint]
    assert np.max(np.abs(series)) / limit == pytest.approx(worst.ratio, rel=2e-3)
    k = int(np.argmax(np.abs(series)))
    assert abs(tr.t[k] - worst.t) < 5e-3
    assert abs(tr.s[k] - worst.s) < 1e-2
    assert p.path.segment_index(worst.s) == worst.segment
    # J grows as t_f shrinks only through J_t; the best of an all-infeasible swarm is the least violating
    assert r.violation > 0 and r.penalty > 0


def test_t_max_too_small_from_the_cli_exits_3_and_says_where(tmp_path, capsys):
    code = main(
        [
            "plan",
            str(PAPER),
            "--json",
            str(tmp_path / "r.json"),
            "--set",
            "pso.t_max=5",
            "pso.swarm_size=12",
            "pso.iterations=15",
        ]
    )
    captured = capsys.readouterr()
    assert code == 3
    doc = json.loads((tmp_path / "r.json").read_text())
    assert doc["feasible"] is False and doc["verification"]["feasible"] is False
    line = [ln for ln in captured.err.splitlines() if "dense direct verification" in ln][0]
    b = doc["verification"]["binding"]
    assert line.startswith("INFEASIBLE: mean plan, dense direct verification, x = [5, ")
    assert f"worst constraint {b['label']} reaches" in line
    assert f"segment {b['segment'] + 1})" in line
    assert "raise pso.t_max" in line
    assert "Traceback" not in captured.err


# ---- atomic output files ------------------------------------------------------------------------


def _only(directory: Path) -> list[str]:
    return sorted(p.name for p in directory.iterdir())


@pytest.mark.parametrize("error", [OSError("disk full"), KeyboardInterrupt()])
def test_an_error_mid_write_leaves_no_partial_file_and_no_temporary(tmp_path, error):
    target = tmp_path / "out.csv"
    with pytest.raises(type(error)):
        with export.atomic_write(target) as f:
            f.write("t,s\n0,0\n")
            raise error
    assert _only(tmp_path) == []
    # An existing file is left as it was.
    target.write_text("previous\n")
    with pytest.raises(type(error)):
        with export.atomic_write(target) as f:
            f.write("half")
            raise error
    assert target.read_text() == "previous\n"
    assert _only(tmp_path) == ["out.csv"]


def test_csv_json_and_figures_are_written_atomically(tmp_path, monkeypatch, paper):
    tr = paper.sample(10.498, 8.394, 0.568, dt=0.05, mode="structured")

    def half_savetxt(f, *args, **kwargs):
        f.write("t,s,sd\n0.0,0.0,0.0\n")
        raise OSError("disk full")

    with monkeypatch.context() as m:
        m.setattr(export.np, "savetxt", half_savetxt)
        with pytest.raises(OSError, match="disk full"):
            export.write_trajectory_csv(tr, tmp_path / "trajectory.csv")
    assert _only(tmp_path) == []

    from matplotlib.figure import Figure
    from tetraj import plots

    def half_png(self, f, **kwargs):
        f.write(b"\x89PNG\r\n")
        raise OSError("disk full")

    with monkeypatch.context() as m:
        m.setattr(Figure, "savefig", half_png)
        with pytest.raises(OSError, match="disk full"):
            plots.fig_profile(tr, paper.profile(10.498, 8.394, 0.568).switching_times, tmp_path / "p.png")
    assert _only(tmp_path) == []

    # and a complete write gives the full file with the usual permissions
    export.write_trajectory_csv(tr, tmp_path / "trajectory.csv")
    export.write_json({"a": 1.5}, tmp_path / "r.json")
    assert _only(tmp_path) == ["r.json", "trajectory.csv"]
    assert json.loads((tmp_path / "r.json").read_text()) == {"a": 1.5}
    rows = (tmp_path / "trajectory.csv").read_text().splitlines()
    assert len(rows) == 1 + len(tr.t)
    assert (tmp_path / "r.json").stat().st_mode & 0o644 == 0o644


# ---- configuration files are data only ----------------------------------------------------------


def test_configuration_values_are_never_executed(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    canary = tmp_path / "pwned"
    payload = f"__import__('os').system('touch {canary}')"
    text = PAPER.read_text().replace('name = "', f'name = "{payload} ', 1)
    (tmp_path / "evil.toml").write_text(text)
    p = tetraj.load(tmp_path / "evil.toml")
    assert p.config["robot"]["name"].startswith("__import__")  # kept as a plain string
    with pytest.raises(ConfigError, match=r"^pso\.seed: expected an integer"):
        tetraj.load(PAPER, overrides=[f"pso.seed={payload}"])
    args = ["evaluate", str(PAPER), "10.5", "8.4", "0.5", "--set", f"pso.threads=$(touch {canary})"]
    assert main(args) == 2
    assert "pso.threads: expected an integer" in capsys.readouterr().err
    assert not canary.exists()


def test_the_package_has_no_code_evaluation():
    # Static check on the syntax tree: no call of the builtins eval/exec/compile/__import__, and no
    # import of pickle, marshal, yaml or importlib (but importlib.metadata, which reads installation
    # records to find a URDF, importlib.resources, which reads the package's own files, and
    # importlib.util's find_spec, which locates the meshcat wheel without importing it) in the package
    # that reads configuration files (method calls such as Segment.eval(u) are fine).
    import ast

    for path in (REPO / "python" / "tetraj").glob("*.py"):
        tree = ast.parse(path.read_text())
        for node in ast.walk(tree):
            if isinstance(node, ast.Call) and isinstance(node.func, ast.Name):
                assert node.func.id not in ("eval", "exec", "compile", "__import__"), (
                    f"{path.name}:{node.lineno} calls {node.func.id}()"
                )
            if isinstance(node, (ast.Import, ast.ImportFrom)):
                names = [a.name for a in node.names] if isinstance(node, ast.Import) else [node.module or ""]
                for name in names:
                    if name in ("importlib.metadata", "importlib.resources"):
                        continue
                    if name == "importlib.util" and [a.name for a in node.names] == ["find_spec"]:
                        continue
                    assert name.split(".")[0] not in ("pickle", "marshal", "yaml", "importlib"), (
                        f"{path.name}:{node.lineno} imports {name}"
                    )


# ---- determinism for 1, 2 and 4 threads (the machine may have fewer cores) -----------------------


def test_same_seed_bit_identical_for_1_2_and_4_threads(paper):
    runs = [paper.optimize(seed=11, threads=t, swarm_size=16, iterations=15) for t in (1, 2, 4)]
    assert [r.threads for r in runs] == [1, 2, 4]
    for r in runs[1:]:
        assert np.array_equal(r.x, runs[0].x)
        assert r.fitness == runs[0].fitness
        assert np.array_equal(r.history, runs[0].history)
        assert np.array_equal(r.history_x, runs[0].history_x)
        assert r.verification.J == runs[0].verification.J


# ---- Ctrl-C from the command line ---------------------------------------------------------------


def test_sigint_stops_a_long_plan_from_the_cli(cli_env, tmp_path):
    out = tmp_path / "out"
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "tetraj",
            "plan",
            str(PAPER),
            "--out",
            str(out),
            "--set",
            "pso.iterations=1000000",
        ],
        env=dict(cli_env, PYTHONUNBUFFERED="1"),
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    # Wait until the swarm runs (the banner is printed before the first iteration).
    line = proc.stdout.readline()
    assert line.startswith("tetraj ")
    time.sleep(1.5)
    assert proc.poll() is None, "the plan ended before the signal"
    sent = time.perf_counter()
    proc.send_signal(signal.SIGINT)
    stdout, stderr = proc.communicate(timeout=60)
    latency = time.perf_counter() - sent
    print(f"SIGINT -> exit: {latency:.3f} s")  # reported, not asserted (tests never assert timings)
    assert proc.returncode == 130, stderr
    assert stderr.strip().splitlines()[-1] == "tetraj: interrupted"
    assert "Traceback" not in stderr
    assert not out.exists() or not any(out.iterdir())  # nothing half-written


# ---- IK failing partway along the path ----------------------------------------------------------


def test_ik_failing_partway_reports_s_segment_and_pose(paper_config):
    # A line through the robot's base column: reachable at its start, not 6.3 cm further on.
    start, end = np.array([0.15, 0.0, -0.05]), np.array([-0.15, 0.0, -0.05])
    cfg = dict(paper_config)
    cfg["path"] = {
        "type": "segments",
        "segments": [{"kind": "line", "start": start.tolist(), "end": end.tolist()}],
        "orientation": paper_config["path"]["orientation"],
    }
    with pytest.raises(tetraj.PathError) as info:
        tetraj.Problem.from_config(cfg)
    e = info.value
    assert isinstance(e, ValueError) and isinstance(e, tetraj.TetrajError)
    assert 0.0 < e.s < 0.3 and e.segment == 0 and e.joint == -1
    assert f"s={e.s:g} m (segment 1, line)" in str(e)
    # The pose in the message is the path point at e.s (oracle: the line's own formula).
    expected = start + e.s * (end - start) / np.linalg.norm(end - start)
    shown = re.search(r"pose p=\[([^\]]*)\]", str(e)).group(1).split()
    assert np.allclose([float(v) for v in shown], expected, atol=1e-7)


# ---- an x outside the optimiser's box -----------------------------------------------------------


def test_x_outside_the_box_is_reported_or_refused(paper, paper_x, capsys):
    assert paper.evaluate(*paper_x).outside_box == ""
    x = (10.0, 9.0, 0.2)  # t_u / t_f = 0.9 > pso.alpha2 = 0.8
    ev = paper.evaluate(*x)
    assert ev.outside_box.startswith("t_u = 9 s is above alpha2 t_f = 8 s")
    assert ev.to_dict()["outside_box"] == ev.outside_box
    with pytest.raises(tetraj.InputError, match="outside the optimiser's box: t_u = 9 s"):
        paper.evaluate(*x, box="error")
    with pytest.raises(ValueError, match='box: expected "report" or "error"'):
        paper.evaluate(*x, box="strict")
    # an x that defines no profile is refused either way, with the profile's reason
    with pytest.raises(tetraj.InputError, match="t_b"):
        paper.evaluate(1.0, 0.9, 0.2)
    code = main(["evaluate", str(PAPER), *map(str, x)])
    out = capsys.readouterr().out
    assert code in (0, 3)
    assert "Note: x is outside the optimiser's box ([pso]): t_u = 9 s is above" in out


# ---- misuse of the bindings never crashes the interpreter ---------------------------------------

MISUSE = r"""
import math, sys
import numpy as np
import tetraj
from tetraj import _core as c

p = tetraj.load(sys.argv[1])
solver = c.RobotSolver(p.robot)
ori = c.ConstantOrientation(np.eye(3))
prof = p.profile(10.498, 8.394, 0.568)


def _two_iterations():
    return c.PlanOptions(swarm=c.PsoOptions(iterations=2))


calls = {
    "Path([None])": lambda: c.Path([None], ori),
    "Path(orientation=None)": lambda: c.Path([c.LineSegment([0, 0, 0], [1, 0, 0])], None),
    "rounded_polygon(orientation=None)": lambda: c.Path.rounded_polygon(np.eye(3), 0.01, True, None),
    "Problem(q_seed=nan)": lambda: c.Problem(p.robot, p.path, np.full(6, math.nan)),
    "link_pose(i=99)": lambda: solver.link_pose(np.zeros(6), 99),
    "segment(999)": lambda: p.path.segment(999),
    "eval_on(-1)": lambda: p.path.eval_on(-1, 0.0),
    "eval(nan)": lambda: p.path.eval(math.nan),
    "at_phase(99)": lambda: prof.at_phase(99, 1.0),
    "at_phase(-1)": lambda: prof.at_phase(-1, 1.0),
    "at(nan)": lambda: prof.at(math.nan),
    "time_at(nan)": lambda: prof.time_at(math.nan),
    "Profile(s_e<0)": lambda: c.Profile(1.0, 0.5, 0.1, -1.0),
    "optimize(swarm 0)": lambda: c.optimize(p.core, c.PlanOptions(swarm=c.PsoOptions(swarm_size=0))),
    "optimize(progress raises)": lambda: c.optimize(p.core, _two_iterations(), lambda *a: 1 / 0),
    "optimize(progress returns str)": lambda: c.optimize(p.core, _two_iterations(), lambda *a: "x"),
    "evaluate(mode)": lambda: p.core.evaluate(10.0, 8.0, 0.5, mode="fast"),
    "evaluate(samples<0)": lambda: p.core.evaluate(10.0, 8.0, 0.5, samples=-5),
    "sample(dt=0)": lambda: p.core.sample(10.0, 8.0, 0.5, 0.0),
    "sample(dt=nan)": lambda: p.core.sample(10.0, 8.0, 0.5, math.nan),
    "sample(dt tiny)": lambda: p.core.sample(10.0, 8.0, 0.5, 1e-12),
    "penalty(sizes)": lambda: c.Problem.penalty([1.0, 2.0], [1.0], 1.0),
    "solve_ik(seed 5)": lambda: c.solve_ik(solver, c.Pose(), np.zeros(5)),
    "joint_derivatives(q 5)": lambda: c.joint_derivatives(solver, np.zeros(5), p.path.eval(0.0)),
    "rnea(qd 7)": lambda: solver.rnea(np.zeros(6), np.zeros(7), np.zeros(6)),
    "mass_matrix(empty)": lambda: solver.mass_matrix(np.zeros(0)),
    "RobotModel(empty)": lambda: c.RobotModel(c.RobotSpec()),
    "Pose(R bad)": lambda: c.Pose(np.ones((2, 2))),
}
for name, call in calls.items():
    try:
        call()
    except Exception as e:  # every misuse must raise, whatever the type, and never crash
        print(name, "->", type(e).__name__)
        continue
    print(name, "-> NO ERROR")
"""


def test_misuse_of_the_bindings_raises_and_never_crashes(cli_env):
    proc = subprocess.run(
        [sys.executable, "-c", MISUSE, str(PAPER)], env=cli_env, capture_output=True, text=True, timeout=120
    )
    assert proc.returncode == 0, proc.stderr  # a segfault or abort gives a negative code
    results = dict(line.split(" -> ") for line in proc.stdout.splitlines())
    assert len(results) == MISUSE.count('": lambda')
    assert "NO ERROR" not in results.values(), results
    other = {
        "optimize(progress raises)": "ZeroDivisionError",  # the callback's own exception, unchanged
        "optimize(progress returns str)": "RuntimeError",  # pybind11 cannot cast 'x' to bool
        "segment(999)": "IndexError",
    }
    for name, kind in results.items():
        assert kind == other.get(name, "InputError"), (name, kind)
