"""``flexdyn report`` on every embedded vehicle, against its goal of 10 s (issue 30).

An absolute time, not a peer's (no other program writes this report): the command as a
user runs it, ``python -m flexdyn report --out DIR --json`` in a fresh process (its
imports, the vehicle files, its default workers: one per core, up to 2, the command's
own process one of them), the median of 3 runs. Beside the wall time: the CPU time of
the command and of its worker (user + system of the finished children), the core count
and the load average before and after each run, so that a loaded machine is seen as
such; ``CPU / processes`` is the wall the run could reach with the work shared evenly
(the goal needs it under 10 s). The ratio printed is ``10 s / wall``: 1 or more meets
the goal.

    python benchmarks/bench_report.py [--runs 3]
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from _common import Row

GOAL_S = 10.0


def run_report(out: Path) -> tuple[dict[str, Any], float, float]:
    """One ``flexdyn report --json`` in a fresh process: its summary, wall and CPU s."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    w0 = time.perf_counter()
    done = subprocess.run(
        [sys.executable, "-m", "flexdyn", "report", "--out", str(out), "--json"],
        check=True,
        capture_output=True,
        text=True,
    )
    wall = time.perf_counter() - w0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)  # the command and its worker
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return json.loads(done.stdout), wall, cpu


def main(argv: list[str] | None = None) -> list[Row]:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=3, help="runs of the command (the median)")
    args = ap.parse_args(argv or [])
    cores = os.cpu_count() or 1
    workers = min(2, cores)  # the command's default
    runs, loads = [], []
    with tempfile.TemporaryDirectory() as tmp:
        for k in range(args.runs):
            before = os.getloadavg()[0]
            runs.append(run_report(Path(tmp) / f"report{k}"))
            loads.append((before, os.getloadavg()[0]))
    wall = statistics.median(r[1] for r in runs)
    cpu = statistics.median(r[2] for r in runs)
    summary = runs[0][0]
    sections = [s for p in summary["pages"] for s in p["sections"]]
    slowest = sorted(sections, key=lambda s: -s["seconds"])[:3]
    load = ", ".join(f"{a:.1f}-{b:.1f}" for a, b in loads)
    print(
        f"  {len(summary['pages'])} vehicles, {len(sections)} sections, the whole command in a "
        f"fresh process, median of {args.runs}: {wall:.1f} s wall (goal {GOAL_S:g} s; runs "
        + ", ".join(f"{r[1]:.1f}" for r in runs)
        + f"), {cpu:.1f} s CPU (runs "
        + ", ".join(f"{r[2]:.1f}" for r in runs)
        + f"; the command and its worker) in {workers} processes on {cores} cores: at best "
        f"{cpu / workers:.1f} s wall if the CPU were shared evenly; load average before-after "
        f"each run {load}; slowest sections (wall, in their process) "
        + ", ".join(f"{s['analysis']} {s['seconds']:.1f} s" for s in slowest)
    )
    return [
        Row(
            "flexdyn report, every embedded vehicle (wall)",
            f"goal {GOAL_S:g} s",
            wall,
            GOAL_S,
            1.0,
            f"{cpu:.1f} s CPU, {workers} processes on {cores} cores, load {load}",
        )
    ]


if __name__ == "__main__":
    for row in main(sys.argv[1:]):
        print(row.line())
