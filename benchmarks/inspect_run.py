"""Where a trained agent's greedy action sits: inside the action box, or saturated at its bounds.

    python benchmarks/inspect_run.py benchmarks/runs/bnaf/sb3_bnaf-Pendulum-v0_seed0 [more run dirs]

For each run directory of ``python -m sb3_bnaf.benchmark`` (its ``model.zip``), plays the greedy
episode and prints: the return, the fraction of steps whose greedy action is within 1 % of the
box's half-range of a bound, and how far the centre mu~ lies outside the box (in half-ranges;
for NAF the centre is the greedy action and never leaves it).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import gymnasium as gym
import numpy as np
import torch as th

import sb3_bnaf  # noqa: F401  (registers the environments)
from sb3_bnaf.zoo import ALGO_CLASSES


def inspect(run_dir: Path) -> dict[str, float]:
    algo, name = run_dir.parent.name, run_dir.name
    env_id = "sb3_bnaf/" + name.split("_seed")[0].split("-", 1)[1]
    model = ALGO_CLASSES[algo].load(run_dir / "model.zip", device="cpu")
    env = gym.make(env_id)
    low, high = env.action_space.low, env.action_space.high
    centre, half = (low + high) / 2, (high - low) / 2
    obs, _ = env.reset()
    total, done, saturated, outside = 0.0, False, [], []
    while not done:
        parts = model.policy.parts(th.as_tensor(obs[None], dtype=th.float32))
        greedy, mu_tilde = parts.greedy[0].detach().numpy(), parts.centre[0].detach().numpy()
        saturated.append(bool(np.any(np.minimum(greedy - low, high - greedy) < 0.01 * half)))
        outside.append(float(np.max(np.abs(mu_tilde - centre) / half)))
        obs, reward, terminated, truncated, _ = env.step(greedy)
        total += float(reward)
        done = terminated or truncated
    meta = json.loads((run_dir / "checkpoint.json").read_text())
    return dict(
        episode=meta["episode"],
        greedy_return=total,
        saturated_fraction=float(np.mean(saturated)),
        centre_max_half_ranges=float(np.max(outside)),
        centre_median_half_ranges=float(np.median(outside)),
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("runs", nargs="+", type=Path)
    args = parser.parse_args()
    print("| run | episode | greedy return | steps saturated | max abs(mu~ - c)/s | median abs(mu~ - c)/s |")
    print("|---|---|---|---|---|---|")
    for run_dir in args.runs:
        r = inspect(run_dir)
        print(
            f"| {run_dir.parent.name}/{run_dir.name} | {r['episode']} | {r['greedy_return']:.4f} | "
            f"{r['saturated_fraction']:.0%} | {r['centre_max_half_ranges']:.2f} | {r['centre_median_half_ranges']:.2f} |"
        )


if __name__ == "__main__":
    main()
