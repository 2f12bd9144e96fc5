"""Field types of ``[path]``: blend radii, explicit segments and orientation keys."""

from __future__ import annotations

import difflib
from collections.abc import Mapping
from typing import Any

from .degrees import _DegTwin, is_twin, twin_value
from .errors import ConfigError, _fail, _is_number
from .fields import _Field, _Float, _Int, _Matrix3, _numbers, _Rows, _Vec


class _Radii(_Field):
    """A list of blend radii [m], one per corner (their count and values are checked by the core)."""

    def describe(self, ctx: dict | None = None) -> str:
        return "a list of finite numbers [m] (one blend radius per corner)"

    def convert(self, value: Any, key: str, ctx: dict) -> list[float] | None:
        if value is None:
            return None
        out = _numbers(value, None)
        if out is None:
            raise _fail(key, self.describe(), value)
        return out


def _resolve_radii(table: Mapping, key: str, ctx: dict) -> dict:
    """``{"blend_radius": r}`` (one radius for every corner) or ``{"blend_radii": [...]}`` (one per
    corner; ``[]`` when neither is given). The core checks the count and the values, naming the key."""
    one, many = table.get("blend_radius"), table.get("blend_radii")
    if one is not None and many is not None:
        raise ConfigError(f"{key}: give either blend_radius or blend_radii, not both")
    if one is not None:
        return {"blend_radius": _Float().convert(one, f"{key}.blend_radius", ctx)}
    return {"blend_radii": [] if many is None else _Radii().convert(many, f"{key}.blend_radii", ctx)}


class _TableList(_Field):
    """A non-empty list of tables (``[[...]]`` in TOML), each converted by :meth:`entry`."""

    #: What one entry must be, for the message of an entry that is not a table.
    TABLE = "a table"

    def convert(self, value: Any, key: str, ctx: dict) -> list[dict] | None:
        if value is None:
            return None
        if not isinstance(value, (list, tuple)) or not value:
            raise _fail(key, self.describe(), value)
        out: list[dict] = []
        for i, item in enumerate(value):
            k = f"{key}[{i}]"
            if not isinstance(item, Mapping):
                raise _fail(k, self.TABLE, item)
            out.append(self.entry(i, item, k, ctx))
        return out

    def entry(self, i: int, item: Mapping, k: str, ctx: dict) -> dict:  # pragma: no cover - abstract
        raise NotImplementedError


class _Segments(_TableList):
    """``[[path.segments]]``: tables ``kind = "line"`` (start, end), ``kind = "arc"`` (centre, start,
    normal, angle [rad]), ``kind = "arc3"`` (start, via, end: the arc through three points; start
    defaults to the end of the previous segment) or ``kind = "waypoints"`` (points, blend_radius or
    blend_radii: an open polyline with its corners rounded)."""

    KINDS = {
        "line": {"start": _Vec(), "end": _Vec()},
        "arc": {
            "centre": _Vec(),
            "start": _Vec(),
            "normal": _Vec(),
            "angle": _Float(),
            "angle_deg": _DegTwin("angle", None, "the arc's angle [deg]"),
        },
        "arc3": {"start": _Vec(), "via": _Vec(), "end": _Vec()},
        "waypoints": {
            "points": _Rows(width=3, min_rows=2, what="points [x, y, z]"),
            "blend_radius": _Float(),
            "blend_radii": _Radii(),
        },
    }
    #: Fields that may be left out: arc3.start (the previous segment's end), the radii of a polyline.
    OPTIONAL = {("arc3", "start"), ("waypoints", "blend_radius"), ("waypoints", "blend_radii")}

    def describe(self, ctx: dict | None = None) -> str:
        return (
            'a list of tables with kind = "line" (start, end), "arc" (centre, start, normal, angle), '
            '"arc3" (start, via, end) or "waypoints" (points, blend_radius or blend_radii)'
        )

    def entry(self, i: int, item: Mapping, k: str, ctx: dict) -> dict:
        kind = item.get("kind")
        if kind not in self.KINDS:
            raise _fail(f"{k}.kind", '"line", "arc", "arc3" or "waypoints"', kind)
        fields = self.KINDS[kind]
        for name in item:
            if name != "kind" and name not in fields:
                close = difflib.get_close_matches(str(name), list(fields), n=1, cutoff=0.6)
                hint = f"did you mean {k}.{close[0]}? " if close else ""
                known = ", ".join(["kind", *fields])
                raise ConfigError(f"{k}.{name}: unknown key for a {kind} segment ({hint}known: {known})")
        seg: dict[str, Any] = {"kind": kind}
        for name, field in fields.items():
            given, radians = twin_value(item, fields, name, f"{k}.", ctx)
            if is_twin(field) or given:
                if given:
                    seg[name] = radians
                continue
            if name not in item:
                if (kind, name) in self.OPTIONAL:
                    if kind == "arc3" and i == 0:
                        raise ConfigError(
                            f"{k}.start: missing (the first segment has no previous segment to start from)"
                        )
                    continue
                raise ConfigError(f"{k}.{name}: missing (a {kind} segment needs {', '.join(fields)})")
            seg[name] = field.convert(item[name], f"{k}.{name}", ctx)
        if kind == "waypoints":
            seg.pop("blend_radius", None)
            seg.pop("blend_radii", None)
            seg.update(_resolve_radii(item, k, ctx))
        return seg


class _Lead(_Field):
    """``path.lead_in`` / ``path.lead_out``: a length [m] (a line tangent to the seam's end, 0: none) or
    a list of segment tables as in ``[[path.segments]]``. The core checks the values: a length >= 0, the
    segments meeting the seam at its end point and tangent (Path.with_leads)."""

    def describe(self, ctx: dict | None = None) -> str:
        return "a length [m] or a list of segment tables as in path.segments"

    def convert(self, value: Any, key: str, ctx: dict) -> float | list[dict]:
        if isinstance(value, (list, tuple)):
            return _Segments().convert(value, key, ctx)
        if not _is_number(value):
            raise _fail(key, self.describe(), value)
        return float(value)


class _OrientationKeys(_TableList):
    """``path.orientation.keys``: key orientations along the path for ``kind = "interpolated"``.

    Each key gives where (``s`` [m], ``fraction`` of the path length in [0, 1], or ``waypoint``: a point
    index of a waypoints / rounded_polygon path) and the orientation (``rpy`` [rad] or ``matrix``).
    """

    WHERE = ("s", "fraction", "waypoint")
    WHAT = ("rpy", "rpy_deg", "matrix")
    #: The key orientation as roll-pitch-yaw in radians, or its _deg twin (degrees.py).
    RPY = {"rpy": _Vec(), "rpy_deg": _DegTwin("rpy", None, "roll-pitch-yaw [deg]")}
    TABLE = "a table with one of s, fraction, waypoint and one of rpy, matrix"

    def describe(self, ctx: dict | None = None) -> str:
        return (
            "a list of at least 1 table, each with one of s [m], fraction or waypoint (where) and one of "
            "rpy [rad] or matrix (the orientation)"
        )

    def entry(self, i: int, item: Mapping, k: str, ctx: dict) -> dict:
        for name in item:
            if name not in self.WHERE + self.WHAT:
                raise ConfigError(
                    f"{k}.{name}: unknown key for an orientation key "
                    f"(known: {', '.join(self.WHERE + self.WHAT)})"
                )
        where = [n for n in self.WHERE if n in item]
        given, rpy = twin_value(item, self.RPY, "rpy", f"{k}.", ctx)  # (both rpy and rpy_deg: refused)
        what = [n for n in self.WHAT if n in item]
        if len(where) != 1:
            raise ConfigError(
                f"{k}: expected exactly one of s [m], fraction, waypoint (where the key is), got "
                f"{', '.join(where) if where else 'none'}"
            )
        if len(what) != 1:
            raise ConfigError(
                f"{k}: expected exactly one of rpy [rad], rpy_deg [deg], matrix (the key orientation), got "
                f"{', '.join(what) if what else 'none'}"
            )
        w = where[0]
        if w == "s":
            at: Any = _Float().convert(item["s"], f"{k}.s", ctx)
        elif w == "fraction":
            at = _Float(lo=0.0, hi=1.0).convert(item["fraction"], f"{k}.fraction", ctx)
        else:
            at = _Int(lo=0).convert(item["waypoint"], f"{k}.waypoint", ctx)
        if given:
            return {w: at, "rpy": rpy}
        if what[0] == "rpy":
            rot: Any = _Vec().convert(item["rpy"], f"{k}.rpy", ctx)
        else:
            rot = _Matrix3().convert(item["matrix"], f"{k}.matrix", ctx)
        return {w: at, what[0]: rot}
