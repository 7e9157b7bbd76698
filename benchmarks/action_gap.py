"""How much one step's action is worth to the optimal Q-function: the action gap of Q*.

    python benchmarks/action_gap.py [--envs sb3_bnaf/TargetProblem-v0] [--out benchmarks/results/action_gap.md]

For each problem, at five steps i of the optimal trajectory (``sb3_bnaf.optimal.solve``), the
script measures the action gap

    gap(u) = V*(t_i, x_i) - Q*(t_i, x_i, u),

the return lost by taking the action u at step i instead of the optimal one when every later
action is optimal again. Q*(t_i, x_i, u) is the running reward of u plus the best return found
from the state u leads to: L-BFGS-B on the later actions, started from the optimal tail and, on a
second try, along a path from u* to u (see :func:`action_return`). V*(t_i, x_i) is the best of the
same refinement with the first action free and of the Q*(u) found, since V* >= Q*(u) for every u.
Every value found is the return of some control sequence, a lower bound of the true one; where
the solver misses the optimal tail after u, the gap is over-estimated. ``--thorough`` solves for
the optimal trajectory with the solver's thorough setting, whose tails are closer to optimal;
``--global-tails`` (n <= 2) also solves every tail by the solver's dynamic programming, a global
method, which an unstable system (Van der Pol, whose origin repels) needs after a large change of
the first action.

The actions u are the corners of the box U (where a gap is largest for these problems). Beside
each measured gap is Theorem 1's prediction dt_k (u - u*)^T r (u - u*): its advantage with
mu~ = u*, which holds where u* is inside U, up to terms of higher order in dt_k (on a linear-
quadratic problem the exact gap adds (u - u*)^2 dt_k^2 / (1 + (N - 1) dt_k), N steps left; see
the tests). The last column puts the largest gap of a step beside what the whole control
sequence is worth, J* - J(u = centre of U at every step): the fraction of the return that the
greedy action of one step decides (the median step, and the largest). A critic has to resolve Q
to that precision, from Bellman targets built on its own V, before its greedy action is right.
"""

from __future__ import annotations

import argparse
import dataclasses
import itertools
import platform
import sys
from pathlib import Path

import numpy as np
from tqdm.auto import tqdm

from sb3_bnaf.optimal import Discretised, OptimalSolution, is_autonomous, refine, solve
from sb3_bnaf.problems.env import ControlProblemEnv

ENV_IDS = ("sb3_bnaf/VanDerPol-v0", "sb3_bnaf/Pendulum-v0", "sb3_bnaf/DubinsCar-v0", "sb3_bnaf/TargetProblem-v0")


GLOBAL_DP_POINTS = 161  # grid points per state dimension of a tail's DP (its rollout is refined by L-BFGS-B)


def tail_problem(solution: OptimalSolution, state: np.ndarray, num_steps: int) -> Discretised:
    """The problem of the last ``num_steps`` steps from ``state`` (the problems are autonomous)."""
    return Discretised(solution.problem, solution.dt, num_steps, solution.integrator, solution.substeps, state)


def check_autonomous(solution: OptimalSolution) -> None:
    """Raise unless f, g, q and r are independent of t: a tail is solved as a problem starting at t = 0."""
    disc = tail_problem(solution, solution.initial_state, solution.num_steps)
    box = np.stack([solution.states.min(axis=0) - 1.0, solution.states.max(axis=0) + 1.0], axis=1)
    if not is_autonomous(disc, box, np.random.default_rng(0)):
        raise ValueError(
            f"action_gap.py needs an autonomous problem (f, g, q and r independent of t); {solution.problem_name!r} is not"
        )


def global_return(solution: OptimalSolution, state: np.ndarray, num_steps: int) -> float:
    """J* of the last ``num_steps`` steps from ``state``, by the solver's dynamic programming (n <= 2)."""
    if solution.problem.n > 2:
        raise ValueError(
            f"--global-tails needs n <= 2 (dynamic programming); {solution.problem_name!r} has n = {solution.problem.n}"
        )
    problem = dataclasses.replace(solution.problem, horizon=num_steps * solution.dt)
    env = ControlProblemEnv(problem, solution.dt, solution.integrator, solution.substeps, initial_state=state)
    if env.num_steps != num_steps:
        raise RuntimeError(f"the tail environment has {env.num_steps} steps, expected {num_steps}")
    return solve(env, method="dp", dp_points=GLOBAL_DP_POINTS).value


def free_return(solution: OptimalSolution, step: int, max_iter: int, global_tails: bool = False) -> float:
    """The best return found from step ``step`` of the optimal trajectory (all actions free).

    The tail of the optimal controls, refined by at most ``max_iter`` L-BFGS-B iterations; with
    ``global_tails`` also the tail's own dynamic-programming solve.
    """
    state, remaining = solution.states[step], solution.num_steps - step
    tail = tail_problem(solution, state, remaining)
    warm = solution.controls[step:]
    value, _ = refine(tail, warm, max_iter)
    value = max(value, tail.simulate(warm)[0])
    return max(value, global_return(solution, state, remaining)) if global_tails else value


def _after_action(solution: OptimalSolution, step: int, action: np.ndarray) -> tuple[float, np.ndarray]:
    """The running reward of ``action`` at step ``step`` of the optimal trajectory, and the state it leads to."""
    state = solution.states[step]
    _, states = tail_problem(solution, state, 1).simulate(action[None])
    running_reward = -solution.problem.running_cost_scalar(step * solution.dt, tuple(state), tuple(action)) * solution.dt
    return running_reward, states[1]


def _fixed_first_action(
    solution: OptimalSolution, step: int, action: np.ndarray, warm: np.ndarray, max_iter: int
) -> tuple[float, np.ndarray]:
    """The return with ``action`` at step ``step`` and the later actions refined from ``warm``, and those actions."""
    remaining = solution.num_steps - step
    if remaining == 1:  # the last step: its reward includes the terminal reward sigma
        return tail_problem(solution, solution.states[step], 1).simulate(action[None])[0], warm
    running_reward, next_state = _after_action(solution, step, action)
    tail = tail_problem(solution, next_state, remaining - 1)
    value, controls = refine(tail, warm, max_iter)
    warm_value = tail.simulate(warm)[0]
    return (running_reward + value, controls) if value >= warm_value else (running_reward + warm_value, warm)


def action_return(
    solution: OptimalSolution, step: int, action: np.ndarray, max_iter: int, global_tails: bool = False
) -> float:
    """The best return found from step ``step`` of the optimal trajectory with its first action fixed.

    The later actions are refined twice, keeping the better: from the optimal tail directly, and
    along a path from u* to ``action`` (halfway first, then the whole way, each refinement
    starting from the one before). After a large change of the first action the optimal open-loop
    tail can be a poor start, above all on an unstable system; on Van der Pol (whose origin repels)
    neither try recovers after u = -1 at step 0 (a gap of 1.56, where the tail's dynamic
    programming gives 0.008). With ``global_tails`` that solve replaces the path.
    Every value is a return some control sequence gets, so a lower bound of Q*.
    """
    warm = solution.controls[step + 1 :]
    direct, _ = _fixed_first_action(solution, step, action, warm, max_iter)
    if solution.num_steps - step == 1:
        return direct
    if global_tails:
        running_reward, next_state = _after_action(solution, step, action)
        return max(direct, running_reward + global_return(solution, next_state, solution.num_steps - step - 1))
    u_star = solution.controls[step]
    _, halfway = _fixed_first_action(solution, step, (u_star + action) / 2, warm, max_iter)
    along_path, _ = _fixed_first_action(solution, step, action, halfway, max_iter)
    return max(direct, along_path)


def predicted_gap(solution: OptimalSolution, step: int, action: np.ndarray) -> float:
    """Theorem 1's advantage with mu~ = u*: dt_k (u - u*)^T r (u - u*)."""
    difference = action - solution.controls[step]
    r = np.asarray(solution.problem.r(step * solution.dt, solution.states[step]), dtype=np.float64)
    return float(solution.dt * difference @ r @ difference)


def analyse(env_id: str, max_iter: int, thorough: bool, global_tails: bool) -> list[str]:
    """The markdown rows of one problem."""
    solution = solve(env_id, thorough=thorough)
    check_autonomous(solution)
    low, high = np.asarray(solution.problem.low, dtype=np.float64), np.asarray(solution.problem.high, dtype=np.float64)
    corners = [np.array(corner) for corner in itertools.product(*zip(low, high))]
    k = solution.num_steps
    steps = sorted({0, k // 4, k // 2, (3 * k) // 4, k - 1})
    centre_return = tail_problem(solution, solution.initial_state, k).simulate(np.tile((low + high) / 2, (k, 1)))[0]
    worth = solution.value - centre_return
    rows = []
    largest_per_step = []
    for step in tqdm(steps, desc=env_id, file=sys.stderr):
        returns = [action_return(solution, step, corner, max_iter, global_tails) for corner in corners]
        value = max(free_return(solution, step, max_iter, global_tails), *returns)  # V* >= Q*(u) for every u
        u_star = solution.controls[step]
        margin = 1e-3 * (high - low) / 2
        inside = bool(np.all((u_star > low + margin) & (u_star < high - margin)))
        gaps = [value - corner_return for corner_return in returns]
        predictions = [predicted_gap(solution, step, corner) for corner in corners]
        largest_per_step.append(max(gaps))
        cells = "; ".join(
            f"{np.array2string(corner, precision=2)}: {gap:.2e} ({prediction:.2e})"
            for corner, gap, prediction in zip(corners, gaps, predictions)
        )
        rows.append(
            f"| {env_id} | {step} | {np.array2string(u_star, precision=3)} | {'yes' if inside else 'no'} | {cells} | |"
        )
    typical, largest = float(np.median(largest_per_step)), max(largest_per_step)
    rows.append(
        f"| {env_id} | all | | | largest gap per step: median {typical:.2e}, max {largest:.2e}; "
        f"J* = {solution.value:.4f}, J(centre) = {centre_return:.4f} | {typical / worth:.1e}, {largest / worth:.1e} |"
    )
    return rows


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--envs", default=",".join(ENV_IDS), help="comma-separated env ids")
    parser.add_argument("--out", type=Path, default=Path("benchmarks/results/action_gap.md"))
    parser.add_argument("--max-iter", type=int, default=300, help="L-BFGS-B iterations per tail (default 300)")
    parser.add_argument(
        "--thorough", action="store_true", help="solve for the optimal trajectory with solve(thorough=True) (minutes)"
    )
    parser.add_argument(
        "--global-tails",
        action="store_true",
        help="also solve every tail by dynamic programming (problems with n <= 2 only; minutes per step)",
    )
    args = parser.parse_args(argv)
    lines = [
        "# The action gap of Q* along the optimal trajectory",
        "",
        f"Made by `python benchmarks/action_gap.py --envs {args.envs} --max-iter {args.max_iter}"
        f"{' --thorough' if args.thorough else ''}{' --global-tails' if args.global_tails else ''}` "
        f"(Python {platform.python_version()}, {platform.machine()}).",
        "Per step: the optimal action u*, whether it is inside U, and per corner u of U the measured gap",
        "V* - Q*(u) with Theorem 1's prediction dt_k (u - u*)^T r (u - u*) in brackets. Last row: the largest",
        "gap of each step (over the corners), its median and maximum over the steps, and both as fractions of",
        "J* - J(centre), what the whole control sequence is worth.",
        "",
        "| problem | step i | u* | inside U | gap per corner (Theorem 1) | largest gap / (J* - J(centre)): median, max |",
        "|---|---|---|---|---|---|",
    ]
    for env_id in args.envs.split(","):
        lines.extend(analyse(env_id, args.max_iter, args.thorough, args.global_tails))
        args.out.write_text("\n".join(lines) + "\n", encoding="utf-8")  # incremental: one problem at a time
    print("\n".join(lines))


if __name__ == "__main__":
    main()
