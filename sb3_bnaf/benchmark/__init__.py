"""The paper's experiment (section 5.4, Figure 1) as a resumable benchmark: ``python -m sb3_bnaf.benchmark``.

One module per part: :mod:`~sb3_bnaf.benchmark.results` (the problems, the algorithms and the CSV),
:mod:`~sb3_bnaf.benchmark.runs` (one run and the local worker pool),
:mod:`~sb3_bnaf.benchmark.cluster` (runs on a Dask cluster), :mod:`~sb3_bnaf.benchmark.report`
(figures, RESULTS.md, the README's table) and :mod:`~sb3_bnaf.benchmark.cli` (the command line,
whose help says how it is run).
"""

from sb3_bnaf.benchmark.cli import main
from sb3_bnaf.benchmark.cluster import CLUSTER_EXTRA, run_on_cluster
from sb3_bnaf.benchmark.report import (
    LATE_EVALUATIONS,
    TARGETS_HEADER,
    evaluations_by_run,
    late_median,
    report,
    run_late_median,
    target_lines,
    update_readme,
)
from sb3_bnaf.benchmark.results import (
    ALGO_COLORS,
    AUTHORS_RESULTS,
    BENCHMARK_ALGOS,
    CSV_FIELDS,
    DEFAULT_CSV,
    DEFAULT_OUT_DIR,
    DEFAULT_RUNS,
    PAPER_ALGOS,
    PAPER_ENVS,
    PEER_ALGOS,
    TARGET_GAPS,
    append_row,
    dt_csv,
    final_returns,
    furthest_runs,
    read_rows,
)
from sb3_bnaf.benchmark.runs import RunSpec, run, run_all, train_run

__all__ = [
    "ALGO_COLORS",
    "AUTHORS_RESULTS",
    "BENCHMARK_ALGOS",
    "CLUSTER_EXTRA",
    "CSV_FIELDS",
    "DEFAULT_CSV",
    "DEFAULT_OUT_DIR",
    "DEFAULT_RUNS",
    "LATE_EVALUATIONS",
    "PAPER_ALGOS",
    "PAPER_ENVS",
    "PEER_ALGOS",
    "TARGETS_HEADER",
    "TARGET_GAPS",
    "RunSpec",
    "append_row",
    "dt_csv",
    "evaluations_by_run",
    "final_returns",
    "furthest_runs",
    "late_median",
    "main",
    "read_rows",
    "report",
    "run",
    "run_all",
    "run_late_median",
    "run_on_cluster",
    "target_lines",
    "train_run",
    "update_readme",
]
