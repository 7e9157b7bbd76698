"""The Δt sweep's report: the gap to J*(Δt) against the step Δt, per problem and algorithm.

    python -m sb3_bnaf.benchmark --algos naf,bnaf,rb_bnaf,gb_bnaf,ddpg --envs sb3_bnaf/VanDerPol-v0 \\
        --seeds 0,1,2 --dt 0.2,0.05 --csv benchmarks/results/dt_sweep.csv --runs-dir benchmarks/runs/dt_sweep
    python -m sb3_bnaf.dt_sweep --csv benchmarks/results/dt_sweep.csv --dts 0.2,0.1,0.05 --out docs/benchmark/DT_SWEEP.md

The paper's theory (Theorems 1-3) is about Δt → 0: the bounded family can represent Q* to within
O(Δt) per step where NAF's family cannot (Theorem 3). Each Δt's runs are read from
``<csv stem>_dt<Δt>.csv`` (the benchmark's ``--dt`` output); Δt = 0.1 is read from the paper
benchmark's CSV (the same settings) where the sweep has no file for it. J*(Δt) is the stored value
(``sb3_bnaf.optimal.reference_value(env, dt)``; store one with ``python -m sb3_bnaf.optimal --env ID
--dt 0.05 --write``), else solved here (said in the output).
"""

from __future__ import annotations

import argparse
import functools
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from sb3_bnaf.benchmark import (
    ALGO_COLORS,
    BENCHMARK_ALGOS,
    DEFAULT_CSV,
    PAPER_ENVS,
    dt_csv,
    final_returns,
    furthest_runs,
    read_rows,
)
from sb3_bnaf.common.plotting import save_figure

DEFAULT_DT = 0.1


@functools.cache
def optimum(env_id: str, dt: float) -> tuple[float, str]:
    """J*(Δt) and where it came from."""
    from sb3_bnaf.optimal import reference_value, solve

    try:
        return reference_value(env_id, None if dt == DEFAULT_DT else dt), "stored"
    except KeyError:
        return solve(env_id, dt=dt).value, "solved now (solve() defaults)"


def sweep_finals(csv_path: Path, dts: Sequence[float], paper_csv: Path | None) -> dict[float, dict]:
    """Per Δt: final_returns of its CSV's furthest runs.

    Δt = 0.1 comes from the paper benchmark's CSV where the sweep has no file for it, restricted to
    the problems and seeds the sweep ran (so that each Δt is the same set of seeds).
    """
    tables = {}
    for dt in dts:
        path = dt_csv(csv_path, dt)
        if path.exists():
            tables[dt] = read_rows(path)
    swept = {(row["env"], row["seed"]) for rows in tables.values() for row in rows}
    if DEFAULT_DT in dts and DEFAULT_DT not in tables and paper_csv is not None and paper_csv.exists():
        tables[DEFAULT_DT] = [row for row in read_rows(paper_csv) if (row["env"], row["seed"]) in swept]
    return {dt: final_returns(furthest_runs(rows)[0]) for dt, rows in tables.items() if rows}


def report(csv_path: Path, dts: Sequence[float], out: Path, paper_csv: Path | None = DEFAULT_CSV) -> str:
    """DT_SWEEP.md and one figure per problem beside it; returns the markdown."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    finals = sweep_finals(csv_path, sorted(dts), paper_csv)
    out.parent.mkdir(parents=True, exist_ok=True)
    lines = [
        "# The Δt sweep: the gap to J*(Δt) against the step",
        "",
        f"Made by `python -m sb3_bnaf.dt_sweep --csv {csv_path} --dts {','.join(f'{dt:g}' for dt in dts)}`. Per problem, "
        "algorithm and Δt: the median over seeds of the final greedy return (the last episode all seeds reached), "
        "and its gap to the optimum of the same discretisation, J*(Δt).",
        "",
        "| problem | Δt | J*(Δt) | J* from | algorithm | episode | seeds | median return | median gap | [min, max] gap |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    figures = []
    for env_id in PAPER_ENVS:
        present = [dt for dt in finals if any(env == env_id for env, _ in finals[dt])]
        if not present:
            continue
        fig, ax = plt.subplots(figsize=(6.5, 4.2))
        for algo in BENCHMARK_ALGOS:
            points = []
            for dt in sorted(present):
                if (env_id, algo) not in finals[dt]:
                    continue
                best, source = optimum(env_id, dt)
                episode, returns = finals[dt][env_id, algo]
                gaps = best - np.asarray(returns)
                points.append((dt, np.median(gaps), gaps.min(), gaps.max()))
                lines.append(
                    f"| {env_id} | {dt:g} | {best:.4f} | {source} | {algo} | {episode} | {len(returns)} | "
                    f"{np.median(returns):.4f} | {np.median(gaps):.4f} | [{gaps.min():.4f}, {gaps.max():.4f}] |"
                )
            if points:
                xs, medians, lows, highs = (np.array(column) for column in zip(*points))
                color = ALGO_COLORS.get(algo, "black")
                ax.plot(xs, np.maximum(medians, 1e-5), "o-", color=color, label=algo)
                ax.fill_between(xs, np.maximum(lows, 1e-5), np.maximum(highs, 1e-5), color=color, alpha=0.12, linewidth=0)
        ax.set_xscale("log")
        ax.set_yscale("log")
        figure = save_figure(
            fig,
            ax,
            out.parent / f"dt_sweep_{env_id.split('/')[-1]}.png",
            xlabel="Δt",
            ylabel="gap J*(Δt) − J (median, min-max band)",
            title=f"{env_id}: final greedy return against the step",
            log_grid=True,
        )
        figures.append(f"![{env_id}]({figure.name})")
    text = "\n".join([*lines, "", *figures]) + "\n"
    out.write_text(text)
    return text


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--csv", type=Path, required=True, help="the benchmark's --csv of the sweep (without _dt<Δt>)")
    parser.add_argument("--dts", default="0.2,0.1,0.05")
    parser.add_argument(
        "--paper-csv", type=Path, default=DEFAULT_CSV, help="where the Δt = 0.1 runs are when the sweep has none"
    )
    parser.add_argument("--out", type=Path, default=Path("docs/benchmark/DT_SWEEP.md"))
    args = parser.parse_args(argv)
    print(report(args.csv, [float(dt) for dt in args.dts.split(",")], args.out, args.paper_csv))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
