"""How to install an optional extra, as the error that needs it says: ``pip install 'tetraj[robots]'``
for a package from PyPI, ``pip install '/path/to/checkout[robots]'`` for one installed from a checkout
(``bash scripts/run.sh``) or run from it in place."""

from __future__ import annotations

from pathlib import Path

__all__ = ["install_hint"]


def install_hint(extra: str) -> str:
    """The pip command that installs the extra ``extra`` (e.g. "robots") where tetraj came from."""
    src = checkout()
    return f"pip install '{src}[{extra}]'" if src else f"pip install 'tetraj[{extra}]'"


def checkout() -> Path | None:
    """The source folder tetraj runs from in place (python/tetraj of a checkout) or was installed from
    (pip's direct_url.json, PEP 610: a local folder, or a wheel file inside a checkout, as the test
    command installs it); None for a package from an index."""
    here = Path(__file__).resolve().parents[2]
    if (here / "pyproject.toml").is_file():
        return here
    import importlib.metadata as metadata  # here: slow to import, needed only on this error path
    import json
    from urllib.parse import unquote, urlparse

    try:
        text = metadata.distribution("tetraj").read_text("direct_url.json")
    except metadata.PackageNotFoundError:
        return None
    url = json.loads(text or "{}")
    if not str(url.get("url", "")).startswith("file://"):
        return None
    where = Path(unquote(urlparse(url["url"]).path))
    if "dir_info" in url:  # pip install /path/to/checkout
        return where
    # a wheel file built in a checkout (scripts/run.sh: build/wheel/, dist/): the checkout around it
    if "archive_info" in url:
        for folder in where.parents:
            if (folder / "pyproject.toml").is_file() and (folder / "python" / "tetraj").is_dir():
                return folder
    return None
