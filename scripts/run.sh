#!/usr/bin/env bash
# tetraj set-up and jobs, for a fresh Debian 12 / Ubuntu 22.04+ machine with python3, pip and git.
#
#   bash scripts/run.sh paper   install what is needed, then plan the paper's example (writes out/paper/)
#   bash scripts/run.sh test    install what is needed, then run every test: formatting (clang-format, ruff),
#                               C++ (ctest), the C++ tests again under AddressSanitizer +
#                               UndefinedBehaviorSanitizer, Python (pytest), and the binary wheel made
#                               from that build (auditwheel repair, scripts/wheel_smoke.sh)
#   bash scripts/run.sh wheel   install what is needed, then build the binary wheel and the sdist into dist/:
#                               the wheel carries KDL, urdfdom, console_bridge and tinyxml (auditwheel
#                               repair) and their licences, and passes scripts/wheel_smoke.sh --robots
#   bash scripts/run.sh setup   only install
#
# What it installs: the Debian packages below when missing (apt-get, as root or through sudo), a virtual
# environment in .venv, and the package with `pip install .` (its Python dependencies come from PyPI).
# Nothing else is downloaded.
set -euo pipefail
cd "$(dirname "$0")/.."

APT_PACKAGES=(g++ make cmake pkg-config liborocos-kdl-dev liburdfdom-dev libeigen3-dev libgtest-dev python3-dev python3-venv
  chromium)  # chromium: the headless browser of tests/python/test_html_report.py (report.html)
VENV=${TETRAJ_VENV:-.venv}
PY=${TETRAJ_PYTHON:-python3}

log() { printf '\n== %s\n' "$*" >&2; }

install_apt_packages() {
  local missing=()
  for p in "${APT_PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  log "installing Debian packages: ${missing[*]}"
  local sudo=()
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "need root or sudo to install: ${missing[*]}" >&2; exit 1; }
    sudo=(sudo)
  fi
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -q
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
}

make_venv() {
  if [ ! -x "$VENV/bin/python" ]; then
    log "creating the virtual environment $VENV"
    "$PY" -m venv "$VENV"
  fi
  export PATH="$PWD/$VENV/bin:$PATH"
}

# pip install . builds the C++ core and the extension (scikit-build-core + CMake). With "test" it also
# builds the C++ tests and the benchmark in build/pip, which ctest then runs, and installs the
# optional extra "compare" (TOPP-RA, from PyPI) so that the comparison tests run too.
# "test" and "wheel" build the wheel once (pip wheel, into build/wheel; `pip install .` does the same
# internally) and install that file, so that the binary wheel is made from the very build the tests
# ran on, without compiling again (build_wheel).
install_package() {
  local extra=$1
  log "building and installing tetraj ($extra)"
  local args=(--config-settings=build-dir=build/pip)
  if [ "$extra" = test ]; then
    args+=(--config-settings=cmake.define.TETRAJ_BUILD_TESTS=ON --config-settings=cmake.define.TETRAJ_BUILD_BENCH=ON)
  fi
  if [ "$extra" = main ]; then
    python -m pip install -q ".[report]" "${args[@]}"
    return
  fi
  rm -rf build/wheel && mkdir -p build/wheel
  python -m pip wheel -q . --no-deps -w build/wheel "${args[@]}"
  local whl extras=report,wheel
  whl=$(ls build/wheel/tetraj-*.whl)
  # [robots]: example-robot-data, the UR5 URDF of examples/ur5_surface.toml and of its tests;
  # [compare]: toppra and clarabel, for `tetraj compare` (--bound) and its tests; [copp]: COPP beside the
  # lower bound (tests/python/test_bound.py); [dask], [ray]: the batch engines and their tests;
  # [ros2]: rosbags; [report]: meshcat's viewer bundle; [wheel]: auditwheel, patchelf, build (build_wheel)
  [ "$extra" = test ] && extras=test,robots,compare,copp,dask,ray,ros2,report,wheel
  python -m pip uninstall -q -y tetraj 2>/dev/null || true
  python -m pip install -q "$whl[$extras]"
}

# The binary wheel (docs/development.md): auditwheel repair copies the shared libraries the extension
# needs (KDL, urdfdom, console_bridge, tinyxml) into it and sets the platform tag it determines
# (manylinux_2_35_x86_64 on Debian 12); scripts/wheel_licenses.py adds their Debian copyright files;
# scripts/wheel_smoke.sh installs it into a fresh venv outside the checkout, fails when a library
# resolves from the system, and plans the paper's example. "wheel" also builds the sdist and runs the
# smoke test with the UR5 example ([robots]).
build_wheel() {
  local job=$1
  log "repairing the wheel (auditwheel) into dist/"
  rm -rf build/wheel/repaired dist/tetraj-*.whl && mkdir -p dist
  auditwheel repair -w build/wheel/repaired build/wheel/tetraj-*-linux_*.whl
  local whl
  whl=$(ls build/wheel/repaired/tetraj-*.whl)
  python scripts/wheel_licenses.py "$whl"
  mv "$whl" dist/
  whl=dist/$(basename "$whl")
  auditwheel show "$whl" | sed -n 1,3p >&2
  if [ "$job" = wheel ]; then
    log "building the sdist into dist/"
    rm -f dist/tetraj-*.tar.gz
    python -m build -q --sdist -o dist . >/dev/null
    bash scripts/wheel_smoke.sh "$whl" --robots
  else
    bash scripts/wheel_smoke.sh "$whl"
  fi
  log "$(ls -l --block-size=K dist/tetraj-* | awk '{print $5, $9}' | paste -sd ' ')"
}

# The C++ tests again, built with -fsanitize=address,undefined -fno-sanitize-recover=all in build/asan
# (plain CMake, no Python extension): any finding stops the test with an error. Debian's KDL is not
# instrumented, so errors inside KDL itself are only caught where they touch our memory.
run_sanitized_cpp_tests() {
  log "C++ tests under AddressSanitizer + UndefinedBehaviorSanitizer (build/asan)"
  cmake -S . -B build/asan -DTETRAJ_BUILD_PYTHON=OFF -DTETRAJ_BUILD_TESTS=ON -DTETRAJ_BUILD_BENCH=OFF \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTETRAJ_SANITIZE=address,undefined >/dev/null
  cmake --build build/asan -j "$(nproc)"
  ASAN_OPTIONS=halt_on_error=1:detect_leaks=1:detect_stack_use_after_return=1 \
    UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
    ctest --test-dir build/asan --output-on-failure
}

# Formatting is part of the tests: clang-format (C++) and ruff (lint and format), at the versions pinned in
# the "test" extra of pyproject.toml, so that every machine formats alike. Fix with
#   clang-format -i $(git ls-files 'cpp/*.[ch]pp' 'bench/*.cpp' 'tests/cpp/*.cpp' 'examples/*.[ch]pp')
#   ruff format python tests bench examples && ruff check --fix python tests bench examples
check_format() {
  log "formatting: clang-format $(clang-format --version | grep -o '[0-9][0-9.]*' | head -1), $(ruff --version)"
  local cxx
  mapfile -t cxx < <(git ls-files 'cpp/*.cpp' 'cpp/*.hpp' 'bench/*.cpp' 'tests/cpp/*.cpp' 'examples/*.cpp' 'examples/*.hpp')
  clang-format --dry-run --Werror "${cxx[@]}"
  ruff check python tests bench examples
  ruff format --check python tests bench examples
}

job=${1:-}
case "$job" in
  setup)
    install_apt_packages
    make_venv
    install_package main
    ;;
  wheel)
    install_apt_packages
    make_venv
    install_package wheel
    build_wheel wheel
    ;;
  paper)
    install_apt_packages
    make_venv
    install_package main
    log "planning the paper's example: tetraj plan examples/paper.toml --runs 3 --out out/paper --report"
    tetraj plan examples/paper.toml --runs 3 --out out/paper --report
    ;;
  test)
    install_apt_packages
    make_venv
    install_package test
    check_format
    log "C++ tests (ctest)"
    ctest --test-dir build/pip --output-on-failure
    run_sanitized_cpp_tests
    log "Python tests (pytest)"
    python -m pytest tests/python -q
    build_wheel test
    ;;
  *)
    echo "usage: bash scripts/run.sh paper|test|wheel|setup" >&2
    exit 2
    ;;
esac
