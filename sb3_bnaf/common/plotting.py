"""The finishing of the package's line figures (labels, grid, legend, file), in one place."""

from __future__ import annotations

from pathlib import Path
from typing import Any


def save_figure(
    fig: Any, ax: Any, path: Path, *, xlabel: str, ylabel: str, title: str, log_grid: bool = False, **legend: Any
) -> Path:
    """Label ``ax``, draw its grid and legend (``legend``: its keyword arguments), save ``fig`` at 110 dpi and close it."""
    import matplotlib.pyplot as plt

    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(alpha=0.3, which="both" if log_grid else "major")
    ax.legend(**{"fontsize": 8, **legend})
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
