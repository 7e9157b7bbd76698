"""What the A/B scripts of one update share: a trained Pendulum model and alternating timings.

Used by the A/B scripts of this folder and by ``update_flops.py --time`` (run them as scripts: this module
is imported from their folder).
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable

import torch as th

from sb3_bnaf import DecayingOrnsteinUhlenbeckNoise
from sb3_bnaf.naf.naf import NAF


def trained_pendulum_model(algo: type[NAF], steps: int = 1000) -> NAF:
    """``algo`` with ``torch_compile=True`` on ``sb3_bnaf/Pendulum-v0`` (seed 0, one torch thread), after ``steps`` steps."""
    th.set_num_threads(1)
    model = algo(
        "MlpPolicy",
        "sb3_bnaf/Pendulum-v0",
        action_noise=DecayingOrnsteinUhlenbeckNoise(action_dim=1),
        seed=0,
        torch_compile=True,
    )
    return model.learn(steps)


def alternating_microseconds(variants: dict[str, Callable[[], None]], updates: int, repeats: int) -> dict[str, list[float]]:
    """Microseconds per call of each variant, ``repeats`` times, alternating (A B A B ...) after a warm-up."""

    def microseconds(update: Callable[[], None]) -> float:
        for _ in range(20):
            update()
        start = time.perf_counter()
        for _ in range(updates):
            update()
        return (time.perf_counter() - start) / updates * 1e6

    timings: dict[str, list[float]] = {name: [] for name in variants}
    for _ in range(repeats):
        for name, update in variants.items():
            timings[name].append(microseconds(update))
    return timings


def print_medians(timings: dict[str, list[float]], unit: str) -> None:
    for name, values in timings.items():
        print(f"{name}: median {statistics.median(values):.0f} us per {unit}  {[round(v) for v in values]}")
