"""Closeness to a singularity is reported in the evaluation, not refused (the paper's start has q5 ~ 4 deg).

Oracle: the SVD of the numpy modified-D-H geometric Jacobian at the IK nodes.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import tetraj
from oracles import geometric_jacobian, paper_robot_data

PAPER = Path(__file__).resolve().parents[2] / "examples" / "paper.toml"


@pytest.fixture(scope="module")
def paper():
    return tetraj.load(PAPER)


def test_min_singular_value_matches_numpy_svd_on_the_grid(paper):
    robot = paper_robot_data()
    jp = paper.joint_path
    sigma = np.array([np.linalg.svd(geometric_jacobian(robot, q), compute_uv=False)[-1] for q in jp.q])
    k = int(np.argmin(sigma))
    ev = paper.evaluate(10.53, 8.42, 0.568)
    c = ev.conditioning
    assert c["min_sigma"] == pytest.approx(sigma[k], rel=1e-9)
    assert c["s"] == pytest.approx(jp.s[k], abs=1e-12)
    assert c["segment"] == int(jp.segment[k])
    tol = paper.config["ik"]["ill_conditioned_tol"]
    assert c["ill_conditioned_nodes"] == int(np.sum(sigma < tol)) > 0
    # Near the wrist singularity: q5 stays small where sigma is smallest.
    assert abs(jp.q[k][4]) < np.radians(6)
    # Reported but not refused: the plan is still evaluated and feasible.
    assert ev.feasible


def test_conditioning_is_in_the_json_and_the_cli_note(paper, tmp_path):
    out = tmp_path / "ev.json"
    run = subprocess.run(
        [
            sys.executable,
            "-m",
            "tetraj",
            "evaluate",
            str(PAPER),
            "10.53",
            "8.42",
            "0.568",
            "--json",
            str(out),
        ],
        capture_output=True,
        text=True,
    )
    assert run.returncode == 0, run.stderr
    doc = json.loads(out.read_text())
    cond = doc["conditioning"] if "conditioning" in doc else doc["evaluation"]["conditioning"]
    assert cond["ill_conditioned_nodes"] > 0
    assert "near a singularity" in run.stdout
