"""The benchmark's results: the problems and algorithms it runs, and its CSV (read, append, the final returns)."""

from __future__ import annotations

import contextlib
import csv
import fcntl
import itertools
import os
from collections.abc import Iterator
from pathlib import Path
from typing import Any

PAPER_ENVS = ("sb3_bnaf/VanDerPol-v0", "sb3_bnaf/Pendulum-v0", "sb3_bnaf/DubinsCar-v0", "sb3_bnaf/TargetProblem-v0")


PAPER_ALGOS = ("naf", "bnaf", "rb_bnaf", "gb_bnaf", "ddpg")


#: The Zoo's algorithms a user would pick instead (issue #17): hyperparams/td3.yml and sac.yml.
PEER_ALGOS = ("td3", "sac")


BENCHMARK_ALGOS = (*PAPER_ALGOS, *PEER_ALGOS)


CSV_FIELDS = ("algo", "env", "seed", "episode", "greedy_return", "total_variation")


#: The columns of CSVs written before the greedy control's total variation was recorded (issue #17):
#: rows appended to such a file keep its columns, so one file never mixes the two layouts.
LEGACY_CSV_FIELDS = CSV_FIELDS[:5]


DEFAULT_CSV = Path("benchmarks/results/paper.csv")


DEFAULT_RUNS = Path("benchmarks/runs")


DEFAULT_OUT_DIR = Path("docs/benchmark")


#: The authors' reported returns at episode 1000 (NOTES.md: their README figure, 10 seeds).
AUTHORS_RESULTS: dict[str, dict[str, float]] = {
    "sb3_bnaf/VanDerPol-v0": {"naf": -1.65, "bnaf": -0.30, "rb_bnaf": -0.20, "gb_bnaf": -0.57, "ddpg": -0.80},
    "sb3_bnaf/Pendulum-v0": {"naf": -1.70, "bnaf": -1.90, "rb_bnaf": -0.50, "gb_bnaf": -1.50, "ddpg": -0.30},
    "sb3_bnaf/DubinsCar-v0": {"naf": -6.8, "bnaf": -4.4, "rb_bnaf": -0.7, "gb_bnaf": -2.0, "ddpg": -2.6},
    "sb3_bnaf/TargetProblem-v0": {"naf": -140.0, "bnaf": -43.0, "rb_bnaf": -7.0, "gb_bnaf": -5.0, "ddpg": -77.0},
}


# ================================================================================== the CSV
@contextlib.contextmanager
def csv_lock(path: Path) -> Iterator[None]:
    """An exclusive lock beside ``path``, so that parallel workers append whole rows."""
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path.with_suffix(path.suffix + ".lock"), "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(lock, fcntl.LOCK_UN)


def read_rows(csv_path: Path) -> list[dict[str, Any]]:
    """The CSV's rows with typed values (an absent file has none).

    ``total_variation`` is the greedy control's sum_i |u_{i+1} - u_i|, None where the CSV predates it.
    """
    if not csv_path.exists():
        return []
    with open(csv_path, newline="") as f:
        return [
            dict(
                algo=r["algo"],
                env=r["env"],
                seed=int(r["seed"]),
                episode=int(r["episode"]),
                greedy_return=float(r["greedy_return"]),
                total_variation=float(r["total_variation"]) if r.get("total_variation") else None,
            )
            for r in csv.DictReader(f)
        ]


def csv_fields(csv_path: Path) -> tuple[str, ...]:
    """The columns of the CSV at ``csv_path`` (:data:`CSV_FIELDS` for a new or empty file)."""
    if not csv_path.exists() or csv_path.stat().st_size == 0:
        return CSV_FIELDS
    with open(csv_path, newline="") as f:
        header = tuple(next(csv.reader(f)))
    if header not in (CSV_FIELDS, LEGACY_CSV_FIELDS):
        raise ValueError(f"{csv_path}: unknown columns {header}; expected {CSV_FIELDS} or {LEGACY_CSV_FIELDS}")
    return header


def format_row(row: dict[str, Any], fields: tuple[str, ...]) -> dict[str, Any]:
    """``row`` as written to a CSV with ``fields``: returns with 6 decimals, an absent total variation empty."""
    out = {name: row.get(name) for name in fields}
    out["greedy_return"] = f"{row['greedy_return']:.6f}"
    if "total_variation" in fields:
        tv = row.get("total_variation")
        out["total_variation"] = "" if tv is None else f"{tv:.6f}"
    return out


def append_row(csv_path: Path, row: dict[str, Any]) -> None:
    """Append one evaluation, unless the CSV already holds it (a resumed run re-reaching a checkpoint)."""
    with csv_lock(csv_path):
        key = (row["algo"], row["env"], int(row["seed"]), int(row["episode"]))
        if any((r["algo"], r["env"], r["seed"], r["episode"]) == key for r in read_rows(csv_path)):
            return
        fields = csv_fields(csv_path)
        new = not csv_path.exists() or csv_path.stat().st_size == 0
        with open(csv_path, "a", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=fields)
            if new:
                writer.writeheader()
            writer.writerow(format_row(row, fields))
            f.flush()
            os.fsync(f.fileno())


def furthest_runs(rows: list[dict[str, Any]]) -> tuple[list[dict[str, Any]], list[str]]:
    """The rows of the seeds that reached their (env, algo)'s furthest episode, and the others' names.

    A seed still in progress would hold the whole table and figure back at its episode; it is left
    out until it catches up, and named (``algo env seed N at episode E``).
    """
    reached: dict[tuple[str, str, int], int] = {}
    for r in rows:
        key = (r["env"], r["algo"], r["seed"])
        reached[key] = max(reached.get(key, 0), r["episode"])
    furthest: dict[tuple[str, str], int] = {}
    for (env, algo, _), episode in reached.items():
        furthest[env, algo] = max(furthest.get((env, algo), 0), episode)
    behind = {key for key, episode in reached.items() if episode < furthest[key[:2]]}
    names = [f"{algo} {env} seed {seed} at episode {reached[env, algo, seed]}" for env, algo, seed in sorted(behind)]
    return [r for r in rows if (r["env"], r["algo"], r["seed"]) not in behind], names


def final_returns(rows: list[dict[str, Any]]) -> dict[tuple[str, str], tuple[int, list[float]]]:
    """Per (env, algo): the last episode reached by all seeds and the seeds' greedy returns there."""
    by_run: dict[tuple[str, str, int], dict[int, float]] = {}
    for r in rows:
        by_run.setdefault((r["env"], r["algo"], r["seed"]), {})[r["episode"]] = r["greedy_return"]
    out: dict[tuple[str, str], tuple[int, list[float]]] = {}
    for (env, algo), group in itertools.groupby(sorted(by_run), key=lambda k: k[:2]):
        runs = [by_run[k] for k in group]
        last = min(max(r) for r in runs)
        out[env, algo] = (last, [r[max(e for e in r if e <= last)] for r in runs])
    return out


#: One colour per algorithm in every figure.
ALGO_COLORS = dict(
    naf="tab:gray",
    bnaf="tab:blue",
    rb_bnaf="tab:green",
    gb_bnaf="tab:red",
    ddpg="tab:orange",
    td3="tab:purple",
    sac="tab:brown",
)


#: The issue's goals: the best BNAF variant's median final return within these of J*.
TARGET_GAPS = {
    "sb3_bnaf/VanDerPol-v0": 0.05,
    "sb3_bnaf/Pendulum-v0": 0.10,
    "sb3_bnaf/DubinsCar-v0": 0.20,
    "sb3_bnaf/TargetProblem-v0": 0.50,
}


def dt_csv(csv_path: Path, dt: float) -> Path:
    """The CSV of a Δt sweep's runs at step ``dt``: ``<stem>_dt<dt>.csv`` beside ``csv_path``."""
    return csv_path.with_name(f"{csv_path.stem}_dt{dt:g}{csv_path.suffix}")
