"""The scripting example runs (a smoke test) and prints the numbers the README quotes."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def test_paper_evaluate_example_runs():
    run = subprocess.run(
        [sys.executable, str(ROOT / "examples" / "paper_evaluate.py"), "--optimize"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert run.returncode == 0, run.stderr
    assert "binding: qdd of joint 1" in run.stdout
    assert "feasible = True" in run.stdout


def test_ur5_surface_example_plans_feasibly(tmp_path):
    # The README's real-robot example (needs example-robot-data: pip install "tetraj[robots]").
    config = ROOT / "examples" / "ur5_surface.toml"
    run = subprocess.run(
        [sys.executable, "-m", "tetraj", "plan", str(config), "--out", str(tmp_path)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert run.returncode == 0, run.stdout + run.stderr
    assert "robot 'ur5' (6 joints)" in run.stdout
    assert "feasible = yes" in run.stdout
    assert (tmp_path / "trajectory.csv").is_file()


def test_batch_example_runs():
    run = subprocess.run(
        [sys.executable, str(ROOT / "examples" / "batch.py"), "--iterations", "10"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert run.returncode == 0, run.stderr
    assert "6 plans on 2 worker thread(s)" in run.stdout
    assert "identical results: yes" in run.stdout


def test_general_path_example_plans_feasibly(run_cli, tmp_path):
    """examples/general_path.toml (waypoints with blend radii, arc3 segments, a tilting tool) plans
    feasibly, as the README says."""
    out = tmp_path / "plan.json"
    run = run_cli(
        "plan", ROOT / "examples" / "general_path.toml", "--threads", "2", "--json", out, timeout=300
    )
    assert run.returncode == 0, run.stdout + run.stderr
    doc = json.loads(out.read_text())
    assert doc["feasible"] is True and doc["verification"]["feasible"] is True
    assert doc["config"]["path"]["orientation"]["kind"] == "interpolated"
    assert "path segments of 9 segments" in run.stdout


def test_cam_weld_and_panda_examples_plan_feasibly(run_cli, tmp_path):
    """examples/weld_cam.toml (a UR5 seam from a CSV, a torch payload, a free tool axis), its twin
    weld_cam_g2.toml (the same rows from JSON, clothoid blends 0.1 mm from every row: no q'' step at any
    junction) and examples/panda_cell.toml (a 7-joint Panda) plan feasibly with the numbers their docs
    quote."""
    expected = {
        "weld_cam.toml": (14.8309, "robot 'ur5' (6 joints), path poses of 37 segments, length 0.4855 m"),
        "weld_cam_g2.toml": (14.8178, "robot 'ur5' (6 joints), path poses of 47 segments, length 0.4854 m"),
        "panda_cell.toml": (5.5381, "robot 'panda' (7 joints), path rounded_polygon of 8 segments"),
    }
    for name, (t_f, head) in expected.items():
        out = tmp_path / f"{name}.json"
        run = run_cli("plan", ROOT / "examples" / name, "--json", out, timeout=300)
        assert run.returncode == 0, run.stdout + run.stderr
        assert head in run.stdout
        doc = json.loads(out.read_text())
        assert doc["feasible"] is True and doc["verification"]["feasible"] is True
        assert abs(doc["mean"]["t_f"] - t_f) < 1e-3, doc["mean"]["t_f"]
        if name == "weld_cam_g2.toml":
            assert [c["deviation"] for c in doc["corner_blends"]] == pytest.approx([1e-4] * 10, abs=1e-15)
            assert max(j["max_qdd_step"] for j in doc["junctions"]) < 1e-12
