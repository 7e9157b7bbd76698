"""J*(z') for many initial states z' at once: one dynamic programme for n <= 2, a solve per state otherwise.

For n <= 2 one value iteration on a grid that holds every state's optimal path gives the value
function at t = 0 for all of them; each state's greedy rollout of it is then refined by L-BFGS-B
on the exact objective, as :func:`~sb3_bnaf.optimal.solve` does for one state. For n >= 3 the DP
grid would be too large, and each state gets its own :func:`~sb3_bnaf.optimal.solve`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import gymnasium as gym
import numpy as np
from tqdm.auto import tqdm

from sb3_bnaf.optimal.discretised import Discretised
from sb3_bnaf.optimal.dynamic_programming import (
    _control_set,
    _explore_bounds,
    _greedy_rollout,
    _grow_bounds,
    _value_iteration,
    _zoom_bounds,
    is_autonomous,
)
from sb3_bnaf.optimal.local import refine
from sb3_bnaf.optimal.solver import solve


@dataclass(frozen=True)
class StateOptima:
    """The optimal value and open-loop controls from each of several initial states."""

    states: np.ndarray  #: the initial states, (S, n)
    values: np.ndarray  #: J*(z') of each, (S,)
    controls: np.ndarray  #: the optimal control sequence of each, (S, k, m)
    method: str  #: how they were computed


def discretised(env: gym.Env, initial_state: Sequence[float] | np.ndarray | None = None) -> Discretised:
    """The discretised problem an environment runs (its step, integrator, sub-steps), from ``initial_state``."""
    base = env.unwrapped
    for attribute in ("problem", "dt_k", "num_steps", "integrator", "substeps", "initial_state"):
        if not hasattr(base, attribute):
            raise TypeError(f"needs a ControlProblemEnv (its unwrapped env lacks {attribute!r}), got {type(base).__name__}")
    z = base.initial_state if initial_state is None else np.asarray(initial_state, dtype=np.float64)
    return Discretised(base.problem, base.dt_k, base.num_steps, base.integrator, base.substeps, z)


def optimal_values(
    env_id: str,
    states: np.ndarray,
    *,
    dp_points: int = 201,
    dp_controls: int = 41,
    max_iter: int = 600,
    seed: int = 0,
    verbose: bool = False,
    per_state: bool = False,
    **env_kwargs: Any,
) -> StateOptima:
    """J*(z') and the optimal controls from each initial state z' (rows of ``states``).

    :param env_id: A registered ``sb3_bnaf`` environment id (made with ``env_kwargs``).
    :param states: The initial states, shape (S, n).
    :param dp_points: Grid points per dimension of the one DP (n <= 2).
    :param dp_controls: Control levels per component of the DP (m = 1: this many).
    :param max_iter: L-BFGS-B iterations of each state's refinement.
    :param seed: Seed of the DP's box exploration (and of the per-state solves for n >= 3).
    :param verbose: Progress bars on stderr.
    :param per_state: One :func:`~sb3_bnaf.optimal.solve` per state also for n <= 2 (its own fitted DP box
        and full refinement): slower, and more accurate where the states' paths spread over a box too wide
        for one grid (the pendulum's spinning paths).
    """
    env = gym.make(env_id, **env_kwargs)
    states = np.atleast_2d(np.asarray(states, dtype=np.float64))
    base = discretised(env)
    env.close()
    if states.shape[1] != base.n:
        raise ValueError(f"states must have n = {base.n} columns for {env_id}, got shape {states.shape}")
    if base.n > 2 or per_state:
        solutions = [
            solve(env_id, seed=seed, initial_state=list(z), **env_kwargs)
            for z in tqdm(states, desc="solve per state", disable=not verbose)
        ]
        return StateOptima(
            states,
            np.array([s.value for s in solutions]),
            np.stack([s.controls for s in solutions]),
            f"a solve() per state ({solutions[0].method})",
        )
    problems = [discretised(gym.make(env_id, **env_kwargs), z) for z in states]
    rng = np.random.default_rng(seed)
    bounds = np.stack([_explore_bounds(d, rng) for d in problems])
    bounds = np.stack([bounds[:, :, 0].min(axis=0), bounds[:, :, 1].max(axis=0)], axis=-1)
    autonomous = is_autonomous(base, bounds, rng)
    substeps = min(base.substeps, 2) if autonomous else 1  # as dp_stage: the DP only finds the basin
    controls = _control_set(base, dp_controls if base.m == 1 else max(3, round(dp_controls ** (1 / base.m))))
    rollout_controls = _control_set(base, 4 * (dp_controls - 1) + 1) if base.m == 1 else controls

    def rollouts_on(points: int, label: str) -> tuple[Any, list[np.ndarray], list[np.ndarray]]:
        grid = _value_iteration(base, bounds, points, controls, substeps, autonomous, verbose, label)
        rollouts = [_greedy_rollout(d, grid, rollout_controls) for d in problems]
        return grid, rollouts, [d.simulate(r)[1] for d, r in zip(problems, rollouts)]

    def grow(paths: list[np.ndarray], spacing: np.ndarray) -> bool:
        nonlocal bounds
        grown = False
        for path in paths:
            bounds, grew = _grow_bounds(bounds, path, spacing)
            grown = grown or grew
        return grown

    # As dp_stage for one state: fit the box on a coarse grid until every state's greedy path stays
    # inside, zoom in on where those paths go, then the fine grid (grown again if a path reaches its edge).
    for round_ in range(8):
        grid, rollouts, paths = rollouts_on(max(21, dp_points // 4 + 1), f"DP box {round_}")
        if not grow(paths, grid.spacing):
            break
    zoomed = np.stack([_zoom_bounds(bounds, path, grid.spacing) for path in paths])
    bounds = np.stack([zoomed[:, :, 0].min(axis=0), zoomed[:, :, 1].max(axis=0)], axis=-1)
    for _ in range(3):
        grid, rollouts, paths = rollouts_on(dp_points, f"DP {dp_points}^{base.n}")
        if not grow(paths, grid.spacing / 2):
            break
    refined = [refine(d, r, max_iter) for d, r in tqdm(list(zip(problems, rollouts)), desc="L-BFGS-B", disable=not verbose)]
    box = " x ".join(f"[{lo:.3g}, {hi:.3g}]" for lo, hi in bounds)
    return StateOptima(
        states,
        np.array([d.simulate(c)[0] for d, (_, c) in zip(problems, refined)]),
        np.stack([d.clip(c) for d, (_, c) in zip(problems, refined)]),
        f"one DP on a {dp_points}^{base.n} grid on {box} for all states, each greedy rollout refined by L-BFGS-B",
    )


def open_loop_returns(env_id: str, states: np.ndarray, controls: np.ndarray, **env_kwargs: Any) -> np.ndarray:
    """The return of one fixed control sequence (e.g. the optimum from z) replayed from each initial state."""
    env = gym.make(env_id, **env_kwargs)
    returns = np.array([discretised(env, z).simulate(controls)[0] for z in np.atleast_2d(states)])
    env.close()
    return returns
