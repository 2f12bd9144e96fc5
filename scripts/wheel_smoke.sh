#!/usr/bin/env bash
# Smoke test of a built wheel, as a user without the build machine would get it (scripts/run.sh test and
# scripts/run.sh wheel run it; docs/development.md):
#
#   bash scripts/wheel_smoke.sh dist/tetraj-*.whl [--robots]
#
# It installs the wheel into a fresh virtual environment in a temporary directory outside the checkout
# (numpy, matplotlib, rich from PyPI), then FAILS when
#   - the installed extension links a library that resolves outside the wheel (ldd): KDL, urdfdom,
#     console_bridge, tinyxml and everything else not in the manylinux set (libc, libm, libstdc++,
#     libgcc_s, ld-linux, ...) must come from the wheel's tetraj.libs/, never from /usr/lib or /lib;
#   - a bundled library has no licence in <dist-info>/licenses/bundled/ (scripts/wheel_licenses.py);
#   - `tetraj plan examples/paper.toml` (run from that directory, on a copy of examples/) fails with the
#     system's own KDL, urdfdom, console_bridge and tinyxml hidden: in a private mount namespace (unshare,
#     as root or through a user namespace) each of their files is covered by an empty one (/dev/null);
#   - with --robots: `pip install WHEEL[robots]` and `tetraj plan examples/ur5_surface.toml` fail.
# An unrepaired wheel (no auditwheel repair) fails the first check: KDL resolves from /lib; with the
# check removed it would fail the plan (the hidden KDL is an empty file).
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
wheel=$(realpath "${1:?usage: bash scripts/wheel_smoke.sh WHEEL [--robots]}")
robots=${2:-}
PY=${TETRAJ_PYTHON:-python3}

fail() { echo "wheel smoke test FAILED: $*" >&2; exit 1; }
log() { printf '\n== wheel smoke: %s\n' "$*" >&2; }

work=$(mktemp -d "${TMPDIR:-/tmp}/tetraj-wheel-smoke.XXXXXX")
trap 'rm -rf "$work"' EXIT
case "$work/" in "$repo"/*) fail "the temporary directory $work is inside the checkout" ;; esac

log "installing $(basename "$wheel") into a fresh venv in $work"
"$PY" -m venv "$work/venv"
spec=$wheel
[ "$robots" = --robots ] && spec="$wheel[robots]"
"$work/venv/bin/python" -m pip install -q "$spec"

# Nothing of the checkout may leak in: run from $work with a clean environment.
run() { (cd "$work" && env -u PYTHONPATH -u LD_LIBRARY_PATH -u LD_PRELOAD "$@"); }
site=$(run "$work/venv/bin/python" -c 'import sysconfig; print(sysconfig.get_paths()["platlib"])')
ext=$(run "$work/venv/bin/python" -c 'import tetraj._core as m; print(m.__file__)')
case "$ext" in "$site"/tetraj/*) ;; *) fail "tetraj._core was imported from $ext, not from the venv ($site)" ;; esac

log "where the extension's libraries resolve (ldd $ext)"
ldd_out=$(run ldd "$ext")
printf '%s\n' "$ldd_out" >&2
# The libraries every manylinux system provides (auditwheel's whitelist) may come from the system.
system_ok='^(linux-vdso\.so|ld-linux-x86-64\.so|libc\.so|libm\.so|libdl\.so|librt\.so|libpthread\.so|libstdc\+\+\.so|libgcc_s\.so)'
bad=()
while read -r name arrow path _; do
  [ "$arrow" = "=>" ] || continue
  [ "$path" = "not" ] && { bad+=("$name: not found"); continue; }
  case "$(realpath -m "$path")" in "$site"/tetraj.libs/*) continue ;; esac
  [[ $name =~ $system_ok ]] || bad+=("$name => $path")
done <<<"$ldd_out"
[ ${#bad[@]} -eq 0 ] || fail "libraries not bundled in the wheel (resolved from the system): ${bad[*]}"
for lib in liborocos-kdl liburdfdom_model libconsole_bridge libtinyxml; do
  path=$(awk -v l="$lib" '$1 ~ "^"l"[-.]" && $2 == "=>" {print $3}' <<<"$ldd_out")
  case "$(realpath -m "${path:-/missing}")" in
    "$site"/tetraj.libs/*) ;;
    *) fail "$lib does not resolve into $site/tetraj.libs (ldd: ${path:-not linked})" ;;
  esac
done

log "licences of the bundled libraries"
licenses=$(echo "$site"/tetraj-*.dist-info)/licenses/bundled
[ -f "$licenses/README.txt" ] || fail "no $licenses/README.txt (scripts/wheel_licenses.py did not run)"
for f in "$site"/tetraj.libs/*; do
  grep -q "^tetraj.libs/$(basename "$f") .*Debian package" "$licenses/README.txt" ||
    fail "$(basename "$f") is bundled but not listed in $licenses/README.txt"
done
n_copyright=$(find "$licenses" -name copyright | wc -l)
[ "$n_copyright" -ge "$(find "$site/tetraj.libs" -type f | wc -l)" ] || fail "fewer copyright files than bundled libraries"
cat "$licenses/README.txt" >&2

# The system's copies of what the wheel bundles (every file ldconfig knows, symlinks resolved), hidden
# below for the plans. A mount namespace of our own: plain unshare as root, else (or when that is not
# allowed) through a user namespace.
cache=$(PATH=$PATH:/usr/sbin:/sbin ldconfig -p) || fail "ldconfig -p failed: cannot list the system's libraries"
mapfile -t copies < <(awk '/liborocos-kdl|liburdfdom|libconsole_bridge|libtinyxml/ {print $NF}' <<<"$cache" |
  xargs -r realpath | sort -u)
ns=(unshare --map-root-user --mount)
if [ "$(id -u)" -eq 0 ] && unshare --mount true 2>/dev/null; then ns=(unshare --mount); fi
"${ns[@]}" true 2>/dev/null ||
  fail "cannot make a private mount namespace (unshare --mount, or --map-root-user --mount) to hide the system's KDL/urdfdom"
hidden() {
  run "${ns[@]}" bash -euc 'n=$1; shift
    for ((i = 0; i < n; i++)); do mount --bind /dev/null "$1"; [ ! -s "$1" ]; shift; done
    exec "$@"' _ "${#copies[@]}" "${copies[@]}" "$@"
}

cp -r "$repo/examples" "$work/examples"
log "tetraj plan examples/paper.toml (in $work; hidden: ${copies[*]:-nothing, none installed})"
hidden "$work/venv/bin/tetraj" plan examples/paper.toml --out out/paper
[ -s "$work/out/paper/result.json" ] || fail "tetraj plan wrote no out/paper/result.json"
if [ "$robots" = --robots ]; then
  log "tetraj plan examples/ur5_surface.toml (in $work, the same libraries hidden)"
  hidden "$work/venv/bin/tetraj" plan examples/ur5_surface.toml --out out/ur5
  [ -s "$work/out/ur5/result.json" ] || fail "tetraj plan wrote no out/ur5/result.json"
fi
log "passed: $(basename "$wheel")"
