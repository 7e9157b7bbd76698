"""Plots of an optimal solution's states and controls against time (:func:`plot_solution`)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from sb3_bnaf.optimal.solver import OptimalSolution

__all__ = ["plot_solution"]


def plot_solution(
    solution: OptimalSolution,
    path: str | Path,
    extra: Mapping[str, Any] | Sequence[Mapping[str, Any]] | None = None,
    title: str | None = None,
) -> Path:
    """Plot each state component and control of ``solution`` against time into a PNG.

    States are drawn as lines, controls as steps (held over each step). Other trajectories can
    be overlaid, e.g. a trained agent's greedy rollout.

    Parameters
    ----------
    solution:
        The optimal solution (solid lines, labelled with J*).
    path:
        The output file (PNG, or any format the Agg canvas writes, by its suffix).
    extra:
        One trajectory or a list of them, each a mapping with the keys ``label`` (str),
        ``times`` (``(k' + 1,)``; default ``solution.times``), ``states`` (``(k' + 1, n)``,
        optional) and ``controls`` (``(k', m)``, optional), and optionally ``value`` (its
        return, shown in the legend).
    title:
        The figure title (default: the problem name and J*).

    Returns
    -------
    Path
        ``path``.
    """
    # A bare Figure with the Agg canvas: no pyplot state, so callers' backends are left alone.
    from matplotlib import rcParams
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    extras = [] if extra is None else [extra] if isinstance(extra, Mapping) else list(extra)
    n, m = solution.states.shape[1], solution.controls.shape[1]
    problem = solution.problem
    state_labels = [f"x{i + 1}" for i in range(n)]
    control_labels = [f"u{j + 1}" for j in range(m)]
    if problem is not None and problem.state_labels:
        state_labels = list(problem.state_labels)
    if problem is not None and problem.control_labels:
        control_labels = list(problem.control_labels)
    fig = Figure(figsize=(8, 1.7 * (n + m) + 0.8))
    FigureCanvasAgg(fig)
    axes = fig.subplots(n + m, 1, sharex=True, squeeze=False)[:, 0]
    optimum_label = f"optimal (J* = {solution.value:.5g})"
    for i in range(n):
        axes[i].plot(solution.times, solution.states[:, i], color="black", lw=1.6, label=optimum_label)
        axes[i].set_ylabel(state_labels[i])
    for j in range(m):
        axes[n + j].stairs(solution.controls[:, j], solution.times, color="black", lw=1.6, label=optimum_label, baseline=None)
        axes[n + j].set_ylabel(control_labels[j])
    colors = rcParams["axes.prop_cycle"].by_key()["color"]
    for e, trajectory in enumerate(extras):
        color = colors[e % len(colors)]
        label = str(trajectory.get("label", f"trajectory {e + 1}"))
        if trajectory.get("value") is not None:
            label += f" (J = {float(trajectory['value']):.5g})"
        times = np.asarray(trajectory.get("times", solution.times), dtype=np.float64)
        if trajectory.get("states") is not None:
            states = np.asarray(trajectory["states"], dtype=np.float64).reshape(len(times), -1)
            for i in range(min(n, states.shape[1])):
                axes[i].plot(times, states[:, i], color=color, lw=1.2, ls="--", label=label)
        if trajectory.get("controls") is not None:
            controls = np.asarray(trajectory["controls"], dtype=np.float64).reshape(len(times) - 1, -1)
            for j in range(min(m, controls.shape[1])):
                axes[n + j].stairs(controls[:, j], times, color=color, lw=1.2, ls="--", label=label, baseline=None)
    axes[-1].set_xlabel("t")
    for ax in axes:
        ax.grid(alpha=0.3)
    # One legend for every trajectory, also those drawn only on the control axes.
    legend: dict[str, Any] = {}
    for ax in axes:
        for handle, label in zip(*ax.get_legend_handles_labels()):
            legend.setdefault(label, handle)
    axes[0].legend(list(legend.values()), list(legend), loc="best", fontsize="small")
    fig.suptitle(title or f"{solution.problem_name}: J* = {solution.value:.6g}")
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=110)
    return path
