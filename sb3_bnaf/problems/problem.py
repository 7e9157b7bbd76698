"""The paper's class of control-affine optimal control problems, (6)-(8), as data."""

from __future__ import annotations

import dataclasses
import importlib
import math
import numbers
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from operator import mul
from typing import Any

import numpy as np
import torch as th

from sb3_bnaf.problems.ops import MATH, MathOps, NumpyOps, TorchOps, ops_for
from sb3_bnaf.problems.shapes import conform, is_nested_numbers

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
        r(t, x, ops) -> m x m positive-definite matrix, or a constant: an m x m matrix, or a
        scalar c meaning c times the identity.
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
    # The same constant as nested tuples, for the scalar path (built once, not at every step).
    _constant_r_rows: tuple[tuple[float, ...], ...] | None = field(default=None, init=False, repr=False, compare=False)
    # And as a tensor: converting the array at each call puts a numpy conversion into traced code,
    # which torch.compile under torch.func.grad cannot guard (a dispatch-key mismatch).
    _constant_r_tensor: th.Tensor | None = field(default=None, init=False, repr=False, compare=False)
    # n and m as Python ints (reading the arrays' sizes inside traced code is a numpy conversion too).
    _dims: tuple[int, int] = field(default=(0, 0), init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        set_ = object.__setattr__  # frozen dataclass: normalise the fields once
        for what in ("low", "high", "initial_state"):
            try:
                set_(self, what, np.asarray(getattr(self, what), dtype=np.float64).reshape(-1))
            except (TypeError, ValueError) as exc:
                raise ValueError(f"{self.name}: {what} must be a vector of numbers, got {getattr(self, what)!r}") from exc
        horizon = self.horizon
        if isinstance(horizon, bool) or not isinstance(horizon, numbers.Real) or not (math.isfinite(horizon) and horizon > 0):
            raise ValueError(f"{self.name}: horizon T must be a finite number > 0, got {horizon!r}")
        set_(self, "horizon", float(horizon))
        if self.low.shape != self.high.shape or self.low.size == 0:
            raise ValueError(f"{self.name}: low and high must have the same length m >= 1, got {self.low} and {self.high}")
        if not np.all(np.isfinite(self.low)) or not np.all(np.isfinite(self.high)) or np.any(self.low >= self.high):
            raise ValueError(
                f"{self.name}: the control box needs finite low < high componentwise, got low={self.low}, high={self.high}"
            )
        if self.initial_state.size == 0 or not np.all(np.isfinite(self.initial_state)):
            raise ValueError(f"{self.name}: initial_state must be a non-empty finite vector, got {self.initial_state}")
        set_(self, "_dims", (int(self.initial_state.size), int(self.low.size)))
        n, m = self.n, self.m
        if not callable(self.control_cost):
            try:
                r = np.asarray(self.control_cost, dtype=np.float64)
            except (TypeError, ValueError) as exc:
                raise ValueError(f"{self.name}: control_cost must be callable, a number or an m x m matrix") from exc
            if r.ndim == 0:
                r = r * np.eye(m)
            if r.shape != (m, m):
                raise ValueError(
                    f"{self.name}: a constant control_cost r must be a scalar or have shape ({m}, {m}), got {r.shape}"
                )
            set_(self, "_constant_r", r)
            set_(self, "_constant_r_rows", tuple(tuple(float(v) for v in row) for row in r))
            set_(self, "_constant_r_tensor", th.tensor(r))  # a copy: r may be the caller's array
        for labels, size, what in ((self.state_labels, n, "state_labels"), (self.control_labels, m, "control_labels")):
            if labels is not None and len(labels) != size:
                raise ValueError(f"{self.name}: {what} must have {size} entries, got {len(labels)}")
        self._validate_at(0.0, self.initial_state)
        for array in (self.low, self.high, self.initial_state):
            array.setflags(write=False)  # shared by every environment of the problem: read-only

    def __copy__(self) -> ControlAffineProblem:
        return self

    def __deepcopy__(self, memo: dict) -> ControlAffineProblem:
        # A problem is immutable (frozen, its functions pure), so a copy is the problem itself.
        # gymnasium deep-copies the registered kwargs at every ``gym.make``: without this each
        # environment would get its own copy and ``env.unwrapped.problem is PENDULUM`` would fail.
        return self

    def __reduce_ex__(self, protocol: Any) -> Any:
        # A problem defined as a module constant (the paper's, see pickle_by_reference) pickles as a
        # reference to its definition: its functions are lambdas, which plain pickle (SubprocVecEnv's
        # pipes) cannot send, and a saved model then always gets the definition of the installed
        # package. Other problems travel by value through cloudpickle (used by ``model.save``), so
        # that their lambdas reach a SubprocVecEnv worker too; rebuilding them validates them again.
        entry = _PICKLED_BY_REFERENCE.get(id(self))
        if entry is not None and entry[0] is self:  # the same object, not one that reuses a freed id
            return problem_by_reference, entry[1:]
        import cloudpickle

        arguments = {f.name: getattr(self, f.name) for f in dataclasses.fields(self) if f.init}
        return _rebuild_problem, (cloudpickle.dumps(arguments),)

    # ------------------------------------------------------------------ sizes
    @property
    def n(self) -> int:
        """Dimension of the state x."""
        return self._dims[0]

    @property
    def m(self) -> int:
        """Dimension of the control u."""
        return self._dims[1]

    # ------------------------------------------------------------------ model
    def f(self, t: Any, x: Any) -> Any:
        """Drift f(t, x): shape ``(..., n)`` for a batch of states ``(..., n)``."""
        ops = ops_for(x)
        value = self.drift(t, ops.components(x), ops)
        return value if ops is MATH else conform(value, x, (self.n,))

    def g(self, t: Any, x: Any) -> Any:
        """Control matrix g(t, x): shape ``(..., n, m)``."""
        ops = ops_for(x)
        value = self.control_matrix(t, ops.components(x), ops)
        return value if ops is MATH else conform(value, x, (self.n, self.m))

    def q(self, t: Any, x: Any) -> Any:
        """State cost q(t, x): shape ``(...)``."""
        ops = ops_for(x)
        components = ops.components(x)
        if callable(self.state_cost):
            value = self.state_cost(t, components, ops)
            return value if ops is MATH else conform(value, x, ())
        return ops.scalar(self.state_cost, like=None if ops is MATH else components[0])

    def r(self, t: Any, x: Any) -> Any:
        """Control cost matrix r(t, x): shape ``(..., m, m)``, positive definite."""
        ops = ops_for(x)
        if callable(self.control_cost):
            value = self.control_cost(t, ops.components(x), ops)
            return value if ops is MATH else conform(value, x, (self.m, self.m))
        if ops is MATH:
            return self._constant_r_rows
        if isinstance(x, th.Tensor):
            # The numpy copy is not read here: under torch.compile with torch.func.grad, torch 2.8 guarded
            # on it as a tensor and failed the guard check (2.13 does not).
            return self._constant_r_tensor.to(dtype=x.dtype, device=x.device).expand(*x.shape[:-1], self.m, self.m)
        return np.broadcast_to(self._constant_r, (*np.shape(x)[:-1], self.m, self.m))

    def sigma(self, x: Any) -> Any:
        """Terminal reward sigma(x): shape ``(...)``."""
        ops = ops_for(x)
        value = self.terminal_reward(ops.components(x), ops)
        return value if ops is MATH else conform(value, x, ())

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

        Parameters
        ----------
        t:
            The time at the start of the step.
        x:
            The state, shape ``(..., n)``.
        u:
            The control, shape ``(..., m)``, held constant over the step.
        dt:
            The length of the step.
        integrator:
            ``"rk4"`` (classical Runge-Kutta) or ``"euler"``.
        substeps:
            Number of integrator sub-steps of length ``dt / substeps`` (>= 1).

        Returns
        -------
        The state at ``t + dt``, same shape and type as ``x``.
        """
        _check_integrator(integrator, substeps)
        h = dt / substeps
        for j in range(substeps):
            s = t + j * h
            if integrator == "euler":
                x = x + h * self.velocity(s, x, u)
            else:
                k1 = self.velocity(s, x, u)
                k2 = self.velocity(s + h / 2, x + (h / 2) * k1, u)
                k3 = self.velocity(s + h / 2, x + (h / 2) * k2, u)
                k4 = self.velocity(s + h, x + h * k3, u)
                x = x + (h / 6) * (k1 + 2 * k2 + 2 * k3 + k4)
        return x

    def integrate_scalar(
        self, t: float, x: tuple[float, ...], u: tuple[float, ...], dt: float, integrator: str, substeps: int
    ) -> tuple[float, ...]:
        """:meth:`integrate` for one state as floats: the environment's fast path (no arrays).

        Same arithmetic as :meth:`integrate`, written out on tuples of floats: at n <= 6 the array
        overhead of numpy would cost more than the arithmetic itself.
        """
        if integrator not in INTEGRATORS:
            raise ValueError(f"integrator must be one of {INTEGRATORS}, got {integrator!r}")
        drift, control_matrix, ops = self.drift, self.control_matrix, MATH
        if len(u) == 1:
            # The common case m = 1 without the inner sum (the result is the same: 0 + a == a).
            u0 = u[0]

            def velocity(s: float, y: tuple[float, ...]) -> list[float]:
                return [fi + gi[0] * u0 for fi, gi in zip(drift(s, y, ops), control_matrix(s, y, ops))]

        elif len(u) == 2:
            # The bracket keeps the summation order of the general case: fi + ((0 + a) + b).
            u0, u1 = u

            def velocity(s: float, y: tuple[float, ...]) -> list[float]:
                return [fi + (gi[0] * u0 + gi[1] * u1) for fi, gi in zip(drift(s, y, ops), control_matrix(s, y, ops))]

        else:

            def velocity(s: float, y: tuple[float, ...]) -> list[float]:
                return [fi + sum(map(mul, gi, u)) for fi, gi in zip(drift(s, y, ops), control_matrix(s, y, ops))]

        h = dt / substeps
        h2 = h / 2
        h6 = h / 6
        x = tuple(x)
        if integrator == "euler":
            for j in range(substeps):
                x = tuple([xi + h * vi for xi, vi in zip(x, velocity(t + j * h, x))])
            return x
        for j in range(substeps):
            s = t + j * h
            k1 = velocity(s, x)
            k2 = velocity(s + h2, tuple([xi + h2 * ki for xi, ki in zip(x, k1)]))
            k3 = velocity(s + h2, tuple([xi + h2 * ki for xi, ki in zip(x, k2)]))
            k4 = velocity(s + h, tuple([xi + h * ki for xi, ki in zip(x, k3)]))
            x = tuple([xi + h6 * (a + 2 * b + 2 * c + d) for xi, a, b, c, d in zip(x, k1, k2, k3, k4)])
        return x

    def running_cost_scalar(self, t: float, x: tuple[float, ...], u: tuple[float, ...]) -> float:
        """:meth:`running_cost` for one state as floats: q(t, x) + u^T r(t, x) u."""
        r = self._constant_r_rows if self._constant_r_rows is not None else self.control_cost(t, tuple(x), MATH)
        q = self.state_cost(t, tuple(x), MATH) if callable(self.state_cost) else self.state_cost
        return float(q) + sum(ui * rij * uj for ui, row in zip(u, r) for rij, uj in zip(row, u))

    # ------------------------------------------------------------- validation
    def _validate_at(self, t: float, x: np.ndarray) -> None:
        """Evaluate every function at (t, x) on the numpy and the scalar path and check the results.

        Errors in a user's definition (a wrong shape, a non-number, a function that fails) then
        surface once, at construction, as a ValueError naming the function, rather than deep
        inside a training run.
        """
        n, m = self.n, self.m
        x_scalar = tuple(float(v) for v in x)
        evaluations = (
            ("drift f", lambda y: self.f(t, y), (n,)),
            ("control_matrix g", lambda y: self.g(t, y), (n, m)),
            ("state_cost q", lambda y: self.q(t, y), ()),
            ("control_cost r", lambda y: self.r(t, y), (m, m)),
            ("terminal_reward sigma", self.sigma, ()),
        )
        for what, evaluate, shape in evaluations:
            values = []
            for point, path in ((x, "numpy"), (x_scalar, "scalar")):
                try:
                    raw = evaluate(point)
                    value = np.asarray(raw, dtype=np.float64)
                except (TypeError, ValueError, IndexError, ArithmeticError, AttributeError) as exc:
                    raise ValueError(f"{self.name}: {what} failed on the {path} path at the initial state: {exc}") from exc
                if value.shape != shape:
                    raise ValueError(f"{self.name}: {what} must have shape {shape} (n={n}, m={m}), got {value.shape}")
                if path == "scalar" and not is_nested_numbers(raw, len(shape)):
                    # The environment steps on this path; arrays there would be slow or break it.
                    raise ValueError(f"{self.name}: {what} must give Python numbers on the scalar (math) path, got {raw!r}")
                if not np.all(np.isfinite(value)):
                    raise ValueError(f"{self.name}: {what} is not finite at the initial state: {value}")
                values.append(value)
            if not np.allclose(values[0], values[1], rtol=1e-9, atol=1e-12):
                raise ValueError(f"{self.name}: {what} differs between the numpy and the scalar path: {values}")
        r = np.asarray(self.r(t, x), dtype=np.float64)
        if not np.allclose(r, r.T) or np.min(np.linalg.eigvalsh(r)) <= 0:
            raise ValueError(f"{self.name}: control_cost r must be symmetric positive definite, got {r.tolist()}")


def _check_integrator(integrator: str, substeps: int) -> None:
    if integrator not in INTEGRATORS:
        raise ValueError(f"integrator must be one of {INTEGRATORS}, got {integrator!r}")
    if isinstance(substeps, bool) or not isinstance(substeps, (int, np.integer)) or substeps < 1:
        raise ValueError(f"substeps must be an integer >= 1, got {substeps!r}")


#: id() of a problem that pickles as a reference -> (the problem, module, attribute where it is defined).
_PICKLED_BY_REFERENCE: dict[int, tuple[ControlAffineProblem, str, str]] = {}


def pickle_by_reference(problem: ControlAffineProblem, module: str, attribute: str) -> ControlAffineProblem:
    """Make ``problem`` pickle as the reference ``module.attribute`` (a module-level constant), not by value.

    For a problem defined in an importable module: the unpickling imports that module and takes
    the constant, so its lambdas need not be pickled. Returns the problem.
    """
    _PICKLED_BY_REFERENCE[id(problem)] = (problem, module, attribute)
    return problem


def problem_by_reference(module: str, attribute: str) -> ControlAffineProblem:
    """The problem ``module.attribute`` (the unpickling of :func:`pickle_by_reference`)."""
    return getattr(importlib.import_module(module), attribute)


def _rebuild_problem(arguments: bytes) -> ControlAffineProblem:
    """The unpickling of a problem that is not one of the paper's (see ``__reduce_ex__``)."""
    import cloudpickle

    return ControlAffineProblem(**cloudpickle.loads(arguments))
