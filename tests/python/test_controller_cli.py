"""``tetraj export`` (from a saved result.json) and ``tetraj plan --export``: exit codes, one-line errors."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import yaml
from tetraj import controller
from tetraj.cli import main
from tetraj.export import write_json

X = tuple(1.1 * v for v in (10.498, 8.394, 0.568))


@pytest.fixture
def result_json(paper, tmp_path):
    path = tmp_path / "result.json"
    write_json({"config": paper.config, "mean": {"x": list(X)}}, path)
    return path


def test_export_from_result_json(result_json, tmp_path, paper, capsys):
    out = tmp_path / "goal.yaml"
    assert main(["export", str(result_json), "--format", "ros2", "--rate", "20", "--out", str(out)]) == 0
    pts = yaml.safe_load(out.read_text())["trajectory"]["points"]
    tr = paper.sample(*X, dt=0.05)
    np.testing.assert_allclose([p["positions"] for p in pts], tr.q, rtol=0, atol=1e-12)
    text = capsys.readouterr().out
    assert "quintic at 500 Hz" in text and "acceleration" in text


def _error_line(capsys):
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    return err[0]


@pytest.mark.parametrize(
    ("extra", "words"),
    [
        (["--format", "mcap"], ["--format: unknown format 'mcap'"]),
        (["--format", "stream", "--rate", "0"], ["--rate: expected a rate in Hz"]),
        (
            ["--format", "urscript", "--rate", "200"],
            ["--rate: 200 Hz does not divide the controller rate 500"],
        ),
        (
            ["--format", "urscript", "--rate", "125", "--strict"],
            ["--strict: urscript not written", "--rate 500"],
        ),
    ],
)
def test_export_errors_exit_2_with_one_line(result_json, tmp_path, capsys, extra, words):
    out = tmp_path / "f"
    assert main(["export", str(result_json), *extra, "--out", str(out)]) == 2
    line = _error_line(capsys)
    assert line.startswith("tetraj: error: ")
    for w in words:
        assert w in line
    assert not out.exists()


def test_export_of_a_file_that_is_no_result(tmp_path, capsys):
    bad = tmp_path / "r.json"
    bad.write_text(json.dumps({"feasible": True}))
    assert main(["export", str(bad), "--format", "stream", "--out", str(tmp_path / "s.csv")]) == 2
    assert "not a tetraj plan result (expected the keys config and mean.x" in _error_line(capsys)


def test_export_missing_rosbags(result_json, tmp_path, capsys, monkeypatch):
    import sys

    monkeypatch.setitem(sys.modules, "rosbags", None)
    assert main(["export", str(result_json), "--format", "ros2-bag", "--out", str(tmp_path / "bag")]) == 2
    repo = Path(__file__).resolve().parents[2]  # the tests run tetraj from the checkout
    assert f"pip install '{repo}[ros2]'" in _error_line(capsys)


def test_plan_export_writes_every_format(paper_toml, tmp_path, capsys):
    out = tmp_path / "o"
    args = [
        "plan",
        str(paper_toml),
        "--out",
        str(out),
        "--no-plots",
        "--export",
        "ros2,ros2-bag,urscript,stream",
    ]
    code = main([*args, "--set", "pso.swarm_size=10", "pso.iterations=5"])
    assert code in (0, 3)
    names = {p.name for p in out.iterdir()}
    assert {
        "trajectory_goal.yaml",
        "trajectory_bag",
        "trajectory.script",
        "stream.csv",
        "result.json",
    } <= names
    doc = json.loads((out / "result.json").read_text())
    assert [e["format"] for e in doc["exports"]] == ["ros2", "ros2-bag", "urscript", "stream"]
    assert all(set(e["worst"]) == {"qd", "qdd"} for e in doc["exports"])
    problem, x = controller.load_result(out / "result.json")
    assert x == doc["mean"]["x"] and problem.dof == 6


def test_plan_export_unknown_format_before_planning(paper_toml, tmp_path, capsys):
    assert main(["plan", str(paper_toml), "--out", str(tmp_path / "o"), "--export", "ros2,kuka"]) == 2
    assert "--export: unknown format 'kuka'" in _error_line(capsys)
    assert not (tmp_path / "o").exists()


def test_readme_ur5_exports_urscript_and_a_bag(repo_root, tmp_path):
    from rosbags.rosbag2 import Reader

    out = tmp_path / "ur5"
    args = ["plan", str(repo_root / "examples" / "ur5_surface.toml"), "--out", str(out), "--no-plots"]
    code = main([*args, "--export", "urscript,ros2-bag", "--set", "pso.swarm_size=8", "pso.iterations=3"])
    assert code in (0, 3)
    script = (out / "trajectory.script").read_text()
    assert "shoulder_pan_joint" in script and script.count("servoj(") > 100
    with Reader(out / "trajectory_bag") as reader:
        assert [c.msgtype for c in reader.connections] == ["trajectory_msgs/msg/JointTrajectory"]
        assert reader.message_count == 1


def test_plan_export_needs_out(paper_toml, capsys):
    assert main(["plan", str(paper_toml), "--export", "ros2"]) == 2
    assert "--export: needs --out DIR" in _error_line(capsys)


def test_export_set_overrides_joint_names(result_json, tmp_path):
    out = tmp_path / "s.csv"
    names = '["a1","a2","a3","a4","a5","a6"]'
    assert (
        main(
            [
                "export",
                str(result_json),
                "--format",
                "stream",
                "--out",
                str(out),
                "--set",
                f"robot.joint_names={names}",
            ]
        )
        == 0
    )
    assert out.read_text().splitlines()[0].startswith("t [s],a1 [rad],a2 [rad],")


def test_result_json_restores_infinite_limits(paper, tmp_path):
    cfg = paper.config
    cfg["robot"]["jerk_max"] = [6.0, float("inf"), 6.0, 6.0, 6.0, 6.0]
    cfg["robot"]["q_min"] = [float("-inf")] * 6
    cfg["robot"]["q_max"] = [float("inf"), 3.0, 3.0, 3.0, 3.0, 3.0]
    path = tmp_path / "result.json"
    write_json({"config": cfg, "mean": {"x": list(X)}}, path)
    assert json.loads(path.read_text())["config"]["robot"]["jerk_max"][1] is None
    problem, x = controller.load_result(path)
    assert x == list(X)
    robot = problem.config["robot"]
    assert robot["jerk_max"][1] == float("inf") and robot["q_min"] == [float("-inf")] * 6
    assert robot["q_max"][0] == float("inf") and problem.has_jerk_limit


def test_plan_strict_refuses_an_export_beyond_a_limit(tmp_path, capsys, monkeypatch):
    # servoj at 125 Hz (a CB3) interpolates the paper's plan past its acceleration limit: with --strict
    # tetraj plan refuses the export (exit 2, one line, nothing written) instead of warning.
    from tetraj.controller import options

    monkeypatch.setitem(options.DEFAULT_RATE, "urscript", 125.0)
    paper = Path(__file__).resolve().parents[2] / "examples" / "paper.toml"
    out = tmp_path / "o"
    argv = ["plan", str(paper), "--out", str(out), "--export", "urscript", "--no-plots"]
    assert main(argv) == 0  # without --strict: a warning, the file written
    assert (out / "trajectory.script").exists() and "WARNING" in capsys.readouterr().err
    (out / "trajectory.script").unlink()
    assert main([*argv, "--strict"]) == 2
    line = _error_line(capsys)
    assert line.startswith("tetraj: error: --strict: urscript not written") and "--rate 500" in line
    assert not (out / "trajectory.script").exists()
