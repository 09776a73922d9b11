"""``flexdyn report`` on every embedded vehicle, against its goal of 10 s (issue 30).

An absolute time, not a peer's (no other program writes this report): the wall time of
:func:`flexdyn.app.report.pages.write_report` with its default workers (one per core, up
to 2, this process one of them), the CPU time of this process and of its worker beside
it, the core count and the load average before and after, so that a loaded machine is
seen as such; ``CPU / processes`` is the wall the run could reach with the work shared
evenly (the goal needs it under 10 s). The ratio printed is ``10 s / wall``: 1 or more
meets the goal.

    python benchmarks/bench_report.py
"""

from __future__ import annotations

import os
import resource
import tempfile
import time
from pathlib import Path

from _common import Row

from flexdyn.app.report.pages import write_report

GOAL_S = 10.0


def _cpu() -> float:
    own = resource.getrusage(resource.RUSAGE_SELF)
    kids = resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + kids.ru_utime + kids.ru_stime


def main(argv: list[str] | None = None) -> list[Row]:
    cores = os.cpu_count() or 1
    workers = min(2, cores)  # write_report's default
    before = os.getloadavg()
    with tempfile.TemporaryDirectory() as tmp:
        c0, t0 = _cpu(), time.perf_counter()
        summary = write_report(None, Path(tmp) / "report")
        wall, cpu = time.perf_counter() - t0, _cpu() - c0
    sections = [s for p in summary["pages"] for s in p["sections"]]
    slowest = sorted(sections, key=lambda s: -s["seconds"])[:3]
    load = ", ".join(f"{x:.1f}" for x in before)
    print(
        f"  {len(summary['pages'])} vehicles, {len(sections)} sections: {wall:.1f} s wall "
        f"(goal {GOAL_S:g} s), {cpu:.1f} s CPU (this process and its workers) in {workers} "
        f"processes on {cores} cores: at best {cpu / workers:.1f} s wall if the CPU were "
        f"shared evenly; load average {load} before, "
        + ", ".join(f"{x:.1f}" for x in os.getloadavg())
        + " after; slowest sections (wall) "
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
    for row in main():
        print(row.line())
