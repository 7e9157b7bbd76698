"""The paper benchmark's report: Figure-1-style plots per problem, RESULTS.md and the README's table."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from sb3_bnaf.benchmark.results import (
    ALGO_COLORS,
    AUTHORS_RESULTS,
    BENCHMARK_ALGOS,
    DEFAULT_CSV,
    DEFAULT_OUT_DIR,
    PAPER_ALGOS,
    PAPER_ENVS,
    TARGET_GAPS,
    final_returns,
    furthest_runs,
    read_rows,
)
from sb3_bnaf.common.plotting import save_figure

README_START, README_END = "<!-- benchmark-results:start -->", "<!-- benchmark-results:end -->"


def report(csv_path: Path = DEFAULT_CSV, out_dir: Path = DEFAULT_OUT_DIR) -> str:
    """Figure-1-style plots per problem and ``RESULTS.md`` from the CSV; returns the markdown table."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from sb3_bnaf.optimal import reference_value

    rows, in_progress = furthest_runs(read_rows(csv_path))
    out_dir.mkdir(parents=True, exist_ok=True)
    finals = final_returns(rows)
    colors = dict(ALGO_COLORS)
    lines = [
        "# The paper's experiment: greedy return at the last evaluated episode",
        "",
        f"Made by `python -m sb3_bnaf.benchmark report` from `{csv_path}`; median and [min, max] over the seeds "
        "run so far, the gap to the optimal value J* (`sb3_bnaf.optimal.reference_value`), and the authors' "
        "reported value at episode 1000 (their problems differ slightly: compare the gaps). "
        "Episodes < 1000 mean the runs are unfinished. A seed behind the others of its problem and algorithm "
        "is left out until it catches up" + (": " + "; ".join(in_progress) + "." if in_progress else " (none now)."),
        "",
        f"'late median' is the median over seeds of each seed's median over its last {LATE_EVALUATIONS} "
        "evaluations: the greedy return swings from one evaluation to the next, and it shows where a run has settled.",
        "",
        "Why the gaps are what they are, in short: the README's 'What we know about the gap to J*'; every experiment "
        "and its command: [TUNING.md](TUNING.md); the options beyond the paper: [OPTIONS.md](OPTIONS.md).",
        "",
        "| problem | J* | algorithm | episode | seeds | median return | [min, max] | median gap | late median | authors |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    summary = ["", "## Against the targets", "", *TARGETS_HEADER]
    for env_id in PAPER_ENVS:
        optimum = reference_value(env_id)
        env_rows = [r for r in rows if r["env"] == env_id]
        if env_rows:
            fig, ax = plt.subplots(figsize=(7, 4.2))
        for algo in BENCHMARK_ALGOS:
            algo_rows = [r for r in env_rows if r["algo"] == algo]
            if not algo_rows:
                continue
            seeds = sorted({r["seed"] for r in algo_rows})
            episodes = sorted({r["episode"] for r in algo_rows})
            table = np.full((len(seeds), len(episodes)), np.nan)
            for r in algo_rows:
                table[seeds.index(r["seed"]), episodes.index(r["episode"])] = r["greedy_return"]
            complete = ~np.isnan(table).any(axis=0)
            xs, ys = np.array(episodes)[complete], table[:, complete]
            ax.plot(xs, np.median(ys, axis=0), color=colors[algo], label=f"{algo} ({len(seeds)} seeds)")
            ax.fill_between(xs, ys.min(axis=0), ys.max(axis=0), color=colors[algo], alpha=0.15, linewidth=0)
            last, values = finals[env_id, algo]
            median = float(np.median(values))
            authors = AUTHORS_RESULTS[env_id].get(algo)
            lines.append(
                f"| {env_id} | {optimum:.4f} | {algo} | {last} | {len(values)} | {median:.4f} | "
                f"[{min(values):.4f}, {max(values):.4f}] | {optimum - median:.4f} | "
                f"{late_median(algo_rows):.4f} | {'–' if authors is None else f'{authors:g}'} |"
            )
        if env_rows:
            ax.axhline(optimum, color="black", linestyle="--", linewidth=1, label=f"J* = {optimum:.4f}")
            low = min(optimum - 1.0, np.percentile([r["greedy_return"] for r in env_rows], 5))
            ax.set_ylim(low, optimum + 0.1 * (optimum - low) + 1e-3)
            save_figure(
                fig,
                ax,
                out_dir / f"{env_id.split('/')[-1]}.png",
                xlabel="episode",
                ylabel="greedy return",
                title=f"{env_id}: median and min-max over seeds",
                loc="lower right",
            )
        summary.extend(target_lines(env_id, optimum, finals))
    text = "\n".join(lines + summary) + "\n"
    (out_dir / "RESULTS.md").write_text(text)
    return text


LATE_EVALUATIONS = 10


TARGETS_HEADER = [
    "| problem | episode | best BNAF variant | its median gap | target gap | met | RB-BNAF ≥ DDPG | GB-BNAF ≥ DDPG |",
    "|---|---|---|---|---|---|---|---|",
]


def evaluations_by_run(rows: list[dict[str, Any]]) -> dict[tuple[str, str, int], list[tuple[int, float]]]:
    """Per run (algo, env, seed): its (episode, greedy return) evaluations, in episode order."""
    runs: dict[tuple[str, str, int], list[tuple[int, float]]] = {}
    for r in rows:
        runs.setdefault((r["algo"], r["env"], r["seed"]), []).append((r["episode"], r["greedy_return"]))
    return {key: sorted(evaluations) for key, evaluations in runs.items()}


def run_late_median(evaluations: list[tuple[int, float]], last: int = LATE_EVALUATIONS) -> float:
    """One run's median greedy return over its last ``last`` evaluations (in episode order)."""
    return float(np.median([value for _, value in evaluations[-last:]]))


def late_median(algo_rows: list[dict[str, Any]], last: int = LATE_EVALUATIONS) -> float:
    """Median over seeds of each seed's median greedy return over its last ``last`` evaluations."""
    return float(np.median([run_late_median(evals, last) for evals in evaluations_by_run(algo_rows).values()]))


def target_lines(env_id: str, optimum: float, finals: dict[tuple[str, str], tuple[int, list[float]]]) -> list[str]:
    """One row of the targets table: is the best BNAF variant close enough, and do RB/GB match DDPG?"""
    medians = {algo: float(np.median(finals[env_id, algo][1])) for algo in PAPER_ALGOS if (env_id, algo) in finals}
    variants = [a for a in ("bnaf", "rb_bnaf", "gb_bnaf") if a in medians]
    if not variants:
        return []
    # The best variant among those that reached the furthest episode: no comparison across episodes.
    furthest = max(finals[env_id, a][0] for a in variants)
    best = max((a for a in variants if finals[env_id, a][0] == furthest), key=medians.__getitem__)
    gap = optimum - medians[best]

    def against_ddpg(algo: str) -> str:
        if algo not in medians or "ddpg" not in medians or finals[env_id, algo][0] != finals[env_id, "ddpg"][0]:
            return "–"  # compared only at the same episode
        return "yes" if medians[algo] >= medians["ddpg"] else "no"

    return [
        f"| {env_id} | {furthest} | {best} | {gap:.4f} | {TARGET_GAPS[env_id]:.2f} | "
        f"{'yes' if gap <= TARGET_GAPS[env_id] else 'no'} | "
        f"{against_ddpg('rb_bnaf')} | {against_ddpg('gb_bnaf')} |"
    ]


def update_readme(readme: Path, report_text: str) -> None:
    """Replace what lies between the README's results markers with the report's tables."""
    content = readme.read_text()
    if README_START not in content or README_END not in content:
        raise ValueError(f"{readme} has no {README_START} ... {README_END} block to fill in")
    tables = report_text[report_text.index("| problem |") :].replace("## Against the targets", "Against the targets:")
    head, rest = content.split(README_START, 1)
    _, tail = rest.split(README_END, 1)
    readme.write_text(f"{head}{README_START}\n{tables}{README_END}{tail}")
