"""``tetraj report`` and ``plan --report``: the self-contained report.html of a plan (docs/report.md)."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from .compare import MissingDependencyError
from .config.errors import ConfigError
from .html_report import report_from_result, require_viewer, write_report

__all__ = ["add_report", "check_plan_report", "cmd_report", "write_plan_report"]


def _require_viewer() -> None:
    """Refused before any work when meshcat (``tetraj[report]``) is missing."""
    try:
        require_viewer()
    except MissingDependencyError as e:
        raise ConfigError(str(e)) from None


def check_plan_report(report: bool, out: str | None) -> None:
    """``plan --report`` checked before planning: it needs ``--out`` and the viewer."""
    if not report:
        return
    if not out:
        raise ConfigError("--report: expected --out DIR too (report.html is written there)")
    _require_viewer()


def write_plan_report(problem: Any, doc: dict, out_dir: Path, phases: Any) -> Path:
    """Write ``out_dir/report.html`` of a plan's document; its own phase ``report.html``."""
    path = write_report(problem, doc, out_dir / "report.html")
    phases.lap("report.html")
    return path


def cmd_report(args: argparse.Namespace) -> int:
    """``tetraj report RESULT_JSON``: the self-contained report.html beside it."""
    _require_viewer()
    print(f"Wrote {report_from_result(args.result)}")
    return 0


def add_report(sub: Any) -> argparse.ArgumentParser:
    rep = sub.add_parser("report", help="write DIR/report.html from DIR/result.json of tetraj plan")
    rep.add_argument("result", metavar="RESULT_JSON", help="result.json written by tetraj plan --out DIR")
    rep.set_defaults(func=cmd_report)
    return rep
