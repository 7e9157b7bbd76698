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


def return_parts(env: str | gym.Env, controls: np.ndarray, **env_kwargs: Any) -> tuple[float, float]:
    """The running cost and the terminal reward of playing ``controls`` from the initial state.

    The return of the episode is ``terminal_reward - running_cost``. The split says where a gap to J*
    comes from: a greedy control at the bounds of U pays in the running cost ``sum_k (q + u_k^T r u_k) dt_k``
    even where it reaches the terminal target. The environment reports both parts in its ``info``
    (``"running_cost"`` per step, ``"terminal_reward"`` on the last; a diverged episode's penalty counts as
    its terminal reward), and on these deterministic problems replaying an episode's controls replays it.

    Parameters
    ----------
    env:
        A gymnasium id (made with ``env_kwargs``) or an environment of this package (reset here).
    controls:
        One control per step, shape ``(k, m)``, as :func:`greedy_episode` returns them.

    Returns
    -------
    tuple[float, float]
        The running cost (>= 0) and the terminal reward.
    """
    if isinstance(env, str):
        env = gym.make(env, **env_kwargs)
    env.reset()
    running_cost, terminal_reward, done = 0.0, None, False
    for step, control in enumerate(np.asarray(controls, dtype=np.float32)):
        if done:
            raise ValueError(f"controls has {len(controls)} steps, but the episode ended after {step}")
        _, _, terminated, truncated, info = env.step(control)
        running_cost += info.get("running_cost", 0.0)
        # A diverged episode ends with its penalty in place of the terminal reward.
        terminal_reward = info.get("terminal_reward", -info.get("divergence_penalty", 0.0) if terminated else None)
        done = terminated or truncated
    if terminal_reward is None:
        raise ValueError(f"controls has {len(controls)} steps, too few to end the episode")
    return float(running_cost), float(terminal_reward)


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
