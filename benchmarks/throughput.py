"""Training throughput of NAF, BNAF, RB-BNAF, GB-BNAF against SB3's DDPG (issue: twice as fast).

Every algorithm gets the same work: 256-128 ReLU networks, batch 128, one gradient step per
environment step from the moment the buffer holds one batch, on ``sb3_bnaf/Pendulum-v0``. The runs
alternate (A B C D E A B C D E ...) so that a change in the machine's load hits all of them alike,
and the ratio to DDPG is taken between medians of the same run. Each run also times its ``train()``
calls (the gradient steps); the rest of a step (acting, the environment, the buffer) is the same work for
every algorithm, so the table gives the ratio of the gradient steps alone beside the whole one's.

    python benchmarks/throughput.py [--steps 3000] [--repeats 3] [--n-envs 1] [--threads N] [--compile]

``--no-flush`` trains them without the subnormal flush of ``train()`` (an A/B of that change).
``--compile`` trains the NAF family with ``torch_compile=True`` (DDPG stays SB3's own); the
one-time compilation happens in the untimed warm-up.

Also reports the memory of a 1M-transition replay buffer (its arrays, and the process RSS growth).
"""

from __future__ import annotations

import argparse
import contextlib
import gc
import platform
import resource
import statistics
import time
from typing import Any
from unittest import mock

import numpy as np
import torch as th
from stable_baselines3 import DDPG, TD3
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.noise import OrnsteinUhlenbeckActionNoise

import sb3_bnaf
from sb3_bnaf import BNAF, GBBNAF, NAF, RBBNAF, DecayingOrnsteinUhlenbeckNoise

ENV_ID = "sb3_bnaf/Pendulum-v0"
ALGOS = {"naf": NAF, "bnaf": BNAF, "rb_bnaf": RBBNAF, "gb_bnaf": GBBNAF, "ddpg": DDPG}


def build(name: str, n_envs: int, buffer_size: int = 100_000, torch_compile: bool = False):
    env = make_vec_env(ENV_ID, n_envs=n_envs)
    common = dict(
        learning_rate=1e-3,
        batch_size=128,
        tau=0.01,
        gamma=1.0,
        learning_starts=128,
        train_freq=1,
        gradient_steps=1,
        buffer_size=buffer_size,
        seed=0,
        device="cpu",
    )
    if name in ("ddpg", "td3"):
        # TD3 (not in the default --algos) with DDPG's settings and noise, as issue #17's peer runs.
        noise = OrnsteinUhlenbeckActionNoise(np.zeros(1), 0.3 * np.ones(1))
        peer = DDPG if name == "ddpg" else TD3
        return peer("MlpPolicy", env, action_noise=noise, policy_kwargs=dict(net_arch=[256, 128]), **common)
    noise = DecayingOrnsteinUhlenbeckNoise(action_dim=1, decay_episodes=1000)
    return ALGOS[name](
        "MlpPolicy", env, action_noise=noise, torch_compile=torch_compile, policy_kwargs=dict(net_arch=[256, 128]), **common
    )


def steps_per_second(name: str, steps: int, n_envs: int, torch_compile: bool = False) -> tuple[float, float]:
    """(environment steps a second, the share of the timed wall clock spent in ``train()``: the gradient steps)."""
    model = build(name, n_envs, torch_compile=torch_compile)
    model.learn(256)  # warm-up: fills one batch and runs the first updates (not timed)
    in_train = [0.0]
    train = model.train

    def timed_train(*args: Any, **kwargs: Any) -> None:
        # The rest of an environment step (acting, the environment, the buffer) is the same work for every
        # algorithm; the split shows how much of the ratio the gradient step alone would give.
        started = time.perf_counter()
        train(*args, **kwargs)
        in_train[0] += time.perf_counter() - started

    model.train = timed_train
    start = time.perf_counter()
    model.learn(steps, reset_num_timesteps=False)
    elapsed = time.perf_counter() - start
    return steps / elapsed, in_train[0] / elapsed


def buffer_memory() -> tuple[float, float]:
    """(MB held by the arrays of a 1M-transition buffer, MB of RSS growth after filling it)."""
    gc.collect()
    rss_before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    model = build("bnaf", 1, buffer_size=1_000_000)
    buffer = model.replay_buffer
    arrays = [buffer.observations, buffer.next_observations, buffer.actions, buffer.rewards, buffer.dones, buffer.timeouts]
    for array in arrays:
        if array is not None:
            array.fill(0)  # touch every page, so that the RSS counts it
    rss_after = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    return sum(a.nbytes for a in arrays if a is not None) / 2**20, rss_after - rss_before


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--steps", type=int, default=3000)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--n-envs", type=int, default=1)
    parser.add_argument("--threads", type=int, default=None, help="torch threads (default: torch's own choice)")
    parser.add_argument("--algos", default=",".join(ALGOS))
    parser.add_argument("--compile", action="store_true", help="torch_compile=True for the NAF family")
    parser.add_argument("--no-flush", action="store_true", help="train as plain IEEE (no subnormal flush), for an A/B")
    parser.add_argument("--no-memory", action="store_true")
    args = parser.parse_args()
    if args.threads:
        th.set_num_threads(args.threads)
    if args.no_flush:
        mock.patch("sb3_bnaf.naf.naf.flush_denormals", contextlib.nullcontext).start()
    names = args.algos.split(",")
    print(
        f"# sb3-bnaf {sb3_bnaf.__version__}, torch {th.__version__}, {platform.processor() or platform.machine()}, "
        f"{th.get_num_threads()} torch threads, n_envs={args.n_envs}, {args.steps} steps x {args.repeats} repeats, "
        f"torch_compile={args.compile}, subnormals {'kept' if args.no_flush else 'flushed'} in train()"
    )
    results: dict[str, list[float]] = {name: [] for name in names}
    train_ms: dict[str, list[float]] = {name: [] for name in names}  # ms of train() per environment step
    for repeat in range(args.repeats):
        for name in names:  # alternate the algorithms within every repeat
            rate, train_share = steps_per_second(name, args.steps, args.n_envs, args.compile)
            results[name].append(rate)
            train_ms[name].append(1e3 * train_share / rate)
            print(
                f"  repeat {repeat} {name:8s} {rate:7.1f} steps/s, {1e3 / rate:.3f} ms a step, "
                f"{train_ms[name][-1]:.3f} ms of it in train()",
                flush=True,
            )
    medians = {name: statistics.median(values) for name, values in results.items()}
    train_medians = {name: statistics.median(values) for name, values in train_ms.items()}
    print("\n| algorithm | median steps/s | ratio to DDPG | median ms in train() a step | train() ratio to DDPG |")
    print("|---|---|---|---|---|")
    for name in names:
        ratio = medians[name] / medians["ddpg"] if "ddpg" in medians else float("nan")
        train_ratio = train_medians["ddpg"] / train_medians[name] if "ddpg" in train_medians else float("nan")
        print(f"| {name} | {medians[name]:.0f} | {ratio:.2f} | {train_medians[name]:.3f} | {train_ratio:.2f} |")
    if not args.no_memory:
        arrays_mb, rss_mb = buffer_memory()
        print(f"\n1M-transition replay buffer ({ENV_ID}): arrays {arrays_mb:.1f} MiB, RSS growth {rss_mb:.1f} MiB")


if __name__ == "__main__":
    main()
