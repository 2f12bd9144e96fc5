"""Configuration files: load, validate, override and turn into core objects.

A configuration is a TOML file with the sections ``[robot]``, ``[path]``, ``[ik]``, ``[cost]``,
``[pso]`` and ``[output]`` (see ``examples/paper.toml`` for every key, its unit and its default).
:func:`resolve` checks it against a schema and fills in the defaults; the result is a plain,
JSON-ready dict ("the resolved configuration") that :func:`resolve` accepts again unchanged.
Every problem is reported as a :class:`ConfigError` naming the dotted key, the value and what was
expected.

This module only converts plain values: kinematics, dynamics, the path geometry and the
optimiser live in :mod:`tetraj._core`, and the ``build_*`` functions below just hand the values
over to it.
"""

from __future__ import annotations

import copy
import difflib
import math
import re
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path as _FsPath
from typing import Any, Callable

import numpy as np

from . import _core

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - exercised on Python < 3.11 only
    import tomli as tomllib

__all__ = [
    "ConfigError",
    "SCHEMA",
    "load_toml",
    "resolve",
    "apply_overrides",
    "parse_override",
    "known_keys",
    "build_robot",
    "build_orientation",
    "build_segments",
    "build_path",
    "build_ik_options",
    "build_problem_options",
    "build_pso_options",
    "resolve_pso",
    "anchor_paths",
    "urdf_file",
    "URDF_PACKAGES",
    "resolve_mode",
]


class ConfigError(_core.InputError):
    """An invalid configuration: the message names the dotted key, the value and the expectation.

    A :class:`ValueError` and a ``tetraj.TetrajError`` (through ``tetraj._core.InputError``), like
    every bad input tetraj reports (see docs/errors.md).
    """


def _unknown_key(dotted: str, name: str, known: Sequence[str], where: str, prefix: str) -> ConfigError:
    """'KEY: unknown key (did you mean SECTION.NAME? known keys in [SECTION]: ...)'.

    ``name`` is the unknown part of the dotted ``KEY``, ``prefix`` the dotted section it is in (with
    its trailing dot); the suggestion is the closest valid key of that section, if any is close.
    """
    close = difflib.get_close_matches(name, list(known), n=1, cutoff=0.6)
    hint = f"did you mean {prefix}{close[0]}? " if close else ""
    return ConfigError(f"{dotted}: unknown key ({hint}known keys in {where}: {', '.join(known)})")


# ----------------------------------------------------------------------------------------------
# Formatting helpers
# ----------------------------------------------------------------------------------------------


def _show(value: Any, limit: int = 70) -> str:
    """Short repr of a user value for error messages (long lists are cut with '...')."""
    if isinstance(value, (list, tuple)):
        parts: list[str] = []
        length = 1
        for item in value:
            text = _show(item, limit)
            if length + len(text) + 2 > limit and parts:
                parts.append("...")
                break
            parts.append(text)
            length += len(text) + 2
        return "[" + ", ".join(parts) + "]"
    if isinstance(value, dict):
        text = "{" + ", ".join(f"{k} = {_show(v, limit)}" for k, v in value.items()) + "}"
    elif isinstance(value, str):
        text = repr(value)
    elif isinstance(value, float) and value.is_integer() and math.isfinite(value):
        text = repr(value)
    else:
        text = str(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _fail(key: str, expected: str, value: Any) -> ConfigError:
    return ConfigError(f"{key}: expected {expected}, got {_show(value)}")


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(
        value, (bool, np.bool_)
    )


# ----------------------------------------------------------------------------------------------
# Field types of the schema
# ----------------------------------------------------------------------------------------------

_REQUIRED = object()


class _CoreDefault:
    """A default read from a default-constructed core options struct (one source of truth)."""

    def __init__(self, cls_name: str, attr: str, path: tuple[str, ...] = ()):
        self.cls_name = cls_name
        self.attr = attr
        self.path = path

    def get(self) -> Any:
        obj = getattr(_core, self.cls_name)()
        for part in self.path:
            obj = getattr(obj, part)
        return getattr(obj, self.attr)


class _Field:
    """A leaf of the schema: converts a user value (or the default) into its resolved form."""

    expected = "a value"
    #: Whether a None default is filled in by convert() (per-link defaults need the joint count).
    fills_none = False

    def __init__(self, default: Any = _REQUIRED, doc: str = ""):
        self.default = default
        self.doc = doc

    def default_value(self, ctx: dict) -> Any:
        if isinstance(self.default, _CoreDefault):
            return self.default.get()
        if callable(self.default):
            return self.default(ctx)
        return copy.deepcopy(self.default)

    def convert(self, value: Any, key: str, ctx: dict) -> Any:  # pragma: no cover - abstract
        raise NotImplementedError

    def describe(self, ctx: dict | None = None) -> str:
        return self.expected


_SIGN_TEXT = {"any": "finite", "positive": "positive", "nonneg": "non-negative"}


def _check_sign(x: float, sign: str, allow_inf: bool = False) -> bool:
    if math.isnan(x):
        return False
    if math.isinf(x):
        return allow_inf and (sign == "any" or x > 0)
    if sign == "positive":
        return x > 0
    if sign == "nonneg":
        return x >= 0
    return True


class _Float(_Field):
    def __init__(
        self,
        default: Any = _REQUIRED,
        doc: str = "",
        sign: str = "any",
        lo: float | None = None,
        hi: float | None = None,
        allow_inf: bool = False,
    ):
        super().__init__(default, doc)
        self.sign, self.lo, self.hi, self.allow_inf = sign, lo, hi, allow_inf

    def describe(self, ctx: dict | None = None) -> str:
        if self.lo is not None and self.hi is not None:
            return f"a number in [{self.lo}, {self.hi}]"
        word = _SIGN_TEXT[self.sign]
        return f"a {word} number" + (" (inf allowed)" if self.allow_inf else "")

    def convert(self, value: Any, key: str, ctx: dict) -> float:
        if not _is_number(value):
            raise _fail(key, self.describe(), value)
        x = float(value)
        ok = _check_sign(x, self.sign, self.allow_inf)
        if ok and self.lo is not None and x < self.lo:
            ok = False
        if ok and self.hi is not None and x > self.hi:
            ok = False
        if not ok:
            raise _fail(key, self.describe(), value)
        return x


#: Largest value of the core's int fields (C++ int); the seed is a 64-bit unsigned integer.
_INT_MAX = 2**31 - 1
_UINT64_MAX = 2**64 - 1


class _Int(_Field):
    def __init__(
        self,
        default: Any = _REQUIRED,
        doc: str = "",
        lo: int | None = None,
        hi: int | None = None,
        type_max: int = _INT_MAX,
    ):
        super().__init__(default, doc)
        self.lo = lo
        self.hi = hi
        self.type_max = type_max  # what the core's field can hold, when no tighter hi is given

    def describe(self, ctx: dict | None = None) -> str:
        if self.lo is not None and self.hi is not None:
            return f"an integer in [{self.lo}, {self.hi}]"
        return "an integer" + (f" >= {self.lo}" if self.lo is not None else "")

    def convert(self, value: Any, key: str, ctx: dict) -> int:
        if isinstance(value, (float, np.floating)) and float(value).is_integer():
            value = int(value)
        if not isinstance(value, (int, np.integer)) or isinstance(value, bool):
            raise _fail(key, self.describe(), value)
        if (self.lo is not None and value < self.lo) or (self.hi is not None and value > self.hi):
            raise _fail(key, self.describe(), value)
        if value > self.type_max:
            raise _fail(key, f"{self.describe()} and <= {self.type_max}", value)
        return int(value)


class _Bool(_Field):
    expected = "true or false"

    def convert(self, value: Any, key: str, ctx: dict) -> bool:
        if not isinstance(value, (bool, np.bool_)):
            raise _fail(key, self.expected, value)
        return bool(value)


class _Str(_Field):
    def __init__(self, default: Any = _REQUIRED, doc: str = "", choices: Sequence[str] | None = None):
        super().__init__(default, doc)
        self.choices = tuple(choices) if choices else None

    def describe(self, ctx: dict | None = None) -> str:
        if self.choices:
            return "one of " + ", ".join(f'"{c}"' for c in self.choices)
        return "a string"

    def convert(self, value: Any, key: str, ctx: dict) -> str:
        if not isinstance(value, str) or (self.choices and value not in self.choices):
            raise _fail(key, self.describe(), value)
        return value


def _numbers(
    value: Any, length: int | None, sign: str = "any", allow_inf: bool = False
) -> list[float] | None:
    """``value`` as a list of floats of ``length`` satisfying ``sign``, or None if it is not one."""
    if isinstance(value, np.ndarray):
        value = value.tolist()
    if not isinstance(value, (list, tuple)) or (length is not None and len(value) != length):
        return None
    if not all(_is_number(v) for v in value):
        return None
    out = [float(v) for v in value]
    if not all(_check_sign(x, sign, allow_inf) for x in out):
        return None
    return out


class _Vec(_Field):
    """A fixed-length vector of finite numbers (a point, a direction, an rpy triple)."""

    def __init__(self, default: Any = _REQUIRED, doc: str = "", length: int = 3):
        super().__init__(default, doc)
        self.length = length

    def describe(self, ctx: dict | None = None) -> str:
        return f"{self.length} finite numbers"

    def convert(self, value: Any, key: str, ctx: dict) -> list[float]:
        out = _numbers(value, self.length)
        if out is None:
            raise _fail(key, self.describe(), value)
        return out


class _JointVec(_Field):
    """One number per joint; a scalar is broadcast to every joint. ``None`` allowed if nullable."""

    def __init__(
        self,
        default: Any = _REQUIRED,
        doc: str = "",
        sign: str = "any",
        allow_inf: bool = False,
        nullable: bool = False,
    ):
        super().__init__(default, doc)
        self.sign, self.allow_inf, self.nullable = sign, allow_inf, nullable

    def describe(self, ctx: dict | None = None) -> str:
        n = ctx["n"] if ctx and "n" in ctx else "n"
        word = _SIGN_TEXT[self.sign]
        return f"{n} {word} numbers (one per joint: robot.dh has {n} rows), or one number for all joints"

    def convert(self, value: Any, key: str, ctx: dict) -> list[float] | None:
        if value is None and self.nullable:
            return None
        n = ctx["n"]
        if _is_number(value):
            value_list = [value] * n
        else:
            value_list = value
        out = _numbers(value_list, n, self.sign, self.allow_inf)
        if out is None:
            raise _fail(key, self.describe(ctx), value)
        return out


class _Rows(_Field):
    """A list of rows of ``width`` finite numbers (D-H rows, polygon corners)."""

    def __init__(
        self, default: Any = _REQUIRED, doc: str = "", width: int = 3, min_rows: int = 1, what: str = "rows"
    ):
        super().__init__(default, doc)
        self.width, self.min_rows, self.what = width, min_rows, what

    def describe(self, ctx: dict | None = None) -> str:
        return f"a list of at least {self.min_rows} {self.what} of {self.width} finite numbers"

    def convert(self, value: Any, key: str, ctx: dict) -> list[list[float]]:
        if isinstance(value, np.ndarray):
            value = value.tolist()
        if not isinstance(value, (list, tuple)) or len(value) < self.min_rows:
            raise _fail(key, self.describe(), value)
        rows = []
        for i, row in enumerate(value):
            out = _numbers(row, self.width)
            if out is None:
                raise _fail(f"{key}[{i}]", f"{self.width} finite numbers", row)
            rows.append(out)
        return rows


class _PerLinkVec3(_Field):
    """Centre of mass of each link in its frame [m]: n points, or one point for every link."""

    fills_none = True

    def describe(self, ctx: dict | None = None) -> str:
        n = ctx["n"] if ctx and "n" in ctx else "n"
        return f"a list of {n} points [x, y, z] (one per link), or one point for all links"

    def convert(self, value: Any, key: str, ctx: dict) -> list[list[float]]:
        n = ctx["n"]
        if value is None:
            return [[0.0, 0.0, 0.0] for _ in range(n)]
        single = _numbers(value, 3)
        if single is not None:
            return [list(single) for _ in range(n)]
        if not isinstance(value, (list, tuple)) or len(value) != n:
            raise _fail(key, self.describe(ctx), value)
        rows = []
        for i, row in enumerate(value):
            out = _numbers(row, 3)
            if out is None:
                raise _fail(f"{key}[{i}]", "a point [x, y, z] of 3 finite numbers", row)
            rows.append(out)
        return rows


class _PerLinkInertia(_Field):
    """Inertia of each link about its centre of mass, frame-i axes [kg m^2].

    Per link: a symmetric 3x3 matrix, or 3 principal moments [Ixx, Iyy, Izz] (a diagonal matrix).
    A single 3x3 matrix or a number (``I * eye(3)``) applies to every link.
    """

    fills_none = True

    def describe(self, ctx: dict | None = None) -> str:
        n = ctx["n"] if ctx and "n" in ctx else "n"
        return (
            f"a list of {n} symmetric 3x3 matrices or [Ixx, Iyy, Izz] triples (one per link), "
            "or one matrix / number for all links"
        )

    @staticmethod
    def _one(value: Any) -> list[list[float]] | None:
        if _is_number(value):
            x = float(value)
            return [[x, 0.0, 0.0], [0.0, x, 0.0], [0.0, 0.0, x]] if math.isfinite(x) and x >= 0 else None
        diag = _numbers(value, 3, "nonneg")
        if diag is not None:
            return [[diag[0], 0.0, 0.0], [0.0, diag[1], 0.0], [0.0, 0.0, diag[2]]]
        if isinstance(value, (list, tuple)) and len(value) == 3:
            rows = [_numbers(r, 3) for r in value]
            if all(r is not None for r in rows):
                m = np.array(rows)
                if np.allclose(m, m.T, rtol=0, atol=1e-12):
                    eig = np.linalg.eigvalsh(m)
                    if eig.min() >= -1e-12 * (1.0 + np.abs(eig).max()):
                        return [list(r) for r in rows]  # type: ignore[arg-type]
        return None

    def convert(self, value: Any, key: str, ctx: dict) -> list[list[list[float]]]:
        n = ctx["n"]
        if value is None:
            return [[[0.0] * 3 for _ in range(3)] for _ in range(n)]
        if isinstance(value, np.ndarray):
            value = value.tolist()
        if _is_number(value):
            one = self._one(value)
            if one is None:
                raise _fail(key, self.describe(ctx), value)
            return [copy.deepcopy(one) for _ in range(n)]
        # one 3x3 matrix for all links (distinguishable from n triples unless n == 3)
        if (
            isinstance(value, (list, tuple))
            and len(value) == 3
            and n != 3
            and all(
                isinstance(r, (list, tuple)) and len(r) == 3 and all(_is_number(x) for x in r) for r in value
            )
        ):
            one = self._one(value)
            if one is None:
                raise _fail(key, "a symmetric positive semi-definite 3x3 matrix", value)
            return [copy.deepcopy(one) for _ in range(n)]
        if not isinstance(value, (list, tuple)) or len(value) != n:
            raise _fail(key, self.describe(ctx), value)
        out = []
        for i, item in enumerate(value):
            one = self._one(item)
            if one is None:
                raise _fail(
                    f"{key}[{i}]",
                    "a symmetric positive semi-definite 3x3 matrix or 3 non-negative principal moments",
                    item,
                )
            out.append(one)
        return out


class _Matrix3(_Field):
    expected = "a 3x3 rotation matrix [[r11, r12, r13], [r21, r22, r23], [r31, r32, r33]]"

    def convert(self, value: Any, key: str, ctx: dict) -> list[list[float]] | None:
        if value is None:
            return None
        if isinstance(value, np.ndarray):
            value = value.tolist()
        if not isinstance(value, (list, tuple)) or len(value) != 3:
            raise _fail(key, self.expected, value)
        rows = [_numbers(r, 3) for r in value]
        if any(r is None for r in rows):
            raise _fail(key, self.expected, value)
        m = np.array(rows)
        if not np.allclose(m @ m.T, np.eye(3), atol=1e-9) or np.linalg.det(m) < 0:
            raise _fail(key, "an orthonormal 3x3 matrix with determinant +1", value)
        return [list(r) for r in rows]  # type: ignore[arg-type]


class _OptionalVec3(_Vec):
    def convert(self, value: Any, key: str, ctx: dict) -> list[float] | None:
        return None if value is None else super().convert(value, key, ctx)


class _Radii(_Field):
    """A list of blend radii [m] (finite, >= 0), one per corner."""

    def describe(self, ctx: dict | None = None) -> str:
        return "a list of non-negative numbers [m] (one blend radius per corner)"

    def convert(self, value: Any, key: str, ctx: dict) -> list[float] | None:
        if value is None:
            return None
        out = _numbers(value, None, "nonneg")
        if out is None:
            raise _fail(key, self.describe(), value)
        return out


def _corner_count(npoints: int, closed: bool) -> tuple[int, str]:
    """Number of corners of a polyline of ``npoints`` points, and which points they are."""
    if closed:
        return npoints, f"one per point of the closed path, points[0]..points[{npoints - 1}]"
    if npoints <= 2:
        return 0, "an open path of 2 points has no corner"
    return npoints - 2, f"one per inner point of the open path, points[1]..points[{npoints - 2}]"


def _resolve_radii(table: Mapping, key: str, npoints: int, closed: bool, ctx: dict) -> list[float]:
    """``blend_radius`` (one for every corner) or ``blend_radii`` (one per corner) as a list."""
    one, many = table.get("blend_radius"), table.get("blend_radii")
    count, which = _corner_count(npoints, closed)
    if one is not None and many is not None:
        raise ConfigError(f"{key}: give either blend_radius or blend_radii, not both")
    if one is None and many is None:
        if count == 0:
            return []
        raise ConfigError(
            f"{key}.blend_radius: missing (expected blend_radius = r [m] for every corner, or "
            f"blend_radii = [...] with {count} radii, {which})"
        )
    if one is not None:
        r = _Float(sign="nonneg").convert(one, f"{key}.blend_radius", ctx)
        return [r] * count
    radii = _Radii().convert(many, f"{key}.blend_radii", ctx)
    if len(radii) != count:
        raise _fail(f"{key}.blend_radii", f"{count} radii ({which})", many)
    return radii


class _Segments(_Field):
    """``[[path.segments]]``: tables ``kind = "line"`` (start, end), ``kind = "arc"`` (centre, start,
    normal, angle [rad]), ``kind = "arc3"`` (start, via, end: the arc through three points; start
    defaults to the end of the previous segment) or ``kind = "waypoints"`` (points, blend_radius or
    blend_radii: an open polyline with its corners rounded)."""

    KINDS = {
        "line": {"start": _Vec(), "end": _Vec()},
        "arc": {"centre": _Vec(), "start": _Vec(), "normal": _Vec(), "angle": _Float(sign="positive")},
        "arc3": {"start": _Vec(), "via": _Vec(), "end": _Vec()},
        "waypoints": {
            "points": _Rows(width=3, min_rows=2, what="points [x, y, z]"),
            "blend_radius": _Float(sign="nonneg"),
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

    def convert(self, value: Any, key: str, ctx: dict) -> list[dict] | None:
        if value is None:
            return None
        if not isinstance(value, (list, tuple)) or not value:
            raise _fail(key, self.describe(), value)
        out = []
        for i, item in enumerate(value):
            k = f"{key}[{i}]"
            if not isinstance(item, Mapping):
                raise _fail(k, "a table", item)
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
                if name not in item:
                    if (kind, name) in self.OPTIONAL:
                        if kind == "arc3" and i == 0:
                            raise ConfigError(
                                f"{k}.start: missing (the first segment has no previous segment to "
                                "start from)"
                            )
                        continue
                    raise ConfigError(f"{k}.{name}: missing (a {kind} segment needs {', '.join(fields)})")
                seg[name] = field.convert(item[name], f"{k}.{name}", ctx)
            if kind == "waypoints":
                seg["blend_radii"] = _resolve_radii(item, k, len(seg["points"]), False, ctx)
                seg.pop("blend_radius", None)
            out.append(seg)
        return out


class _OrientationKeys(_Field):
    """``path.orientation.keys``: key orientations along the path for ``kind = "interpolated"``.

    Each key gives where (``s`` [m], ``fraction`` of the path length in [0, 1], or ``waypoint``: a point
    index of a waypoints / rounded_polygon path) and the orientation (``rpy`` [rad] or ``matrix``).
    """

    WHERE = ("s", "fraction", "waypoint")
    WHAT = ("rpy", "matrix")

    def describe(self, ctx: dict | None = None) -> str:
        return (
            "a list of at least 1 table, each with one of s [m], fraction or waypoint (where) and one of "
            "rpy [rad] or matrix (the orientation)"
        )

    def convert(self, value: Any, key: str, ctx: dict) -> list[dict] | None:
        if value is None:
            return None
        if not isinstance(value, (list, tuple)) or not value:
            raise _fail(key, self.describe(), value)
        out = []
        for i, item in enumerate(value):
            k = f"{key}[{i}]"
            if not isinstance(item, Mapping):
                raise _fail(k, "a table with one of s, fraction, waypoint and one of rpy, matrix", item)
            for name in item:
                if name not in self.WHERE + self.WHAT:
                    raise ConfigError(
                        f"{k}.{name}: unknown key for an orientation key "
                        f"(known: {', '.join(self.WHERE + self.WHAT)})"
                    )
            where = [n for n in self.WHERE if n in item]
            what = [n for n in self.WHAT if n in item]
            if len(where) != 1:
                raise ConfigError(
                    f"{k}: expected exactly one of s [m], fraction, waypoint (where the key is), got "
                    f"{', '.join(where) if where else 'none'}"
                )
            if len(what) != 1:
                raise ConfigError(
                    f"{k}: expected exactly one of rpy [rad], matrix (the key orientation), got "
                    f"{', '.join(what) if what else 'none'}"
                )
            w = where[0]
            if w == "s":
                at: Any = _Float(sign="nonneg").convert(item["s"], f"{k}.s", ctx)
            elif w == "fraction":
                at = _Float(lo=0.0, hi=1.0).convert(item["fraction"], f"{k}.fraction", ctx)
            else:
                at = _Int(lo=0).convert(item["waypoint"], f"{k}.waypoint", ctx)
            if what[0] == "rpy":
                rot: Any = _Vec().convert(item["rpy"], f"{k}.rpy", ctx)
            else:
                rot = _Matrix3().convert(item["matrix"], f"{k}.matrix", ctx)
            out.append({w: at, what[0]: rot})
        return out


# ----------------------------------------------------------------------------------------------
# The schema
# ----------------------------------------------------------------------------------------------

_INF = math.inf

SCHEMA: dict[str, Any] = {
    "robot": {
        "name": _Str("robot", "name of the robot"),
        "gravity": _Vec([0.0, 0.0, -9.81], "gravity acceleration in the base frame [m/s^2]"),
        "dh": _Rows(
            _REQUIRED,
            "modified D-H rows [alpha_{i-1} (rad), a_{i-1} (m), d_i (m), theta_offset (rad)]",
            width=4,
            min_rows=1,
            what="D-H rows [alpha, a, d, theta_offset]",
        ),
        "mass": _JointVec(_REQUIRED, "link masses [kg]", sign="nonneg"),
        "com": _PerLinkVec3(None, "centre of mass of each link in its frame [m] (default: frame origin)"),
        "inertia": _PerLinkInertia(None, "inertia about the centre of mass [kg m^2] (default: zero)"),
        "qd_max": _JointVec(_REQUIRED, "joint speed limits [rad/s]", sign="positive", allow_inf=True),
        "qdd_max": _JointVec(
            _REQUIRED, "joint acceleration limits [rad/s^2]", sign="positive", allow_inf=True
        ),
        "tau_max": _JointVec(_REQUIRED, "joint torque limits [N m]", sign="positive", allow_inf=True),
        "jerk_max": _JointVec(
            None,
            "joint jerk limits |q'''| [rad/s^3] (default: none; inf for one joint: none on that joint)",
            sign="positive",
            allow_inf=True,
            nullable=True,
        ),
        "viscous": _JointVec(0.0, "viscous friction coefficients mu_i [N m s/rad]", sign="nonneg"),
        "q_min": _JointVec(
            None, "joint position lower limits [rad] (default: none)", allow_inf=True, nullable=True
        ),
        "q_max": _JointVec(
            None, "joint position upper limits [rad] (default: none)", allow_inf=True, nullable=True
        ),
        # A robot from a URDF file instead of dh/mass/com/inertia (see "Real robots" in the README).
        "urdf": _Str(None, "URDF file (relative to the configuration file, or to urdf_package's data)"),
        "urdf_package": _Str(
            None,
            "PyPI package holding robot.urdf (default: none, a plain file)",
            choices=("example-robot-data",),
        ),
        "base_link": _Str(None, "URDF link that becomes the base frame"),
        "tip_link": _Str(None, "URDF link whose frame is the last link frame (robot.tool is given in it)"),
        "ignore_coulomb_friction": _Bool(
            False, "drop a nonzero URDF <dynamics friction> (Coulomb, not modelled) instead of refusing it"
        ),
        "tool": {
            "xyz": _Vec([0.0, 0.0, 0.0], "tool point in the last link frame [m]"),
            "rpy": _Vec(
                [0.0, 0.0, 0.0], "tool frame orientation in the last link frame, roll-pitch-yaw [rad]"
            ),
        },
    },
    "path": {
        "type": _Str("rounded_polygon", "kind of path", choices=("rounded_polygon", "segments", "waypoints")),
        "corners": _Rows(None, "polygon corners [m]", width=3, min_rows=2, what="points [x, y, z]"),
        "corner_radius": _Float(None, "radius of the arcs rounding the corners [m]", sign="positive"),
        "closed": _Bool(True, "closed polygon (back to the start) or open polyline"),
        "segments": _Segments(None, "explicit line / arc / arc3 / waypoints segments"),
        "points": _Rows(
            None, "waypoints of a 3-D polyline [m]", width=3, min_rows=2, what="points [x, y, z]"
        ),
        "blend_radius": _Float(None, "radius of the arc at every corner [m]", sign="nonneg"),
        "blend_radii": _Radii(None, "radius of the arc at each corner [m] (0 only at straight corners)"),
        "orientation": {
            "kind": _Str("constant", "orientation law", choices=("constant", "interpolated")),
            "rpy": _OptionalVec3(None, "constant tool orientation, roll-pitch-yaw [rad]"),
            "matrix": _Matrix3(None, "constant tool orientation as a rotation matrix"),
            "keys": _OrientationKeys(None, "key orientations of an interpolated orientation"),
        },
    },
    "ik": {
        "seed": _JointVec(None, "IK seed at the start of the path [rad]", nullable=True),
        "seed_deg": _JointVec(None, "IK seed at the start of the path [deg]", nullable=True),
        "ds": _Float(_CoreDefault("IkOptions", "ds"), "node spacing of the IK grid [m]", sign="positive"),
        "min_nodes_per_segment": _Int(
            _CoreDefault("IkOptions", "min_nodes_per_segment"), "minimum IK intervals per segment", lo=3
        ),
        "tolerance": _Float(
            _CoreDefault("IkOptions", "tolerance"), "IK convergence [m + rad]", sign="positive"
        ),
        "max_iterations": _Int(
            _CoreDefault("IkOptions", "max_iterations"), "Newton iterations per node", lo=1
        ),
        "singular_tol": _Float(
            _CoreDefault("IkOptions", "singular_tol"), "refuse the path below this sigma_min", sign="positive"
        ),
        "ill_conditioned_tol": _Float(
            _CoreDefault("IkOptions", "ill_conditioned_tol"), "flag nodes below this sigma_min", sign="nonneg"
        ),
        "max_step": _Float(
            _CoreDefault("IkOptions", "max_step"), "largest Newton step [rad]", sign="positive"
        ),
        "threads": _Int(
            _CoreDefault("IkOptions", "threads"), "threads building the grid (0: all cores)", lo=0
        ),
    },
    "cost": {
        "w1": _Float(_CoreDefault("ProblemOptions", "w1"), "weight of J_t [1/s]", sign="nonneg"),
        "w2": _Float(_CoreDefault("ProblemOptions", "w2"), "weight of J_e [1/(N^2 m^2 s)]", sign="nonneg"),
        "sigma": _Float(_CoreDefault("ProblemOptions", "sigma"), "penalty factor of eq. (11)", sign="nonneg"),
        "samples": _Int(
            _CoreDefault("ProblemOptions", "samples"), "quadrature intervals on [0, t_f]", lo=16, hi=1_000_000
        ),
    },
    "pso": {
        "swarm_size": _Int(_CoreDefault("PsoOptions", "swarm_size"), "particles m", lo=1, hi=1_000_000),
        "iterations": _Int(_CoreDefault("PsoOptions", "iterations"), "iterations N", lo=0),
        "inertia": _Float(_CoreDefault("PsoOptions", "inertia"), "velocity inertia w"),
        "c1": _Float(_CoreDefault("PsoOptions", "c1"), "individual factor", sign="nonneg"),
        "c2": _Float(_CoreDefault("PsoOptions", "c2"), "social factor", sign="nonneg"),
        "pseudo_time": _Float(
            _CoreDefault("PsoOptions", "pseudo_time"), "pseudo time interval p_t", sign="positive"
        ),
        "t_max": _Float(_CoreDefault("PsoOptions", "t_max"), "largest motion time [s]", sign="positive"),
        "t_min": _Float(_CoreDefault("PsoOptions", "t_min"), "smallest motion time [s]", sign="positive"),
        "alpha1": _Float(_CoreDefault("PsoOptions", "alpha1"), "t_u > alpha1 t_f", lo=0.0, hi=1.0),
        "alpha2": _Float(_CoreDefault("PsoOptions", "alpha2"), "t_u < alpha2 t_f", lo=0.0, hi=1.0),
        "t_a_margin": _Float(_CoreDefault("PsoOptions", "t_a_margin"), "keeps t_b > 0", lo=0.0, hi=1.0),
        "t_b_min": _Float(
            _CoreDefault("PsoOptions", "t_b_min"),
            "shortest transition t_b [s] (0: the paper's box)",
            sign="nonneg",
        ),
        "limit_margin": _Float(
            _CoreDefault("PsoOptions", "limit_margin"),
            "the swarm plans against limits x (1 - limit_margin)",
            lo=0.0,
            hi=1.0,
        ),
        "verify_factor": _Int(
            _CoreDefault("PsoOptions", "verify_factor"),
            "the best x is verified in direct mode on verify_factor x cost.samples intervals",
            lo=1,
            hi=100,
        ),
        "bounds": _Str("clamp", "bound handling", choices=("clamp", "reflect", "fraction")),
        "constraints": _Str(
            "feasibility_first", "constraint handling", choices=("feasibility_first", "paper")
        ),
        "seed": _Int(_CoreDefault("PsoOptions", "seed"), "random seed", lo=0, type_max=_UINT64_MAX),
        "threads": _Int(
            _CoreDefault("PsoOptions", "threads"), "worker threads (0: all cores)", lo=0, hi=1024
        ),
    },
    "output": {
        "rate": _Float(1000.0, "sample rate of the exported trajectory [Hz]", sign="positive"),
    },
    "mode": {
        "cruise_speed": _Float(
            _CoreDefault("PsoOptions", "cruise_speed"),
            "required cruise (uniform-section) tool speed [m/s]; 0: free (chosen by the optimiser)",
            sign="nonneg",
        ),
        "total_time": _Float(
            _CoreDefault("PsoOptions", "total_time"),
            "fixed total time t_f [s]; 0: free (the search runs over t_u, t_a only when set)",
            sign="nonneg",
        ),
    },
}

#: Pairs of keys of which at most one may be given; an override of one removes the other.
_ALTERNATIVES = {
    ("ik", "seed"): ("ik", "seed_deg"),
    ("ik", "seed_deg"): ("ik", "seed"),
    ("path", "orientation", "rpy"): ("path", "orientation", "matrix"),
    ("path", "orientation", "matrix"): ("path", "orientation", "rpy"),
    ("mode", "cruise_speed"): ("mode", "total_time"),
    ("mode", "total_time"): ("mode", "cruise_speed"),
}

#: Keys that only apply to one path type.
_PATH_TYPE_KEYS = {
    "rounded_polygon": ("corners", "corner_radius", "closed"),
    "segments": ("segments",),
    "waypoints": ("points", "blend_radius", "blend_radii", "closed"),
}


def known_keys(schema: Mapping | None = None, prefix: str = "") -> list[str]:
    """All dotted leaf keys of the schema, e.g. ``"pso.swarm_size"``."""
    schema = SCHEMA if schema is None else schema
    keys: list[str] = []
    for name, item in schema.items():
        dotted = f"{prefix}{name}"
        if isinstance(item, Mapping):
            keys.extend(known_keys(item, dotted + "."))
        else:
            keys.append(dotted)
    return keys


# ----------------------------------------------------------------------------------------------
# Loading and resolving
# ----------------------------------------------------------------------------------------------


def load_toml(path: str | _FsPath) -> dict:
    """Read a TOML configuration file into a plain (unresolved) dict.

    Parameters
    ----------
    path : str or pathlib.Path
        The file.

    Returns
    -------
    dict
        The parsed TOML document.

    Raises
    ------
    FileNotFoundError
        If the file does not exist.
    ConfigError
        If it is not valid TOML (the message names the file and the parser's position).
    """
    path = _FsPath(path)
    with path.open("rb") as f:
        try:
            return tomllib.load(f)
        except tomllib.TOMLDecodeError as e:
            raise ConfigError(f"{path}: invalid TOML: {e}") from e


def _check_unknown(data: Mapping, schema: Mapping, prefix: str) -> None:
    for name, value in data.items():
        dotted = f"{prefix}{name}"
        if not isinstance(name, str) or name not in schema:
            where = f"[{prefix[:-1]}]" if prefix else "the top level"
            raise _unknown_key(dotted, str(name), list(schema), where, prefix)
        sub = schema[name]
        if isinstance(sub, Mapping):
            if not isinstance(value, Mapping):
                raise _fail(dotted, f"a table with keys {', '.join(sub)}", value)
            _check_unknown(value, sub, dotted + ".")


def _resolve_section(
    data: Mapping, schema: Mapping, prefix: str, ctx: dict, skip: Sequence[str] = ()
) -> dict:
    out: dict[str, Any] = {}
    for name, field in schema.items():
        dotted = f"{prefix}{name}"
        if name in skip:
            continue
        if isinstance(field, Mapping):
            out[name] = _resolve_section(data.get(name, {}), field, dotted + ".", ctx)
            continue
        if name in data:
            out[name] = field.convert(data[name], dotted, ctx)
        elif field.default is _REQUIRED:
            raise ConfigError(f"{dotted}: missing (expected {field.describe(ctx)}; {field.doc})")
        else:
            default = field.default_value(ctx)
            out[name] = (
                None if default is None and not field.fills_none else field.convert(default, dotted, ctx)
            )
    return out


# ----------------------------------------------------------------------------------------------
# Robots from URDF files
# ----------------------------------------------------------------------------------------------

#: Keys of [robot] that only apply to a URDF robot, and keys that only apply to a D-H robot.
_URDF_KEYS = ("urdf", "urdf_package", "base_link", "tip_link", "ignore_coulomb_friction")
_DH_ONLY_KEYS = ("dh", "mass", "com", "inertia")

#: Packages that ``robot.urdf_package`` may name, with the folder of their installed data that
#: ``robot.urdf`` is relative to, and the extra that installs them.
URDF_PACKAGES = {
    "example-robot-data": ("cmeel.prefix/share/example-robot-data", "tetraj[robots]"),
}


def urdf_file(urdf: str, package: str | None = None) -> _FsPath:
    """The URDF file named by ``robot.urdf`` (and ``robot.urdf_package``).

    Parameters
    ----------
    urdf : str
        A path; relative paths are taken as they are (relative to the working directory) unless
        ``package`` is given. :func:`tetraj.load` makes them relative to the configuration file first
        (see :func:`anchor_paths`).
    package : str, optional
        A key of :data:`URDF_PACKAGES`: ``urdf`` is then relative to that installed package's data folder,
        found from the package's installation record (the package is not imported).

    Raises
    ------
    ConfigError
        If the package is not installed or the file does not exist (naming the key).
    """
    if package is None:
        path = _FsPath(urdf)
        if not path.is_file():
            raise ConfigError(f"robot.urdf: expected an existing URDF file, got {urdf!r} (no such file)")
        return path
    if package not in URDF_PACKAGES:
        raise _fail("robot.urdf_package", "one of " + ", ".join(f'"{p}"' for p in URDF_PACKAGES), package)
    folder, extra = URDF_PACKAGES[package]
    import importlib.metadata as metadata

    try:
        dist = metadata.distribution(package)
    except metadata.PackageNotFoundError:
        raise ConfigError(
            f'robot.urdf_package: "{package}" is not installed (expected the PyPI package; '
            f"install it with: pip install '{extra}')"
        ) from None
    root = _FsPath(str(dist.locate_file(folder)))
    path = root / urdf
    if not path.is_file():
        raise ConfigError(
            f'robot.urdf: expected a file of the package "{package}" (relative to {root}), got {urdf!r} '
            "(no such file)"
        )
    return path


def anchor_paths(cfg: Mapping, base_dir: str | _FsPath) -> dict:
    """A copy of a parsed configuration with its relative file paths made relative to ``base_dir``.

    Only ``robot.urdf`` is a file path (when ``robot.urdf_package`` is not set). :func:`tetraj.load`
    calls this with the configuration file's folder before applying ``--set`` overrides, so that a
    path in the file is relative to the file and a path on the command line to the working directory.
    """
    out = copy.deepcopy(dict(cfg))
    robot = out.get("robot")
    if isinstance(robot, dict) and isinstance(robot.get("urdf"), str) and robot.get("urdf_package") is None:
        path = _FsPath(robot["urdf"])
        if not path.is_absolute():
            robot["urdf"] = str(_FsPath(base_dir) / path)
    return out


def _load_urdf_chain(robot: Mapping) -> Any:
    """The core UrdfChain of a [robot] table that has urdf, base_link and tip_link (ConfigError if not)."""
    urdf = SCHEMA["robot"]["urdf"].convert(robot.get("urdf"), "robot.urdf", {})
    package = robot.get("urdf_package")
    if package is not None:
        package = SCHEMA["robot"]["urdf_package"].convert(package, "robot.urdf_package", {})
    links = {}
    for name in ("base_link", "tip_link"):
        if robot.get(name) is None:
            doc = SCHEMA["robot"][name].doc
            raise ConfigError(f"robot.{name}: missing (required with robot.urdf; {doc})")
        links[name] = SCHEMA["robot"][name].convert(robot[name], f"robot.{name}", {})
    ignore = SCHEMA["robot"]["ignore_coulomb_friction"].convert(
        robot.get("ignore_coulomb_friction", False), "robot.ignore_coulomb_friction", {}
    )
    path = urdf_file(urdf, package)
    options = _core.UrdfOptions(
        base_link=links["base_link"], tip_link=links["tip_link"], ignore_coulomb_friction=ignore
    )
    try:
        return _core.robot_from_urdf_file(str(path), options)
    except ValueError as e:
        text = str(e)
        if text.startswith("URDF: base_link") or text.startswith("URDF: tip_link"):
            raise ConfigError(f"robot.{text[len('URDF: ') :]}") from e
        raise ConfigError(f"robot.urdf: {text}") from e


def _resolve_urdf_robot(robot_in: Mapping, ctx: dict) -> dict:
    """Resolve a [robot] section given by a URDF file: limits default to the URDF's."""
    for name in _DH_ONLY_KEYS:
        if name in robot_in:
            raise ConfigError(
                f"robot.{name}: not used with robot.urdf (the URDF gives the kinematics and the link masses, "
                "centres of mass and inertias); remove it"
            )
    if "urdf" not in robot_in:
        raise ConfigError("robot.urdf: missing (robot.urdf_package names where robot.urdf is, not the file)")
    chain = _load_urdf_chain(robot_in)
    spec = chain.spec
    n = spec.dof
    ctx["n"] = n
    names = list(chain.joint_names)
    joints = list(spec.joints)
    from_urdf = {
        "qd_max": ("<limit velocity>", [j.qd_max for j in joints]),
        "tau_max": ("<limit effort>", [j.tau_max for j in joints]),
    }
    for key, (what, values) in from_urdf.items():
        if key in robot_in:
            continue
        for name, v in zip(names, values):
            if not v > 0:
                raise ConfigError(
                    f"robot.{key}: the URDF gives {what} = {v} for joint '{name}' (expected > 0); "
                    f"set robot.{key} in the configuration"
                )
    q_min = [j.q_min for j in joints]
    q_max = [j.q_max for j in joints]
    schema = dict(SCHEMA["robot"])
    schema["name"] = _Str(spec.name, "name of the robot (default: the URDF's robot name)")
    schema["qd_max"] = _JointVec(
        from_urdf["qd_max"][1], "joint speed limits [rad/s] (default: URDF)", sign="positive", allow_inf=True
    )
    schema["tau_max"] = _JointVec(
        from_urdf["tau_max"][1], "joint torque limits [N m] (default: URDF)", sign="positive", allow_inf=True
    )
    schema["viscous"] = _JointVec(
        [j.viscous for j in joints], "viscous friction [N m s/rad] (default: URDF damping)", sign="nonneg"
    )
    all_free = all(math.isinf(v) for v in q_min + q_max)
    schema["q_min"] = _JointVec(
        None if all_free else q_min,
        "lower position limits [rad] (default: URDF)",
        allow_inf=True,
        nullable=True,
    )
    schema["q_max"] = _JointVec(
        None if all_free else q_max,
        "upper position limits [rad] (default: URDF)",
        allow_inf=True,
        nullable=True,
    )
    schema["qdd_max"] = _JointVec(
        _REQUIRED,
        "joint acceleration limits [rad/s^2] (URDF has none: required)",
        sign="positive",
        allow_inf=True,
    )
    robot = _resolve_section(robot_in, schema, "robot.", ctx, skip=_DH_ONLY_KEYS)
    if robot["urdf_package"] is None:
        del robot["urdf_package"]
    return robot


def resolve(cfg: Mapping) -> dict:
    """Validate a configuration and fill in every default.

    Parameters
    ----------
    cfg : Mapping
        A parsed TOML document (or an already resolved configuration).

    Returns
    -------
    dict
        The resolved configuration: every section and key of :data:`SCHEMA` that applies, with
        plain Python values (floats, ints, bools, strings, nested lists). Per-joint scalars are
        broadcast to one value per joint, ``ik.seed_deg`` is converted to ``ik.seed`` [rad], and
        keys that do not apply to ``path.type`` are left out. ``resolve(resolve(c)) == resolve(c)``.

    Raises
    ------
    ConfigError
        Naming the dotted key, the value and the expectation.
    """
    if not isinstance(cfg, Mapping):
        raise _fail("configuration", "a table of sections", cfg)
    _check_unknown(cfg, SCHEMA, "")
    ctx: dict[str, Any] = {}

    robot_in = cfg.get("robot", {})
    if "urdf" in robot_in or "urdf_package" in robot_in:
        robot = _resolve_urdf_robot(robot_in, ctx)
    else:
        for name in _URDF_KEYS:
            if name in robot_in:
                raise ConfigError(
                    f"robot.{name}: only used with robot.urdf (this robot is given by robot.dh)"
                )
        if "dh" not in robot_in:
            raise ConfigError(
                "robot.dh: missing (expected a list of D-H rows [alpha, a, d, theta_offset], one per joint; "
                "or robot.urdf, a URDF file)"
            )
        dh = SCHEMA["robot"]["dh"].convert(robot_in["dh"], "robot.dh", ctx)
        ctx["n"] = len(dh)
        robot = _resolve_section(robot_in, SCHEMA["robot"], "robot.", ctx, skip=_URDF_KEYS)

    out: dict[str, Any] = {}
    for lo, hi in zip(robot["q_min"] or [], robot["q_max"] or []):
        if lo >= hi:
            raise _fail("robot.q_min", "values below robot.q_max", robot["q_min"])
    out["robot"] = robot

    path_in = cfg.get("path", {})
    ptype = SCHEMA["path"]["type"].convert(path_in.get("type", "rounded_polygon"), "path.type", ctx)
    mine = _PATH_TYPE_KEYS[ptype]
    other = [k for t, keys in _PATH_TYPE_KEYS.items() if t != ptype for k in keys if k not in mine]
    for t, keys in _PATH_TYPE_KEYS.items():
        for name in keys:
            if t != ptype and name in path_in and name not in mine:
                users = " or ".join(f'"{u}"' for u, k in _PATH_TYPE_KEYS.items() if name in k)
                raise ConfigError(
                    f'path.{name}: only used with path.type = {users} (this path is "{ptype}"; remove the '
                    "key or change path.type)"
                )
    path = _resolve_section(path_in, SCHEMA["path"], "path.", ctx, skip=other)
    if ptype == "rounded_polygon":
        for name in ("corners", "corner_radius"):
            if path[name] is None:
                raise ConfigError(
                    f'path.{name}: missing (required with path.type = "rounded_polygon"; '
                    f"expected {SCHEMA['path'][name].describe(ctx)})"
                )
    elif ptype == "waypoints":
        if path["points"] is None:
            raise ConfigError(
                'path.points: missing (required with path.type = "waypoints"; expected '
                f"{SCHEMA['path']['points'].describe(ctx)})"
            )
        if path["closed"] and len(path["points"]) < 3:
            raise _fail(
                "path.points", "at least 3 points for a closed path (path.closed = true)", path["points"]
            )
        path["blend_radii"] = _resolve_radii(path, "path", len(path["points"]), path["closed"], ctx)
        del path["blend_radius"]
    elif path["segments"] is None:
        raise ConfigError(
            'path.segments: missing (required with path.type = "segments"; expected '
            f"{SCHEMA['path']['segments'].describe(ctx)})"
        )
    _resolve_orientation(path)
    out["path"] = path

    ik = _resolve_section(cfg.get("ik", {}), SCHEMA["ik"], "ik.", ctx)
    if ik["seed"] is not None and ik["seed_deg"] is not None:
        raise ConfigError("ik: give either seed [rad] or seed_deg [deg], not both")
    if ik["seed_deg"] is not None:
        ik["seed"] = [math.radians(x) for x in ik["seed_deg"]]
    if ik["seed"] is None:
        raise ConfigError(
            "ik.seed: missing (expected the joint configuration [rad] at the start of the path "
            "that selects the IK branch; or ik.seed_deg in degrees)"
        )
    del ik["seed_deg"]
    out["ik"] = ik

    for section in ("cost", "pso", "output"):
        out[section] = _resolve_section(cfg.get(section, {}), SCHEMA[section], section + ".", ctx)
    _check_alphas(out["pso"])
    out["mode"] = resolve_mode(cfg.get("mode", {}))
    return out


def resolve_mode(mode: Mapping, overrides: Mapping[str, Any] | None = None) -> dict:
    """A resolved ``[mode]`` section: ``cruise_speed`` [m/s] and ``total_time`` [s], 0 meaning free.

    Parameters
    ----------
    mode : Mapping
        The ``[mode]`` table (possibly empty).
    overrides : Mapping, optional
        ``cruise_speed`` and/or ``total_time``; a value that is not ``None`` replaces the section
        (the other mode becomes free), as ``--set`` does.

    Raises
    ------
    ConfigError
        For a negative or non-numeric value, or both modes set.
    """
    given = {k: v for k, v in (overrides or {}).items() if v is not None}
    for name in given:
        if name not in SCHEMA["mode"]:
            raise ConfigError(f"mode.{name}: unknown key (known keys in [mode]: {', '.join(SCHEMA['mode'])})")
    out = _resolve_section(given if given else mode, SCHEMA["mode"], "mode.", {})
    if out["cruise_speed"] > 0 and out["total_time"] > 0:
        raise ConfigError(
            f"mode: give either cruise_speed [m/s] or total_time [s], not both (got cruise_speed = "
            f"{out['cruise_speed']}, total_time = {out['total_time']}; 0 means free)"
        )
    return out


def _resolve_orientation(path: dict) -> None:
    """Check ``path.orientation`` in place: a constant one keeps rpy or matrix (only), an interpolated
    one keeps ``kind`` and ``keys``."""
    orient = path["orientation"]
    if orient["kind"] == "interpolated":
        for name in ("rpy", "matrix"):
            if orient[name] is not None:
                raise ConfigError(
                    f'path.orientation.{name}: only used with path.orientation.kind = "constant" (an '
                    "interpolated orientation takes its rotations from path.orientation.keys)"
                )
            del orient[name]
        if orient["keys"] is None:
            raise ConfigError(
                'path.orientation.keys: missing (required with path.orientation.kind = "interpolated"; '
                f"expected {SCHEMA['path']['orientation']['keys'].describe()})"
            )
        npoints = {"waypoints": "points", "rounded_polygon": "corners"}.get(path["type"])
        for i, key in enumerate(orient["keys"]):
            if "waypoint" not in key:
                continue
            if npoints is None:
                raise ConfigError(
                    f'path.orientation.keys[{i}].waypoint: only used with path.type = "waypoints" or '
                    f'"rounded_polygon" (this path is "{path["type"]}"; give s [m] or fraction instead)'
                )
            count = len(path[npoints])
            if key["waypoint"] >= count:
                raise _fail(
                    f"path.orientation.keys[{i}].waypoint",
                    f"a point index in [0, {count - 1}]",
                    key["waypoint"],
                )
        return
    if orient["keys"] is not None:
        raise ConfigError(
            'path.orientation.keys: only used with path.orientation.kind = "interpolated" (this '
            'orientation is "constant"; set path.orientation.kind = "interpolated" or remove the keys)'
        )
    del orient["keys"], orient["kind"]
    if orient["rpy"] is not None and orient["matrix"] is not None:
        raise ConfigError("path.orientation: give either rpy or matrix, not both")
    if orient["matrix"] is None:
        if orient["rpy"] is None:
            orient["rpy"] = [0.0, 0.0, 0.0]
        del orient["matrix"]
    else:
        del orient["rpy"]


def _check_alphas(pso: Mapping) -> None:
    """0 < alpha1 < alpha2 < 1 (the uniform section's share of t_f), as the core's PsoOptions requires."""
    a1, a2 = pso["alpha1"], pso["alpha2"]
    if not 0.0 < a1 < 1.0:
        raise _fail("pso.alpha1", "a number in the open interval (0, 1) (0 < alpha1 < alpha2 < 1)", a1)
    if not 0.0 < a2 < 1.0:
        raise _fail("pso.alpha2", "a number in the open interval (0, 1) (0 < alpha1 < alpha2 < 1)", a2)
    if not a1 < a2:
        raise _fail("pso.alpha2", f"a number above pso.alpha1 = {a1} (0 < alpha1 < alpha2 < 1)", a2)


# ----------------------------------------------------------------------------------------------
# Overrides ("--set KEY=VALUE")
# ----------------------------------------------------------------------------------------------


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
        ``path.orientation.matrix``) removes the other.

    Returns
    -------
    dict
        The new configuration (not yet resolved: pass it to :func:`resolve`).

    Raises
    ------
    ConfigError
        For a malformed override or a key that is not in the schema.
    """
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
        other = _ALTERNATIVES.get(parts)
        if other is not None:
            holder = out
            for part in other[:-1]:
                holder = holder.get(part, {})
            holder.pop(other[-1], None)
    return out


# ----------------------------------------------------------------------------------------------
# Core objects
# ----------------------------------------------------------------------------------------------


#: The core's RobotSpec field names -> the configuration's keys (per-link and per-joint lists).
_ROBOT_FIELDS = re.compile(r"^RobotSpec\.(?:links|joints)\[(\d+)\]\.(\w+): ")


def _config_message(section: str, message: str) -> str:
    """A core message in configuration terms: 'RobotSpec.links[2].inertia: ...' -> 'robot.inertia[2]: ...'."""
    if section == "robot":
        m = _ROBOT_FIELDS.match(message)
        if m and m.group(2) in SCHEMA["robot"]:
            return f"robot.{m.group(2)}[{m.group(1)}]: {message[m.end() :]}"
    return f"{section}: {message}"


def _rethrow(section: str) -> Callable:
    """Decorator: a ValueError of the core while building ``section`` becomes a ConfigError."""

    def wrap(fn: Callable) -> Callable:
        def inner(*args: Any, **kwargs: Any) -> Any:
            try:
                return fn(*args, **kwargs)
            except ConfigError:
                raise
            except _core.PathError:
                raise
            except ValueError as e:
                raise ConfigError(_config_message(section, str(e))) from e

        inner.__doc__ = fn.__doc__
        inner.__name__ = fn.__name__
        return inner

    return wrap


@_rethrow("robot")
def build_robot(robot: Mapping) -> _core.RobotModel:
    """The core robot model of a resolved ``[robot]`` section.

    Parameters
    ----------
    robot : Mapping
        ``resolve(cfg)["robot"]``.

    Returns
    -------
    tetraj._core.RobotModel
    """
    tool = _core.Pose(R=_core.rpy(*robot["tool"]["rpy"]), p=np.asarray(robot["tool"]["xyz"], dtype=float))
    frames: list = []
    if "urdf" in robot:
        # The URDF gives the kinematics and the links; the limits come from the resolved section.
        spec = _load_urdf_chain(robot).spec
        n = spec.dof
        dh: list = []
        frames = list(spec.frames)
        links = list(spec.links)
        # robot.tool is given in the tip_link frame, after the URDF's fixed joints to it.
        tip = spec.tool
        R_tip = np.asarray(tip.R)
        tool = _core.Pose(R=R_tip @ np.asarray(tool.R), p=R_tip @ np.asarray(tool.p) + np.asarray(tip.p))
    else:
        n = len(robot["dh"])
        dh = [_core.DhRow(alpha=r[0], a=r[1], d=r[2], theta_offset=r[3]) for r in robot["dh"]]
        links = [
            _core.LinkInertia(
                mass=robot["mass"][i],
                com=np.asarray(robot["com"][i], dtype=float),
                inertia=np.asarray(robot["inertia"][i], dtype=float),
            )
            for i in range(n)
        ]
    q_min = robot["q_min"] or [-_INF] * n
    q_max = robot["q_max"] or [_INF] * n
    jerk_max = robot.get("jerk_max") or [_INF] * n
    joints = [
        _core.JointLimits(
            qd_max=robot["qd_max"][i],
            qdd_max=robot["qdd_max"][i],
            tau_max=robot["tau_max"][i],
            viscous=robot["viscous"][i],
            q_min=q_min[i],
            q_max=q_max[i],
            jerk_max=jerk_max[i],
        )
        for i in range(n)
    ]
    spec = _core.RobotSpec(
        name=robot["name"],
        dh=dh,
        links=links,
        joints=joints,
        gravity=np.asarray(robot["gravity"], dtype=float),
        tool=tool,
        frames=frames,
    )
    return _core.RobotModel(spec)


def _rotation(table: Mapping) -> np.ndarray:
    if "matrix" in table:
        return np.asarray(table["matrix"], dtype=float)
    return np.asarray(_core.rpy(*table["rpy"]), dtype=float)


@_rethrow("path.orientation")
def build_orientation(orientation: Mapping, path: _core.Path | None = None) -> _core.Orientation:
    """The tool orientation law of a resolved ``[path.orientation]`` table.

    Parameters
    ----------
    orientation : Mapping
        ``resolve(cfg)["path"]["orientation"]``.
    path : tetraj._core.Path, optional
        The path geometry; needed by an interpolated orientation to place keys given by ``fraction``
        (of ``path.length``) or ``waypoint`` (``path.waypoint_s``).

    Returns
    -------
    tetraj._core.ConstantOrientation or tetraj._core.InterpolatedOrientation
    """
    if orientation.get("kind", "constant") == "constant":
        return _core.ConstantOrientation(_rotation(orientation))
    if path is None:
        raise ValueError("an interpolated orientation needs the path (to place its keys)")
    s_keys = []
    for key in orientation["keys"]:
        if "s" in key:
            s_keys.append(float(key["s"]))
        elif "fraction" in key:
            s_keys.append(float(key["fraction"]) * path.length)
        else:
            s_keys.append(float(path.waypoint_s[key["waypoint"]]))
    for i, (key, x) in enumerate(zip(orientation["keys"], s_keys)):
        if x > path.length + 1e-9:
            raise _fail(
                f"path.orientation.keys[{i}].s", f"an arc length in [0, {path.length:.6g}] m", key["s"]
            )
    try:
        return _core.InterpolatedOrientation(s_keys, [_rotation(k) for k in orientation["keys"]])
    except ValueError as e:
        where = ", ".join(f"{x:.6g}" for x in s_keys)
        raise ConfigError(f"path.orientation.keys: {e} (key arc lengths s = [{where}] m)") from e


def _segment_end(segment: Any) -> np.ndarray:
    return np.asarray(segment.eval(segment.length()).p, dtype=float)


@_rethrow("path")
def build_segments(path: Mapping) -> list:
    """The core segments of a resolved ``[path]`` section, without building (or checking) the path.

    For ``type = "segments"`` these are the segments as given (arc3 and waypoints entries expanded),
    so that :func:`tetraj._core.tangent_continuity` can report how they meet even when
    :class:`tetraj._core.Path` would refuse them; for the other types, the segments of the path.
    """
    if path["type"] != "segments":
        return list(_build_geometry(path).segments())
    segments: list = []
    for i, seg in enumerate(path["segments"]):
        kind = seg["kind"]
        try:
            if kind == "line":
                segments.append(_core.LineSegment(np.asarray(seg["start"]), np.asarray(seg["end"])))
            elif kind == "arc":
                segments.append(
                    _core.ArcSegment(
                        np.asarray(seg["centre"]),
                        np.asarray(seg["start"]),
                        np.asarray(seg["normal"]),
                        seg["angle"],
                    )
                )
            elif kind == "arc3":
                start = np.asarray(seg["start"]) if "start" in seg else _segment_end(segments[-1])
                segments.append(
                    _core.ArcSegment.through(start, np.asarray(seg["via"]), np.asarray(seg["end"]))
                )
            else:
                segments.extend(
                    _core.blend_waypoints(np.asarray(seg["points"], dtype=float), seg["blend_radii"], False)
                )
        except ValueError as e:
            raise ConfigError(f"path.segments[{i}] ({kind}): {e}") from e
    return segments


def _build_geometry(path: Mapping) -> _core.Path:
    """The path with a placeholder (identity) orientation."""
    placeholder = _core.ConstantOrientation(np.eye(3))
    if path["type"] == "rounded_polygon":
        corners = np.asarray(path["corners"], dtype=float)
        return _core.Path.rounded_polygon(corners, path["corner_radius"], path["closed"], placeholder)
    if path["type"] == "waypoints":
        points = np.asarray(path["points"], dtype=float)
        return _core.Path.from_waypoints(points, path["blend_radii"], path["closed"], placeholder)
    return _core.Path(build_segments(path), placeholder)


@_rethrow("path")
def build_path(path: Mapping) -> _core.Path:
    """The core path of a resolved ``[path]`` section.

    Parameters
    ----------
    path : Mapping
        ``resolve(cfg)["path"]``.

    Returns
    -------
    tetraj._core.Path
    """
    geometry = _build_geometry(path)
    return geometry.with_orientation(build_orientation(path["orientation"], geometry))


@_rethrow("ik")
def build_ik_options(ik: Mapping) -> _core.IkOptions:
    """The core IK options of a resolved ``[ik]`` section (the seed is not part of them)."""
    names = [k for k in SCHEMA["ik"] if k not in ("seed", "seed_deg")]
    return _core.IkOptions(**{k: ik[k] for k in names})


@_rethrow("cost")
def build_problem_options(cfg: Mapping) -> _core.ProblemOptions:
    """The core problem options of a resolved configuration (``[cost]`` and ``[ik]``)."""
    cost = cfg["cost"]
    return _core.ProblemOptions(
        samples=cost["samples"],
        w1=cost["w1"],
        w2=cost["w2"],
        sigma=cost["sigma"],
        ik=build_ik_options(cfg["ik"]),
    )


def resolve_pso(pso: Mapping, overrides: Mapping[str, Any] | None = None) -> dict:
    """A resolved ``[pso]`` section with keyword overrides applied and validated.

    Parameters
    ----------
    pso : Mapping
        ``resolve(cfg)["pso"]``.
    overrides : Mapping, optional
        PSO field name -> value (``None`` values are ignored).

    Returns
    -------
    dict
    """
    merged = dict(pso)
    for name, value in (overrides or {}).items():
        if name not in SCHEMA["pso"]:
            raise _unknown_key(f"pso.{name}", str(name), list(SCHEMA["pso"]), "[pso]", "pso.")
        if value is not None:
            merged[name] = value
    out = _resolve_section(merged, SCHEMA["pso"], "pso.", {})
    _check_alphas(out)
    return out


@_rethrow("pso")
def build_pso_options(pso: Mapping, sigma: float | None = None) -> _core.PsoOptions:
    """The core PSO options of a resolved ``[pso]`` section.

    Parameters
    ----------
    pso : Mapping
        ``resolve(cfg)["pso"]`` (or :func:`resolve_pso` of it).
    sigma : float, optional
        Penalty factor of eq. (11) used by the swarm; pass ``cost.sigma`` so that the swarm and the
        evaluations use the same value (the core's default is 1).
    """
    kwargs = {k: pso[k] for k in SCHEMA["pso"]}
    if sigma is not None:
        kwargs["sigma"] = sigma
    return _core.PsoOptions(**kwargs)
