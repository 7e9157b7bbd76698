"""Adam with a direct call of torch's fused kernel for the plain case."""

from __future__ import annotations

from collections.abc import Callable, Iterable
from typing import Any

import torch as th


def _unhooked_adam_step(optimizer: th.optim.Adam, closure: Callable[[], float] | None) -> float | None:
    step = th.optim.Adam.step
    return getattr(step, "__wrapped__", step)(optimizer, closure)


class LeanAdam(th.optim.Adam):
    """torch's Adam (fused by default), whose ``step`` calls the fused kernel directly when it can.

    For the few small tensors of these networks, ``Adam.step`` spends longer in Python (checking
    every option per call, building and grouping the tensor lists) than in its fused kernel (the
    measurement is in docs/benchmark/THROUGHPUT.md). This ``step`` makes
    the same two calls Adam's fused path makes (``_foreach_add_`` on the step counts, then
    ``torch._fused_adam_``) with the parameter and state lists built once, so the update is the
    same to the bit. Everything else goes through ``Adam.step``: a closure, ``amsgrad``,
    ``maximize``, ``capturable``, ``differentiable``, decoupled weight decay, a tensor learning
    rate, an AMP grad scaler, several parameter groups or devices, a parameter without a
    gradient, and the first step (which creates the state). Step hooks run as for any optimizer.

    Parameters
    ----------
    params:
        The parameters to optimise (or parameter groups).
    fused:
        Use torch's fused kernel (default True; False gives plain ``torch.optim.Adam`` behaviour).
    **kwargs:
        The other arguments of :class:`torch.optim.Adam` (``lr``, ``betas``, ``eps``, ...).
    """

    def __init__(self, params: Iterable[Any], fused: bool | None = True, **kwargs: Any) -> None:
        super().__init__(params, fused=fused, **kwargs)
        self._state_lists: tuple[list[th.Tensor], list[th.Tensor], list[th.Tensor], list[th.Tensor]] | None = None

    def _direct_step_lists(self) -> tuple[list[th.Tensor], list[th.Tensor], list[th.Tensor], list[th.Tensor]] | None:
        """(params, exp_avgs, exp_avg_sqs, steps) when the direct step applies, else None."""
        if self._state_lists is not None:
            return self._state_lists
        if len(self.param_groups) != 1:
            return None
        group = self.param_groups[0]
        unsupported = ("amsgrad", "maximize", "capturable", "differentiable", "decoupled_weight_decay")
        if not group["fused"] or any(group.get(option, False) for option in unsupported) or th.is_tensor(group["lr"]):
            return None
        params = list(group["params"])
        if not params or any(p not in self.state or "exp_avg" not in self.state[p] for p in params):
            return None  # the first step creates the state
        if len({(p.device, p.dtype) for p in params}) != 1:
            return None
        states = [self.state[p] for p in params]
        self._state_lists = (
            params,
            [s["exp_avg"] for s in states],
            [s["exp_avg_sq"] for s in states],
            [s["step"] for s in states],
        )
        return self._state_lists

    @th.no_grad()
    def step(self, closure: Callable[[], float] | None = None) -> float | None:  # type: ignore[override]
        lists = None if closure is not None or getattr(self, "grad_scale", None) is not None else self._direct_step_lists()
        grads = [] if lists is None else [p.grad for p in lists[0]]
        if lists is None or any(g is None or g.is_sparse for g in grads):
            # Adam.step without the hook wrapper torch puts on it once an Adam exists: this step's own
            # wrapper already runs the step hooks.
            return _unhooked_adam_step(self, closure)
        params, exp_avgs, exp_avg_sqs, steps = lists
        group = self.param_groups[0]
        beta1, beta2 = group["betas"]
        th._foreach_add_(steps, 1)
        th._fused_adam_(
            params,
            grads,
            exp_avgs,
            exp_avg_sqs,
            [],
            steps,
            amsgrad=False,
            lr=group["lr"],
            beta1=beta1,
            beta2=beta2,
            weight_decay=group["weight_decay"],
            eps=group["eps"],
            maximize=False,
            grad_scale=None,
            found_inf=None,
        )
        return None

    def load_state_dict(self, state_dict: dict[str, Any]) -> None:
        self._state_lists = None  # the state tensors are replaced
        super().load_state_dict(state_dict)

    def add_param_group(self, param_group: dict[str, Any]) -> None:
        self._state_lists = None
        super().add_param_group(param_group)

    def __setstate__(self, state: dict[str, Any]) -> None:
        super().__setstate__(state)
        self._state_lists = None
