"""Field types of the schema: each converts one user value (or its default) into its resolved form.

The types and shapes are checked here (is it a number, a list of 3, a known choice). Value rules
belong to the core; the schema still gives ranges where the core has no check, checks only later
(PlanOptions: when the swarm starts) or does not yet show the value well.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from .. import _core
from .errors import ConfigError, _fail, _is_number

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


class _AutoFloat(_Float):
    """A number whose default (None) is derived later, e.g. pso.t_max from the path and the mode; a
    resolved None stays None."""

    def convert(self, value: Any, key: str, ctx: dict) -> float | None:
        return None if value is None else super().convert(value, key, ctx)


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
        if value < -self.type_max - 1:  # (C++ int; the unsigned seed has lo = 0)
            raise _fail(key, f"{self.describe()} and >= {-self.type_max - 1}", value)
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


class _Enum(_Field):
    """The name of a value of a core option enum (``_core.BoundHandling`` or its name
    ``"BoundHandling"``): the choices are the enum's ``names`` and the core converts the name, so a bad
    one is the core's error (under the key). The resolved value stays the name."""

    def __init__(self, enum: Any, default: Any = _REQUIRED, doc: str = ""):
        super().__init__(default, doc)
        self.enum = getattr(_core, enum) if isinstance(enum, str) else enum
        self.choices = tuple(self.enum.names)

    def default_value(self, ctx: dict) -> Any:
        return str(super().default_value(ctx))

    def describe(self, ctx: dict | None = None) -> str:
        return "one of " + ", ".join(self.choices)  # (the core's enum_names(), as its own error says)

    def convert(self, value: Any, key: str, ctx: dict) -> str:
        if not isinstance(value, str):
            raise _fail(key, self.describe(), value)
        try:
            return str(self.enum(value))
        except _core.InputError as e:
            raise ConfigError(f"{key}: {e.detail}") from e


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
        # (an infinite limit means none: "numbers", not "finite numbers"; the core checks the values)
        word = "" if self.sign == "any" and self.allow_inf else _SIGN_TEXT[self.sign] + " "
        # (where the joint count comes from: robot.dh, or the URDF chain, which has no robot.dh)
        source = ctx.get("n_source", f"robot.dh has {n} rows") if ctx else f"robot.dh has {n} rows"
        return f"{n} {word}numbers (one per joint: {source}), or one number for all joints"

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
        """The 3x3 matrix of one link's value (None unless it has that shape); whether it is an
        inertia (symmetric, positive semi-definite, physical) is the core's check."""
        if _is_number(value):
            x = float(value)
            return [[x, 0.0, 0.0], [0.0, x, 0.0], [0.0, 0.0, x]] if math.isfinite(x) else None
        diag = _numbers(value, 3)
        if diag is not None:
            return [[diag[0], 0.0, 0.0], [0.0, diag[1], 0.0], [0.0, 0.0, diag[2]]]
        if isinstance(value, (list, tuple)) and len(value) == 3:
            rows = [_numbers(r, 3) for r in value]
            if all(r is not None for r in rows):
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
                raise _fail(key, "a 3x3 matrix of finite numbers", value)
            return [copy.deepcopy(one) for _ in range(n)]
        if not isinstance(value, (list, tuple)) or len(value) != n:
            raise _fail(key, self.describe(ctx), value)
        out = []
        for i, item in enumerate(value):
            one = self._one(item)
            if one is None:
                raise _fail(f"{key}[{i}]", "a 3x3 matrix or 3 principal moments [Ixx, Iyy, Izz]", item)
            out.append(one)
        return out


class _Inertia(_Field):
    """One inertia about a centre of mass [kg m^2]: a 3x3 matrix, 3 principal moments or a number
    (``I * eye(3)``); that it is an inertia (symmetric, positive semi-definite, physical) is the core's
    check (e.g. RobotSpec.payload.inertia, named robot.payload.inertia through core_fields)."""

    def describe(self, ctx: dict | None = None) -> str:
        return "a symmetric 3x3 matrix, 3 principal moments [Ixx, Iyy, Izz] or a number [kg m^2]"

    def convert(self, value: Any, key: str, ctx: dict) -> list[list[float]]:
        if isinstance(value, np.ndarray):
            value = value.tolist()
        one = _PerLinkInertia._one(value)
        if one is None:
            raise _fail(key, self.describe(ctx), value)
        return one


class _Matrix3(_Field):
    """A 3x3 matrix of finite numbers; that it is a rotation is the core's check (e.g.
    ConstantOrientation.R, named path.orientation.matrix through core_fields)."""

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
        return [list(r) for r in rows]  # type: ignore[arg-type]


class _OptionalVec3(_Vec):
    def convert(self, value: Any, key: str, ctx: dict) -> list[float] | None:
        return None if value is None else super().convert(value, key, ctx)


class _Names(_Field):
    """One distinct, non-empty name per joint (``robot.joint_names``); ``None``: the default names."""

    def describe(self, ctx: dict | None = None) -> str:
        n = ctx["n"] if ctx and "n" in ctx else "n"
        return f"a list of {n} distinct non-empty strings (one per joint)"

    def convert(self, value: Any, key: str, ctx: dict) -> list[str] | None:
        if value is None:
            return None
        ok = isinstance(value, (list, tuple)) and len(value) == ctx["n"]
        ok = ok and all(isinstance(v, str) and v.strip() for v in value) and len(set(value)) == len(value)
        if not ok:
            raise _fail(key, self.describe(ctx), value)
        return list(value)
