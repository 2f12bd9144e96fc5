"""The key tables of docs/configuration.md, generated from the schema (and so, for the sections that
mirror a core struct, from the C++ defaults and the binding's docstrings).

Each table sits between ``<!-- keys: SECTION -->`` and ``<!-- /keys -->`` in the page. A test diffs the
page against :func:`update`, as the stub is diffed; after a change to the schema or to a bound struct::

    python -m tetraj.config.doc_table docs/configuration.md --write
"""

from __future__ import annotations

import argparse
import re
import sys
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from .fields import _REQUIRED, _CoreDefault, _Enum, _Field, _Str
from .schema import SCHEMA

_BLOCK = re.compile(r"(<!-- keys: (?P<section>[a-z_.]+) -->\n)(?P<table>.*?)(<!-- /keys -->)", re.S)


def _literal(value: Any) -> str:
    """A default as it is written in TOML."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return f'"{value}"'
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_literal(v) for v in value) + "]"
    if isinstance(value, float) and value.is_integer() and abs(value) < 1e15:
        return str(int(value))
    return str(value)


def _default(field: _Field) -> str:
    if field.default is _REQUIRED:
        return "required"
    if isinstance(field.default, _CoreDefault):
        value = field.default.get()
        shown = f'"{value}"' if isinstance(field, _Enum) else _literal(value)
        return f"`{shown}` (core)"
    if field.default is None:
        return "none"
    return f"`{_literal(field.default)}`"


def _meaning(field: _Field) -> str:
    doc = field.doc.replace("|", "\\|")
    choices = getattr(field, "choices", None) if isinstance(field, (_Enum, _Str)) else None
    if choices and not all(f'"{c}"' in doc or f"`{c}`" in doc for c in choices):
        doc += "; one of " + ", ".join(f'`"{c}"`' for c in choices)
    return doc


def _rows(schema: Mapping, prefix: str) -> list[str]:
    rows: list[str] = []
    for name, item in schema.items():
        if isinstance(item, Mapping):
            rows.extend(_rows(item, f"{prefix}{name}."))
        else:
            rows.append(f"| `{prefix}{name}` | {_default(item)} | {_meaning(item)} |")
    return rows


def table(section: str) -> str:
    """The markdown key table of one schema section (``"ik"``, ``"robot.tool"``)."""
    schema: Any = SCHEMA
    for part in section.split("."):
        schema = schema[part]
    lines = ["| key | default | meaning |", "|---|---|---|", *_rows(schema, section + ".")]
    return "\n".join(lines) + "\n"


def update(text: str) -> str:
    """``text`` with every ``<!-- keys: SECTION -->`` block replaced by the section's table."""
    return _BLOCK.sub(lambda m: m.group(1) + table(m.group("section")) + m.group(4), text)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m tetraj.config.doc_table", description=__doc__)
    parser.add_argument("page", type=Path, help="docs/configuration.md")
    parser.add_argument("--write", action="store_true", help="rewrite the page (default: check only)")
    args = parser.parse_args(argv)
    text = args.page.read_text(encoding="utf-8")
    new = update(text)
    if args.write:
        args.page.write_text(new, encoding="utf-8")
        return 0
    if new != text:
        print(f"{args.page}: the key tables differ from the schema; run with --write", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
