"""The committed type stub python/tetraj/_core.pyi is what pybind11-stubgen makes of the built module:
a binding changed without regenerating the stub (``bash scripts/stubs.sh``) fails here with the diff.

pybind11-stubgen comes from the ``test`` extra (pinned in pyproject.toml); without it this test fails
rather than skips, like a missing extension."""

import ast
import difflib
import os
import subprocess
import sys
from pathlib import Path

import tetraj._core as core

ROOT = Path(__file__).resolve().parents[2]
COMMITTED = ROOT / "python" / "tetraj" / "_core.pyi"


def test_stubgen_is_installed():
    import pybind11_stubgen  # noqa: F401  (the test extra installs it)


def test_committed_stub_matches_the_module(tmp_path):
    # Generate from the module this test session imports (in-place build or installed package).
    env = dict(os.environ, PYTHON=sys.executable)
    env["PYTHONPATH"] = os.pathsep.join(
        [str(Path(core.__file__).resolve().parents[1])]
        + ([env["PYTHONPATH"]] if env.get("PYTHONPATH") else [])
    )
    run = subprocess.run(
        ["bash", str(ROOT / "scripts" / "stubs.sh"), str(tmp_path)], env=env, capture_output=True, text=True
    )
    assert run.returncode == 0, run.stderr
    fresh = (tmp_path / "_core.pyi").read_text()
    committed = COMMITTED.read_text()
    diff = "".join(
        difflib.unified_diff(
            committed.splitlines(True), fresh.splitlines(True), "committed _core.pyi", "generated _core.pyi"
        )
    )
    assert not diff, "python/tetraj/_core.pyi is out of date; run `bash scripts/stubs.sh`:\n" + diff


def test_stub_is_valid_python():
    # A binding that gives a default to an argument before a required one makes a signature Python
    # cannot parse (it happened: Path.from_waypoints' `closed`).
    ast.parse(COMMITTED.read_text(), filename=str(COMMITTED))


def test_stub_is_deterministic():
    text = COMMITTED.read_text()
    assert " at 0x" not in text  # no object addresses (default values are given a repr)
    assert "class PsoOptions" in text and "def optimize(" in text
