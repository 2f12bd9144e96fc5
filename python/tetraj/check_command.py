"""``tetraj check CONFIG``: the path checked before planning (segments, tangent continuity, reachability),
or with ``--robot`` the arm drawn at a configuration (:mod:`tetraj.robot_view`)."""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any, TextIO

from . import __version__, report
from .check import check_path
from .export import to_jsonable, write_json
from .robot_view import add_robot_args, cmd_check_robot

__all__ = ["add_check", "cmd_check"]

EXIT_OK = 0
EXIT_USER_ERROR = 2


def cmd_check(args: argparse.Namespace) -> int:
    """``tetraj check``: see the module docstring (``--robot``: :mod:`tetraj.robot_view`)."""
    if args.robot:
        return cmd_check_robot(args)
    json_stdout = args.json == "-"
    out: TextIO = sys.stderr if json_stdout else sys.stdout
    checked = check_path(args.config, args.set or ())
    print(f"tetraj {__version__}: {args.config}", file=out)
    lines = report.check_lines(checked)
    for line in lines:
        print(line, file=out)
    doc = dict(checked, version=__version__, config_file=str(args.config))
    if args.json:
        if json_stdout:
            print(json.dumps(to_jsonable(doc), indent=2, allow_nan=False))
        else:
            write_json(doc, args.json)
    ok = bool(checked["tangent_continuous"] and checked["reachable"])
    if not ok:
        verdict = next(
            x for x in lines if x.startswith(("NOT TANGENT-CONTINUOUS", "UNREACHABLE", "JOINT LIMIT"))
        )
        if out is not sys.stderr:
            print(verdict, file=sys.stderr)
        return EXIT_USER_ERROR
    return EXIT_OK


def add_check(sub: Any) -> argparse.ArgumentParser:
    chk = sub.add_parser("check", help="check the path: segments, tangent continuity, reachability")
    chk.add_argument("config", metavar="CONFIG", help="TOML configuration file")
    chk.add_argument("--json", default=None, metavar="FILE", help="write the report as JSON ('-': stdout)")
    add_robot_args(chk)
    chk.set_defaults(func=cmd_check)
    return chk
