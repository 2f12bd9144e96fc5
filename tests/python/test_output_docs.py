"""The documentation stays navigable and short: every relative link in README.md and docs/*.md
resolves to a file inside the repository (and an anchor to a heading of it), every docs/ page is
reachable from the README, the README stays at most 250 lines, and the configuration reference names
every key that the example configurations resolve to."""

from __future__ import annotations

import re
import unicodedata
from pathlib import Path

import pytest
from tetraj.config import load_toml, resolve

REPO = Path(__file__).resolve().parents[2]
PAGES = [REPO / "README.md", *sorted((REPO / "docs").glob("*.md"))]
LINK = re.compile(r"(?<!!)\[[^\]]*\]\(([^)\s]+)\)")
FENCE = re.compile(r"^```.*?^```", re.S | re.M)


def links(page: Path) -> list[str]:
    text = FENCE.sub("", page.read_text(encoding="utf-8"))  # no links inside code blocks
    return LINK.findall(text)


def slug(heading: str) -> str:
    """GitHub's anchor of a heading: lower case, punctuation dropped, spaces to hyphens."""
    text = heading.strip().lower()
    kept = [c for c in text if c in " -_" or unicodedata.category(c)[0] in "LN"]
    return "".join(kept).replace(" ", "-")


def anchors(page: Path) -> set[str]:
    text = FENCE.sub("", page.read_text(encoding="utf-8"))
    return {slug(m) for m in re.findall(r"^#+\s+(.*)$", text, re.M)}


def test_pages_exist():
    names = {p.name for p in PAGES}
    for name in (
        "configuration.md",
        "paper.md",
        "design.md",
        "performance.md",
        "reliability.md",
        "errors.md",
        "smooth-corners.md",
    ):
        assert name in names


@pytest.mark.parametrize("page", PAGES, ids=lambda p: str(p.relative_to(REPO)))
def test_relative_links_resolve_inside_the_repository(page):
    found = links(page)
    for target in found:
        if re.match(r"^[a-z][a-z0-9+.-]*:", target):  # https:, mailto: ...
            continue
        file_part, _, anchor = target.partition("#")
        dest = (page.parent / file_part).resolve() if file_part else page
        assert dest.is_relative_to(REPO), f"{page.name}: {target} leaves the repository"
        assert dest.exists(), f"{page.name}: {target} does not exist"
        if anchor and dest.suffix == ".md":
            assert anchor in anchors(dest), f"{page.name}: {target}: no heading with that anchor"


def test_every_docs_page_is_linked_from_the_readme():
    readme = REPO / "README.md"
    linked = {(readme.parent / t.partition("#")[0]).resolve() for t in links(readme)}
    for page in PAGES[1:]:
        assert page.resolve() in linked, f"{page.name} is not linked from README.md"


def test_readme_is_short():
    lines = (REPO / "README.md").read_text(encoding="utf-8").splitlines()
    assert len(lines) <= 250, len(lines)


def test_readme_keeps_the_two_set_up_commands():
    text = (REPO / "README.md").read_text(encoding="utf-8")
    assert "bash scripts/run.sh paper" in text
    assert "bash scripts/run.sh test" in text  # .ci/run calls it


def keys(table: dict, prefix: str = ""):
    for k, v in table.items():
        if isinstance(v, dict):
            yield from keys(v, f"{prefix}{k}.")
        else:
            yield f"{prefix}{k}"


@pytest.mark.parametrize(
    "example", ["paper.toml", "general_path.toml", "weld_seam.toml", "smooth_corners.toml"]
)
def test_configuration_reference_names_every_key(example):
    reference = (REPO / "docs" / "configuration.md").read_text(encoding="utf-8")
    for key in keys(resolve(load_toml(REPO / "examples" / example))):
        assert f"`{key}`" in reference, f"docs/configuration.md does not document {key}"
