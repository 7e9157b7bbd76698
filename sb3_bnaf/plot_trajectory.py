"""``python -m sb3_bnaf.plot_trajectory``: a trained agent's greedy trajectory beside the optimal one.

It loads an agent from the Zoo's log layout (``<folder>/<algo>/<env name>_<exp id>/``, where
the env name is the id with ``/`` replaced by ``-``, e.g. ``logs/gb_bnaf/sb3_bnaf-VanDerPol-v0_1``),
runs one deterministic (greedy) episode, and writes a PNG of every state component and control
against time, next to the optimal open-loop solution of :func:`sb3_bnaf.optimal.solve`. It
prints the greedy return, J* and the gap. Example::

    python -m sb3_bnaf.plot_trajectory --algo gb_bnaf --env sb3_bnaf/VanDerPol-v0 -f logs -o vdp.png
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import yaml
from huggingface_sb3 import EnvironmentName
from rl_zoo3.utils import ALGOS, StoreDict, get_model_path, get_saved_hyperparams
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.off_policy_algorithm import OffPolicyAlgorithm
from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

from sb3_bnaf.zoo import optimal_value, register

__all__ = [
    "Rollout",
    "agent_rollout",
    "greedy_rollout",
    "load_agent",
    "main",
    "optimal_reference",
    "plot_rollouts",
    "plot_trajectory",
]


@dataclass
class Rollout:
    """One episode: ``times`` (k + 1,), ``states`` (k + 1, n), ``controls`` (k, m) and its return."""

    times: np.ndarray
    states: np.ndarray
    controls: np.ndarray
    value: float


def _saved_env_kwargs(log_path: str, env_name: EnvironmentName) -> dict[str, Any]:
    """The env kwargs the agent was trained with (config file, then the command line), as in the Zoo's enjoy."""
    env_kwargs: dict[str, Any] = {}
    config_path = os.path.join(log_path, env_name, "config.yml")
    if os.path.isfile(config_path):
        with open(config_path) as file:
            config = yaml.load(file, Loader=yaml.UnsafeLoader) or {}
        env_kwargs.update(config.get("env_kwargs") or {})
    args_path = os.path.join(log_path, env_name, "args.yml")
    if os.path.isfile(args_path):
        with open(args_path) as file:
            args = yaml.load(file, Loader=yaml.UnsafeLoader) or {}
        if args.get("env_kwargs") is not None:
            env_kwargs = dict(args["env_kwargs"])
    return env_kwargs


def load_agent(
    algo: str,
    env_id: str,
    folder: str = "logs",
    exp_id: int = 0,
    load_best: bool = False,
    load_checkpoint: int | None = None,
    device: str = "cpu",
) -> tuple[BaseAlgorithm, str, dict[str, Any]]:
    """Load an agent from the Zoo's log layout.

    Parameters
    ----------
    algo, env_id:
        The Zoo's algorithm name and the environment id.
    folder:
        The Zoo's log folder (``-f``).
    exp_id:
        The experiment id (0: the latest, as in the Zoo).
    load_best, load_checkpoint:
        Load ``best_model.zip`` or ``rl_model_<n>_steps.zip`` instead of the final model.
    device:
        The torch device.

    Returns
    -------
    tuple
        The model, its log folder and the env kwargs it was trained with.
    """
    register()
    if algo not in ALGOS:
        raise ValueError(f"unknown algorithm {algo!r}; choose from {', '.join(sorted(ALGOS))}")
    env_name = EnvironmentName(env_id)
    _, model_path, log_path = get_model_path(exp_id, folder, algo, env_name, load_best, load_checkpoint)  # type: ignore[arg-type]
    kwargs: dict[str, Any] = {}
    if issubclass(ALGOS[algo], OffPolicyAlgorithm):
        kwargs["buffer_size"] = 1  # no replay memory is needed to act
    custom_objects = {"learning_rate": 0.0, "lr_schedule": lambda _: 0.0}
    model = ALGOS[algo].load(model_path, device=device, custom_objects=custom_objects, **kwargs)
    print(f"Loaded {model_path}")
    return model, log_path, _saved_env_kwargs(log_path, env_name)


def greedy_rollout(model: BaseAlgorithm, env: gym.Env, normalizer: VecNormalize | None = None, seed: int = 0) -> Rollout:
    """One deterministic episode of ``model`` on ``env``.

    States are the control problem's state x (``env.unwrapped.state``) where the env has one,
    else the observations; times are the env's time where it has one, else step indices.
    """
    base = env.unwrapped
    obs, _ = env.reset(seed=seed)

    def snapshot(observation: np.ndarray) -> tuple[float, np.ndarray]:
        state = getattr(base, "state", None)
        time = getattr(base, "time", None)
        return (float(time) if time is not None else float(len(times))), np.array(
            observation if state is None else state, dtype=np.float64
        ).reshape(-1)

    times: list[float] = []
    states: list[np.ndarray] = []
    controls: list[np.ndarray] = []
    t, x = snapshot(obs)
    times.append(t)
    states.append(x)
    total = 0.0
    done = False
    while not done:
        policy_obs = obs if normalizer is None else normalizer.normalize_obs(obs)
        action, _ = model.predict(policy_obs, deterministic=True)
        action = np.asarray(action, dtype=np.float64).reshape(-1)
        if isinstance(env.action_space, gym.spaces.Box):
            action = np.clip(action, env.action_space.low, env.action_space.high)  # what the env applies
        obs, reward, terminated, truncated, _ = env.step(action.astype(env.action_space.dtype))
        total += float(reward)
        controls.append(action)
        t, x = snapshot(obs)
        times.append(t)
        states.append(x)
        done = terminated or truncated
    return Rollout(np.array(times), np.array(states), np.array(controls), total)


def _plot_plain(rollouts: Mapping[str, Rollout], path: Path, title: str) -> Path:
    """Plot for an environment without an optimal solution (e.g. gymnasium's Pendulum-v1)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    first = next(iter(rollouts.values()))
    n, m = first.states.shape[1], first.controls.shape[1]
    fig, axes = plt.subplots(n + m, 1, sharex=True, figsize=(8, 1.7 * (n + m) + 0.8), squeeze=False)
    axes = axes[:, 0]
    for label, rollout in rollouts.items():
        legend = f"{label} (J = {rollout.value:.5g})"
        for i in range(n):
            axes[i].plot(rollout.times, rollout.states[:, i], lw=1.2, label=legend)
        for j in range(m):
            axes[n + j].stairs(rollout.controls[:, j], rollout.times, lw=1.2, baseline=None, label=legend)
    for i in range(n):
        axes[i].set_ylabel(f"x{i + 1}")
    for j in range(m):
        axes[n + j].set_ylabel(f"u{j + 1}")
    axes[-1].set_xlabel("t")
    for ax in axes:
        ax.grid(alpha=0.3)
    axes[0].legend(loc="best", fontsize="small")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def agent_rollout(
    algo: str,
    env_id: str,
    folder: str = "logs",
    exp_id: int = 0,
    load_best: bool = False,
    load_checkpoint: int | None = None,
    env_kwargs: dict[str, Any] | None = None,
    seed: int = 0,
    device: str = "cpu",
) -> tuple[Rollout, dict[str, Any], str]:
    """Load an agent (see :func:`load_agent`) and run one greedy episode on the env it was trained on.

    Returns
    -------
    tuple
        The rollout, the env kwargs used (``env_kwargs``, else those it was trained with) and the
        experiment's log folder.
    """
    model, log_path, saved_kwargs = load_agent(algo, env_id, folder, exp_id, load_best, load_checkpoint, device)
    kwargs = dict(saved_kwargs if env_kwargs is None else env_kwargs)
    env = gym.make(env_id, **kwargs)
    hyperparams, stats_path = get_saved_hyperparams(os.path.join(log_path, EnvironmentName(env_id)))
    normalizer = None
    if hyperparams.get("normalize") and stats_path is not None:
        # Trained with VecNormalize (the Zoo's `normalize`): the policy expects normalised observations.
        normalizer = VecNormalize.load(
            os.path.join(stats_path, "vecnormalize.pkl"), DummyVecEnv([lambda: gym.make(env_id, **kwargs)])
        )
        normalizer.training = False
    try:
        return greedy_rollout(model, env, normalizer, seed=seed), kwargs, log_path
    finally:
        env.close()


def optimal_reference(env_id: str, env_kwargs: dict[str, Any] | None = None) -> tuple[float | None, Any]:
    """J* and the optimal open-loop solution (:func:`sb3_bnaf.optimal.solve`), or (stored J* or None, None).

    J* is the stored reference value (at the default env settings) or the value of the fresh
    solve, whichever is higher. An environment without a problem has no solve.
    """
    kwargs = dict(env_kwargs or {})
    probe = gym.make(env_id, **kwargs)
    is_problem = hasattr(probe.unwrapped, "problem")
    probe.close()
    reference = optimal_value(env_id, kwargs)
    if not is_problem:
        return reference, None
    from sb3_bnaf.optimal import solve

    print(f"Solving {env_id} for the optimal open-loop solution ...")
    solution = solve(env_id, **kwargs)
    return (solution.value if reference is None or solution.value > reference else reference), solution


def plot_rollouts(
    env_id: str,
    rollouts: Mapping[str, Rollout],
    path: str | Path,
    env_kwargs: dict[str, Any] | None = None,
    optimal: bool = True,
    reference: tuple[float | None, Any] | None = None,
) -> float | None:
    """Plot greedy rollouts (label -> rollout) beside the optimal solution; return J* (None if unknown).

    J* and the solution are :func:`optimal_reference`'s, computed here unless ``reference`` gives them.
    """
    kwargs = dict(env_kwargs or {})
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    labels = " / ".join(rollouts)
    if not optimal:
        reference = (optimal_value(env_id, kwargs), None)
    value, solution = optimal_reference(env_id, kwargs) if reference is None else reference
    if solution is not None:
        from sb3_bnaf.optimal import plot_solution

        extras = [
            {"label": label, "times": r.times, "states": r.states, "controls": r.controls, "value": r.value}
            for label, r in rollouts.items()
        ]
        plot_solution(solution, path, extra=extras, title=f"{env_id}: {labels} vs optimal (J* = {value:.5g})")
    else:
        _plot_plain(rollouts, path, f"{env_id}: {labels}")
    return value


def plot_trajectory(
    algo: str,
    env_id: str,
    folder: str = "logs",
    exp_id: int = 0,
    output: str | Path | None = None,
    load_best: bool = False,
    load_checkpoint: int | None = None,
    env_kwargs: dict[str, Any] | None = None,
    optimal: bool = True,
    seed: int = 0,
    device: str = "cpu",
) -> dict[str, Any]:
    """Load an agent, roll it out greedily and plot it beside the optimal solution.

    Parameters
    ----------
    algo, env_id, folder, exp_id, load_best, load_checkpoint, device:
        As for :func:`load_agent`.
    output:
        The PNG to write (default: ``<log folder>/<env name>_trajectory.png``).
    env_kwargs:
        Override the env kwargs the agent was trained with.
    optimal:
        Solve for the optimal solution and draw it (on the ``sb3_bnaf`` control problems).
    seed:
        Seed of the environment's reset.

    Returns
    -------
    dict
        ``return`` (the greedy return), ``optimal_value`` (J* or None), ``gap`` (J* - return or
        None), ``path`` (the PNG) and ``rollout``.
    """
    rollout, kwargs, log_path = agent_rollout(
        algo, env_id, folder, exp_id, load_best, load_checkpoint, env_kwargs, seed, device
    )
    path = Path(output) if output is not None else Path(log_path) / f"{EnvironmentName(env_id)}_trajectory.png"
    reference = plot_rollouts(env_id, {f"{algo} greedy": rollout}, path, kwargs, optimal)
    gap = None if reference is None else reference - rollout.value
    line = f"Greedy return on {env_id}: {rollout.value:.6g}"
    if reference is not None:
        line += f", J* = {reference:.6g}, gap = {gap:.6g}"
    print(line)
    print(f"Trajectory plot: {path}")
    return {"return": rollout.value, "optimal_value": reference, "gap": gap, "path": path, "rollout": rollout}


def main(argv: Sequence[str] | None = None, prog: str = "python -m sb3_bnaf.plot_trajectory") -> int:
    """Command line: load an agent from the Zoo's logs, plot its greedy trajectory beside the optimum."""
    register()
    parser = argparse.ArgumentParser(prog=prog, description=__doc__.split("\n\n")[0])
    parser.add_argument("--algo", required=True, choices=list(ALGOS.keys()), help="RL algorithm")
    parser.add_argument("--env", required=True, help="environment ID")
    parser.add_argument("-f", "--folder", default="logs", help="the Zoo's log folder")
    parser.add_argument("--exp-id", type=int, default=0, help="experiment ID (default: 0: latest, -1: no exp folder)")
    parser.add_argument("-o", "--output", default=None, help="PNG to write (default: in the experiment's folder)")
    parser.add_argument("--load-best", action="store_true", help="load best_model.zip instead of the final model")
    parser.add_argument("--load-checkpoint", type=int, default=None, help="load the checkpoint of this many timesteps")
    parser.add_argument("--env-kwargs", type=str, nargs="+", action=StoreDict, help="override the env's keyword arguments")
    parser.add_argument("--no-optimal", action="store_true", help="do not solve for (and draw) the optimal solution")
    parser.add_argument("--seed", type=int, default=0, help="seed of the env's reset")
    parser.add_argument("--device", default="cpu", help="PyTorch device")
    args = parser.parse_args(argv)
    if args.env not in gym.registry:
        parser.error(f"unknown environment {args.env!r} (not in the gymnasium registry)")
    plot_trajectory(
        args.algo,
        args.env,
        args.folder,
        args.exp_id,
        args.output,
        args.load_best,
        args.load_checkpoint,
        args.env_kwargs,
        optimal=not args.no_optimal,
        seed=args.seed,
        device=args.device,
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
