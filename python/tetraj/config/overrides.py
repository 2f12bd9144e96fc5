"""Overrides ("--set KEY=VALUE"): dotted keys applied to a configuration before it is resolved."""

from __future__ import annotations

import copy
import sys
from collections.abc import Mapping, Sequence
from typing import Any

from .errors import ConfigError, _fail, _unknown_key
from .schema import _ALTERNATIVES, SCHEMA

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - exercised on Python < 3.11 only
    import tomli as tomllib


def _schema_at(parts: Sequence[str]) -> Any:
    node: Any = SCHEMA
    for i, part in enumerate(parts):
        if not isinstance(node, Mapping) or part not in node:
            dotted = ".".join(parts)
            scope = ".".join(parts[:i])
            if not isinstance(node, Mapping):
                raise ConfigError(f"{dotted}: unknown key ({scope} is a value, not a table)")
            where = f"[{scope}]" if scope else "the top level"
            raise _unknown_key(dotted, part, list(node), where, scope + "." if scope else "")
        node = node[part]
    return node


def parse_override(text: str) -> tuple[str, Any]:
    """Split ``"KEY=VALUE"``; VALUE is read as a TOML literal, or kept as a string if it is not one.

    Parameters
    ----------
    text : str
        E.g. ``"pso.seed=3"``, ``"robot.tau_max=[10,65,45,25,10,5]"``, ``"pso.bounds=reflect"``.

    Returns
    -------
    (str, object)
        The dotted key and the parsed value.
    """
    if "=" not in text:
        raise ConfigError(f"{text}: expected KEY=VALUE (e.g. pso.seed=3)")
    key, raw = text.split("=", 1)
    key, raw = key.strip(), raw.strip()
    if not key or not raw:
        raise ConfigError(f"{text}: expected KEY=VALUE (e.g. pso.seed=3)")
    try:
        value = tomllib.loads(f"v = {raw}")["v"]
    except tomllib.TOMLDecodeError:
        value = raw
    return key, value


def apply_overrides(cfg: Mapping, overrides: Sequence[str] | Mapping[str, Any] = ()) -> dict:
    """Return a copy of ``cfg`` with dotted-key overrides applied.

    Parameters
    ----------
    cfg : Mapping
        A configuration (parsed or resolved); not modified.
    overrides : sequence of str or Mapping
        ``"KEY=VALUE"`` strings (see :func:`parse_override`) or a mapping of dotted key to value.
        Setting one of two alternatives (``ik.seed`` / ``ik.seed_deg``, ``path.orientation.rpy`` /
        ``path.orientation.matrix``, ``path.corner_tolerance`` / the radius keys) removes the other.

    Returns
    -------
    dict
        The new configuration (not yet resolved: pass it to :func:`resolve`).

    Raises
    ------
    ConfigError
        For a malformed override or a key that is not in the schema.
    """
    if isinstance(overrides, (str, bytes)) or not isinstance(overrides, (Sequence, Mapping)):
        # (a str is a sequence of one-character "overrides": refused, not iterated)
        shown = repr(overrides) if len(repr(overrides)) <= 60 else repr(overrides)[:57] + "..."
        raise ConfigError(
            f"overrides: expected a list of KEY=VALUE strings or a mapping of keys to values, got {shown}"
            + (f" (write [{overrides!r}])" if isinstance(overrides, str) else "")
        )
    for o in () if isinstance(overrides, Mapping) else overrides:
        if not isinstance(o, str):
            raise ConfigError(f"overrides: expected KEY=VALUE strings, got {o!r}")
    out = copy.deepcopy(dict(cfg))
    items = overrides.items() if isinstance(overrides, Mapping) else (parse_override(o) for o in overrides)
    for key, value in items:
        parts = tuple(key.split("."))
        node = _schema_at(parts)
        if isinstance(node, Mapping):
            raise ConfigError(
                f"{key}: is a table; set one of its keys ({', '.join(f'{key}.{k}' for k in node)})"
            )
        target = out
        for i, part in enumerate(parts[:-1]):
            sub = target.get(part)
            if sub is None:
                sub = target[part] = {}
            if not isinstance(sub, dict):
                raise _fail(".".join(parts[: i + 1]), "a table", sub)
            target = sub
        target[parts[-1]] = value
        for other in _ALTERNATIVES.get(parts, ()):
            holder = out
            for part in other[:-1]:
                holder = holder.get(part, {})
            holder.pop(other[-1], None)
    return out
