"""The ``tetraj`` command line: evaluate, plan, outputs, exit codes and error reporting."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest
import tetraj
from tetraj.cli import main
from tetraj.export import trajectory_columns

SMALL = ["pso.swarm_size=12", "pso.iterations=15", "cost.samples=200"]


def _no_traceback(text: str) -> None:
    assert "Traceback" not in text, text


# ---- evaluate --------------------------------------------------------------------------------


def test_evaluate_json_matches_problem_evaluate(run_cli, paper, paper_toml, paper_x, tmp_path):
    out = tmp_path / "eval.json"
    proc = run_cli("evaluate", paper_toml, *paper_x, "--json", out)
    _no_traceback(proc.stderr)
    doc = json.loads(out.read_text())
    ev = paper.evaluate(*paper_x)
    assert proc.returncode == (0 if ev.feasible else 3), proc.stderr
    for key in (
        "J",
        "J_t",
        "J_e",
        "penalty",
        "fitness",
        "feasible",
        "violation",
        "max_abs",
        "ratio",
        "at_t",
        "at_s",
        "binding",
        "t_b",
        "sdd_max",
        "sd_max",
        "mode",
        "samples",
        "version",
        "config",
    ):
        assert key in doc, key
    assert doc["version"] == tetraj.__version__
    assert doc["mode"] == "structured"
    assert doc["feasible"] is ev.feasible
    assert doc["J"] == pytest.approx(ev.J, rel=1e-12)
    assert doc["J_e"] == pytest.approx(ev.J_e, rel=1e-12)
    assert doc["J_t"] == pytest.approx(paper_x[0], rel=1e-12)
    assert doc["fitness"] == pytest.approx(ev.J + ev.penalty, rel=1e-12)
    for q in ("tau", "qd", "qdd"):
        np.testing.assert_allclose(doc["ratio"][q], ev.ratio[q], rtol=1e-12)
        np.testing.assert_allclose(doc["max_abs"][q], ev.max_abs[q], rtol=1e-12)
        np.testing.assert_allclose(np.array(doc["max_abs"][q]) / np.array(doc["limits"][q]), doc["ratio"][q])
    b = doc["binding"]
    assert b["quantity"] in ("tau", "qd", "qdd") and 0 <= b["joint"] < 6
    assert b["ratio"] == pytest.approx(max(max(v) for v in doc["ratio"].values()))
    assert b["label"] == f"{b['quantity']} of joint {b['joint'] + 1}"
    assert doc["feasible"] == (b["ratio"] <= 1.0)
    # the table goes to stdout, with the binding constraint
    assert "Binding constraint" in proc.stdout
    if not ev.feasible:
        assert "INFEASIBLE" in proc.stdout and "INFEASIBLE" in proc.stderr


def test_evaluate_direct_mode_and_json_to_stdout(paper, paper_toml, paper_x, capsys):
    code = main(["evaluate", str(paper_toml), *map(str, paper_x), "--mode", "direct", "--json", "-"])
    captured = capsys.readouterr()
    doc = json.loads(captured.out)
    assert doc["mode"] == "direct"
    assert code == (0 if doc["feasible"] else 3)
    ev = paper.evaluate(*paper_x, mode="direct")
    assert doc["J"] == pytest.approx(ev.J, rel=1e-12)


def test_evaluate_with_override(paper_toml, paper_x, tmp_path, capsys):
    out = tmp_path / "e.json"
    code = main(["evaluate", str(paper_toml), *map(str, paper_x), "--json", str(out), "--set", "cost.w2=0"])
    assert code in (0, 3)
    doc = json.loads(out.read_text())
    assert doc["J"] == pytest.approx(paper_x[0], rel=1e-12)  # J = w1 J_t with w2 = 0
    assert doc["config"]["cost"]["w2"] == 0.0


# ---- plan ------------------------------------------------------------------------------------


def test_plan_small_swarm_writes_all_outputs(run_cli, paper, paper_toml, tmp_path):
    out_dir = tmp_path / "out"
    proc = run_cli(
        "plan", paper_toml, "--runs", "2", "--seed", "4", "--threads", "2", "--out", out_dir, "--set", *SMALL
    )
    _no_traceback(proc.stderr)
    doc = json.loads((out_dir / "result.json").read_text())
    assert set(doc) >= {"runs", "mean", "verification", "config", "version"}
    assert proc.returncode == (0 if doc["feasible"] else 3), proc.stdout + proc.stderr
    assert doc["version"] == tetraj.__version__
    assert doc["config"]["pso"]["swarm_size"] == 12 and doc["config"]["cost"]["samples"] == 200

    runs = doc["runs"]
    assert [r["seed"] for r in runs] == [4, 5]
    for r in runs:
        assert set(r) >= {
            "seed",
            "t_f",
            "t_u",
            "t_a",
            "fitness",
            "penalty",
            "J",
            "J_t",
            "J_e",
            "feasible",
            "history",
        }
        assert len(r["history"]) == 16
        assert 0 < r["t_f"] <= 20 and 0.1 * r["t_f"] <= r["t_u"] <= 0.8 * r["t_f"] + 1e-12
    mean = doc["mean"]
    assert set(mean) >= {"t_f", "t_u", "t_a", "fitness", "penalty", "J", "J_e", "feasible"}
    x = np.mean([[r["t_f"], r["t_u"], r["t_a"]] for r in runs], axis=0)
    np.testing.assert_allclose([mean["t_f"], mean["t_u"], mean["t_a"]], x, rtol=1e-12)
    small = tetraj.load(paper_toml, overrides=SMALL)
    assert mean["J"] == pytest.approx(small.evaluate(*x).J, rel=1e-10)
    ver = doc["verification"]
    assert ver["mode"] == "direct" and ver["samples"] >= small.config["pso"]["verify_factor"] * 200
    assert set(ver["ratio"]) == {"tau", "qd", "qdd"} and all(len(v) == 6 for v in ver["ratio"].values())
    assert doc["feasible"] == (mean["feasible"] and ver["feasible"])

    # the report: Table IV-like rows, the mean, the verification, the binding constraint, the wall time
    for text in (
        "t_f [s]",
        "Mean solution",
        "Verification",
        "Binding constraint",
        "Wall time",
        "cruise speed",
    ):
        assert text in proc.stdout, text

    # trajectory CSV at output.rate = 1 kHz from the mean solution
    with (out_dir / "trajectory.csv").open() as f:
        rows = list(csv.reader(f))
    assert rows[0] == trajectory_columns(6, seam=True)
    assert rows[0][:4] == ["t", "s", "sd", "sdd"] and rows[0][-5:] == ["x", "y", "z", "speed", "seam"]
    assert abs((len(rows) - 1) - (1000 * mean["t_f"] + 1)) <= 1.5
    data = np.array(rows[1:], dtype=float)
    assert data[0, 0] == 0.0 and data[-1, 0] == pytest.approx(mean["t_f"], abs=1e-8)
    assert data[-1, 1] == pytest.approx(paper.path_length, rel=1e-6)
    np.testing.assert_allclose(data[0, -5:-2], [0.23, -0.1, -0.05], atol=1e-6)  # starts at P11
    assert (data[:, -1] == 1.0).all()  # no leads: the whole path is the seam

    pngs = [
        "convergence.png",
        "joint_states_1_2.png",
        "joint_states_3_4.png",
        "joint_states_5_6.png",
        "path_3d.png",
        "profile.png",
        "tool_speed.png",
        "utilisation.png",
    ]
    for name in pngs:
        p = out_dir / name
        assert p.is_file() and p.stat().st_size > 1000, name
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_plan_json_and_no_plots(paper_toml, tmp_path, capsys):
    out_dir, js = tmp_path / "o", tmp_path / "r.json"
    code = main(
        [
            "plan",
            str(paper_toml),
            "--json",
            str(js),
            "--out",
            str(out_dir),
            "--no-plots",
            "--set",
            "pso.swarm_size=6",
            "pso.iterations=4",
            "cost.samples=100",
            "output.rate=100",
        ]
    )
    captured = capsys.readouterr()
    doc = json.loads(js.read_text())
    assert code == (0 if doc["feasible"] else 3)
    assert len(doc["runs"]) == 1 and doc["runs"][0]["seed"] == 1
    assert json.loads((out_dir / "result.json").read_text())["runs"][0]["x"] == doc["runs"][0]["x"]
    assert not list(out_dir.glob("*.png"))
    rows = (out_dir / "trajectory.csv").read_text().splitlines()
    assert abs((len(rows) - 1) - (100 * doc["mean"]["t_f"] + 1)) <= 1.5
    assert "Wall time" in captured.out
    assert code == 0 or "INFEASIBLE" in captured.err


def test_plan_infeasible_exits_3(paper_toml, capsys):
    code = main(
        [
            "plan",
            str(paper_toml),
            "--set",
            "robot.tau_max=[0.1,0.1,0.1,0.1,0.1,0.1]",
            "pso.iterations=3",
            "pso.swarm_size=6",
        ]
    )
    captured = capsys.readouterr()
    assert code == 3
    assert "INFEASIBLE" in captured.out and "INFEASIBLE" in captured.err
    assert "worst constraint tau of joint" in captured.err
    _no_traceback(captured.err)


# ---- user errors: one line on stderr, exit 2 --------------------------------------------------


def test_bad_set_key_exits_2(run_cli, paper_toml):
    proc = run_cli("plan", paper_toml, "--set", "pso.swarmsize=3")
    assert proc.returncode == 2
    assert "pso.swarmsize" in proc.stderr
    assert proc.stderr.count("\n") == 1
    _no_traceback(proc.stderr)


@pytest.mark.parametrize(
    ("args", "expected"),
    [
        (
            ["evaluate", "{toml}", "10", "8", "0.5", "--set", "robot.tau_max=[10,-1]"],
            "robot.tau_max: expected",
        ),
        (["evaluate", "{toml}", "1", "0.9", "0.2"], "t_b"),
        (["evaluate", "missing.toml", "10", "8", "0.5"], "missing.toml"),
        (["plan", "{toml}", "--runs", "0"], "--runs"),
        (["plan", "{toml}", "--set", "pso.bounds=bounce"], "pso.bounds"),
        (["plan", "{toml}", "--set", "path.corner_radius=0.15"], "path.corner_radius: 0.15 m does not fit"),
        (["plan", "{toml}", "--set", "ik.seed_deg"], "expected KEY=VALUE"),
    ],
)
def test_user_errors_exit_2(paper_toml, capsys, args, expected):
    code = main([a.format(toml=paper_toml) for a in args])
    captured = capsys.readouterr()
    assert code == 2
    assert expected in captured.err
    assert captured.err.startswith("tetraj: error: ")
    _no_traceback(captured.err)


def test_invalid_toml_exits_2(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text("[robot\n")
    assert main(["evaluate", str(bad), "10", "8", "0.5"]) == 2
    assert "bad.toml: invalid TOML" in capsys.readouterr().err


def test_usage_errors_exit_2(capsys):
    assert main([]) == 2
    assert main(["evaluate"]) == 2
    assert main(["plan", "x.toml", "--runs", "two"]) == 2
    capsys.readouterr()
    assert main(["--version"]) == 0
    assert tetraj.__version__ in capsys.readouterr().out


def test_a_plan_is_feasible_only_when_both_evaluations_are(paper):
    """The document's (and the exit code's) ``feasible``: the structured evaluation and the dense
    verification must both hold; either one failing makes the plan infeasible."""
    from tetraj.outputs import plan_document

    x = np.array((10.498, 8.394, 0.568))
    slow, fast = 1.05 * x, 0.95 * x  # within, and over, the limits: both evaluations agree on each
    good = (paper.evaluate(*slow), paper.verify(*slow))
    bad = (paper.evaluate(*fast), paper.verify(*fast))
    assert [e.feasible for e in good + bad] == [True, True, False, False]
    feasible = {}
    for s_ok in (True, False):
        for v_ok in (True, False):
            mean = (good[0] if s_ok else bad[0], good[1] if v_ok else bad[1])
            feasible[s_ok, v_ok] = plan_document(paper, [], slow, mean, [], 0.0)["feasible"]
    assert feasible == {(True, True): True, (True, False): False, (False, True): False, (False, False): False}
