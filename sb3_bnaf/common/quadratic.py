r"""The one quadratic Q-head shared by NAF, BNAF, RB-BNAF and GB-BNAF.

All four algorithms approximate

.. math::
    Q(s, u) = V(s) + A(s, u), \qquad
    A(s, u) = -(u - \tilde\mu)^T P (u - \tilde\mu) + (\mu - \tilde\mu)^T P (\mu - \tilde\mu),

in the environment's own action units u (paper, (18)-(19)). The variants differ only in where
the three parts come from:

* the *centre* :math:`\tilde\mu(s)`: a network (NAF, BNAF, RB-BNAF) or
  :math:`\tfrac12 r^{-1} g^T \nabla_x V` (GB-BNAF, :class:`GradientCentre`);
* the *precision* :math:`P(s)`: a Cholesky network :math:`L L^T` (NAF, BNAF,
  :class:`CholeskyPrecision`) or :math:`r(t, x)\,\Delta t_k` from the problem (RB-BNAF, GB-BNAF,
  :class:`ControlCostPrecision`);
* the *greedy action* :math:`\mu(s) \in U`: for the paper's family :math:`\mathbb{Q}` the centre is
  unconstrained and :math:`\mu = \tanh_{\alpha,\beta}(\tilde\mu)` or :math:`\mathrm{clip}_{\alpha,\beta}
  (\tilde\mu)`; for NAF (24) the centre itself is squashed into U, :math:`\tilde\mu = \mu`, and the
  second term of A vanishes. One formula serves both families.
"""

from __future__ import annotations

import numbers
from collections.abc import Callable
from typing import Any, NamedTuple, TypeVar

import numpy as np
import torch as th
from torch import nn

SQUASHES = ("tanh", "clip")
Array = TypeVar("Array", th.Tensor, np.ndarray)


def tanh_box(nu: Array, low: Array, high: Array) -> Array:
    r""":math:`\tanh_{\alpha,\beta}(\nu) = \alpha + (1 + \tanh\nu)(\beta - \alpha)/2` (paper, §5.1); tensors or arrays."""
    tanh = np.tanh if isinstance(nu, np.ndarray) else th.tanh
    return low + (1 + tanh(nu)) * (high - low) / 2


def clip_box(nu: Array, low: Array, high: Array) -> Array:
    r""":math:`\mathrm{clip}_{\alpha,\beta}(\nu)`: the exact minimiser of (19) over the box when P is diagonal."""
    return np.clip(nu, low, high) if isinstance(nu, np.ndarray) else th.clamp(nu, low, high)


def bilinear_form(a: th.Tensor, precision: th.Tensor, b: th.Tensor) -> th.Tensor:
    """``a^T P b`` for a batch: ``a``, ``b`` are ``(B, m)``, ``P`` is ``(B, m, m)``; returns ``(B,)``."""
    if precision.shape[-1] == 1:
        return a[..., 0] * precision[..., 0, 0] * b[..., 0]
    return (a.unsqueeze(-2) @ precision @ b.unsqueeze(-1))[..., 0, 0]


class QuadraticParts(NamedTuple):
    """The parts of the quadratic Q-function at a batch of states, in real action units."""

    value: th.Tensor  #: V(s), shape (B,)
    centre: th.Tensor  #: the centre of the quadratic (mu~, or NAF's mu), shape (B, m)
    greedy: th.Tensor  #: the greedy action mu(s) in U, shape (B, m)
    precision: th.Tensor  #: P(s), positive definite, shape (B, m, m)
    #: V of the second and further value networks (clipped double V), shape (K - 1, B); None with one V.
    extra_values: th.Tensor | None = None


class QuadraticHead(nn.Module):
    """Q = V + A from its parts, the greedy action, and the change to scaled action units.

    Parameters
    ----------
    low, high:
        The action box U = [low, high] in the environment's units.
    free_centre:
        ``True`` for the paper's family (18)-(19) (BNAF and its variants: the centre is
        unconstrained), ``False`` for NAF (24) (the centre is squashed into U).
    squash:
        ``"tanh"`` or ``"clip"``: the map from the unconstrained centre into U.
    """

    def __init__(self, low: np.ndarray, high: np.ndarray, free_centre: bool, squash: str = "tanh") -> None:
        super().__init__()
        if squash not in SQUASHES:
            raise ValueError(f"squash must be one of {SQUASHES}, got {squash!r}")
        self.free_centre = free_centre
        self.squash_name = squash
        self._squash: Callable[[th.Tensor, th.Tensor, th.Tensor], th.Tensor] = tanh_box if squash == "tanh" else clip_box
        self.register_buffer("low", th.as_tensor(np.asarray(low), dtype=th.float32))
        self.register_buffer("high", th.as_tensor(np.asarray(high), dtype=th.float32))

    @property
    def action_centre(self) -> th.Tensor:
        """c = (low + high) / 2."""
        return (self.low + self.high) / 2

    @property
    def action_half_range(self) -> th.Tensor:
        """s = (high - low) / 2 (the diagonal of S)."""
        return (self.high - self.low) / 2

    def squash(self, nu: Array) -> Array:
        """Map an unconstrained vector into U (a tensor, or a numpy array with the head on the CPU)."""
        if isinstance(nu, np.ndarray):
            return self._squash(nu, self.low.numpy(), self.high.numpy())  # views: a loaded box shows through
        return self._squash(nu, self.low, self.high)

    def centre_and_greedy(self, raw_centre: Array) -> tuple[Array, Array]:
        """(centre, greedy action) from the unconstrained output of the centre source."""
        if self.free_centre:
            return raw_centre, self.squash(raw_centre)
        mu = self.squash(raw_centre)
        return mu, mu

    @staticmethod
    def advantage(actions: th.Tensor, parts: QuadraticParts) -> th.Tensor:
        r"""A(s,u) = -(u - mu~)^T P (u - mu~) + (mu - mu~)^T P (mu - mu~), shape (B,).

        Computed as the same function rearranged, :math:`-(u + \mu - 2\tilde\mu)^T P (u - \mu)`
        (write u - mu~ = (u - mu) + (mu - mu~) and expand). The paper's form is a difference of two
        quadratics that are both huge where the centre is far outside U (RB/GB-BNAF's
        :math:`\tfrac12 r^{-1} g^T \nabla_x V` with a small r), and it cancels in float32; here the
        large factor multiplies the small u - mu, and nothing cancels. For NAF (mu~ = mu) it is
        -(u - mu)^T P (u - mu).
        """
        step = actions - parts.greedy
        return -bilinear_form(step + 2 * (parts.greedy - parts.centre), parts.precision, step)

    def q_values(self, actions: th.Tensor, parts: QuadraticParts) -> th.Tensor:
        """Q(s, u) = V(s) + A(s, u) for real actions u, shape (B,)."""
        return parts.value + self.advantage(actions, parts)

    # -------------------------------------------------------------- units
    def scale_actions(self, actions: th.Tensor) -> th.Tensor:
        """a = S^{-1} (u - c): real units to SB3's [-1, 1]."""
        return (actions - self.action_centre) / self.action_half_range

    def unscale_actions(self, scaled_actions: th.Tensor) -> th.Tensor:
        """u = c + S a: SB3's [-1, 1] to real units."""
        return self.action_centre + self.action_half_range * scaled_actions

    def to_scaled_units(self, parts: QuadraticParts) -> QuadraticParts:
        """The same Q as a function of a = S^{-1}(u - c): P_a = S P S, mu~_a = S^{-1}(mu~ - c)."""
        s = self.action_half_range
        return QuadraticParts(
            value=parts.value,
            centre=self.scale_actions(parts.centre),
            greedy=self.scale_actions(parts.greedy),
            precision=s.unsqueeze(-1) * parts.precision * s.unsqueeze(-2),
        )


class ControlTerms(nn.Module):
    """What RB-BNAF and GB-BNAF know of the problem: the control terms r(t, x) and g(t, x), and the step Δt_k.

    Parameters
    ----------
    dt_k:
        The environment step Δt_k = T / k.
    control_cost:
        r(t, x) -> (B, m, m) tensor (e.g. :meth:`ControlAffineProblem.r`), or a constant
        (a scalar for m = 1, or an m x m matrix).
    control_matrix:
        g(t, x) -> (B, n, m) tensor, a constant n x m matrix, or None (not needed by RB-BNAF).
    time_in_observation:
        If True (the problems of this package), the observation is ``[t, x]``; otherwise the
        whole observation is x and t is taken as 0.
    """

    def __init__(
        self,
        dt_k: float,
        control_cost: Any,
        control_matrix: Any = None,
        time_in_observation: bool = True,
    ) -> None:
        super().__init__()
        if not (isinstance(dt_k, numbers.Real) and np.isfinite(dt_k) and dt_k > 0):
            raise ValueError(f"dt_k (the environment step Δt_k) must be a number > 0, got {dt_k!r}")
        self.dt_k = float(dt_k)
        self.time_in_observation = time_in_observation
        self._r_fn, self._r_const = self._callable_or_constant(control_cost, "control_cost")
        self._g_fn, self._g_const = self._callable_or_constant(control_matrix, "control_matrix")
        if self._r_const is not None:
            r = self._r_const.reshape(1, 1) if self._r_const.ndim == 0 else self._r_const
            if r.ndim != 2 or r.shape[0] != r.shape[1] or not np.allclose(r, r.T) or np.linalg.eigvalsh(r).min() <= 0:
                raise ValueError(f"control_cost must be a symmetric positive-definite m x m matrix, got {r.tolist()}")
            self.register_buffer("r_constant", th.as_tensor(r, dtype=th.float32))
        if self._g_const is not None:
            g = self._g_const.reshape(-1, 1) if self._g_const.ndim == 1 else self._g_const
            self.register_buffer("g_constant", th.as_tensor(g, dtype=th.float32))

    @staticmethod
    def _callable_or_constant(value: Any, what: str) -> tuple[Callable | None, np.ndarray | None]:
        if value is None or callable(value):
            return value, None
        array = np.asarray(value, dtype=np.float64)
        if not np.all(np.isfinite(array)):
            raise ValueError(f"{what} must be finite, got {value!r}")
        return None, array

    @property
    def has_control_matrix(self) -> bool:
        return self._g_fn is not None or self._g_const is not None

    def split(self, obs: th.Tensor) -> tuple[th.Tensor, th.Tensor]:
        """(t, x) from a batch of observations."""
        if self.time_in_observation:
            return obs[:, 0], obs[:, 1:]
        return th.zeros_like(obs[:, 0]), obs

    def state_gradient(self, grad_obs: th.Tensor) -> th.Tensor:
        """The x part of a gradient with respect to the observation."""
        return grad_obs[:, 1:] if self.time_in_observation else grad_obs

    def r(self, obs: th.Tensor) -> th.Tensor:
        """r(t, x) for a batch: (B, m, m), or (m, m) when constant."""
        if self._r_fn is None:
            return self.r_constant.to(obs)  # a no-op unless obs is of another dtype or device
        t, x = self.split(obs)
        return th.as_tensor(self._r_fn(t, x)).to(obs)

    def g(self, obs: th.Tensor) -> th.Tensor:
        """g(t, x) for a batch: (B, n, m), or (n, m) when constant."""
        if self._g_fn is None:
            if self._g_const is None:
                raise ValueError("control_matrix (g) is needed for the gradient-based centre and was not given")
            return self.g_constant.to(obs)
        t, x = self.split(obs)
        return th.as_tensor(self._g_fn(t, x)).to(obs)


def _renamed_terms(module: nn.Module, state_dict: dict[str, Any], prefix: str, *args: Any) -> None:
    """Models saved before ControlModel became ControlTerms hold its buffers under ``model.``: read them as ``terms.``."""
    for key in [key for key in state_dict if key.startswith(prefix + "model.")]:
        state_dict[prefix + "terms." + key[len(prefix + "model.") :]] = state_dict.pop(key)


class CholeskyPrecision(nn.Module):
    """P = L L^T with L lower triangular, exp() on its diagonal (the usual NAF parameterisation)."""

    def __init__(self, action_dim: int) -> None:
        super().__init__()
        self.action_dim = action_dim
        self.num_outputs = action_dim * (action_dim + 1) // 2
        rows, cols = th.tril_indices(action_dim, action_dim)
        self.register_buffer("rows", rows)
        self.register_buffer("cols", cols)
        self.register_buffer("diagonal", rows == cols)

    def forward(self, raw: th.Tensor, obs: th.Tensor) -> th.Tensor:
        if self.action_dim == 1:
            return th.exp(2 * raw).unsqueeze(-1)  # L = exp(l), P = exp(2 l): no matrix work for m = 1
        entries = th.where(self.diagonal, th.exp(raw), raw)
        lower = raw.new_zeros(raw.shape[0], self.action_dim, self.action_dim)
        lower[:, self.rows, self.cols] = entries
        return lower @ lower.transpose(-1, -2)


class ControlCostPrecision(nn.Module):
    """P = r(t, x) Δt_k, as Theorem 1 (21) prescribes (RB-BNAF, §5.2)."""

    num_outputs = 0

    def __init__(self, terms: ControlTerms) -> None:
        super().__init__()
        self.terms = terms
        self.register_load_state_dict_pre_hook(_renamed_terms)

    def forward(self, raw: th.Tensor | None, obs: th.Tensor) -> th.Tensor:
        r = self.terms.r(obs) * self.terms.dt_k
        return r.expand(obs.shape[0], *r.shape[-2:])


class NetworkCentre(nn.Module):
    """The centre is the output of its own network."""

    needs_value_gradient = False

    def __init__(self, action_dim: int) -> None:
        super().__init__()
        self.num_outputs = action_dim

    def forward(self, raw: th.Tensor, obs: th.Tensor, value: th.Tensor) -> th.Tensor:
        return raw


class GradientCentre(nn.Module):
    r"""The centre :math:`\tilde\mu = \tfrac12 r^{-1} g^T \nabla_x V` (GB-BNAF, §5.3).

    Parameters
    ----------
    terms:
        Where r, g and the split of the observation into (t, x) come from.
    create_graph:
        If True, the loss is differentiated through :math:`\nabla_x V` as well (second order);
        the default, like the authors' code, treats the centre as a constant of the loss.
    """

    needs_value_gradient = True
    num_outputs = 0

    def __init__(self, terms: ControlTerms, create_graph: bool = False) -> None:
        super().__init__()
        if not terms.has_control_matrix:
            raise ValueError("GB-BNAF needs the control matrix g(t, x): pass policy_kwargs=dict(control_matrix=...)")
        self.terms = terms
        self.register_load_state_dict_pre_hook(_renamed_terms)
        self.create_graph = create_graph

    def forward(self, raw: th.Tensor | None, obs: th.Tensor, value: th.Tensor) -> th.Tensor:
        # retain_graph: the loss still backpropagates through V after this gradient is taken.
        (grad_obs,) = th.autograd.grad(value.sum(), obs, create_graph=self.create_graph, retain_graph=True)
        grad_x = self.terms.state_gradient(grad_obs)
        g = self.terms.g(obs)
        r = self.terms.r(obs)
        gt_grad = (g.transpose(-1, -2) @ grad_x.unsqueeze(-1)).squeeze(-1)  # (B, m)
        if r.shape[-1] == 1:
            centre = 0.5 * gt_grad / r[..., 0]
        else:
            centre = 0.5 * th.linalg.solve(r, gt_grad.unsqueeze(-1)).squeeze(-1)
        # Without create_graph the centre is a constant of the loss (g and r may still depend on x).
        return centre if self.create_graph else centre.detach()
