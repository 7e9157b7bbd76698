"""The stored reference values J*: ``sb3_bnaf/data/optimal_values.json`` (package data).

Regenerated with ``python -m sb3_bnaf.optimal --env ID --thorough --write``.
"""

from __future__ import annotations

import datetime
import importlib.resources
import json
from pathlib import Path
from typing import Any

from sb3_bnaf.optimal.solver import OptimalSolution

__all__ = [
    "NOTES_VALUES",
    "data_path",
    "dt_key",
    "known_env_ids",
    "load_reference_values",
    "reference_entry",
    "reference_value",
    "write_reference",
]


#: The best values reported in the project notes (Table 1 problems, default settings). The stored
#: reference values are at least these (within 1e-3); the solver is tested against them.
NOTES_VALUES: dict[str, float] = {
    "sb3_bnaf/VanDerPol-v0": -0.0384,
    "sb3_bnaf/Pendulum-v0": -0.0400,
    "sb3_bnaf/DubinsCar-v0": -0.1656,
    "sb3_bnaf/TargetProblem-v0": -0.00154,
}

_DATA_PACKAGE = "sb3_bnaf"
_DATA_FILE = "data/optimal_values.json"


def data_path() -> Path:
    """The path of the stored table (``sb3_bnaf/data/optimal_values.json`` in the installed package)."""
    return Path(str(importlib.resources.files(_DATA_PACKAGE).joinpath(_DATA_FILE)))


def load_reference_values() -> dict[str, dict[str, Any]]:
    """All stored reference entries: env id -> ``{"value", "method", "command", ...}``."""
    text = importlib.resources.files(_DATA_PACKAGE).joinpath(_DATA_FILE).read_text(encoding="utf-8")
    return {key: entry for key, entry in json.loads(text).items() if not key.startswith("_")}


def dt_key(env_id: str, dt: float | None) -> str:
    """The table's key of ``env_id`` at step ``dt`` (the plain id at the env's default step, or None)."""
    if dt is None or float(dt) == default_dt(env_id):
        return env_id
    return f"{env_id} dt={float(dt):g}"


def default_dt(env_id: str) -> float | None:
    """The step ``dt`` an id makes by default (its registered kwargs, else the environment's default), if known."""
    import inspect

    import gymnasium as gym

    try:
        spec = gym.spec(env_id)
    except gym.error.Error:
        return None
    if "dt" in spec.kwargs:
        return float(spec.kwargs["dt"])
    from sb3_bnaf.problems.env import ControlProblemEnv

    return float(inspect.signature(ControlProblemEnv).parameters["dt"].default)


def known_env_ids() -> list[str]:
    """The env ids that have a stored reference value at their default settings."""
    return sorted(key for key in load_reference_values() if " dt=" not in key)


def reference_entry(env_id: str, dt: float | None = None) -> dict[str, Any]:
    """The stored record of ``env_id``'s J* (value, how it was found, the regenerating command), at step ``dt``.

    Raises
    ------
    KeyError
        If no value is stored for ``env_id``; the message lists the known ids.
    """
    entries = load_reference_values()
    key = dt_key(env_id, dt)
    if key not in entries:
        raise KeyError(f"no stored optimal value for {key!r}; stored: {', '.join(sorted(entries))}")
    return dict(entries[key])


def reference_value(env_id: str, dt: float | None = None) -> float:
    """The stored J* of a registered problem at its default environment settings (or another step ``dt``).

    Parameters
    ----------
    env_id:
        A registered id, e.g. ``"sb3_bnaf/Pendulum-v0"``.
    dt:
        The environment's ``dt`` keyword, for the Δt sweep's values (None: the default step).

    Returns
    -------
    float
        The best return of any control sequence found for the environment (``gym.make(env_id)``).

    Raises
    ------
    KeyError
        If no value is stored for ``env_id``; the message lists the known ids.
    """
    return float(reference_entry(env_id, dt)["value"])


def write_reference(solution: OptimalSolution, command: str) -> bool:
    """Store ``solution`` as the reference of its env id (at its ``dt``) unless a better value is stored."""
    if solution.env_id is None or set(solution.env_kwargs) - {"dt"}:
        raise ValueError("only solutions of a registered id at default settings (or another dt) can be stored")
    path = data_path()
    data = json.loads(path.read_text(encoding="utf-8")) if path.exists() else {}
    key = dt_key(solution.env_id, solution.env_kwargs.get("dt"))
    old = data.get(key)
    if old is not None and old["value"] > solution.value + 1e-12:
        return False
    data[key] = {
        "problem": solution.problem_name,
        "value": solution.value,
        "num_steps": solution.num_steps,
        "dt": solution.dt,
        "integrator": solution.integrator,
        "substeps": solution.substeps,
        "method": solution.method,
        "command": command,
        # NOTES.md's values are for the default step only.
        "notes_value": NOTES_VALUES.get(solution.env_id) if key == solution.env_id else None,
        "solve_time_s": round(solution.solve_time, 1),
        "date": datetime.date.today().isoformat(),
    }
    ordered = {key: data[key] for key in sorted(data, key=lambda key: (not key.startswith("_"), key))}
    path.write_text(json.dumps(ordered, indent=2) + "\n", encoding="utf-8")
    return True
