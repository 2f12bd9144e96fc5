"""Schema sections that mirror a bound core options struct, derived from the struct itself.

A mirrored key takes its field type from the default of a default-constructed core struct (bool, int,
float or an option enum), its default from that struct (read when the key is resolved, so the C++
header stays the one source) and its doc from the binding's property docstring, which is the key's
one doc (``tetraj.config.doc_table`` writes it into docs/configuration.md). Only types are checked
here; the value rules are the core's (validate(IkOptions), validate(PlanOptions), ...).
"""

from __future__ import annotations

from typing import Any

from .. import _core
from .fields import _Bool, _CoreDefault, _Enum, _Field, _Float, _Int


def core_doc(struct: str, attr: str) -> str:
    """The binding's docstring of ``_core.<struct>.<attr>`` (the key's one doc)."""
    doc = getattr(getattr(_core, struct), attr).__doc__
    if not doc:
        raise TypeError(f"_core.{struct}.{attr} has no docstring: bind it with one (it is the key's doc)")
    return doc.strip()


def _field_for(struct: str, attr: str, extra: dict[str, Any]) -> _Field:
    value = getattr(getattr(_core, struct)(), attr)
    doc = core_doc(struct, attr)
    default = _CoreDefault(struct, attr)
    if value is None:  # an unset std::optional mode: the binding takes 0 for unset
        return _Float(0.0, doc, **extra)
    if isinstance(value, bool):
        return _Bool(default, doc)
    if isinstance(value, int):
        return _Int(default, doc, **extra)
    if isinstance(value, float):
        return _Float(default, doc, **extra)
    if hasattr(type(value), "names"):  # an option enum bound by bind_enum
        return _Enum(type(value), default, doc)
    raise TypeError(f"_core.{struct}.{attr}: no schema field for a {type(value).__name__} default")


def mirror(struct: str, *attrs: str, **extras: dict[str, Any]) -> dict[str, _Field]:
    """Schema fields named as ``_core.<struct>``'s ``attrs`` (in that order); ``extras`` gives a
    field's extra type arguments by name (``seed={"lo": 0}``)."""
    return {attr: _field_for(struct, attr, extras.get(attr, {})) for attr in attrs}
