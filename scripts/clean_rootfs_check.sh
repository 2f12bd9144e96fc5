#!/usr/bin/env bash
# The wheel on a clean Debian 12 root file system: no compiler, no KDL, no urdfdom, no -dev package, only
# python3, python3-venv and python3-pip (docs/development.md). Too slow for CI (debootstrap: minutes);
# run it by hand, as root, after `bash scripts/run.sh wheel`:
#
#   bash scripts/clean_rootfs_check.sh [WHEEL] [ROOTFS]
#
# WHEEL defaults to the manylinux wheel in dist/, ROOTFS to build/rootfs-bookworm. It
#   1. makes ROOTFS with debootstrap (Debian's package; --variant=minbase --include=python3,python3-venv,
#      python3-pip, from $TETRAJ_DEBIAN_MIRROR, default http://deb.debian.org/debian) unless it exists;
#   2. checks that ROOTFS is clean: no g++/gcc/cc, no -dev package, no KDL/urdfdom/console_bridge/tinyxml;
#   3. copies the wheel and examples/ into ROOTFS/tmp/tetraj-check, and the host's /etc/resolv.conf and
#      CA bundle (so that pip reaches PyPI through the host's network);
#   4. in a chroot: a fresh venv, pip install "WHEEL[robots]" (numpy, matplotlib, example-robot-data from
#      PyPI), ldd of the extension, `tetraj plan examples/paper.toml --runs 3` (the paper's Table IV) and
#      `tetraj plan examples/ur5_surface.toml`.
# A fresh /proc is mounted in the chroot when mount works, and unmounted at the end (without it the
# chroot still runs: the plans do not need it); /dev holds the nodes debootstrap made, /sys stays empty.
set -euo pipefail
cd "$(dirname "$0")/.."
[ "$(id -u)" -eq 0 ] || { echo "clean_rootfs_check.sh needs root (debootstrap, chroot)" >&2; exit 1; }
wheel=${1:-$(ls dist/tetraj-*-manylinux_*.whl 2>/dev/null | head -1)}
[ -f "$wheel" ] || { echo "no wheel: run bash scripts/run.sh wheel first (or pass WHEEL)" >&2; exit 1; }
root=$(realpath -m "${2:-build/rootfs-bookworm}")
mirror=${TETRAJ_DEBIAN_MIRROR:-http://deb.debian.org/debian}

log() { printf '\n== clean rootfs: %s\n' "$*" >&2; }

if [ ! -x "$root/usr/bin/python3" ]; then
  if ! command -v debootstrap >/dev/null; then
    log "installing debootstrap (Debian package)"
    DEBIAN_FRONTEND=noninteractive apt-get update -q
    DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends debootstrap
  fi
  log "debootstrap --variant=minbase bookworm $root"
  if grep -q " $root/" /proc/mounts; then echo "something is mounted under $root: unmount it first" >&2; exit 1; fi
  rm -rf "$root"
  debootstrap --variant=minbase --include=python3,python3-venv,python3-pip bookworm "$root" "$mirror"
fi

log "checking that $root is clean"
pkgs=$(chroot "$root" dpkg-query -W -f='${Package}\n')
dirty=$(grep -E -- '-dev$|^(g\+\+|gcc|cpp|clang)(-[0-9]+)?$|orocos|urdfdom|console-bridge|tinyxml|eigen' <<<"$pkgs" || true)
[ -z "$dirty" ] || { echo "the root file system is not clean: $dirty" >&2; exit 1; }
for tool in cc gcc g++ c++ clang; do
  if chroot "$root" sh -c "command -v $tool" >/dev/null 2>&1; then
    echo "the root file system has a compiler: $tool" >&2
    exit 1
  fi
done
if find "$root/usr/lib" "$root/usr/local" -name 'liborocos-kdl*' -o -name 'liburdfdom*' -o -name 'libconsole_bridge*' \
  -o -name 'libtinyxml*' | grep -q .; then
  echo "the root file system has KDL / urdfdom / console_bridge / tinyxml" >&2
  exit 1
fi
echo "clean: $(wc -l <<<"$pkgs") packages, no compiler, no -dev package, no KDL/urdfdom/console_bridge/tinyxml" >&2

mounted=()
cleanup() {
  for ((i = ${#mounted[@]} - 1; i >= 0; i--)); do umount "${mounted[$i]}" 2>/dev/null || true; done
}
trap cleanup EXIT
# Only a fresh /proc (no bind mount of the host's /dev or /sys: debootstrap made the device nodes).
if mount -t proc proc "$root/proc" 2>/dev/null; then mounted+=("$root/proc"); else log "could not mount /proc (running without it)"; fi

check=$root/tmp/tetraj-check
rm -rf "$check" && mkdir -p "$check"
cp "$wheel" "$check/" && cp -r examples "$check/examples"
cp /etc/resolv.conf "$root/etc/resolv.conf"
cp /etc/ssl/certs/ca-certificates.crt "$check/host-ca-bundle.crt"

log "in the chroot: venv, pip install $(basename "$wheel")[robots], ldd, tetraj plan"
chroot "$root" /usr/bin/env -i HOME=/root PATH=/usr/bin:/bin LANG=C.UTF-8 PIP_CERT=/tmp/tetraj-check/host-ca-bundle.crt \
  PIP_DISABLE_PIP_VERSION_CHECK=1 MPLBACKEND=Agg WHEEL="/tmp/tetraj-check/$(basename "$wheel")" /bin/bash -euo pipefail -c '
    cd /tmp/tetraj-check
    echo "python: $(python3 --version), $(. /etc/os-release && echo "$PRETTY_NAME")"
    python3 -m venv venv
    venv/bin/pip install -q "$WHEEL[robots]"
    ext=$(venv/bin/python -c "import tetraj._core as m; print(m.__file__)")
    echo "ldd $ext:"; ldd "$ext"
    if ldd "$ext" | grep -E "orocos|urdfdom|console_bridge|tinyxml" | grep -v tetraj.libs; then
      echo "a bundled library resolves outside the wheel" >&2; exit 1
    fi
    venv/bin/tetraj plan examples/paper.toml --runs 3 --out out/paper
    venv/bin/tetraj plan examples/ur5_surface.toml --out out/ur5
    ls out/paper out/ur5
  '
log "passed: $(basename "$wheel") on a clean Debian 12 root file system ($root)"
