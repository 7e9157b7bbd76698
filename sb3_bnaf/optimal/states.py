"""J*(z') for many initial states z' at once: one dynamic programme for n <= 2, a solve per state otherwise.

For n <= 2 one value iteration on a grid that holds every state's optimal path gives the value
function at t = 0 for all of them; each state's greedy rollout of it is then refined by L-BFGS-B
on the exact objective, as :func:`~sb3_bnaf.optimal.solve` does for one state. For n >= 3 the DP
grid would be too large, and each state gets its own :func:`~sb3_bnaf.optimal.solve`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import gymnasium as gym
import numpy as np
from tqdm.auto import tqdm

from sb3_bnaf.optimal.discretised import Discretised
from sb3_bnaf.optimal.dynamic_programming import control_levels, dp_rollouts
from sb3_bnaf.optimal.local import refine
from sb3_bnaf.optimal.solver import solve


@dataclass(frozen=True)
class StateOptima:
    """The optimal value and open-loop controls from each of several initial states."""

    states: np.ndarray  #: the initial states, (S, n)
    values: np.ndarray  #: J*(z') of each, (S,)
    controls: np.ndarray  #: the optimal control sequence of each, (S, k, m)
    method: str  #: how they were computed


def optimal_values(
    env_id: str,
    states: np.ndarray,
    *,
    dp_points: int | None = None,
    dp_controls: int = 41,
    max_iter: int | None = None,
    seed: int = 0,
    verbose: bool = False,
    per_state: bool = False,
    **env_kwargs: Any,
) -> StateOptima:
    """J*(z') and the optimal controls from each initial state z' (rows of ``states``).

    :param env_id: A registered ``sb3_bnaf`` environment id (made with ``env_kwargs``).
    :param states: The initial states, shape (S, n).
    :param dp_points: Grid points per dimension of the one DP (n <= 2; default 201); per state, solve()'s
        (default: its own).
    :param dp_controls: Control levels per component of the DP (m = 1: this many).
    :param max_iter: L-BFGS-B iterations of each state's refinement (default 600; per state, solve()'s own).
    :param seed: Seed of the DP's box exploration (and of the per-state solves for n >= 3).
    :param verbose: Progress bars on stderr.
    :param per_state: One :func:`~sb3_bnaf.optimal.solve` per state also for n <= 2 (its own fitted DP box
        and full refinement): slower, and more accurate where the states' paths spread over a box too wide
        for one grid (the pendulum's spinning paths).
    """
    env = gym.make(env_id, **env_kwargs)
    states = np.atleast_2d(np.asarray(states, dtype=np.float64))
    base = Discretised.from_env(env)
    problems = [Discretised.from_env(env, z) for z in states]
    env.close()
    if states.shape[1] != base.n:
        raise ValueError(f"states must have n = {base.n} columns for {env_id}, got shape {states.shape}")
    if base.n > 2 or per_state:
        effort = {key: value for key, value in (("dp_points", dp_points), ("max_iter", max_iter)) if value is not None}
        solutions = [
            solve(env_id, seed=seed, initial_state=list(z), **effort, **env_kwargs)
            for z in tqdm(states, desc="solve per state", disable=not verbose)
        ]
        return StateOptima(
            states,
            np.array([s.value for s in solutions]),
            np.stack([s.controls for s in solutions]),
            f"a solve() per state ({solutions[0].method})",
        )
    rng = np.random.default_rng(seed)
    points = 201 if dp_points is None else dp_points
    rollouts, description = dp_rollouts(problems, points, control_levels(base, dp_controls), rng, verbose, None)
    rollouts = [own[0] for own in rollouts]  # the fine grid's
    iterations = 600 if max_iter is None else max_iter
    refined = [refine(d, r, iterations) for d, r in tqdm(list(zip(problems, rollouts)), desc="L-BFGS-B", disable=not verbose)]
    return StateOptima(
        states,
        np.array([d.simulate(c)[0] for d, (_, c) in zip(problems, refined)]),
        np.stack([d.clip(c) for d, (_, c) in zip(problems, refined)]),
        f"one {description} for all states, each rollout refined by L-BFGS-B",
    )


def open_loop_returns(env_id: str, states: np.ndarray, controls: np.ndarray, **env_kwargs: Any) -> np.ndarray:
    """The return of one fixed control sequence (e.g. the optimum from z) replayed from each initial state."""
    env = gym.make(env_id, **env_kwargs)
    returns = np.array([Discretised.from_env(env, z).simulate(controls)[0] for z in np.atleast_2d(states)])
    env.close()
    return returns
