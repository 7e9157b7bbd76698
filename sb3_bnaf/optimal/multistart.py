"""The global stage of :func:`~sb3_bnaf.optimal.solve` for n >= 3: many structured open-loop starts.

Constant, bang-bang with one or two switches, random piecewise-constant and smooth sequences,
evaluated in one batched numpy computation; the best distinct ones are then refined.
"""

from __future__ import annotations

import itertools
import sys
from collections.abc import Sequence

import numpy as np
from tqdm.auto import tqdm

from sb3_bnaf.optimal.discretised import Discretised

__all__ = ["distinct_best", "multistart_stage", "structured_starts"]


def structured_starts(disc: Discretised, count: int, rng: np.random.Generator) -> np.ndarray:
    """``count`` open-loop starts ``(count, k, m)`` of simple shapes.

    Optimal controls of these problems are typically bang-bang-like arcs joined by smooth
    pieces, so the starts cover: every constant on a level grid, one switch between two levels
    at a grid of times, two switches, random piecewise-constant sequences and random smooth ones.
    """
    k, m, low, high = disc.k, disc.m, disc.low, disc.high
    levels = np.linspace(low, high, 9)  # (9, m)
    level_set = np.array(list(itertools.product(*[levels[:, j] for j in range(m)])))  # (9^m, m)
    switch_steps = np.unique(np.linspace(1, k - 1, 15).round().astype(int))
    starts: list[np.ndarray] = [np.broadcast_to(v, (k, m)) for v in level_set]

    def pieces(values: Sequence[np.ndarray], cuts: Sequence[int]) -> np.ndarray:
        out = np.empty((k, m))
        edges = [0, *cuts, k]
        for v, a, b in zip(values, edges[:-1], edges[1:]):
            out[a:b] = v
        return out

    one_switch = [(a, b, s) for a in range(len(level_set)) for b in range(len(level_set)) if a != b for s in switch_steps]
    quota = max(0, count // 3 - len(starts))
    if len(one_switch) > quota:
        one_switch = [one_switch[i] for i in rng.choice(len(one_switch), quota, replace=False)]
    starts += [pieces([level_set[a], level_set[b]], [s]) for a, b, s in one_switch]
    two_switch_count = max(0, (2 * count) // 3 - len(starts)) if len(switch_steps) >= 2 else 0
    for _ in range(two_switch_count):
        a, b, c = rng.integers(len(level_set), size=3)
        s1, s2 = np.sort(rng.choice(switch_steps, 2, replace=False))
        starts.append(pieces([level_set[a], level_set[b], level_set[c]], [s1, s2]))
    remaining = count - len(starts)
    tau = (np.arange(k) + 0.5) / k
    for j in range(max(0, remaining)):
        if j % 2 == 0:  # random piecewise constant with 3-6 pieces, values anywhere in the box
            cuts = np.sort(rng.choice(np.arange(1, k), min(int(rng.integers(2, 6)), k - 1), replace=False))
            values = rng.uniform(low, high, size=(len(cuts) + 1, m))
            starts.append(pieces(list(values), list(cuts)))
        else:  # random smooth: a few cosine modes around a random level, clipped to the box
            center = rng.uniform(low, high, size=m)
            modes = rng.normal(size=(4, m)) * (high - low) / (2 * np.arange(1, 5))[:, None]
            phases = rng.uniform(0, 2 * np.pi, size=(4, m))
            angles = np.pi * np.arange(1, 5)[None, :, None] * tau[:, None, None] + phases[None]  # (k, 4, m)
            wave = np.sum(modes[None] * np.cos(angles), axis=1)
            starts.append(np.clip(center + wave, low, high))
    return np.stack(starts[:count]).astype(np.float64)


def distinct_best(starts: np.ndarray, returns: np.ndarray, count: int, scale: np.ndarray) -> list[np.ndarray]:
    """The best ``count`` starts, skipping near-duplicates of better ones (they share a basin)."""
    chosen: list[np.ndarray] = []
    for index in np.argsort(-returns):
        if not np.isfinite(returns[index]) or len(chosen) >= count:
            break
        candidate = starts[index]
        if all(np.sqrt(np.mean(((candidate - c) / scale) ** 2)) > 0.05 for c in chosen):
            chosen.append(candidate)
    return chosen


def multistart_stage(
    disc: Discretised, count: int, rng: np.random.Generator, verbose: bool, chunk: int = 2048
) -> tuple[np.ndarray, np.ndarray]:
    """Structured starts and their (batched) returns."""
    starts = structured_starts(disc, count, rng)
    returns = np.empty(len(starts))
    for a in tqdm(range(0, len(starts), chunk), desc="starts", disable=not verbose, leave=False, file=sys.stderr):
        returns[a : a + chunk], _ = disc.batch_returns(starts[a : a + chunk])
    return starts, returns
