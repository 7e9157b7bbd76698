"""The command line ``python -m sb3_bnaf.optimal`` (also ``sb3-bnaf optimal``): :func:`main`.

It lives outside ``__main__.py`` so that the package can re-export :func:`main` without
importing ``__main__`` (which ``python -m`` would then warn about).
"""

from __future__ import annotations

import argparse
import contextlib
import platform
from collections.abc import Sequence
from pathlib import Path

import gymnasium as gym

from sb3_bnaf.optimal.plot import plot_solution
from sb3_bnaf.optimal.reference import NOTES_VALUES, data_path, reference_value, write_reference
from sb3_bnaf.optimal.solver import resample_controls, solve

__all__ = ["main"]


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m sb3_bnaf.optimal``: solve one or all problems, print J*, optionally plot/store."""
    parser = argparse.ArgumentParser(prog="python -m sb3_bnaf.optimal", description=main.__doc__)
    parser.add_argument("--env", required=True, help=f"a registered id or 'all' ({', '.join(NOTES_VALUES)})")
    parser.add_argument("--dt", type=float, default=None, help="the env's dt (default: the env's default, 0.1)")
    parser.add_argument("--integrator", choices=("rk4", "euler"), default=None)
    parser.add_argument("--substeps", type=int, default=None)
    parser.add_argument("--thorough", action="store_true", help="more effort (for regenerating the stored values)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument(
        "--dp-points", default=None, help="DP grid points per state dimension, comma-separated for several grids (n <= 2)"
    )
    parser.add_argument("--max-iter", type=int, default=None, help="L-BFGS-B iterations of a full refinement")
    parser.add_argument(
        "--start-from-dt",
        type=float,
        default=None,
        help="also refine the optimum at this other step, resampled to --dt (a finer step's optimum is at least "
        "about a coarser one's; the global stage alone can miss that at a fine step)",
    )
    parser.add_argument("--plot", default=None, help="write a PNG of the solution (with --env all: one per problem)")
    parser.add_argument("--write", action="store_true", help="store the value in the package data (default settings only)")
    parser.add_argument("--quiet", action="store_true", help="no progress bars")
    args = parser.parse_args(argv)

    env_ids = list(NOTES_VALUES) if args.env == "all" else [args.env]
    env_kwargs = {key: v for key in ("dt", "integrator", "substeps") if (v := getattr(args, key)) is not None}
    if args.write and set(env_kwargs) - {"dt"}:
        parser.error("--write stores values for the default integrator and sub-steps only (drop --integrator/--substeps)")
    effort = {}
    if args.dp_points is not None:
        try:
            effort["dp_points"] = [int(p) for p in args.dp_points.split(",")]
        except ValueError:
            parser.error(f"argument --dp-points: comma-separated integers expected, got {args.dp_points!r}")
        if min(effort["dp_points"]) < 3:
            parser.error(f"argument --dp-points: at least 3 points per dimension, got {args.dp_points!r}")
    if args.max_iter is not None:
        if args.max_iter < 1:
            parser.error(f"argument --max-iter: must be >= 1, got {args.max_iter}")
        effort["max_iter"] = args.max_iter
    total = 0.0
    for env_id in env_ids:
        guesses = []
        if args.start_from_dt is not None:
            coarse = solve(env_id, seed=args.seed, verbose=not args.quiet, **{**env_kwargs, "dt": args.start_from_dt})
            base = gym.make(env_id, **env_kwargs).unwrapped
            guesses.append(resample_controls(coarse.controls, coarse.dt, base.num_steps, base.dt_k))
        solution = solve(
            env_id,
            thorough=args.thorough,
            seed=args.seed,
            verbose=not args.quiet,
            initial_guesses=guesses,
            **effort,
            **env_kwargs,
        )
        total += solution.solve_time
        line = f"{solution.problem_name} ({env_id}): J* = {solution.value:.8f}  (k = {solution.num_steps}"
        line += f", {solution.solve_time:.1f} s)"
        if not set(env_kwargs) - {"dt"}:
            with contextlib.suppress(KeyError, FileNotFoundError):
                line += f"  stored: {reference_value(env_id, env_kwargs.get('dt')):.8f}"
        if not env_kwargs and env_id in NOTES_VALUES:
            line += f"  notes: {NOTES_VALUES[env_id]}"
        print(line)
        print(f"    {solution.method}")
        if args.plot:
            path = Path(args.plot)
            if len(env_ids) > 1:
                path = path.with_name(f"{path.stem}_{env_id.split('/')[-1]}{path.suffix or '.png'}")
            print(f"    plot: {plot_solution(solution, path)}")
        if args.write:
            command = f"python -m sb3_bnaf.optimal --env {env_id}" + (" --thorough" if args.thorough else "") + " --write"
            flags = (
                ("--dt", args.dt),
                ("--start-from-dt", args.start_from_dt),
                ("--seed", args.seed or None),
                ("--dp-points", args.dp_points),
                ("--max-iter", args.max_iter),
            )
            for flag, value in flags:
                if value is not None:
                    command = command.replace(" --write", f" {flag} {value} --write")
            stored = write_reference(solution, command)
            print(f"    {'stored in' if stored else 'kept the better stored value in'} {data_path()}")
    if len(env_ids) > 1:
        print(f"total {total:.1f} s on {platform.node() or 'this machine'}")
    return 0
