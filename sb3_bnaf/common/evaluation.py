"""Evaluation of a trained agent on a deterministic problem."""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np


def greedy_episode(model: Any, env: str | gym.Env, **env_kwargs: Any) -> tuple[float, np.ndarray]:
    """The return and the controls of one episode of the greedy (deterministic) policy.

    On this package's problems the dynamics and the initial state are deterministic, so one
    episode is the policy's exact return.

    Parameters
    ----------
    model:
        Anything with SB3's ``predict(obs, deterministic=True)``.
    env:
        A gymnasium id (made with ``env_kwargs``) or an environment (reset here).

    Returns
    -------
    tuple[float, numpy.ndarray]
        The return and the actions the environment was given, shape ``(k, m)`` for k steps.
    """
    if isinstance(env, str):
        env = gym.make(env, **env_kwargs)
    obs, _ = env.reset()
    total, done, controls = 0.0, False, []
    while not done:
        action, _ = model.predict(obs, deterministic=True)
        controls.append(np.asarray(action, dtype=np.float64).reshape(-1))
        obs, reward, terminated, truncated, _ = env.step(action)
        total += float(reward)
        done = terminated or truncated
    return total, np.array(controls)


def greedy_return(model: Any, env: str | gym.Env, **env_kwargs: Any) -> float:
    """The return of one episode of the greedy (deterministic) policy (:func:`greedy_episode`'s first part)."""
    return greedy_episode(model, env, **env_kwargs)[0]


def total_variation(controls: np.ndarray) -> float:
    """The total variation of a control sequence, sum_i |u_{i+1} - u_i| (summed over the components).

    How much a greedy control chatters: a bang-bang one switching between the bounds of U = [-1, 1]
    adds 2 per switch, while the optimal controls of these problems change smoothly (issue #17
    compares the two).

    Parameters
    ----------
    controls:
        The controls of one episode, shape ``(k,)`` or ``(k, m)``.
    """
    u = np.asarray(controls, dtype=np.float64)
    u = u.reshape(len(u), -1)
    return float(np.abs(np.diff(u, axis=0)).sum())


def largest_step(controls: np.ndarray) -> float:
    """The largest change of the control from one step to the next, max_i max_j |u_{i+1,j} - u_{i,j}| (0 for k < 2)."""
    u = np.asarray(controls, dtype=np.float64)
    u = u.reshape(len(u), -1)
    return float(np.abs(np.diff(u, axis=0)).max()) if len(u) > 1 else 0.0
