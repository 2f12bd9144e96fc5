"""URScript: a program a UR controller runs as it is (movej to the first point, then servoj per point).

Positions are printed with 12 decimals (5e-13 rad: q is reproduced to 1e-9 rad).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..export import atomic_write


def _pose(q: np.ndarray) -> str:
    return "[" + ", ".join(f"{round(float(v), 12) + 0.0:.12f}" for v in q) + "]"  # (no "-0.000...")


def program(
    points: object, options: object, uniform: tuple[float, float] | None = None, header: str = ""
) -> str:
    """The .script text.

    Parameters
    ----------
    points : Points
        On a uniform grid of period T = 1 / options.rate.
    options : ExportOptions
        servoj's ``t`` is the period; ``lookahead_time`` and ``gain`` as given; the movej's speed and
        acceleration; with ``digital_output`` the output is set high at the first point at or after
        ``uniform[0]`` and low at the first point at or after ``uniform[1]``.
    uniform : (float, float), optional
        The process window [s]: t at the seam's start and end (``Problem.seam_dict``).
    header : str
        Comment lines (without '#').
    """
    period = options.period
    out = ["def tetraj_trajectory():"]
    out += [f"  # {line}" for line in header.splitlines()]
    out += [
        f"  # {len(points.t)} servoj targets every {period:.6g} s (joints {', '.join(points.names)}; rad)",
        f'  textmsg("tetraj: movej to the first point, then {len(points.t)} servoj targets")',
    ]
    if options.digital_output is not None:
        out.append(f"  set_standard_digital_out({options.digital_output}, False)")
    out.append(f"  movej({_pose(points.q[0])}, a={options.movej_acceleration:g}, v={options.movej_speed:g})")
    on = off = None
    if options.digital_output is not None and uniform is not None:
        on = int(np.searchsorted(points.t, uniform[0] - 1e-9 * period))
        off = int(np.searchsorted(points.t, uniform[1] - 1e-9 * period))
    servo = f", t={period:.6g}, lookahead_time={options.lookahead_time:g}, gain={options.gain:g})"
    for k, q in enumerate(points.q):
        if k == on:
            out.append(f"  set_standard_digital_out({options.digital_output}, True)")
        if k == off:
            out.append(f"  set_standard_digital_out({options.digital_output}, False)")
        out.append(f"  servoj({_pose(q)}{servo}")
    if options.digital_output is not None:
        out.append(f"  set_standard_digital_out({options.digital_output}, False)")
    out += ["  stopj(2.0)", "end", ""]
    return "\n".join(out)


def write_program(points: object, options: object, path: str | Path, **kwargs: object) -> Path:
    """Write :func:`program` atomically."""
    path = Path(path)
    with atomic_write(path) as f:
        f.write(program(points, options, **kwargs))
    return path
