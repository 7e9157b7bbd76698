"""A trained agent as a feedback law: its greedy return from many initial states against J* from each.

    python -m sb3_bnaf.evaluate_states --algo gb_bnaf --env sb3_bnaf/VanDerPol-v0 -f logs [--exp-id N] [--grid K | --random N]
    python -m sb3_bnaf.evaluate_states --algo bnaf --env sb3_bnaf/Pendulum-v0 --model run1/model.zip run2/model.zip

The paper evaluates each problem from its one initial state z. Here the greedy policy plays from
every state of a set around z, and each return is compared with J*(z'), the optimum from that
state (:func:`sb3_bnaf.optimal.states.optimal_values`: for n <= 2 one dynamic programme gives all of
them, each refined by L-BFGS-B; for n >= 3 one solve per state, so keep the set small). Beside it,
the optimal *open-loop* control computed for z is replayed from each state: what a feedback law
buys over a plan, measured.

The set of states is the box z ± ``--box-fraction`` × span, where span_d is how far the optimal
path from z moves in component d (max over t of |x_d(t) − z_d|, at least 0.25): ``--grid K``
takes K points per component, ``--random N`` takes N uniform draws (reproducible with
``--seed``). Outputs under ``--out``: ``states.csv`` (every state and model), ``summary.md`` (the
median, 90th percentile and worst gap, and the share of states within the problem's target gap),
and for n = 2 ``heatmap.png``, the gap over the plane with z marked. ``--optima FILE`` keeps the
solver's J*(z') in an ``.npz``, so that other algorithms on the same states (same env, Δt, set)
reuse it instead of solving again.
"""

from __future__ import annotations

import argparse
import csv
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from sb3_bnaf.benchmark import TARGET_GAPS
from sb3_bnaf.common.evaluation import greedy_return
from sb3_bnaf.optimal.states import StateOptima

#: The smallest half-width of the box per component (a component the optimal path hardly moves).
MIN_SPAN = 0.25


def state_set(z: np.ndarray, path: np.ndarray, fraction: float, grid: int | None, random: int | None, seed: int) -> np.ndarray:
    """The initial states: a grid of ``grid`` points per component, or ``random`` draws, in z ± fraction · span."""
    if not 0 < fraction:
        raise ValueError(f"--box-fraction must be > 0, got {fraction}")
    span = np.maximum(np.abs(path - z).max(axis=0), MIN_SPAN)
    low, high = z - fraction * span, z + fraction * span
    if grid is not None:
        if grid < 2:
            raise ValueError(f"--grid must be >= 2 points per component, got {grid}")
        axes = [np.linspace(lo, hi, grid) for lo, hi in zip(low, high)]
        return np.stack([a.ravel() for a in np.meshgrid(*axes, indexing="ij")], axis=-1)
    if random is None or random < 1:
        raise ValueError(f"--random must be >= 1 states, got {random}")
    return np.random.default_rng(seed).uniform(low, high, size=(random, z.size))


def load_models(algo: str, env_id: str, args: argparse.Namespace) -> list[tuple[str, Any]]:
    """(name, model) for each ``--model`` path, or the Zoo's run ``-f``/``--exp-id``."""
    import stable_baselines3 as sb3
    from huggingface_sb3 import EnvironmentName
    from rl_zoo3.utils import get_model_path

    from sb3_bnaf.zoo import ALGO_CLASSES

    algo_class = ALGO_CLASSES.get(algo) or getattr(sb3, algo.upper(), None)
    if algo_class is None:
        raise ValueError(f"--algo: unknown algorithm {algo!r}; choose from {', '.join(ALGO_CLASSES)}, ddpg, td3, sac")
    if args.model:
        paths = [Path(p) for p in args.model]
    else:
        _, model_path, _ = get_model_path(args.exp_id, args.folder, algo, EnvironmentName(env_id), args.load_best)
        paths = [Path(model_path)]
    missing = [str(p) for p in paths if not p.exists()]
    if missing:
        raise FileNotFoundError(f"no such model: {', '.join(missing)}")
    return [(str(p), algo_class.load(p, device="cpu")) for p in paths]


def read_optima(path: Path, env_id: str, dt: float | None, states: np.ndarray) -> StateOptima | None:
    """The optima stored in ``path`` (see :func:`write_optima`), or None where it is absent or for other states."""
    if not path.exists():
        return None
    with np.load(path, allow_pickle=False) as stored:
        stored_dt = float(stored["dt"])
        same_dt = np.isnan(stored_dt) if dt is None else stored_dt == dt
        if not (str(stored["env_id"]) == env_id and same_dt and np.array_equal(stored["states"], states)):
            print(f"{path} holds the optima of other states (or another env or Δt): computing them again")
            return None
        return StateOptima(stored["states"], stored["values"], stored["controls"], str(stored["method"]))


def write_optima(path: Path, env_id: str, dt: float | None, optima: StateOptima) -> None:
    """Store J*(z') with what it is for (env, Δt and the states), for :func:`read_optima`."""
    path.parent.mkdir(parents=True, exist_ok=True)
    np.savez(
        path,
        env_id=env_id,
        dt=np.nan if dt is None else dt,
        states=optima.states,
        values=optima.values,
        controls=optima.controls,
        method=optima.method,
    )


def gap_statistics(gaps: np.ndarray, target: float) -> dict[str, float]:
    """Median, 90th percentile and worst gap, and the share of states within ``target``."""
    return dict(
        median=float(np.median(gaps)),
        p90=float(np.percentile(gaps, 90)),
        worst=float(gaps.max()),
        within=float(np.mean(gaps <= target)),
    )


def heatmap(states: np.ndarray, gaps: dict[str, np.ndarray], z: np.ndarray, labels: Sequence[str], path: Path) -> None:
    """The gap over the plane, one panel per policy (log colour scale), z marked: cells for a grid, dots otherwise."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import LogNorm

    fig, axes = plt.subplots(1, len(gaps), figsize=(4.4 * len(gaps) + 1.2, 4.0), squeeze=False, sharey=True)
    fig.set_layout_engine("constrained")
    values = np.concatenate(list(gaps.values()))
    norm = LogNorm(vmin=max(1e-4, values[values > 0].min(initial=1e-4)), vmax=max(values.max(), 1e-3))
    xs, ys = np.unique(states[:, 0]), np.unique(states[:, 1])
    is_grid = xs.size * ys.size == len(states) and xs.size > 1 and ys.size > 1
    for column, (ax, (title, gap)) in enumerate(zip(axes[0], gaps.items())):
        shown = np.maximum(gap, norm.vmin)
        if is_grid:  # cells centred on the grid points
            order = np.lexsort((states[:, 1], states[:, 0]))
            image = ax.pcolormesh(
                xs, ys, shown[order].reshape(xs.size, ys.size).T, cmap="magma_r", norm=norm, shading="nearest"
            )
        else:
            image = ax.scatter(states[:, 0], states[:, 1], c=shown, cmap="magma_r", norm=norm, s=120, marker="o")
        ax.plot(*z, marker="*", color="cyan", markersize=15, markeredgecolor="black", linestyle="none", label="z")
        ax.set_xlabel(labels[0])
        if column == 0:
            ax.set_ylabel(labels[1])
        ax.set_title(title, fontsize=9)
        ax.legend(loc="upper right", fontsize=8)
    fig.colorbar(image, ax=axes[0].tolist(), label="gap J*(z') − J(z')")
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--algo", required=True)
    parser.add_argument("--env", required=True)
    parser.add_argument("-f", "--folder", default="logs", help="the Zoo's log folder (without --model)")
    parser.add_argument("--exp-id", type=int, default=0, help="the Zoo's experiment id (0: the latest)")
    parser.add_argument("--load-best", action="store_true", help="the Zoo's best_model.zip")
    parser.add_argument("--model", nargs="+", default=None, help="saved models (e.g. the benchmark's model.zip checkpoints)")
    states_group = parser.add_mutually_exclusive_group()
    states_group.add_argument("--grid", type=int, default=None, metavar="K", help="K points per state component")
    states_group.add_argument("--random", type=int, default=None, metavar="N", help="N random states")
    parser.add_argument(
        "--dt", type=float, default=None, help="the environment's step (e.g. the Δt sweep's models; default: the env's)"
    )
    parser.add_argument("--box-fraction", type=float, default=0.5)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--dp-points", type=int, default=None, help="points per dimension of the one DP grid (n <= 2; 201)")
    parser.add_argument(
        "--max-iter",
        type=int,
        default=None,
        help="L-BFGS-B iterations refining each state's DP rollout (default 100; with a solve per state, solve()'s own)",
    )
    parser.add_argument(
        "--solve-per-state",
        action="store_true",
        help="a full solve() per state also for n <= 2 (slower; for states whose paths spread too wide for one DP grid)",
    )
    parser.add_argument(
        "--optima",
        type=Path,
        default=None,
        metavar="FILE",
        help="an .npz of J*(z') for the states: read where it holds the same env, Δt and states, else computed and "
        "written (the solve per state is the cost; other algorithms on the same states reuse it)",
    )
    parser.add_argument("--out", type=Path, default=None, help="default: states/<env>_<algo>")
    argv = list(sys.argv[1:] if argv is None else argv)
    args = parser.parse_args(argv)
    from sb3_bnaf.optimal import solve
    from sb3_bnaf.optimal.states import open_loop_returns, optimal_values

    if args.dt is not None and not 0 < args.dt <= 1:
        parser.error(f"--dt: the step must be in (0, 1], got {args.dt}")
    env_kwargs = {} if args.dt is None else {"dt": args.dt}
    env = gym.make(args.env, **env_kwargs)
    base = env.unwrapped
    if not hasattr(base, "problem"):
        parser.error(f"--env: {args.env} is not one of this package's problems (it needs a known optimum)")
    if args.grid is None and args.random is None:
        args.grid = 5 if base.problem.n <= 2 else None
        args.random = None if base.problem.n <= 2 else 8
    env.close()
    out = args.out or Path("states") / f"{args.env.split('/')[-1]}_{args.algo}"
    out.mkdir(parents=True, exist_ok=True)
    models = load_models(args.algo, args.env, args)
    reference = solve(args.env, **env_kwargs)
    z = np.asarray(base.initial_state, dtype=np.float64)
    states = state_set(z, reference.states, args.box_fraction, args.grid, args.random, args.seed)
    per_state = base.problem.n > 2 or args.solve_per_state
    if per_state:
        print(f"n = {base.problem.n}: one solve() per state for {len(states)} states (minutes each on 2 cores)")
    # The one DP's rollouts start near their optima: 100 iterations refine them (a full solve takes its own).
    max_iter = args.max_iter if per_state or args.max_iter is not None else 100
    optima = read_optima(args.optima, args.env, args.dt, states) if args.optima is not None else None
    if optima is None:
        optima = optimal_values(
            args.env,
            states,
            dp_points=args.dp_points,
            max_iter=max_iter,
            seed=args.seed,
            verbose=True,
            per_state=args.solve_per_state,
            **env_kwargs,
        )
        if args.optima is not None:
            write_optima(args.optima, args.env, args.dt, optima)
    else:
        print(f"J*(z') of the {len(states)} states read from {args.optima} ({optima.method})")
    # An accuracy check: where z itself is in the set (an odd grid), its J* against the stored one.
    at_z = np.flatnonzero(np.all(np.isclose(states, z), axis=1))
    solved_at_z = float(optima.values[at_z[0]]) if at_z.size else float("nan")
    open_loop = open_loop_returns(args.env, states, reference.controls, **env_kwargs)
    all_returns = [
        np.array([greedy_return(model, args.env, initial_state=list(s), **env_kwargs) for s in states]) for _, model in models
    ]
    # J*(z') is the best return of any control sequence: where the plan or a policy returned more than the
    # solve found (a few 1e-3 at 100 iterations), that return is the better known value.
    best_known = np.max([optima.values, open_loop, *all_returns], axis=0)
    improved = int(np.sum(best_known > optima.values))
    optima = StateOptima(optima.states, best_known, optima.controls, optima.method)
    rows = []
    policy_gaps = []
    for (name, _), returns in zip(models, all_returns):
        policy_gaps.append(optima.values - returns)
        rows += [
            dict(model=name, **{f"x{d + 1}": s[d] for d in range(z.size)}, optimum=j, policy=r, open_loop=o)
            for s, j, r, o in zip(states, optima.values, returns, open_loop)
        ]
    with open(out / "states.csv", "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    target = TARGET_GAPS.get(args.env, 0.1)
    table = {
        **{f"policy {name}": gap_statistics(g, target) for (name, _), g in zip(models, policy_gaps)},
        f"policy, all {len(models)} models": gap_statistics(np.concatenate(policy_gaps), target),
        "open loop (the optimal controls from z)": gap_statistics(optima.values - open_loop, target),
    }
    lines = [
        f"# {args.algo} on {args.env}{'' if args.dt is None else f' (Δt = {args.dt:g})'} from {len(states)} initial states",
        "",
        f"`python -m sb3_bnaf.evaluate_states {' '.join(argv)}`",
        "",
        f"States: z = {np.round(z, 4).tolist()} ± {args.box_fraction} × span, span = "
        f"{np.round(np.maximum(np.abs(reference.states - z).max(axis=0), MIN_SPAN), 4).tolist()} "
        f"({'a ' + str(args.grid) + '-point grid per component' if args.grid else str(args.random) + ' random states'}). "
        f"J*(z'): {optima.method}"
        + ("" if per_state else f" ({max_iter} iterations each)")
        + f". Target gap {target}."
        + (
            f" At z itself the solve gives {solved_at_z:.5f} against the full solve's {reference.value:.5f}."
            if at_z.size
            else ""
        )
        + f" On {improved} of the {len(states)} states a policy or the plan returned more than the solve: that return is J*.",
        "",
        "| policy | median gap | 90th percentile | worst | share within the target |",
        "|---|---|---|---|---|",
        *(f"| {k} | {v['median']:.4f} | {v['p90']:.4f} | {v['worst']:.4f} | {v['within']:.0%} |" for k, v in table.items()),
    ]
    if z.size == 2:
        labels = list(base.problem.state_labels or ("x1", "x2"))
        panels = {f"learned policy (median of {len(models)})": np.median(policy_gaps, axis=0)}
        panels["open loop: the optimal controls from z"] = optima.values - open_loop
        heatmap(states, panels, z, labels, out / "heatmap.png")
        lines += ["", "![the gap over the plane](heatmap.png)"]
    (out / "summary.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
