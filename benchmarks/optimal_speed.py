"""Time :func:`sb3_bnaf.optimal.solve` on the four paper problems at default settings.

Usage::

    python benchmarks/optimal_speed.py [--output benchmarks/results/optimal_speed.txt]

Prints one row per problem (J*, the value in the project notes, the stored reference value and
the seconds the solve took) and the total. The solver is required to finish all four in under
120 s on a 2-core CPU.
"""

from __future__ import annotations

import argparse
import datetime
import os
import platform
import time
from pathlib import Path

import torch as th

from sb3_bnaf.optimal import NOTES_VALUES, reference_value, solve


def machine_description() -> str:
    """The CPU (model and cores) and the library versions the timings are for."""
    model = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as cpuinfo:
            model = next(line.split(":", 1)[1].strip() for line in cpuinfo if line.startswith("model name"))
    except (OSError, StopIteration):
        pass
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    versions = f"torch {th.__version__} ({th.get_num_threads()} threads), Python {platform.python_version()}"
    return f"{model}, {cores} cores available, {versions}"


def run() -> list[str]:
    """Solve each problem once and return the report's lines."""
    lines = [
        f"sb3_bnaf.optimal.solve() at default settings, {datetime.datetime.now().isoformat(timespec='seconds')}",
        f"machine: {machine_description()}",
        "",
        f"{'problem':<28} {'J* (solve)':>12} {'notes':>10} {'stored':>12} {'seconds':>8}",
    ]
    total = 0.0
    for env_id, notes in NOTES_VALUES.items():
        start = time.perf_counter()
        solution = solve(env_id)
        seconds = time.perf_counter() - start
        total += seconds
        lines.append(f"{env_id:<28} {solution.value:>12.6f} {notes:>10.5f} {reference_value(env_id):>12.6f} {seconds:>8.1f}")
        print(lines[-1], flush=True)
    lines.append(f"{'total':<28} {'':>12} {'':>10} {'':>12} {total:>8.1f}")
    return lines


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--output", type=Path, default=None, help="also write the report to this file")
    args = parser.parse_args()
    lines = run()
    print("\n".join(lines))
    if args.output is not None:
        args.output.parent.mkdir(parents=True, exist_ok=True)
        args.output.write_text("\n".join(lines) + "\n", encoding="utf-8")


if __name__ == "__main__":
    main()
