"""The build tells what to install: a missing dependency stops CMake with the Debian package's name."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.parametrize(
    "package, apt",
    [
        ("orocos_kdl", "liborocos-kdl-dev"),
        ("Eigen3", "libeigen3-dev"),
        ("GTest", "libgtest-dev"),
        ("urdfdom", "liburdfdom-dev"),
    ],
)
def test_missing_dependency_names_the_apt_package(tmp_path, package, apt):
    cmake = shutil.which("cmake")
    assert cmake, "cmake is installed by scripts/run.sh"
    run = subprocess.run(
        [
            cmake,
            "-S",
            str(ROOT),
            "-B",
            str(tmp_path),
            f"-DCMAKE_DISABLE_FIND_PACKAGE_{package}=TRUE",
            "-DTETRAJ_BUILD_TESTS=ON",
            "-DTETRAJ_BUILD_PYTHON=OFF",
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert run.returncode != 0
    assert apt in run.stderr


def test_plain_configure_defaults_to_release(tmp_path):
    cmake = shutil.which("cmake")
    assert cmake
    run = subprocess.run(
        [cmake, "-S", str(ROOT), "-B", str(tmp_path), "-DTETRAJ_BUILD_TESTS=OFF", "-DTETRAJ_BUILD_BENCH=OFF"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert run.returncode == 0, run.stderr
    cache = (tmp_path / "CMakeCache.txt").read_text()
    assert "CMAKE_BUILD_TYPE:STRING=Release" in cache
    version = next(
        line for line in (ROOT / "pyproject.toml").read_text().splitlines() if line.startswith("version")
    )
    assert f"CMAKE_PROJECT_VERSION:STATIC={version.split('=')[1].strip().strip(chr(34))}" in cache


def test_the_installed_package_holds_every_module_of_the_source_tree():
    # (pyproject's sdist.exclude once dropped python/tetraj/config/build.py from the wheel: an
    # unanchored "build*" pattern matched it.) From the source tree itself this holds trivially.
    import tetraj

    installed = Path(tetraj.__file__).resolve().parent
    source = ROOT / "python" / "tetraj"

    def modules(top: Path) -> set[Path]:
        return {p.relative_to(top) for p in top.rglob("*.py*") if "__pycache__" not in p.parts}

    missing = modules(source) - modules(installed)
    assert not missing, f"not installed: {sorted(map(str, missing))}"
