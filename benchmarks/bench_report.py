"""What ``--report`` adds to ``analyze`` on ../shared/data/pig-flatfoot (issue 20: <= 1.5 s).

Times, in this one process and on the same file, ``inducedgait analyze walk.c3d`` (both legs,
the default; the tables written) against the same command with ``--report``, alternating,
median of 5 runs each after one warm-up of each (which imports matplotlib), and prints the
difference; then the one-leg form (``--side right``) the same way. One BLAS thread. The report
draws its figures in up to 4 processes (as many as the CPUs this process may use): besides the
wall-clock time it prints the CPU time of this process and of its workers, which tells, on a
machine that other jobs load, what the report costs without waiting for a core.

    python benchmarks/bench_report.py
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import contextlib
import io
import resource
import statistics
import tempfile
import time
from pathlib import Path

from inducedgait.cli import main

TRIAL = Path(__file__).resolve().parents[2] / "shared" / "data" / "pig-flatfoot" / "walk.c3d"
REPEATS = 5


def _cpu() -> float:
    """CPU seconds of this process and of its reaped children (the report's workers)."""
    own, children = (
        resource.getrusage(who) for who in (resource.RUSAGE_SELF, resource.RUSAGE_CHILDREN)
    )
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def _run(arguments: list[str]) -> tuple[float, float]:
    """Wall-clock and CPU seconds of one ``analyze`` with ``arguments``."""
    with tempfile.TemporaryDirectory() as folder, contextlib.redirect_stdout(io.StringIO()):
        start, cpu = time.perf_counter(), _cpu()
        status = main(["analyze", str(TRIAL), *arguments, "--out", folder])
        elapsed, cpu = time.perf_counter() - start, _cpu() - cpu
    if status != 0:
        raise SystemExit(f"analyze {' '.join(arguments)} exited with {status}")
    return elapsed, cpu


def measure(extra: list[str]) -> tuple[tuple[float, float], tuple[float, float]]:
    """Median (wall, CPU) seconds of ``analyze`` and of ``analyze --report``, run in turns."""
    _run(extra)
    _run([*extra, "--report"])
    plain, report = [], []
    for _ in range(REPEATS):
        plain.append(_run(extra))
        report.append(_run([*extra, "--report"]))
    return tuple(
        (statistics.median(t[0] for t in runs), statistics.median(t[1] for t in runs))
        for runs in (plain, report)
    )


if __name__ == "__main__":
    print(
        f"{TRIAL.name}, median of {REPEATS}, {os.cpu_count()} CPUs, load average "
        + " ".join(f"{load:.1f}" for load in os.getloadavg())
    )
    for label, extra in (
        ("both legs (default)", []),
        ("one leg (--side right)", ["--side", "right"]),
    ):
        (plain, plain_cpu), (report, report_cpu) = measure(extra)
        print(
            f"{label:24s} analyze {plain:6.2f} s   analyze --report {report:6.2f} s   "
            f"the report adds {report - plain:5.2f} s (CPU {report_cpu - plain_cpu:5.2f} s)"
        )
