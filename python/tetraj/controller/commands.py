"""The command line of the exports: ``tetraj plan ... --export FORMATS`` and ``tetraj export``."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any, Callable

from .. import _core
from . import (
    DEFAULT_RATE,
    FILE_NAMES,
    FORMATS,
    export,
    load_result,
    parse_formats,
    summary_line,
    warning_lines,
)
from .options import require_rosbags

InputError = _core.InputError

EXIT_OK, EXIT_USER_ERROR, EXIT_LIMIT = 0, 2, 3


def check_plan_exports(formats: str | None, out: str | None = None) -> None:
    """``--export`` checked before planning: with --out, known formats, rosbags installed for ros2-bag."""
    if formats is None:
        return
    if not out:
        raise InputError("--export: needs --out DIR (the exports are written into that folder)")
    if "ros2-bag" in parse_formats(formats):
        require_rosbags()


def add_plan_export_options(plan: argparse.ArgumentParser) -> None:
    """``tetraj plan``'s --export FORMATS and --strict."""
    plan.add_argument(
        "--export", metavar="FORMATS", help="with --out: ros2,ros2-bag,urscript,stream (docs/export.md)"
    )
    plan.add_argument(
        "--strict",
        action="store_true",
        help="with --export: refuse (exit 2, not written) when the controller's motion exceeds a limit",
    )


def plan_exports(
    problem: Any, x: Any, out_dir: Path, formats: str, say: Callable, strict: bool = False
) -> tuple:
    """``tetraj plan --export``: each format into ``out_dir`` (:data:`FILE_NAMES`) at its default rate
    (``strict``: refused when the controller's motion exceeds a limit). Returns (the reports as dicts for
    result.json, the WARNING lines)."""
    names = parse_formats(formats)
    out_dir.mkdir(parents=True, exist_ok=True)
    say()
    say("Controller exports: re-verified on the controller's motion (docs/export.md)")
    docs, loud = [], []
    for fmt in names:
        report = export(problem, x, fmt, out_dir / FILE_NAMES[fmt], strict=strict)
        say(summary_line(f"{fmt} ({report.path.name})", report.reverification, report.options.rate))
        loud += warning_lines(fmt, report.reverification)
        docs.append(report.to_dict())
    return docs, loud


def add_export(sub: Any) -> argparse.ArgumentParser:
    """The ``tetraj export`` sub-command."""
    ex = sub.add_parser("export", help="write a controller export of a saved plan (DIR/result.json)")
    ex.add_argument("result", metavar="RESULT", help="result.json of `tetraj plan --out DIR`")
    ex.add_argument("--format", required=True, metavar="FORMAT", help=f"one of {', '.join(FORMATS)}")
    ex.add_argument("--out", required=True, metavar="FILE", help="the file (ros2-bag: a folder) to write")
    rates = ", ".join(f"{k} {v:g}" for k, v in DEFAULT_RATE.items())
    ex.add_argument("--rate", type=float, default=None, metavar="HZ", help=f"rate of the points ({rates})")
    ex.add_argument(
        "--controller-rate",
        type=float,
        default=None,
        metavar="HZ",
        help="the controller's cycle rate for the re-verification (urscript: 125 CB3 or 500 e-Series, "
        "default 500; ros2: 500; stream: --rate)",
    )
    ex.add_argument("--lookahead-time", type=float, default=0.1, metavar="S", help="servoj (0.03 ... 0.2 s)")
    ex.add_argument("--gain", type=float, default=300.0, metavar="G", help="servoj gain (100 ... 2000)")
    ex.add_argument(
        "--digital-output",
        type=int,
        default=None,
        metavar="N",
        help="urscript: standard digital output N high over the seam (the process window)",
    )
    # (--set KEY=VALUE, added to every command, overrides the saved configuration, e.g. robot.joint_names)
    ex.add_argument("--strict", action="store_true", help="refuse (exit 2) when a limit is exceeded")
    ex.set_defaults(func=cmd_export)
    return ex


def cmd_export(args: argparse.Namespace) -> int:
    """``tetraj export``: rebuild the plan from result.json, write one export, print its re-verification."""
    problem, x = load_result(args.result, args.set or ())
    report = export(
        problem,
        x,
        args.format,
        Path(args.out),
        strict=args.strict,
        rate=args.rate,
        controller_rate=args.controller_rate,
        lookahead_time=args.lookahead_time,
        gain=args.gain,
        digital_output=args.digital_output,
    )
    print(f"Wrote {report.path} ({args.format}, {report.options.rate:g} Hz)")
    print(summary_line(args.format, report.reverification, report.options.rate))
    for line in warning_lines(args.format, report.reverification):
        print(line, file=sys.stderr)
    return EXIT_OK
