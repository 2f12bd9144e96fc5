"""Shared fixtures of the Python tests.

The tests import the real extension: when ``tetraj._core`` is missing they fail at collection
(never skip), because the package has no pure-Python fallback.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
from pathlib import Path

import pytest
import tetraj
from tetraj.config import load_toml

REPO_ROOT = Path(__file__).resolve().parents[2]
PAPER_TOML = REPO_ROOT / "examples" / "paper.toml"

#: The paper's averaged optimal timing, eq. (15) [s].
PAPER_X = (10.498, 8.394, 0.568)


def _signal_state() -> tuple:
    """SIGINT's and SIGTERM's handlers in this process and the main thread's blocked signals."""
    return (
        signal.getsignal(signal.SIGINT),
        signal.getsignal(signal.SIGTERM),
        signal.pthread_sigmask(signal.SIG_BLOCK, []),
    )


@pytest.fixture(autouse=True)
def _signals_kept():
    """Every test leaves the pytest process's SIGINT and SIGTERM handlers and its signal mask as it found
    them: a changed one would pass to the children of every later test (tests/python/sigint_child.py)."""
    before = _signal_state()
    yield
    after = _signal_state()
    assert after == before, (
        f"the test changed the signal handlers (SIGINT, SIGTERM) and mask: {before} -> {after}"
    )


@pytest.fixture(scope="session")
def repo_root() -> Path:
    """The repository root."""
    return REPO_ROOT


@pytest.fixture(scope="session")
def paper_toml() -> Path:
    """Path of examples/paper.toml."""
    return PAPER_TOML


@pytest.fixture
def paper_config() -> dict:
    """The parsed (unresolved) examples/paper.toml; a fresh copy per test."""
    return load_toml(PAPER_TOML)


@pytest.fixture(scope="session")
def paper() -> tetraj.Problem:
    """The paper's problem (Tables I-III), built once per session."""
    return tetraj.load(PAPER_TOML)


@pytest.fixture(scope="session")
def paper_x() -> tuple[float, float, float]:
    """The paper's averaged solution [t_f, t_u, t_a] of eq. (15) [s]."""
    return PAPER_X


@pytest.fixture(scope="session")
def cli_env() -> dict:
    """Environment for running ``python -m tetraj`` as a subprocess with the imported package."""
    env = dict(os.environ)
    package_parent = str(Path(tetraj.__file__).resolve().parents[1])
    env["PYTHONPATH"] = os.pathsep.join(p for p in (package_parent, env.get("PYTHONPATH")) if p)
    env.pop("PYTHONSTARTUP", None)
    return env


@pytest.fixture(scope="session")
def run_cli(cli_env):
    """``run_cli(*args, timeout=...)`` runs ``python -m tetraj *args`` and returns the CompletedProcess."""

    def run(*args: str, timeout: float = 120.0, cwd: Path = REPO_ROOT) -> subprocess.CompletedProcess:
        return subprocess.run(
            [sys.executable, "-m", "tetraj", *map(str, args)],
            cwd=cwd,
            env=cli_env,
            capture_output=True,
            text=True,
            timeout=timeout,
        )

    return run
