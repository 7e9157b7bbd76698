"""The paper's class of control-affine optimal control problems, (6)-(8), as data."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import torch as th

from sb3_bnaf.problems.ops import MATH, MathOps, NumpyOps, TorchOps, ops_for

Ops = MathOps | NumpyOps | TorchOps
#: ``fn(t, x, ops)`` with ``x`` the sequence of state components (see :mod:`sb3_bnaf.problems.ops`).
ProblemFunction = Callable[[Any, Sequence[Any], Ops], Any]
TerminalFunction = Callable[[Sequence[Any], Ops], Any]
INTEGRATORS = ("rk4", "euler")


@dataclass(frozen=True)
class ControlAffineProblem:
    r"""An optimal control problem of the paper's class (6)-(8).

    Maximise :math:`J = \sigma(x(T)) - \int_0^T (q(t,x) + u^T r(t,x) u)\,dt` subject to
    :math:`\dot x = f(t,x) + g(t,x) u`, :math:`x(0) = z`, :math:`u(t) \in [low, high]`.

    Every function is written once against an array namespace ``ops`` and receives the state as
    the sequence of its components, so the same definition steps an environment on floats,
    sweeps a numpy grid and is differentiated by torch.

    Parameters
    ----------
    name:
        Short name, used in plots and error messages.
    horizon:
        The terminal time T > 0.
    low, high:
        The control box U = [low, high] (length m, low < high componentwise).
    initial_state:
        z, the initial state (length n).
    drift:
        f(t, x, ops) -> vector of length n.
    control_matrix:
        g(t, x, ops) -> n x m matrix (``ops.matrix(rows)``).
    control_cost:
        r(t, x, ops) -> m x m positive-definite matrix, or a constant (scalar for m = 1, or m x m).
    terminal_reward:
        sigma(x, ops) -> scalar.
    state_cost:
        q(t, x, ops) -> scalar, or a constant (default 0).
    state_labels, control_labels:
        Names of the components, for plots.
    render_kind:
        How :class:`~sb3_bnaf.problems.env.ControlProblemEnv` draws a state: ``"phase"``,
        ``"pendulum"``, ``"car"`` or ``"spring"``.
    """

    name: str
    horizon: float
    low: Sequence[float]
    high: Sequence[float]
    initial_state: Sequence[float]
    drift: ProblemFunction
    control_matrix: ProblemFunction
    control_cost: ProblemFunction | float | Sequence[Sequence[float]]
    terminal_reward: TerminalFunction
    state_cost: ProblemFunction | float = 0.0
    state_labels: Sequence[str] | None = None
    control_labels: Sequence[str] | None = None
    render_kind: str = "phase"
    _constant_r: np.ndarray | None = field(default=None, init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        set_ = object.__setattr__  # frozen dataclass: normalise the fields once
        set_(self, "low", np.asarray(self.low, dtype=np.float64).reshape(-1))
        set_(self, "high", np.asarray(self.high, dtype=np.float64).reshape(-1))
        set_(self, "initial_state", np.asarray(self.initial_state, dtype=np.float64).reshape(-1))
        if not (np.isfinite(self.horizon) and self.horizon > 0):
            raise ValueError(f"{self.name}: horizon T must be a finite number > 0, got {self.horizon}")
        if self.low.shape != self.high.shape or self.low.size == 0:
            raise ValueError(f"{self.name}: low and high must have the same length m >= 1, got {self.low} and {self.high}")
        if not np.all(np.isfinite(self.low)) or not np.all(np.isfinite(self.high)) or np.any(self.low >= self.high):
            raise ValueError(f"{self.name}: the control box needs finite low < high componentwise, got low={self.low}, high={self.high}")
        if self.initial_state.size == 0 or not np.all(np.isfinite(self.initial_state)):
            raise ValueError(f"{self.name}: initial_state must be a non-empty finite vector, got {self.initial_state}")
        if not callable(self.control_cost):
            r = np.asarray(self.control_cost, dtype=np.float64)
            set_(self, "_constant_r", r.reshape(1, 1) if r.ndim == 0 else r)
        n, m = self.n, self.m
        for labels, size, what in ((self.state_labels, n, "state_labels"), (self.control_labels, m, "control_labels")):
            if labels is not None and len(labels) != size:
                raise ValueError(f"{self.name}: {what} must have {size} entries, got {len(labels)}")
        self._validate_at(0.0, self.initial_state)

    # ------------------------------------------------------------------ sizes
    @property
    def n(self) -> int:
        """Dimension of the state x."""
        return int(self.initial_state.size)

    @property
    def m(self) -> int:
        """Dimension of the control u."""
        return int(self.low.size)

    # ------------------------------------------------------------------ model
    def f(self, t: Any, x: Any) -> Any:
        """Drift f(t, x): shape ``(..., n)`` for a batch of states ``(..., n)``."""
        ops = ops_for(x)
        return self.drift(t, ops.components(x), ops)

    def g(self, t: Any, x: Any) -> Any:
        """Control matrix g(t, x): shape ``(..., n, m)``."""
        ops = ops_for(x)
        return self.control_matrix(t, ops.components(x), ops)

    def q(self, t: Any, x: Any) -> Any:
        """State cost q(t, x): shape ``(...)``."""
        ops = ops_for(x)
        components = ops.components(x)
        if callable(self.state_cost):
            return self.state_cost(t, components, ops)
        return ops.scalar(self.state_cost, like=None if ops is MATH else components[0])

    def r(self, t: Any, x: Any) -> Any:
        """Control cost matrix r(t, x): shape ``(..., m, m)``, positive definite."""
        ops = ops_for(x)
        if callable(self.control_cost):
            return self.control_cost(t, ops.components(x), ops)
        r = self._constant_r
        if ops is MATH:
            return tuple(tuple(float(v) for v in row) for row in r)
        if isinstance(x, th.Tensor):
            return th.as_tensor(r, dtype=x.dtype, device=x.device).expand(*x.shape[:-1], self.m, self.m)
        return np.broadcast_to(r, (*np.shape(x)[:-1], self.m, self.m))

    def sigma(self, x: Any) -> Any:
        """Terminal reward sigma(x): shape ``(...)``."""
        ops = ops_for(x)
        return self.terminal_reward(ops.components(x), ops)

    def velocity(self, t: Any, x: Any, u: Any) -> Any:
        """The right-hand side f(t, x) + g(t, x) u of (7), batched (arrays or tensors)."""
        return self.f(t, x) + (self.g(t, x) @ u[..., None])[..., 0]

    def running_cost(self, t: Any, x: Any, u: Any) -> Any:
        """q(t, x) + u^T r(t, x) u, batched (arrays or tensors)."""
        return self.q(t, x) + (u[..., None, :] @ self.r(t, x) @ u[..., :, None])[..., 0, 0]

    # --------------------------------------------------------------- stepping
    def integrate(self, t: Any, x: Any, u: Any, dt: float, integrator: str = "rk4", substeps: int = 10) -> Any:
        """State after ``dt`` from ``x`` at time ``t`` with the control ``u`` held constant.

        Works on batched numpy arrays and torch tensors (with autograd). ``integrator="euler"``
        with one sub-step is exactly the paper's scheme (13).
        """
        h = dt / substeps
        for j in range(substeps):
            s = t + j * h
            if integrator == "euler":
                x = x + h * self.velocity(s, x, u)
            elif integrator == "rk4":
                k1 = self.velocity(s, x, u)
                k2 = self.velocity(s + h / 2, x + (h / 2) * k1, u)
                k3 = self.velocity(s + h / 2, x + (h / 2) * k2, u)
                k4 = self.velocity(s + h, x + h * k3, u)
                x = x + (h / 6) * (k1 + 2 * k2 + 2 * k3 + k4)
            else:
                raise ValueError(f"integrator must be one of {INTEGRATORS}, got {integrator!r}")
        return x

    def integrate_scalar(
        self, t: float, x: tuple[float, ...], u: tuple[float, ...], dt: float, integrator: str, substeps: int
    ) -> tuple[float, ...]:
        """:meth:`integrate` for one state as floats: the environment's fast path (no arrays)."""
        drift, control_matrix = self.drift, self.control_matrix

        def velocity(s: float, y: tuple[float, ...]) -> list[float]:
            f = drift(s, y, MATH)
            g = control_matrix(s, y, MATH)
            return [fi + sum(gij * uj for gij, uj in zip(gi, u)) for fi, gi in zip(f, g)]

        h = dt / substeps
        for j in range(substeps):
            s = t + j * h
            if integrator == "euler":
                x = tuple(xi + h * vi for xi, vi in zip(x, velocity(s, x)))
            else:
                k1 = velocity(s, x)
                k2 = velocity(s + h / 2, tuple(xi + h / 2 * ki for xi, ki in zip(x, k1)))
                k3 = velocity(s + h / 2, tuple(xi + h / 2 * ki for xi, ki in zip(x, k2)))
                k4 = velocity(s + h, tuple(xi + h * ki for xi, ki in zip(x, k3)))
                x = tuple(
                    xi + h / 6 * (a + 2 * b + 2 * c + d) for xi, a, b, c, d in zip(x, k1, k2, k3, k4)
                )
        return x

    def running_cost_scalar(self, t: float, x: tuple[float, ...], u: tuple[float, ...]) -> float:
        """:meth:`running_cost` for one state as floats."""
        r = self.r(t, x)
        q = self.q(t, x)
        return float(q) + sum(ui * rij * uj for ui, row in zip(u, r) for rij, uj in zip(row, u))

    # ------------------------------------------------------------- validation
    def _validate_at(self, t: float, x: np.ndarray) -> None:
        n, m = self.n, self.m
        checks = (
            ("drift f", self.f(t, x), (n,)),
            ("control_matrix g", self.g(t, x), (n, m)),
            ("state_cost q", self.q(t, x), ()),
            ("control_cost r", self.r(t, x), (m, m)),
            ("terminal_reward sigma", self.sigma(x), ()),
        )
        for what, value, shape in checks:
            value = np.asarray(value, dtype=np.float64)
            if value.shape != shape:
                raise ValueError(f"{self.name}: {what} must have shape {shape} (n={n}, m={m}), got {value.shape}")
            if not np.all(np.isfinite(value)):
                raise ValueError(f"{self.name}: {what} is not finite at the initial state: {value}")
        r = np.asarray(self.r(t, x), dtype=np.float64)
        if not np.allclose(r, r.T) or np.min(np.linalg.eigvalsh(r)) <= 0:
            raise ValueError(f"{self.name}: control_cost r must be symmetric positive definite, got {r.tolist()}")
