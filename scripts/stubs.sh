#!/usr/bin/env bash
# Regenerates the type stub python/tetraj/_core.pyi from the built extension module, with
# pybind11-stubgen (pinned in the `test` extra of pyproject.toml). tests/python/test_stubs.py runs this
# script into a temporary directory and fails with a diff when the committed stub differs.
#
#   bash scripts/stubs.sh             rewrite python/tetraj/_core.pyi
#   bash scripts/stubs.sh DIR         write DIR/_core.pyi instead
#
# The module is imported from python/ first (the in-place build of -DTETRAJ_PYTHON_INPLACE=ON), else
# from the installed package. PYTHON selects the interpreter (default: python3).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/python/tetraj}
py=${PYTHON:-python3}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# python/ only where it holds an in-place build: elsewhere python/tetraj (without _core) would hide the
# installed package.
pp=${PYTHONPATH:-}
if compgen -G "$root/python/tetraj/_core*.so" >/dev/null; then
  pp="$root/python${pp:+:$pp}"
fi
PYTHONPATH="$pp" "$py" -m pybind11_stubgen tetraj._core \
  --output-dir "$tmp" --exit-code --numpy-array-wrap-with-annotated >&2
mkdir -p "$out"
cp "$tmp/tetraj/_core.pyi" "$out/_core.pyi"
