"""The trajectory export's throughput, side by side in one process: the paper's solution sampled at
``--rate`` (direct mode) into one in-memory table, then written as CSV by ``numpy.savetxt`` (the writer
before issue 30) and by ``_core.csv_text`` (the same text), and as .npz; then the whole streamed export
(``tetraj.export.stream_trajectory``: sampling and writing, block by block) to CSV and .npz, with the
peak RSS it adds.

    python bench/bench_export.py [--rate HZ] [--rounds N] [--json OUT] [--quick]

Timings are printed (and written as JSON), never asserted by tests.
"""

from __future__ import annotations

import argparse
import io
import json
import platform
import resource
import statistics
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
X = (10.498, 8.394, 0.568)


def _machine() -> str:
    """The CPU model (/proc/cpuinfo) and the number of CPUs."""
    import os

    try:
        with open("/proc/cpuinfo", encoding="utf-8") as f:
            model = next(line.split(":", 1)[1].strip() for line in f if line.startswith("model name"))
    except (OSError, StopIteration):
        model = platform.processor() or platform.machine()
    return f"{model}, {os.cpu_count()} CPUs"


def _best(rounds: int, f) -> float:
    """Median CPU time of this process [s] over ``rounds`` calls of f (a shared machine's other jobs do
    not add to it; the wall time also waits for the disk: every file is fsync'ed)."""
    times = []
    for _ in range(rounds):
        t0 = time.process_time()
        f()
        times.append(time.process_time() - t0)
    return statistics.median(times)


def _writers(table, columns, rounds: int, tmp: Path) -> dict:
    """Seconds and bytes of each writer of one in-memory table."""
    import numpy as np
    from tetraj import _core
    from tetraj.export import write_trajectory_blocks

    def savetxt() -> None:
        buf = io.StringIO()
        np.savetxt(buf, table, delimiter=",", fmt="%.12g", header=",".join(columns), comments="")
        (tmp / "a.csv").write_text(buf.getvalue())

    out = {
        "csv_bytes": len(_core.csv_text(table)),
        "savetxt_s": _best(rounds, savetxt),
        "csv_text_s": _best(rounds, lambda: write_trajectory_blocks(tmp / "b.csv", columns, [table])),
        "npz_s": _best(rounds, lambda: write_trajectory_blocks(tmp / "c.npz", columns, [table])),
    }
    out["npz_bytes"] = (tmp / "c.npz").stat().st_size
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rate", type=float, default=20000.0, help="sample rate [Hz] (20 kHz: 210k samples)")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--json", help="write the figures here")
    ap.add_argument("--quick", action="store_true", help="100 Hz, 1 round (a smoke run)")
    args = ap.parse_args(argv)
    rate, rounds = (100.0, 1) if args.quick else (args.rate, args.rounds)

    import tetraj
    from tetraj.export import stream_trajectory, trajectory_columns, trajectory_table

    p = tetraj.load(ROOT / "examples" / "paper.toml")
    columns = trajectory_columns(p.dof)
    doc = {"machine": _machine(), "rate_hz": rate}
    with tempfile.TemporaryDirectory() as d:
        stream_trajectory(p, X, Path(d) / "warm.csv", rate=100.0)  # every module and pool loaded
        rss0 = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
        for fmt in ("csv", "npz"):
            target = Path(d) / f"s.{fmt}"
            doc[f"stream_{fmt}_s"] = _best(rounds, lambda t=target: stream_trajectory(p, X, t, rate=rate))
        doc["stream_added_rss_mb"] = (resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - rss0) / 1024
        t0 = time.process_time()
        table = trajectory_table(p.sample(*X, dt=1.0 / rate, mode="direct"), p.dof)
        doc["sample_s"], doc["samples"] = time.process_time() - t0, len(table)
        doc.update(_writers(table, columns, rounds, Path(d)))
        doc["in_memory_added_rss_mb"] = (resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - rss0) / 1024
    mb = doc["csv_bytes"] / 1e6
    print(
        f"export of the paper's plan at {rate:g} Hz: {doc['samples']} samples, CSV {mb:.1f} MB, "
        f"npz {doc['npz_bytes'] / 1e6:.1f} MB (machine: {doc['machine']})"
    )
    print("  (CPU time of the process)")
    print(f"  direct-mode sampling into memory       {doc['sample_s']:7.2f} s")
    for key, label in (
        ("savetxt_s", "CSV, numpy.savetxt (before)"),
        ("csv_text_s", "CSV, _core.csv_text (now)"),
        ("npz_s", ".npz"),
    ):
        print(f"  write the table: {label:24s}{doc[key]:7.3f} s  {mb / doc[key]:7.1f} MB/s of CSV")
    print(f"  csv_text / savetxt: {doc['savetxt_s'] / doc['csv_text_s']:.1f}x faster")
    print(
        f"  streamed export (sampling + writing): CSV {doc['stream_csv_s']:.2f} s, "
        f"npz {doc['stream_npz_s']:.2f} s;"
        f" peak RSS added {doc['stream_added_rss_mb']:.1f} MB (in memory, then written: "
        f"{doc['in_memory_added_rss_mb']:.1f} MB)"
    )
    if args.json:
        Path(args.json).write_text(json.dumps(doc, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
