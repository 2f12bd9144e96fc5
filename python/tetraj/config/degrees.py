"""``_deg`` twins: every angle-valued key ``K`` also accepts ``K_deg``, the same value in degrees.

One rule for every angle: the twin is read with the type of ``K`` (so its shape errors name ``K_deg``),
converted to radians and resolved as ``K``; giving both is an error naming both keys. Only units are
converted here; the values are checked by the core, as for ``K`` itself. Rates keep their time unit: a
speed ``robot.qd_max_deg`` is in deg/s, an acceleration in deg/s^2, a jerk in deg/s^3.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping
from typing import Any

from .errors import ConfigError
from .fields import _Field

__all__ = ["ANGLE_KEYS", "DEG", "add_deg_twins", "twin_value"]

#: Suffix of the degree twin of an angle-valued key.
DEG = "_deg"

#: The angle-valued keys and which entries are angles: None for every number of the value, or the
#: column indices of a table of rows (D-H rows: alpha_{i-1} and theta_offset; a and d stay in m).
ANGLE_KEYS: dict[tuple[str, ...], tuple[int, ...] | None] = {
    ("robot", "dh"): (0, 3),
    ("robot", "qd_max"): None,
    ("robot", "qdd_max"): None,
    ("robot", "jerk_max"): None,
    ("robot", "q_min"): None,
    ("robot", "q_max"): None,
    ("robot", "tool", "rpy"): None,
    ("path", "orientation", "rpy"): None,
    ("ik", "seed"): None,
    ("ik", "rest_posture"): None,
    ("ik", "max_step"): None,
}


def _to_rad(value: Any, columns: tuple[int, ...] | None) -> Any:
    """The value in radians: every number (columns None) or the given columns of each row."""
    if value is None:
        return None
    if isinstance(value, (int, float)):
        return math.radians(value)
    if columns is None:
        return [_to_rad(v, None) for v in value]
    return [[math.radians(x) if j in columns else x for j, x in enumerate(row)] for row in value]


class _DegTwin(_Field):
    """The ``K_deg`` entry of the schema: it holds no value of its own; :func:`twin_value` reads it
    with the field of ``K`` and converts it."""

    def __init__(self, base: str, columns: tuple[int, ...] | None, doc: str):
        super().__init__(None, doc)
        self.base, self.columns = base, columns

    def convert(self, value: Any, key: str, ctx: dict) -> Any:  # pragma: no cover - not resolved alone
        raise AssertionError(f"{key} is resolved through {self.base}")


def add_deg_twins(schema: dict, alternatives: dict) -> None:
    """Insert ``K_deg`` after every key ``K`` of :data:`ANGLE_KEYS` into ``schema`` (in place) and make
    the two alternatives of each other (an override of one removes the other)."""
    for path, columns in ANGLE_KEYS.items():
        section: dict = schema
        for part in path[:-1]:
            section = section[part]
        name = path[-1]
        doc = re.sub(r"\brad\b", "deg", section[name].doc)  # (every base doc states its unit)
        items = list(section.items())
        section.clear()
        for key, field in items:
            section[key] = field
            if key == name:
                section[name + DEG] = _DegTwin(name, columns, doc)
        twin = (*path[:-1], name + DEG)
        alternatives[path] = (*alternatives.get(path, ()), twin)
        alternatives[twin] = (path,)


def is_twin(field: Any) -> bool:
    """Whether a schema entry is a ``_deg`` twin (resolved through its base key)."""
    return isinstance(field, _DegTwin)


def twin_value(data: Mapping, schema: Mapping, name: str, prefix: str, ctx: dict) -> tuple[bool, Any]:
    """(True, value in radians) when ``data`` gives the twin of ``name``, else (False, None).

    Raises
    ------
    ConfigError
        When both ``name`` and its twin are given (naming both keys), or the twin's value has the wrong
        type or shape (naming the twin).
    """
    twin = schema.get(name + DEG)
    if not isinstance(twin, _DegTwin) or name + DEG not in data:
        return False, None
    if name in data:
        raise ConfigError(
            f"{prefix}{name}, {prefix}{name}{DEG}: both given; keep one ({prefix}{name} in radians or "
            f"{prefix}{name}{DEG} in degrees)"
        )
    value = schema[name].convert(data[name + DEG], f"{prefix}{name}{DEG}", ctx)
    return True, _to_rad(value, twin.columns)
