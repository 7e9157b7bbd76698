"""Seed-by-seed comparison of a tuning experiment's CSV against the paper benchmark's.

    python benchmarks/compare_runs.py benchmarks/results/tuning/noise_0.6.csv \
        [--baseline benchmarks/results/paper.csv] [--env sb3_bnaf/Pendulum-v0] [--episodes 1000]

Both CSVs are ``python -m sb3_bnaf.benchmark`` output. For every (algorithm, problem, seed) that
both have finished (a row at ``--episodes``), prints the final greedy return and, in brackets, the
median of the run's last 10 evaluations, and per algorithm and problem the medians over those
seeds. The TUNING.md tables of section 3 are this script's output.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from sb3_bnaf.benchmark import (
    DEFAULT_CSV,
    LATE_EVALUATIONS,
    PAPER_ALGOS,
    PAPER_ENVS,
    evaluations_by_run,
    read_rows,
    run_late_median,
)


def finished_runs(csv_path: Path, episodes: int) -> dict[tuple[str, str, int], tuple[float, float]]:
    """(algo, env, seed) -> (final greedy return, median of the last 10 evaluations), finished runs only."""
    return {
        key: (evaluations[-1][1], run_late_median(evaluations))
        for key, evaluations in evaluations_by_run(read_rows(csv_path)).items()
        if evaluations[-1][0] == episodes
    }


def cell(final: float, late: float) -> str:
    return f"{final:.3f} ({late:.3f})"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("experiment", type=Path)
    parser.add_argument("--baseline", type=Path, default=DEFAULT_CSV)
    parser.add_argument("--env", default=None, help="only this problem")
    parser.add_argument("--episodes", type=int, default=1000)
    args = parser.parse_args()
    experiment = finished_runs(args.experiment, args.episodes)
    baseline = finished_runs(args.baseline, args.episodes)
    common = sorted(
        (key for key in experiment if key in baseline and (args.env is None or key[1] == args.env)),
        key=lambda key: (PAPER_ENVS.index(key[1]), PAPER_ALGOS.index(key[0]), key[2]),
    )
    if not common:
        parser.error(f"no run finished at episode {args.episodes} in both {args.experiment} and {args.baseline}")
    print(f"Final greedy return (median of the last {LATE_EVALUATIONS} evaluations), episode {args.episodes}.\n")
    print(f"| problem | algorithm | seed | {args.baseline.name} | {args.experiment.name} |")
    print("|---|---|---|---|---|")
    for algo, env, seed in common:
        print(f"| {env} | {algo} | {seed} | {cell(*baseline[algo, env, seed])} | {cell(*experiment[algo, env, seed])} |")
    print(f"\n| problem | algorithm | seeds | median over seeds: {args.baseline.name} | {args.experiment.name} |")
    print("|---|---|---|---|---|")
    for algo, env in dict.fromkeys((algo, env) for algo, env, _ in common):
        keys = [key for key in common if key[:2] == (algo, env)]
        medians = [[float(np.median([runs[key][i] for key in keys])) for i in (0, 1)] for runs in (baseline, experiment)]
        print(f"| {env} | {algo} | {len(keys)} | {cell(*medians[0])} | {cell(*medians[1])} |")


if __name__ == "__main__":
    main()
