"""Where a trained agent's greedy action sits: inside the action box, or saturated at its bounds.

    python benchmarks/inspect_run.py benchmarks/runs/bnaf/sb3_bnaf-Pendulum-v0_seed0 [more run dirs]

For each run directory of ``python -m sb3_bnaf.benchmark`` (its ``model.zip``), plays the greedy
episode and prints: the return, the fraction of steps whose greedy action is within 1 % of the
box's half-range of a bound, and how far the centre mu~ lies outside the box (in half-ranges; for
NAF the centre is the greedy action and never leaves it; DDPG, TD3 and SAC have no centre), and the greedy
control's total variation sum_i |u_{i+1} - u_i| (how much it chatters; the benchmark's CSV has it too).
With --trajectory EVERY it also prints every EVERY-th step of each greedy episode (t, x, u, mu~, V(s) and
the return still to come) beside the optimal solution's state and control at that step.
It also prints the critic's value of the initial state z, V(z) = max_u Q(z, u) (DDPG, TD3, SAC: Q(z, pi(z))),
against the return the greedy policy actually gets from z. The network read is the online one
(``policy.parts``); for a run with ``keep_best_greedy`` the column "kept copy's return" is the return of the
copy that ``predict(deterministic=True)`` and the benchmark's CSV deploy, so the two can be compared. The
last three columns are the deployed policy's (``predict(deterministic=True)``): the fraction of its steps at a
bound, and its return split into its running cost
sum_k (q + u^T r u) dt and its terminal reward (return = terminal reward - control cost): where a gap to J*
comes from, reaching the target badly or paying for a control at the bounds. Every
reward of these problems is <= 0, so V(z) > 0 is over-optimism by construction; V(z) close to the
return means a critic that is right about a policy that is not optimal.

Before the runs of each problem it prints the same saturation for the problem's optimal controls
(``sb3_bnaf.optimal.solve`` at its defaults, row ``optimal``), the yardstick: a greedy policy that
saturates where the optimal control does not cannot reach J*.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import torch as th
from stable_baselines3 import DDPG, SAC, TD3

import sb3_bnaf  # noqa: F401  (registers the environments)
from sb3_bnaf.common.evaluation import greedy_episode, return_parts, total_variation
from sb3_bnaf.optimal import solve
from sb3_bnaf.zoo import ALGO_CLASSES

SATURATION_TOLERANCE = 0.01  # of the half-range
PEER_CLASSES: dict[str, type] = {"ddpg": DDPG, "td3": TD3, "sac": SAC}
MODEL_CLASSES: dict[str, type] = {**ALGO_CLASSES, **PEER_CLASSES}


def saturated(actions: np.ndarray, low: np.ndarray, high: np.ndarray) -> np.ndarray:
    """Per step, whether any action component is within the tolerance of a bound of U."""
    half = (high - low) / 2
    return np.any(np.minimum(actions - low, high - actions) < SATURATION_TOLERANCE * half, axis=-1)


def greedy_step(model: Any, obs: np.ndarray) -> tuple[np.ndarray, float, np.ndarray | None]:
    """The greedy action, the critic's value of ``obs`` (DDPG, TD3, SAC: Q(obs, pi(obs))) and (NAF family) the centre mu~."""
    obs_tensor = th.as_tensor(obs[None], dtype=th.float32)
    if isinstance(model, tuple(PEER_CLASSES.values())):  # an actor and its first critic (SAC: its mean action)
        action, _ = model.predict(obs, deterministic=True)
        scaled_action = th.as_tensor(model.policy.scale_action(action)[None], dtype=th.float32)
        with th.no_grad():
            value = float(model.critic(obs_tensor, scaled_action)[0][0, 0])
        return action, value, None
    parts = model.policy.parts(obs_tensor)
    return parts.greedy[0].detach().numpy(), float(parts.value[0].detach()), parts.centre[0].detach().numpy()


CENTRE_KEYS = ("centre_max_half_ranges", "centre_median_half_ranges")


def checkpoint_row(run_dir: Path) -> dict[str, Any]:
    """The benchmark's last CSV row of a run (algo, env, seed, episode), from its checkpoint metadata."""
    return json.loads((run_dir / "checkpoint.json").read_text())["row"]


def inspect(run_dir: Path, steps: list[dict[str, Any]] | None = None) -> dict[str, float]:
    """The greedy episode's summary; ``steps``, where given, receives one dict per step (t, x, u, mu~, V, reward)."""
    row = checkpoint_row(run_dir)
    model = MODEL_CLASSES[row["algo"]].load(run_dir / "model.zip", device="cpu")
    env = gym.make(row["env"])
    low, high = env.action_space.low, env.action_space.high
    centre, half = (low + high) / 2, (high - low) / 2
    obs, _ = env.reset()
    total, done, greedy_actions, outside, initial_value = 0.0, False, [], [], None
    while not done:
        greedy, value, mu_tilde = greedy_step(model, obs)
        initial_value = value if initial_value is None else initial_value
        greedy_actions.append(greedy)
        outside.append(np.nan if mu_tilde is None else float(np.max(np.abs(mu_tilde - centre) / half)))
        if steps is not None:
            steps.append(dict(obs=obs.copy(), action=greedy, centre=mu_tilde, value=value))
        obs, reward, terminated, truncated, _ = env.step(greedy)
        if steps is not None:
            steps[-1]["reward"] = float(reward)
        total += float(reward)
        done = terminated or truncated
    # The deployed policy (predict(deterministic=True): the kept copy where there is one), its return split.
    _, deployed_controls = greedy_episode(model, row["env"])
    deployed_running_cost, deployed_terminal_reward = return_parts(row["env"], deployed_controls)
    return dict(
        episode=row["episode"],
        greedy_return=total,
        initial_value=initial_value,
        saturated_fraction=float(np.mean(saturated(np.array(greedy_actions), low, high))),
        total_variation=total_variation(np.array(greedy_actions)),
        centre_max_half_ranges=float(np.max(outside)),
        centre_median_half_ranges=float(np.median(outside)),
        kept_return=float(model.policy.best_greedy_return) if getattr(model.policy, "q_net_best", None) else np.nan,
        deployed_saturated_fraction=float(np.mean(saturated(deployed_controls, low, high))),
        deployed_running_cost=deployed_running_cost,
        deployed_terminal_reward=deployed_terminal_reward,
    )


def optimal_saturation(env_id: str, solution: Any = None) -> tuple[float, float, float, tuple[float, float]]:
    """J* as found by ``solve`` now (or ``solution``), the fraction of its steps whose control is at a bound, its TV,
    and its return's parts (the running cost and the terminal reward)."""
    solution = solve(env_id) if solution is None else solution
    space = gym.make(env_id).action_space
    fraction = float(np.mean(saturated(solution.controls, space.low, space.high)))
    return solution.value, fraction, total_variation(solution.controls), return_parts(env_id, solution.controls)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("runs", nargs="+", type=Path)
    parser.add_argument("--no-optimal", action="store_true", help="skip the optimal rows (each is a solve of 5-25 s)")
    parser.add_argument(
        "--trajectory",
        type=int,
        default=0,
        metavar="EVERY",
        help="also print every EVERY-th step of each greedy episode: state, action, centre, V and the return still to "
        "come, beside the optimal solution's state and control at that step (without --no-optimal)",
    )
    args = parser.parse_args()
    unknown = [str(run) for run in args.runs if not (run / "checkpoint.json").is_file() or not (run / "model.zip").is_file()]
    if unknown:
        parser.error(f"not a benchmark run directory (no checkpoint.json and model.zip): {', '.join(unknown)}")
    env_ids = {run: checkpoint_row(run)["env"] for run in args.runs}
    print(
        "| run | episode | greedy return | V(z) | steps saturated | total variation | max abs(mu~ - c)/s "
        "| median abs(mu~ - c)/s | kept copy's return | deployed: steps saturated | deployed: control cost "
        "| deployed: terminal reward |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    trajectories: list[tuple[str, list[dict[str, Any]], Any]] = []
    for env_id in dict.fromkeys(env_ids.values()):
        solution = None
        if not args.no_optimal:
            solution = solve(env_id)
            value, fraction, variation, (running_cost, terminal_reward) = optimal_saturation(env_id, solution)
            print(
                f"| optimal {env_id} | - | {value:.4f} | - | {fraction:.0%} | {variation:.3f} | - | - | - | {fraction:.0%} "
                f"| {running_cost:.4f} | {terminal_reward:.4f} |"
            )
        for run_dir in (run for run in args.runs if env_ids[run] == env_id):
            steps: list[dict[str, Any]] = []
            r = inspect(run_dir, steps)
            trajectories.append((f"{run_dir.parent.name}/{run_dir.name}", steps, solution))
            cells = [
                f"{run_dir.parent.name}/{run_dir.name}",
                str(r["episode"]),
                f"{r['greedy_return']:.4f}",
                f"{r['initial_value']:.4f}",
                f"{r['saturated_fraction']:.0%}",
                f"{r['total_variation']:.3f}",
                *("-" if np.isnan(r[key]) else f"{r[key]:.2f}" for key in CENTRE_KEYS),
                "-" if np.isnan(r["kept_return"]) else f"{r['kept_return']:.4f}",
                f"{r['deployed_saturated_fraction']:.0%}",
                f"{r['deployed_running_cost']:.4f}",
                f"{r['deployed_terminal_reward']:.4f}",
            ]
            print("| " + " | ".join(cells) + " |", flush=True)
    if args.trajectory > 0:
        for name, steps, solution in trajectories:
            print_trajectory(name, steps, solution, args.trajectory)


def print_trajectory(name: str, steps: list[dict[str, Any]], solution: Any, every: int) -> None:
    """Every ``every``-th step of a greedy episode: what the agent does and believes, beside the optimal solution."""

    def vector(v: Any) -> str:
        return "-" if v is None else "(" + ", ".join(f"{x:+.3f}" for x in np.ravel(v)) + ")"

    to_come = np.cumsum([s["reward"] for s in steps][::-1])[::-1]  # the return from step i on
    print(f"\n{name}: every {every}-th step of the greedy episode")
    print("| step | t | x | u | mu~ | V(s) | return to come | optimal x | optimal u |")
    print("|---|---|---|---|---|---|---|---|---|")
    for i in range(0, len(steps), every):
        s = steps[i]
        optimal = ("-", "-") if solution is None else (vector(solution.states[i]), vector(solution.controls[i]))
        print(
            f"| {i} | {s['obs'][0]:.2f} | {vector(s['obs'][1:])} | {vector(s['action'])} | {vector(s['centre'])} | "
            f"{s['value']:+.4f} | {to_come[i]:+.4f} | {optimal[0]} | {optimal[1]} |"
        )


if __name__ == "__main__":
    main()
