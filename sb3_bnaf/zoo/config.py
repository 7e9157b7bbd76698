"""The project's hyperparameter files, the decaying noise they name, and the facts of an environment (J*, k)."""

from __future__ import annotations

import importlib.resources
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import yaml
from stable_baselines3.common.vec_env import VecEnv

import sb3_bnaf
from sb3_bnaf.common.noise import DecayingOrnsteinUhlenbeckNoise

#: The Zoo names of this package's algorithms.
ALGO_CLASSES: dict[str, type] = {
    "naf": sb3_bnaf.NAF,
    "bnaf": sb3_bnaf.BNAF,
    "rb_bnaf": sb3_bnaf.RBBNAF,
    "gb_bnaf": sb3_bnaf.GBBNAF,
}


#: The algorithms that read the project's hyperparameter files by default (DDPG is the paper's baseline;
#: TD3 and SAC are the peers of issue #17), on the environments those files list.
PROJECT_ALGOS: tuple[str, ...] = (*ALGO_CLASSES, "ddpg", "td3", "sac")


#: The extra ``noise_type`` understood in hyperparameter files.
DECAYING_OU = "decaying-ornstein-uhlenbeck"


#: Hyperparameter keys of the decaying noise besides ``noise_type`` and ``noise_std``.
DECAY_KEYS = ("noise_decay_episodes", "noise_decay_fraction", "noise_theta", "noise_final_factor", "noise_greedy_every")


#: Training budget in episodes assumed by the samplers when no experiment manager told them (the authors' runs).
DEFAULT_BUDGET_EPISODES = 1000


# ============================================================================ hyperparameter files
def hyperparams_folder() -> Path:
    """The folder of the project's hyperparameter files, inside the installed package.

    In the source tree ``sb3_bnaf/hyperparams`` is a link to the top-level ``hyperparams/``
    folder; setuptools copies its files into the wheel (``package_data``).
    """
    return Path(str(importlib.resources.files("sb3_bnaf").joinpath("hyperparams")))


def hyperparams_file(algo: str) -> Path:
    """The project's hyperparameter file of ``algo`` (``hyperparams/<algo>.yml``); it may not exist."""
    return hyperparams_folder() / f"{algo}.yml"


def file_entries(path: Path) -> dict[str, Any]:
    with open(path) as file:
        return yaml.safe_load(file) or {}


def default_config(algo: str, env_id: str) -> str | None:
    """The hyperparameter file the Zoo should read for ``algo`` on ``env_id`` without ``--conf-file``.

    The four algorithms always read the project's file (so a missing environment is reported
    against it); ``ddpg``, ``td3`` and ``sac`` read it when it has an entry for ``env_id`` and the Zoo's own file
    otherwise. None means the Zoo's default (``rl_zoo3/hyperparams/<algo>.yml``).
    """
    if algo not in PROJECT_ALGOS:
        return None
    path = hyperparams_file(algo)
    if algo in ALGO_CLASSES:
        return str(path)
    if path.is_file() and env_id in file_entries(path):
        return str(path)
    return None


# ========================================================================== optimal values, episodes
def optimal_value(env_id: str, env_kwargs: dict[str, Any] | None = None) -> float | None:
    """The stored J* of ``env_id`` (:func:`sb3_bnaf.optimal.reference_value`), or None if it has none.

    Values are stored for the default environment settings and for other steps ``dt`` (the Δt
    sweep's); with other ``env_kwargs`` (``integrator``, ``initial_state``, ...) there is none
    (``python -m sb3_bnaf.optimal`` computes one).
    """
    from sb3_bnaf.optimal import reference_value

    kwargs = {key: value for key, value in (env_kwargs or {}).items() if key != "render_mode"}
    if set(kwargs) - {"dt"}:
        return None
    try:
        return float(reference_value(env_id, kwargs.get("dt")))
    except (KeyError, FileNotFoundError):
        return None


def episode_length(env: str | gym.Env | VecEnv) -> int | None:
    """Steps per episode: k of a control problem, else the id's ``max_episode_steps``, else None."""
    if isinstance(env, VecEnv):
        try:
            return int(env.get_attr("num_steps", indices=[0])[0])
        except AttributeError:
            spec = env.get_attr("spec", indices=[0])[0]
            return None if spec is None or spec.max_episode_steps is None else int(spec.max_episode_steps)
    made = gym.make(env) if isinstance(env, str) else env
    try:
        num_steps = getattr(made.unwrapped, "num_steps", None)
        if num_steps is not None:
            return int(num_steps)
        spec = made.spec
        return None if spec is None or spec.max_episode_steps is None else int(spec.max_episode_steps)
    finally:
        if isinstance(env, str):
            made.close()


# ================================================================================== action noise
def make_decaying_noise(
    n_actions: int,
    noise_std: float,
    decay_episodes: int,
    theta: float = 0.15,
    final_factor: float = 0.01,
    greedy_every: int = 0,
) -> DecayingOrnsteinUhlenbeckNoise:
    """The authors' exploration noise for ``n_actions`` actions (mean 0, in SB3's [-1, 1] units)."""
    return DecayingOrnsteinUhlenbeckNoise(
        mean=np.zeros(n_actions),
        sigma=float(noise_std) * np.ones(n_actions),
        decay_episodes=int(decay_episodes),
        theta=float(theta),
        final_factor=float(final_factor),
        greedy_every=greedy_every,
    )


def resolve_decay_episodes(params: dict[str, Any], budget_episodes: int | None, where: str) -> int:
    """``noise_decay_fraction`` of the run's episodes if given (it takes precedence), else ``noise_decay_episodes``.

    The precedence lets a tuned trial (``--trial-id``, whose converter gives the fraction) override
    a file's ``noise_decay_episodes``: the Zoo merges the two dicts, it cannot remove a key.
    """
    if "noise_decay_fraction" in params:
        fraction = float(params["noise_decay_fraction"])
        if not 0 < fraction:
            raise ValueError(f"{where}: noise_decay_fraction must be > 0, got {fraction}")
        budget = DEFAULT_BUDGET_EPISODES if budget_episodes is None else budget_episodes
        return max(1, round(fraction * budget))
    return int(params.get("noise_decay_episodes", DEFAULT_BUDGET_EPISODES))
