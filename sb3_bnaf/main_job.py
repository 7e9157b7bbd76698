"""``make train``: GB-BNAF on the Van der Pol problem through the RL Zoo, then the gap to the optimum.

It runs ``python -m sb3_bnaf.train`` (the Zoo's ``train``) with the project's default
hyperparameters for ``gb_bnaf`` on ``sb3_bnaf/VanDerPol-v0`` except the budget: the paper's 1000
episodes take about ten minutes of a free core, so the job trains :data:`EPISODES` episodes
(about four minutes on two shared cores), with the noise decaying over them, evaluating one
greedy episode every :data:`EVAL_EVERY_EPISODES` episodes (the log shows the gap to J*). Then

* it prints the greedy (deterministic) return, the optimal value J* and the gap J* - return of
  the final agent and of the Zoo's ``best_model.zip`` (the agent at its best evaluation: GB-BNAF's
  greedy return still swings from one evaluation to the next at this budget);
* it writes both greedy trajectories beside the optimal one to ``logs/gb_bnaf_vdp_trajectory.png``.

The equivalent commands::

    python -m sb3_bnaf.train --algo gb_bnaf --env sb3_bnaf/VanDerPol-v0 -n 33000 -P --seed 0 \\
        --num-threads 1 --eval-freq 1100 --eval-episodes 1 -params noise_decay_episodes:300
    python -m sb3_bnaf.enjoy --algo gb_bnaf --env sb3_bnaf/VanDerPol-v0 -f logs -n 110 [--load-best]
    python -m sb3_bnaf.plot_trajectory --algo gb_bnaf --env sb3_bnaf/VanDerPol-v0 -f logs \\
        -o logs/gb_bnaf_vdp_trajectory.png [--load-best]
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from collections.abc import Sequence
from pathlib import Path

import numpy as np
from huggingface_sb3 import EnvironmentName
from rl_zoo3.utils import get_latest_run_id

from sb3_bnaf.common.evaluation import largest_step, total_variation
from sb3_bnaf.plot_trajectory import agent_rollout, optimal_reference, plot_rollouts
from sb3_bnaf.train import main as train_main
from sb3_bnaf.zoo import episode_length
from sb3_bnaf.zoo.config import file_entries, hyperparams_folder

__all__ = ["ALGO", "ENV_ID", "EPISODES", "improved_preset", "main"]

ALGO = "gb_bnaf"
ENV_ID = "sb3_bnaf/VanDerPol-v0"
#: Training episodes: about four minutes on two shared cores (GB-BNAF runs 150-250 steps/s there).
EPISODES = 300
#: Evaluate (one greedy episode: the problem is deterministic) every this many episodes; the Zoo
#: keeps the best evaluated agent as best_model.zip, reported beside the final one.
EVAL_EVERY_EPISODES = 10


def improved_preset(algo: str = ALGO, env_id: str = ENV_ID) -> Path | None:
    """``hyperparams/improved/<algo>.yml`` where it has an entry for ``env_id``, else None.

    A preset is written there only where the choice on seeds 0-4 found it better than the authors'
    settings (issue #17, docs/benchmark/IMPROVED.md), so the job uses it where there is one.
    """
    path = hyperparams_folder() / "improved" / f"{algo}.yml"
    return path if path.is_file() and env_id in file_entries(path) else None


def settings_line(preset: Path | None, algo: str = ALGO, env_id: str = ENV_ID) -> str:
    """Which settings the job trains with, in words."""
    if preset is not None:
        return f"Settings: the improved preset {preset.parent.name}/{preset.name} (issue #17; docs/benchmark/IMPROVED.md)"
    return (
        f"Settings: the authors' (hyperparams/{algo}.yml); hyperparams/improved/ has no preset of {algo} for {env_id} "
        "(docs/benchmark/IMPROVED.md)"
    )


def zoo_arguments(episodes: int, seed: int, folder: str, preset: Path | None = None) -> list[str]:
    """The ``python -m sb3_bnaf.train`` arguments of the job (``--conf-file preset`` where one is given)."""
    k = episode_length(ENV_ID)
    assert k is not None
    conf = [] if preset is None else ["--conf-file", str(preset)]
    return [*conf,
        "--algo", ALGO,
        "--env", ENV_ID,
        "-n", str(episodes * k),
        "-P",
        "--seed", str(seed),
        "-f", folder,
        # One torch thread: with the default (one per core) the small networks run many times
        # slower on a shared two-core machine, because the threads wait for each other.
        "--num-threads", "1",
        "--eval-freq", str(EVAL_EVERY_EPISODES * k),
        "--eval-episodes", "1",
        # Quiet SB3 logger tables: the progress bar and the evaluations (with the gap) remain.
        "--verbose", "0",
        # The default noise decays over the paper's 1000 episodes; decay over this run instead,
        # so that the last episodes explore as little as the paper's do.
        "-params", f"noise_decay_episodes:{episodes}",
    ]  # fmt: skip


def main(argv: Sequence[str] | None = None) -> int:
    """Train, roll out greedily, print return / J* / gap, plot. Returns 0."""
    parser = argparse.ArgumentParser(prog="python -m sb3_bnaf.main_job", description=__doc__.split("\n\n")[0])
    parser.add_argument("--episodes", type=int, default=EPISODES, help=f"training episodes (default {EPISODES})")
    parser.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    parser.add_argument("-f", "--log-folder", default="logs", help="the Zoo's log folder (default logs)")
    parser.add_argument(
        "-o", "--output", default=None, help="trajectory PNG (default <log folder>/gb_bnaf_vdp_trajectory.png)"
    )
    args = parser.parse_args(argv)
    output = args.output or os.path.join(args.log_folder, "gb_bnaf_vdp_trajectory.png")

    preset = improved_preset()
    zoo_args = zoo_arguments(args.episodes, args.seed, args.log_folder, preset)
    print(settings_line(preset), flush=True)
    print("python -m sb3_bnaf.train " + " ".join(zoo_args), flush=True)
    start = time.perf_counter()
    train_main(zoo_args)
    train_time = time.perf_counter() - start

    exp_id = get_latest_run_id(os.path.join(args.log_folder, ALGO), EnvironmentName(ENV_ID))
    final, env_kwargs, log_path = agent_rollout(ALGO, ENV_ID, args.log_folder, exp_id)
    rollouts = {"final model": final}
    if os.path.isfile(os.path.join(log_path, "best_model.zip")):
        # The Zoo's best_model.zip: the agent at the evaluation with the best greedy return.
        rollouts["best evaluated"] = agent_rollout(ALGO, ENV_ID, args.log_folder, exp_id, load_best=True)[0]
    reference, solution = optimal_reference(ENV_ID, env_kwargs)
    plot_rollouts(ENV_ID, rollouts, output, env_kwargs, reference=(reference, solution))

    print()
    print(f"GB-BNAF on {ENV_ID}: {args.episodes} episodes in {train_time:.0f} s (seed {args.seed}); J* = {reference:.5f}")
    print(f"  {settings_line(preset)}")

    def chatter(controls: np.ndarray) -> str:
        # How much the control chatters (issue #17): the optimal one changes smoothly.
        return f"total variation {total_variation(controls):7.3f}, largest step {largest_step(controls):.3f}"

    for label, rollout in rollouts.items():
        print(
            f"  {label:<15} greedy return {rollout.value:9.5f}   gap J* - return {reference - rollout.value:8.5f}   "
            f"control: {chatter(rollout.controls)}"
        )
    if solution is not None:
        print(f"  {'optimal':<15} return {solution.value:16.5f}   {'':26s}   control: {chatter(solution.controls)}")
    print(f"  trajectories    {output}")
    print(f"  log folder      {log_path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
