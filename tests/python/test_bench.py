"""The Python side of the benchmark runs (a smoke run: its timings are printed, never asserted),
and the CLI reports its time by phase."""

import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def run_quick(script, out):
    """bench/<script> --quick --json out, which must succeed; its JSON document."""
    run = subprocess.run(
        [sys.executable, str(ROOT / "bench" / script), "--quick", "--json", str(out)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert run.returncode == 0, run.stdout + run.stderr
    return json.loads(out.read_text())


def test_bench_python_quick_runs_and_checks_the_wrapper(tmp_path):
    doc = run_quick("bench_python.py", tmp_path / "py.json")
    for k in (1, 2):
        assert doc[f"core_optimize_ms_{k}"] > 0 and doc[f"python_optimize_ms_{k}"] > 0


def test_bench_batch_quick_plans_every_variant_in_both_cruise_modes(tmp_path):
    doc = run_quick("bench_batch.py", tmp_path / "batch.json")
    assert doc["problems"] == 4
    for cruise in ("closed_form", "sampled"):
        for workers in (1, 2):
            key = f"{cruise}_{workers}_workers"
            assert doc[key + "_failed"] == 0  # the variants are all plannable
            assert doc[key + "_plans_per_cpu_s"] > 0


def test_bench_batch_engines_prints_the_table_with_the_machine(tmp_path):
    """The engine table on a tiny batch (threads only: the others start clusters), no time asserted."""
    out = tmp_path / "engines.json"
    run = subprocess.run(
        [sys.executable, str(ROOT / "bench" / "bench_batch.py"), "--engines", "threads", "--quick"]
        + ["--json", str(out)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert run.returncode == 0, run.stdout + run.stderr
    lines = run.stdout.splitlines()
    cpus = f"{os.cpu_count()} CPUs ("
    assert lines[0].startswith(cpus) and ", Python 3." in lines[0], lines[0]
    assert lines[1] == "4 problems (examples/paper.toml, cost.w2 = 1e-4 ... 4e-4, seed 1), 2 workers"
    assert lines[2] == (
        "engine       workers   1 problem (start-up + 1)   N problems    problems/s   overhead per task"
    )
    assert lines[3].startswith("threads            2 ") and len(lines) == 4, lines
    doc = json.loads(out.read_text())
    assert doc["problems"] == 4 and doc["threads"]["failed"] == 0 and doc["threads"]["problems_per_s"] > 0


def test_bench_export_quick_times_every_writer(tmp_path):
    doc = run_quick("bench_export.py", tmp_path / "export.json")
    assert doc["samples"] == 1051  # the paper's plan at 100 Hz: t = 0, 0.01, ..., 10.49 and t_f
    assert doc["npz_bytes"] > 1051 * 32 * 8 and doc["csv_bytes"] > 0
    for key in ("savetxt_s", "csv_text_s", "npz_s", "stream_csv_s", "stream_npz_s"):
        assert doc[key] > 0


def test_plan_reports_time_by_phase(run_cli, tmp_path):
    out = tmp_path / "plan.json"
    run = run_cli(
        "plan",
        ROOT / "examples" / "paper.toml",
        "--json",
        out,
        "--set",
        "pso.swarm_size=6",
        "pso.iterations=3",
        "cost.samples=200",
    )
    assert run.returncode in (0, 3), run.stdout + run.stderr
    line = [x for x in run.stdout.splitlines() if x.startswith("Time by phase:")]
    assert len(line) == 1
    for phase in ("import", "set-up", "optimisation", "verification"):
        assert f"{phase} " in line[0]
    timings = json.loads(out.read_text())["timings"]
    assert set(timings) >= {"import", "set-up", "optimisation", "verification", "total"}
    parts = sum(v for k, v in timings.items() if k != "total")
    assert all(v >= 0 for v in timings.values()) and parts <= timings["total"] + 1e-6


def test_plot_phases_quick_times_every_figure_of_the_plan(tmp_path):
    doc = run_quick("plot_phases.py", tmp_path / "plots.json")
    files = ["joint_states_1_2", "joint_states_3_4", "joint_states_5_6", "convergence", "path_3d"]
    files += ["profile", "tool_speed", "utilisation"]  # in the order they are drawn
    phases = [f"{f}.png {phase}" for f in files for phase in ("build", "savefig")]
    assert list(doc) == ["import matplotlib", *phases, "total"]
    assert all(seconds >= 0 for seconds in doc.values())
