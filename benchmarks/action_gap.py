"""How much one step's action is worth to the optimal Q-function: the action gap of Q*.

    python benchmarks/action_gap.py [--envs sb3_bnaf/TargetProblem-v0] [--out benchmarks/results/action_gap.md]

For each problem, at a few steps i of the optimal trajectory (``sb3_bnaf.optimal.solve`` at its
defaults), the script measures the action gap

    gap(u) = V*(t_i, x_i) - Q*(t_i, x_i, u),

the return lost by taking the action u at step i instead of the optimal one when every later
action is optimal again. Q*(t_i, x_i, u) is the running reward of u plus the optimal return from
the state u leads to, found by L-BFGS-B from the optimal tail (warm start); V* is the same
refinement with the first action free, so both sides carry the same solver error. A local
refinement can only under-estimate Q*, so a measured gap is an upper bound of the true one
wherever the refinement of V* found the global optimum of the tail.

The actions u are the corners of the box U (where a gap is largest for these problems); beside
each measured gap is Theorem 1's prediction dt_k (u - u*)^T r (u - u*), exact to O(dt_k) when
the optimal action u* is inside U (then mu~ = u*). The last columns put the largest gap beside
what the whole control sequence is worth, J* - J(u = centre of U at every step): the fraction of
the return that the greedy action of one step decides (the median step, and the largest). A critic has to resolve Q to that
precision, from Bellman targets whose errors are of the order of V's, before its greedy action is
right.
"""

from __future__ import annotations

import argparse
import itertools
import platform
import sys
from pathlib import Path

import numpy as np
from tqdm.auto import tqdm

from sb3_bnaf.optimal import OptimalSolution, _Discretised, _is_autonomous, _refine, solve

ENV_IDS = ("sb3_bnaf/VanDerPol-v0", "sb3_bnaf/Pendulum-v0", "sb3_bnaf/DubinsCar-v0", "sb3_bnaf/TargetProblem-v0")


def tail_problem(solution: OptimalSolution, state: np.ndarray, num_steps: int) -> _Discretised:
    """The problem of the last ``num_steps`` steps from ``state`` (the problems are autonomous)."""
    return _Discretised(solution.problem, solution.dt, num_steps, solution.integrator, solution.substeps, state)


def check_autonomous(solution: OptimalSolution) -> None:
    """Raise unless f, g, q and r are independent of t: a tail is solved as a problem starting at t = 0."""
    disc = tail_problem(solution, solution.initial_state, solution.num_steps)
    box = np.stack([solution.states.min(axis=0) - 1.0, solution.states.max(axis=0) + 1.0], axis=1)
    if not _is_autonomous(disc, box, np.random.default_rng(0)):
        raise ValueError(
            f"action_gap.py needs an autonomous problem (f, g, q and r independent of t); {solution.problem_name!r} is not"
        )


def optimal_return(solution: OptimalSolution, step: int, first_action: np.ndarray | None, max_iter: int) -> float:
    """The best return from step ``step`` of the optimal trajectory, with its first action fixed or free.

    The tail is refined by at most ``max_iter`` L-BFGS-B iterations from the optimal tail.
    """
    state, remaining = solution.states[step], solution.num_steps - step
    warm = solution.controls[step:]
    if first_action is None:
        value, _ = _refine(tail_problem(solution, state, remaining), warm, max_iter)
        return max(value, tail_problem(solution, state, remaining).simulate(warm)[0])
    one_step = tail_problem(solution, state, 1)
    if remaining == 1:  # the last step: its reward includes the terminal reward sigma
        return one_step.simulate(first_action[None])[0]
    _, states = one_step.simulate(first_action[None])
    running_reward = -solution.problem.running_cost_scalar(step * solution.dt, tuple(state), tuple(first_action)) * solution.dt
    tail = tail_problem(solution, states[1], remaining - 1)
    value, _ = _refine(tail, warm[1:], max_iter)
    return running_reward + max(value, tail.simulate(warm[1:])[0])


def predicted_gap(solution: OptimalSolution, step: int, action: np.ndarray) -> float:
    """Theorem 1's advantage with mu~ = u*: dt_k (u - u*)^T r (u - u*)."""
    difference = action - solution.controls[step]
    r = np.asarray(solution.problem.r(step * solution.dt, solution.states[step]), dtype=np.float64)
    return float(solution.dt * difference @ r @ difference)


def analyse(env_id: str, max_iter: int) -> list[str]:
    """The markdown rows of one problem."""
    solution = solve(env_id)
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
        value = optimal_return(solution, step, None, max_iter)
        u_star = solution.controls[step]
        inside = bool(np.all((u_star > low + 1e-6) & (u_star < high - 1e-6)))
        gaps = [max(0.0, value - optimal_return(solution, step, corner, max_iter)) for corner in corners]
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
    args = parser.parse_args(argv)
    lines = [
        "# The action gap of Q* along the optimal trajectory",
        "",
        f"Made by `python benchmarks/action_gap.py --max-iter {args.max_iter}` "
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
        lines.extend(analyse(env_id, args.max_iter))
        args.out.write_text("\n".join(lines) + "\n", encoding="utf-8")  # incremental: one problem at a time
    print("\n".join(lines))


if __name__ == "__main__":
    main()
