"""NAF, BNAF, RB-BNAF and GB-BNAF against the Zoo's DDPG, TD3 and SAC on gymnasium's Pendulum-v1 (issue #18).

    python benchmarks/gym_pendulum.py [--algos naf,bnaf,rb_bnaf,gb_bnaf,ddpg,td3,sac] [--seeds 0,1,2,3,4] \\
        [--csv benchmarks/results/gym_pendulum.csv] [--report docs/benchmark/GYM_PENDULUM.md]

Each run is built by the Zoo's experiment manager from the hyperparameter file it reads by
default (``hyperparams/<algo>.yml``' ``Pendulum-v1`` entry for the package's algorithms and DDPG; the
Zoo's own files for TD3 and SAC), trained for the file's ``n_timesteps`` (20k steps), and evaluated
on 10 deterministic episodes of a separately seeded environment (seed 1000 + the run's seed).
One CSV row per run, written when it finishes: a rerun skips finished runs.
"""

from __future__ import annotations

import argparse
import csv
import os
import sys
from pathlib import Path

import numpy as np

ENV_ID = "Pendulum-v1"
ALGOS = ("naf", "bnaf", "rb_bnaf", "gb_bnaf", "ddpg", "td3", "sac")
FIELDS = ("algo", "seed", "timesteps", "mean_return", "std_return", "config")


def train_and_evaluate(algo: str, seed: int, episodes: int, steps: int | None = None) -> dict:
    import gymnasium as gym
    import torch as th
    from stable_baselines3.common.evaluation import evaluate_policy
    from stable_baselines3.common.monitor import Monitor

    from sb3_bnaf.zoo import ExperimentManager, default_config, file_entries, register

    register()
    th.set_num_threads(1)
    config = default_config(algo, ENV_ID)
    if config is None:
        import rl_zoo3

        config = str(Path(rl_zoo3.__file__).parent / "hyperparams" / f"{algo}.yml")
    if steps is None:
        steps = int(float(file_entries(Path(config))[ENV_ID]["n_timesteps"]))
    args = argparse.Namespace(algo=algo, env=ENV_ID, seed=seed, n_timesteps=steps)
    log_dir = Path("benchmarks/runs/gym_pendulum") / f"{algo}_seed{seed}"
    manager = ExperimentManager(
        args, algo, ENV_ID, str(log_dir), n_timesteps=steps, eval_freq=-1, config=config, seed=seed, verbose=0, device="cpu"
    )
    model, _ = manager.setup_experiment()
    model.learn(steps)
    eval_env = Monitor(gym.make(ENV_ID))
    eval_env.reset(seed=1000 + seed)
    mean, std = evaluate_policy(model, eval_env, n_eval_episodes=episodes, deterministic=True)
    return dict(
        algo=algo, seed=seed, timesteps=steps, mean_return=f"{mean:.2f}", std_return=f"{std:.2f}", config=_short(config)
    )


def _short(config: str) -> str:
    """The file as ``package/hyperparams/<algo>.yml`` (not this machine's absolute path)."""
    path = Path(config)
    return f"{path.parent.parent.name}/{path.parent.name}/{path.name}"


def report(csv_path: Path, out: Path) -> str:
    rows = list(csv.DictReader(open(csv_path)))
    lines = [
        "# Pendulum-v1: the NAF family against the Zoo's DDPG, TD3 and SAC",
        "",
        f"Made by `python benchmarks/gym_pendulum.py --csv {csv_path}`: each algorithm's default settings for "
        "Pendulum-v1 (hyperparams/<algo>.yml, the Zoo's files for TD3 and SAC), 20k steps, the mean return of 10 "
        "deterministic episodes per run (an evaluation environment seeded 1000 + seed). Per algorithm: the median over "
        "seeds and [min, max]. gymnasium counts Pendulum-v1 as solved around -150 to -200.",
        "",
        "| algorithm | seeds | median return | [min, max] | per seed |",
        "|---|---|---|---|---|",
    ]
    for algo in ALGOS:
        values = [(int(r["seed"]), float(r["mean_return"])) for r in rows if r["algo"] == algo]
        if not values:
            continue
        returns = np.array([v for _, v in sorted(values)])
        per_seed = ", ".join(f"{v:.1f}" for _, v in sorted(values))
        lines.append(
            f"| {algo} | {len(returns)} | {np.median(returns):.1f} | [{returns.min():.1f}, {returns.max():.1f}] | {per_seed} |"
        )
    text = "\n".join(lines) + "\n"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(text)
    return text


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--algos", default=",".join(ALGOS))
    parser.add_argument("--seeds", default="0,1,2,3,4")
    parser.add_argument("--episodes", type=int, default=10, help="evaluation episodes per run")
    parser.add_argument("--steps", type=int, default=None, help="training steps (default: the file's n_timesteps, 20k)")
    parser.add_argument("--csv", type=Path, default=Path("benchmarks/results/gym_pendulum.csv"))
    parser.add_argument("--report", type=Path, default=Path("docs/benchmark/GYM_PENDULUM.md"))
    args = parser.parse_args(argv)
    done = set()
    if args.csv.exists():
        done = {(r["algo"], int(r["seed"])) for r in csv.DictReader(open(args.csv))}
    for seed in (int(s) for s in args.seeds.split(",")):
        for algo in args.algos.split(","):
            if algo not in ALGOS:
                parser.error(f"--algos: unknown {algo!r}; choose from {', '.join(ALGOS)}")
            if (algo, seed) in done:
                continue
            row = train_and_evaluate(algo, seed, args.episodes, args.steps)
            new = not args.csv.exists()
            args.csv.parent.mkdir(parents=True, exist_ok=True)
            with open(args.csv, "a", newline="") as f:
                writer = csv.DictWriter(f, fieldnames=FIELDS)
                if new:
                    writer.writeheader()
                writer.writerow(row)
                f.flush()
                os.fsync(f.fileno())
            print(f"{algo} seed {seed}: {row['mean_return']} +- {row['std_return']}", file=sys.stderr)
    print(report(args.csv, args.report))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
