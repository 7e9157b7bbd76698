"""Registering problems as gymnasium environments."""

from __future__ import annotations

from typing import Any

import gymnasium as gym

from sb3_bnaf.problems.env import ControlProblemEnv
from sb3_bnaf.problems.problem import ControlAffineProblem

_REGISTERED: dict[str, ControlAffineProblem] = {}


def make_env(problem: ControlAffineProblem, **kwargs: Any) -> ControlProblemEnv:
    """Entry point used by :func:`register_problem`: ``ControlProblemEnv(problem, **kwargs)``."""
    return ControlProblemEnv(problem, **kwargs)


def register_problem(env_id: str, problem: ControlAffineProblem, **default_kwargs: Any) -> None:
    """Register ``problem`` as the gymnasium environment ``env_id``.

    After this, ``gymnasium.make(env_id, dt=..., ...)`` builds a :class:`ControlProblemEnv`.
    Registering the same id twice with the same problem is a no-op; with another problem it
    replaces the old registration.
    """
    if _REGISTERED.get(env_id) is problem and env_id in gym.registry:
        return
    if env_id in gym.registry:
        del gym.registry[env_id]
    gym.register(
        id=env_id,
        entry_point="sb3_bnaf.problems.registration:make_env",
        kwargs={"problem": problem, **default_kwargs},
        disable_env_checker=False,
    )
    _REGISTERED[env_id] = problem


def registered_problem(env_id: str) -> ControlAffineProblem | None:
    """The problem behind a registered id, or None."""
    return _REGISTERED.get(env_id)
