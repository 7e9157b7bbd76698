"""The paper's experiment (section 5.4, Figure 1): five algorithms x four problems x seeds, resumable.

    python -m sb3_bnaf.benchmark [--workers 2] [--algos naf,ddpg] [--envs sb3_bnaf/VanDerPol-v0]
                                 [--seeds 0,1] [--episodes 1000] [--eval-every 20]
    python -m sb3_bnaf.benchmark report      # figures and RESULTS.md from the CSV

Each run (algorithm, problem, seed) is built by the RL Zoo's experiment manager from the
project's ``hyperparams/<algo>.yml`` (the same code path as ``python -m sb3_bnaf.train``) and
trained by SB3's ``learn``. Every ``--eval-every`` episodes (and before training) the greedy policy
plays one deterministic episode; the problems are deterministic, so one episode is its exact
return. Each evaluation is appended to ``benchmarks/results/paper.csv``
(``algo,env,seed,episode,greedy_return,total_variation``, the last the greedy control's sum of
|u_{i+1} - u_i|; a CSV from before it keeps its five columns) right after the run's checkpoint (model, replay buffer,
noise and random state, taken between two steps) is written, so an interrupted benchmark loses
at most the episodes since the last checkpoint of each run in progress; a rerun skips finished
runs and resumes the others, each as if it had not been interrupted. A run whose final row is in
the CSV counts as finished even where its checkpoints are not (another machine); an unfinished
one without its checkpoint restarts and its rows are replaced.

Variants for tuning go through the same path: ``--hyperparams learning_rate:"'lin_1e-3'"`` overrides
the files as the Zoo's flag does, ``--conf-file hyperparams/tuned/rb_bnaf.yml`` reads another file
(write both to their own ``--csv`` and ``--runs-dir``; their report goes beside that CSV), and
``--torch-compile`` compiles the NAF family's loss (faster; the same settings).
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from rl_zoo3.utils import StoreDict

from sb3_bnaf.benchmark.cluster import CLUSTER_EXTRA, run_on_cluster
from sb3_bnaf.benchmark.report import report, update_readme
from sb3_bnaf.benchmark.results import (
    BENCHMARK_ALGOS,
    DEFAULT_CSV,
    DEFAULT_OUT_DIR,
    DEFAULT_RUNS,
    PAPER_ALGOS,
    PAPER_ENVS,
    dt_csv,
)
from sb3_bnaf.benchmark.runs import RunSpec, run_all


# =================================================================================== CLI
def _check_conf_file(parser: argparse.ArgumentParser, conf: Path, algos: list[str], envs: list[str]) -> None:
    """A hyperparameter file is one algorithm's (as the Zoo's --conf-file): one --algos, an entry per --envs."""
    from sb3_bnaf.zoo.config import file_entries

    if not conf.is_file():
        parser.error(f"--conf-file: no such file {str(conf)!r}")
    if len(algos) != 1:
        parser.error(f"--conf-file holds one algorithm's settings: select one with --algos (got {','.join(algos)})")
    entries = file_entries(conf)
    missing = [env_id for env_id in envs if env_id not in entries]
    if missing:
        parser.error(f"--conf-file: {conf} has no entry for {', '.join(missing)}; select its environments with --envs")


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(
        prog="python -m sb3_bnaf.benchmark", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("command", nargs="?", default="run", choices=("run", "report"))
    parser.add_argument("--workers", type=int, default=2, help="local worker processes (without --scheduler)")
    parser.add_argument(
        "--scheduler",
        default=None,
        help=f"a running Dask scheduler (tcp://HOST:8786): each run becomes a task of its workers, which must all see "
        f"--runs-dir; this process alone writes the CSV ({CLUSTER_EXTRA})",
    )
    parser.add_argument("--algos", default=",".join(PAPER_ALGOS))
    parser.add_argument("--envs", default=",".join(PAPER_ENVS))
    parser.add_argument("--seeds", default="0,1,2,3,4")
    parser.add_argument("--episodes", type=int, default=1000)
    parser.add_argument("--eval-every", type=int, default=20)
    parser.add_argument(
        "--hyperparams",
        nargs="+",
        action=StoreDict,
        default={},
        help="override hyperparameters of every selected algorithm, as the Zoo's (e.g. learning_rate:'lin_1e-3'); "
        "give such runs their own --csv and --runs-dir",
    )
    parser.add_argument(
        "--conf-file",
        default=None,
        help="read the hyperparameters of the (one) selected algorithm from this file instead of hyperparams/<algo>.yml "
        "(e.g. hyperparams/tuned/rb_bnaf.yml); give such runs their own --csv and --runs-dir",
    )
    parser.add_argument(
        "--torch-compile",
        action="store_true",
        help="train NAF, BNAF and RB-BNAF with torch_compile=True (GB-BNAF and the Zoo's DDPG, TD3, SAC are unchanged)",
    )
    parser.add_argument(
        "--dt",
        default=None,
        help="a Δt sweep: the environments' dt keyword, comma-separated (e.g. 0.2,0.05); each Δt's rows go to "
        "<csv stem>_dt<Δt>.csv; episodes stay the unit of the budget (and of the noise decay)",
    )
    parser.add_argument("--csv", type=Path, default=DEFAULT_CSV)
    parser.add_argument("--runs-dir", type=Path, default=DEFAULT_RUNS)
    parser.add_argument(
        "--out-dir",
        type=Path,
        default=None,
        help="where the report goes: docs/benchmark for the paper CSV, else <csv dir>/<csv name>_report",
    )
    parser.add_argument(
        "--readme", type=Path, default=None, help="report: also put the tables into this file between its results markers"
    )
    args = parser.parse_args(argv)
    is_paper_csv = args.csv.resolve() == DEFAULT_CSV.resolve()
    if args.out_dir is None:
        # Another experiment's report must not replace the paper's figures and RESULTS.md.
        args.out_dir = DEFAULT_OUT_DIR if is_paper_csv else args.csv.parent / f"{args.csv.stem}_report"
    if args.command == "report":
        text = report(args.csv, args.out_dir)
        if args.readme is not None:
            update_readme(args.readme, text)
        print(text)
        return
    algos, envs = args.algos.split(","), args.envs.split(",")
    for algo in algos:
        if algo not in BENCHMARK_ALGOS:
            parser.error(f"--algos: unknown algorithm {algo!r}; choose from {', '.join(BENCHMARK_ALGOS)}")
    for env_id in envs:
        if env_id not in PAPER_ENVS:
            parser.error(f"--envs: unknown environment {env_id!r}; choose from {', '.join(PAPER_ENVS)}")
    if args.workers < 1 or args.episodes < 1 or args.eval_every < 1:
        parser.error("--workers, --episodes and --eval-every must be >= 1")
    dts: list[float | None] = [None]
    if args.dt is not None:
        try:
            dts = [float(value) for value in args.dt.split(",")]
        except ValueError:
            parser.error(f"--dt: comma-separated numbers expected, got {args.dt!r}")
        if not all(0 < dt <= 1 for dt in dts):
            parser.error(f"--dt: each step must be in (0, 1], got {args.dt}")
    another_experiment = args.hyperparams or args.conf_file or args.dt
    if another_experiment and (is_paper_csv or args.runs_dir.resolve() == DEFAULT_RUNS.resolve()):
        parser.error(
            "--hyperparams, --conf-file and --dt runs are another experiment: give them their own --csv and --runs-dir"
        )
    if another_experiment and args.out_dir.resolve() == DEFAULT_OUT_DIR.resolve():
        parser.error(f"--out-dir: {DEFAULT_OUT_DIR} holds the paper's report; give another experiment its own")
    if args.conf_file is not None:
        _check_conf_file(parser, Path(args.conf_file), algos, envs)
    seeds = [int(s) for s in args.seeds.split(",")]

    # Seed-major order: a partial benchmark has every (algorithm, problem) pair at the lower seeds.
    def overrides(algo: str) -> tuple[tuple[str, Any], ...]:
        # GB-BNAF trains with the eager loss whatever the flag says (it warns): the flag is not passed.
        compile_flag = {"torch_compile": True} if args.torch_compile and algo in ("naf", "bnaf", "rb_bnaf") else {}
        return tuple(sorted({**args.hyperparams, **compile_flag}.items()))

    for dt in dts:
        env_kwargs = () if dt is None else (("dt", dt),)
        csv_path = args.csv if dt is None else dt_csv(args.csv, dt)
        specs = [
            RunSpec(a, e, s, args.episodes, args.eval_every, overrides(a), args.conf_file, env_kwargs)
            for s in seeds
            for e in envs
            for a in algos
        ]
        if args.scheduler is not None:
            run_on_cluster(specs, args.scheduler, csv_path, args.runs_dir)
        else:
            run_all(specs, args.workers, csv_path, args.runs_dir)
        if dt is None:
            print(report(csv_path, args.out_dir))
    if args.dt is not None:
        print(f"Δt sweep rows in {', '.join(str(dt_csv(args.csv, dt)) for dt in dts)}; report: python -m sb3_bnaf.dt_sweep")
