"""What ``model_selection_every`` costs on the pendulum preset: one scored episode against the training it rides on.

Builds GB-BNAF with the eighth pendulum preset's network (``[256, 128]`` Tanh layers, ``create_graph``,
``keep_best_greedy``), fills its buffer with a short run, then times, in one process, (a) one greedy episode of
the private copy of the environment (what ``ModelEpisodeSelection`` plays every k steps) and (b) one call of
``train()`` with the preset's two gradient steps on a batch of 128 (what every environment step pays). Each is the
median of several repeats. Prints the estimated cost of the option over a 50,000-step run at k = 10 and its ratio
to the updates of that run (the rollouts' own steps are not counted, so the ratio is an upper bound).

Usage::

    python benchmarks/model_selection_cost.py [--repeats 30] [--every 10] [--steps 50000]
"""

from __future__ import annotations

import argparse
import platform
import statistics
import time

import gymnasium as gym
import torch as th
from torch import nn

import sb3_bnaf  # noqa: F401  (registers the environment ids)
from sb3_bnaf import GBBNAF, DecayingOrnsteinUhlenbeckNoise
from sb3_bnaf.common.evaluation import greedy_return

ENV_ID = "sb3_bnaf/Pendulum-v0"


def median_seconds(call, repeats: int) -> float:
    """The median wall time of ``call()`` over ``repeats`` calls."""
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        call()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--repeats", type=int, default=30)
    parser.add_argument("--every", type=int, default=10, help="k of model_selection_every")
    parser.add_argument("--steps", type=int, default=50_000, help="the run's environment steps")
    args = parser.parse_args()
    noise = DecayingOrnsteinUhlenbeckNoise(action_dim=1, greedy_every=5)
    policy_kwargs = dict(net_arch=[256, 128], keep_best_greedy=True, create_graph=True, activation_fn=nn.Tanh)
    model = GBBNAF("MlpPolicy", ENV_ID, action_noise=noise, learning_starts=128, gradient_steps=2,
                   hjb_weight=0.3, centre_smoothness=1e-3, policy_kwargs=policy_kwargs, seed=0)  # fmt: skip
    model.learn(500)
    copy = gym.make(ENV_ID)
    # The kept copy is the acting network's architecture: its greedy episode costs what a scored one does.
    episode = median_seconds(lambda: greedy_return(model, copy), args.repeats)
    update = median_seconds(lambda: model.train(gradient_steps=2, batch_size=128), args.repeats)
    scored, option, updates = args.steps // args.every, args.steps // args.every * episode, args.steps * update
    print(f"{platform.processor() or platform.machine()}, torch {th.__version__}, {th.get_num_threads()} thread(s)")
    print(f"one greedy episode of the copy: {episode * 1e3:.1f} ms; one train() of 2 updates: {update * 1e3:.2f} ms")
    print(
        f"a {args.steps}-step run at k = {args.every}: {scored} episodes, {option:.0f} s, against {updates:.0f} s "
        f"of updates ({option / updates:.1%} of them)"
    )


if __name__ == "__main__":
    main()
