"""Environment steps per second for the paper's four problems (one environment, one process).

Measures ``ControlProblemEnv`` directly ("unwrapped") and through ``gymnasium.make`` (with its
order-enforcing and passive-checker wrappers, what SB3 and the RL Zoo step), with zero actions
and with uniformly random actions drawn beforehand (so the generator is not timed). Each cell is
the median of several repeats; resets are included in the timing. Default settings unless told
otherwise: ``dt=0.1``, RK4, 10 sub-steps.

Usage::

    python benchmarks/env_speed.py [--steps 5000] [--repeats 5] [--integrator rk4] [--substeps 10]
"""

from __future__ import annotations

import argparse
import platform
import statistics
import time
from datetime import datetime, timezone

import gymnasium as gym
import numpy as np

import sb3_bnaf  # noqa: F401  (registers the environment ids)
from sb3_bnaf.problems import PAPER_PROBLEMS, ControlProblemEnv


def steps_per_second(env: gym.Env, actions: np.ndarray) -> float:
    """Step ``env`` through ``actions`` (resetting at each episode end) and return steps/s.

    Parameters
    ----------
    env:
        The environment, reset here first.
    actions:
        The actions to take, shape ``(steps, m)``, float32.

    Returns
    -------
    The number of steps divided by the wall-clock time they took.
    """
    env.reset(seed=0)
    step, reset = env.step, env.reset  # bound once: the loop measures the env, not attribute lookups
    start = time.perf_counter()
    for action in actions:
        _, _, terminated, truncated, _ = step(action)
        if terminated or truncated:
            reset()
    return len(actions) / (time.perf_counter() - start)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--steps", type=int, default=5000, help="steps per measurement")
    parser.add_argument("--repeats", type=int, default=5, help="measurements per cell (the median is shown)")
    parser.add_argument("--integrator", default="rk4")
    parser.add_argument("--substeps", type=int, default=10)
    args = parser.parse_args()

    now = datetime.now(timezone.utc)
    print(f"# env_speed: {now:%Y-%m-%d %H:%M} UTC, Python {platform.python_version()}, {platform.machine()}")
    print(f"# {args.steps} steps x {args.repeats} repeats (median), integrator={args.integrator}, substeps={args.substeps}")
    header = f"{'problem':<28} {'unwrapped zero':>15} {'unwrapped rand':>15} {'gym.make zero':>15} {'gym.make rand':>15}"
    print(header)
    print("-" * len(header))
    rng = np.random.default_rng(0)
    for env_id, problem in PAPER_PROBLEMS.items():
        kwargs = dict(integrator=args.integrator, substeps=args.substeps)
        envs = {"unwrapped": ControlProblemEnv(problem, **kwargs), "gym.make": gym.make(env_id, **kwargs)}
        action_sets = {
            "zero": np.zeros((args.steps, problem.m), dtype=np.float32),
            "rand": rng.uniform(problem.low, problem.high, size=(args.steps, problem.m)).astype(np.float32),
        }
        cells = []
        for env in envs.values():
            for actions in action_sets.values():
                steps_per_second(env, actions[: args.steps // 10])  # warm-up
                rates = [steps_per_second(env, actions) for _ in range(args.repeats)]
                cells.append(statistics.median(rates))
        print(f"{env_id:<28} " + " ".join(f"{rate:>15,.0f}" for rate in cells))


if __name__ == "__main__":
    main()
