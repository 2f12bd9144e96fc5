"""Configuration errors and their messages: the dotted key, the value and what was expected."""

from __future__ import annotations

import difflib
import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from .. import _core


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
