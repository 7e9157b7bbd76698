"""Evaluation of a trained agent on a deterministic problem."""

from __future__ import annotations

from typing import Any

import gymnasium as gym


def greedy_return(model: Any, env: str | gym.Env, **env_kwargs: Any) -> float:
    """The return of one episode of the greedy (deterministic) policy.

    On this package's problems the dynamics and the initial state are deterministic, so one
    episode is the policy's exact return.

    Parameters
    ----------
    model:
        Anything with SB3's ``predict(obs, deterministic=True)``.
    env:
        A gymnasium id (made with ``env_kwargs``) or an environment (reset here).
    """
    if isinstance(env, str):
        env = gym.make(env, **env_kwargs)
    obs, _ = env.reset()
    total, done = 0.0, False
    while not done:
        action, _ = model.predict(obs, deterministic=True)
        obs, reward, terminated, truncated, _ = env.step(action)
        total += float(reward)
        done = terminated or truncated
    return total
