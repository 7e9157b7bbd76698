"""The issue's targets with the best settings measured so far, per algorithm and problem.

    python benchmarks/best_settings.py [--experiments benchmarks/results/tuning/experiments.yml] \
        [--out docs/benchmark/BEST.md]

The paper benchmark (``RESULTS.md``) holds the authors' settings fixed. This report asks the
other question: with the best settings any recorded 1000-episode experiment found, where does
each algorithm stand? For every (algorithm, problem) it takes, among the experiments listed in
``experiments.yml`` that finished all of seeds 0-4 there, the one with the best median final
greedy return, and then fills the same targets table as ``RESULTS.md`` from those choices.

The choice is made on the same five seeds that it reports, so these medians are optimistic
(a selection over a handful of settings); the seed-by-seed tables are in ``TUNING.md``. On a tie
the experiment listed first wins (``paper.csv``, the authors' settings, is listed first).
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from sb3_bnaf.benchmark import (
    PAPER_ALGOS,
    PAPER_ENVS,
    TARGETS_HEADER,
    evaluations_by_run,
    read_rows,
    run_late_median,
    target_lines,
)
from sb3_bnaf.optimal import reference_value

SEEDS = (0, 1, 2, 3, 4)
EPISODES = 1000
DEFAULT_EXPERIMENTS = Path("benchmarks/results/tuning/experiments.yml")
DEFAULT_OUT = Path("docs/benchmark/BEST.md")


def complete_runs(csv_path: Path) -> dict[tuple[str, str], dict[int, list[tuple[int, float]]]]:
    """(algo, env) -> seed -> evaluations up to :data:`EPISODES`, where every seed of :data:`SEEDS` got there."""
    if not csv_path.is_file():
        raise FileNotFoundError(f"experiment CSV {csv_path} does not exist (listed in the experiments file)")
    by_pair: dict[tuple[str, str], dict[int, list[tuple[int, float]]]] = {}
    for (algo, env, seed), evaluations in evaluations_by_run(read_rows(csv_path)).items():
        until = [(episode, value) for episode, value in evaluations if episode <= EPISODES]
        if seed in SEEDS and until and until[-1][0] == EPISODES:  # a longer run counts at episode EPISODES
            by_pair.setdefault((algo, env), {})[seed] = until
    return {pair: runs for pair, runs in by_pair.items() if set(runs) == set(SEEDS)}


def best_choices(experiments: dict[str, dict[str, Any]], folder: Path) -> dict[tuple[str, str], dict[str, Any]]:
    """(algo, env) -> the experiment with the best median final return there, with its numbers."""
    choices: dict[tuple[str, str], dict[str, Any]] = {}
    for name, about in experiments.items():
        for pair, runs in complete_runs(folder / about.get("path", name)).items():
            finals = [runs[seed][-1][1] for seed in SEEDS]
            candidate = {
                "experiment": name,
                "settings": about["settings"],
                "doc": about["doc"],
                "finals": finals,
                "median": float(np.median(finals)),
                "late": float(np.median([run_late_median(runs[seed]) for seed in SEEDS])),
            }
            if pair not in choices or candidate["median"] > choices[pair]["median"]:
                choices[pair] = candidate
    return choices


def report(experiments_file: Path) -> str:
    """The markdown page: the chosen experiment per algorithm and problem, then the targets table."""
    experiments = yaml.safe_load(experiments_file.read_text())
    choices = best_choices(experiments, experiments_file.parent)
    lines = [
        "# The targets with the best settings measured so far",
        "",
        f"Made by `python benchmarks/best_settings.py` from the experiments listed in `{experiments_file}`.",
        f"Per algorithm and problem: of the experiments that finished seeds {SEEDS[0]}-{SEEDS[-1]} at episode "
        f"{EPISODES}, the one with the best median final greedy return. The choice is made on the same seeds it "
        "reports, so the medians are optimistic; [RESULTS.md](RESULTS.md) is the benchmark with the authors' "
        "settings throughout.",
        "",
        "| problem | algorithm | settings | median final return | [min, max] | gap to J* | late median | where |",
        "|---|---|---|---|---|---|---|---|",
    ]
    targets = ["", "## Against the targets", "", *TARGETS_HEADER]
    for env_id in PAPER_ENVS:
        optimum = reference_value(env_id)
        finals: dict[tuple[str, str], tuple[int, list[float]]] = {}
        for algo in PAPER_ALGOS:
            choice = choices.get((algo, env_id))
            if choice is None:
                continue
            finals[env_id, algo] = (EPISODES, choice["finals"])
            lines.append(
                f"| {env_id} | {algo} | {choice['settings']} | {choice['median']:.4f} | "
                f"[{min(choice['finals']):.4f}, {max(choice['finals']):.4f}] | {optimum - choice['median']:.4f} | "
                f"{choice['late']:.4f} | {choice['doc']} |"
            )
        targets.extend(target_lines(env_id, optimum, finals))
    return "\n".join(lines + targets) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--experiments", type=Path, default=DEFAULT_EXPERIMENTS)
    parser.add_argument("--out", type=Path, default=DEFAULT_OUT)
    args = parser.parse_args()
    text = report(args.experiments)
    args.out.write_text(text)
    print(text, end="")


if __name__ == "__main__":
    main()
