"""Put the licences of what a repaired wheel bundles into the wheel itself (scripts/run.sh wheel).

    python scripts/wheel_licenses.py dist/tetraj-*-manylinux_*.whl

auditwheel copies the shared libraries the extension needs (KDL, urdfdom, console_bridge, tinyxml) into
tetraj.libs/ under hashed names. For each of them this script finds the Debian package that holds the
original library (dpkg-query -S on its soname) and copies that package's /usr/share/doc/<pkg>/copyright
into <dist-info>/licenses/bundled/<pkg>/copyright. The header-only code compiled into the extension is
listed too: Eigen (Debian's libeigen3-dev) and pybind11 (its PyPI distribution, the `wheel` extra pins the
version of the build requirement). <dist-info>/licenses/bundled/README.txt says which file comes from
which package and version. The wheel's RECORD is rewritten for the new files. It fails when a bundled
library has no Debian package or no copyright file, so that nothing is shipped without its licence.
"""

from __future__ import annotations

import base64
import hashlib
import importlib.metadata
import re
import subprocess
import sys
import zipfile
from pathlib import Path

HEADER_ONLY_DEBIAN = {"libeigen3-dev": "Eigen (header-only, compiled into tetraj/_core)"}
PYPI_COMPILED_IN = {"pybind11": "pybind11 (header-only, compiled into tetraj/_core)"}


def dpkg(*args: str) -> str:
    return subprocess.run(["dpkg-query", *args], check=True, capture_output=True, text=True).stdout


def original_soname(grafted: str) -> str:
    """tetraj.libs/liborocos-kdl-c070c7ed.so.1.5.1 -> liborocos-kdl.so.1.5.1 (auditwheel's hash removed)."""
    m = re.fullmatch(r"(.+)-[0-9a-f]{8}(\.so.*)", grafted)
    if not m:
        raise SystemExit(f"wheel_licenses: {grafted}: not a name auditwheel gives a bundled library")
    return m.group(1) + m.group(2)


def debian_package_of(soname: str) -> tuple[str, str]:
    """The Debian package (name, version) that installed a library of this file name."""
    try:
        out = dpkg("-S", f"*/{soname}")
    except subprocess.CalledProcessError:
        raise SystemExit(f"wheel_licenses: no Debian package holds {soname}") from None
    pkg = out.splitlines()[0].split(":")[0].strip()
    return pkg, dpkg("-W", "-f=${Version}", pkg).strip()


def debian_copyright(pkg: str) -> bytes:
    path = Path("/usr/share/doc") / pkg / "copyright"
    if not path.is_file():
        raise SystemExit(f"wheel_licenses: {path} missing: the licence of {pkg} cannot be shipped")
    return path.read_bytes()


def pypi_license(name: str) -> tuple[str, bytes]:
    try:
        dist = importlib.metadata.distribution(name)
    except importlib.metadata.PackageNotFoundError:
        raise SystemExit(f"wheel_licenses: {name} is not installed (pip install '.[wheel]')") from None
    files = [f for f in dist.files or [] if "LICENSE" in f.name.upper()]
    if not files:
        raise SystemExit(f"wheel_licenses: {name} {dist.version} ships no LICENSE file")
    return dist.version, files[0].locate().read_bytes()


def collect(names: list[str], dist_info: str) -> dict[str, bytes]:
    """The new files of the wheel, by archive path."""
    base = f"{dist_info}/licenses/bundled"
    grafted = sorted(Path(n).name for n in names if re.match(r"[^/]+\.libs/[^/]+$", n))
    if not grafted:
        raise SystemExit("wheel_licenses: the wheel bundles no library (run auditwheel repair first)")
    new: dict[str, bytes] = {}
    rows = []
    for lib in grafted:
        pkg, version = debian_package_of(original_soname(lib))
        new[f"{base}/{pkg}/copyright"] = debian_copyright(pkg)
        rows.append(f"tetraj.libs/{lib}  <-  {original_soname(lib)}, Debian package {pkg} {version}")
    for pkg, what in HEADER_ONLY_DEBIAN.items():
        new[f"{base}/{pkg}/copyright"] = debian_copyright(pkg)
        rows.append(f"{what}  <-  Debian package {pkg} {dpkg('-W', '-f=${Version}', pkg).strip()}")
    for name, what in PYPI_COMPILED_IN.items():
        version, text = pypi_license(name)
        new[f"{base}/{name}/LICENSE"] = text
        rows.append(f"{what}  <-  PyPI {name} {version}")
    readme = (
        "What this wheel bundles, where it comes from, and its licence (the copyright file beside it).\n"
        "Written by scripts/wheel_licenses.py when the wheel is built (scripts/run.sh wheel).\n\n"
    )
    new[f"{base}/README.txt"] = (readme + "\n".join(rows) + "\n").encode()
    return new


def record_line(name: str, data: bytes) -> str:
    digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode()
    return f"{name},sha256={digest},{len(data)}"


def rewrite(wheel: Path) -> list[str]:
    with zipfile.ZipFile(wheel) as zin:
        names = zin.namelist()
        dist_info = next(n.split("/")[0] for n in names if n.endswith(".dist-info/RECORD"))
        new = collect(names, dist_info)
        tmp = wheel.with_suffix(".tmp")
        with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as zout:
            record = [ln for ln in zin.read(f"{dist_info}/RECORD").decode().splitlines() if ln]
            for info in zin.infolist():
                if info.filename != f"{dist_info}/RECORD" and info.filename not in new:
                    zout.writestr(info, zin.read(info))
            for name, data in new.items():
                zout.writestr(name, data)
                record = [ln for ln in record if not ln.startswith(name + ",")] + [record_line(name, data)]
            rec = [ln for ln in record if not ln.startswith(f"{dist_info}/RECORD,")] + [
                f"{dist_info}/RECORD,,"
            ]
            zout.writestr(f"{dist_info}/RECORD", "\n".join(rec) + "\n")
    tmp.replace(wheel)
    return sorted(new)


def main() -> None:
    if len(sys.argv) != 2:
        raise SystemExit("usage: python scripts/wheel_licenses.py WHEEL")
    for name in rewrite(Path(sys.argv[1])):
        print(f"  added {name}")


if __name__ == "__main__":
    main()
