"""The checks of the arguments the algorithms share: a clear error that names the parameter and its range."""

from __future__ import annotations

import numbers
from typing import Any

import numpy as np

from sb3_bnaf.common.loss import LOSSES

__all__ = ["check_arguments", "check_policy_options", "check_unnormalised", "require_problem"]


def check_arguments(
    *,
    batch_size: int,
    tau: float,
    gamma: float,
    loss: str,
    max_grad_norm: float | None,
    centre_penalty: float,
    hjb_weight: float,
    n_steps: int,
    optimize_memory_usage: bool,
    model_actions: int = 0,
    model_states: int = 0,
    target_value_max: float | None = None,
    centre_smoothness: float = 0.0,
    centre_penalty_start: float = 0.0,
    model_selection_every: int = 0,
) -> None:
    """Raise a ``ValueError`` naming the first argument of :class:`~sb3_bnaf.NAF` out of its range.

    Checked before SB3 builds anything, so that a bad value never reaches the networks as a NaN.
    """
    if not (isinstance(batch_size, (int, np.integer)) and batch_size >= 1):
        raise ValueError(f"batch_size must be an integer >= 1, got {batch_size!r}")
    if not (isinstance(tau, numbers.Real) and 0 < tau <= 1):
        raise ValueError(f"tau must be in (0, 1], got {tau!r}")
    if not (isinstance(gamma, numbers.Real) and 0 <= gamma <= 1):
        raise ValueError(f"gamma must be in [0, 1], got {gamma!r}")
    if loss not in LOSSES:
        raise ValueError(f"loss must be one of {LOSSES}, got {loss!r}")
    if max_grad_norm is not None and not max_grad_norm > 0:
        raise ValueError(f"max_grad_norm must be > 0 or None, got {max_grad_norm!r}")
    for name, weight in (
        ("centre_penalty", centre_penalty),
        ("hjb_weight", hjb_weight),
        ("centre_smoothness", centre_smoothness),
    ):
        if isinstance(weight, bool) or not (isinstance(weight, numbers.Real) and np.isfinite(weight) and weight >= 0):
            raise ValueError(f"{name} must be a finite number >= 0 (0: off), got {weight!r}")
    if isinstance(centre_penalty_start, bool) or not (
        isinstance(centre_penalty_start, numbers.Real) and 0 <= centre_penalty_start < 1
    ):
        raise ValueError(
            f"centre_penalty_start must be a fraction of the run in [0, 1) (0: from the start), got {centre_penalty_start!r}"
        )
    if centre_penalty_start and not centre_penalty:
        raise ValueError(
            f"centre_penalty_start={centre_penalty_start!r} delays a penalty that is off: set centre_penalty > 0, "
            "or centre_penalty_start=0"
        )
    if isinstance(n_steps, bool) or not (isinstance(n_steps, (int, np.integer)) and n_steps >= 1):
        raise ValueError(f"n_steps must be an integer >= 1 (1: the paper's one-step target), got {n_steps!r}")
    for name, count in (
        ("model_actions", model_actions),
        ("model_states", model_states),
        ("model_selection_every", model_selection_every),
    ):
        if isinstance(count, bool) or not (isinstance(count, (int, np.integer)) and count >= 0):
            raise ValueError(f"{name} must be an integer >= 0 (0: off), got {count!r}")
    if target_value_max is not None and (
        isinstance(target_value_max, bool)
        or not (isinstance(target_value_max, numbers.Real) and np.isfinite(target_value_max))
    ):
        raise ValueError(f"target_value_max must be a finite number or None (None: off), got {target_value_max!r}")
    if model_states and not model_actions:
        raise ValueError(
            f"model_states > 0 (got {model_states!r}) needs model_actions >= 1: the drawn states get the model's "
            "transitions of model_actions actions each"
        )
    if n_steps > 1 and optimize_memory_usage:
        raise ValueError(
            "n_steps > 1 needs optimize_memory_usage=False (SB3's n-step replay buffer has no memory-saving mode)"
        )
    if hjb_weight and gamma != 1:
        raise ValueError(
            f"hjb_weight > 0 needs gamma = 1: the residual is the undiscounted HJB equation of the finite-horizon "
            f"problem, got gamma={gamma!r}"
        )


def check_policy_options(policy: Any, centre_penalty: float, algo_name: str, centre_smoothness: float = 0.0) -> None:
    """The options beyond the paper need what they act on: a clear error where the policy lacks it."""
    if centre_penalty and not policy.free_centre:
        raise ValueError(
            f"centre_penalty acts on a centre that may leave U; {algo_name}'s centre is squashed into U "
            "by construction (use BNAF, RB-BNAF or GB-BNAF, or centre_penalty=0)"
        )
    for name, weight in (("centre_penalty", centre_penalty), ("centre_smoothness", centre_smoothness)):
        if weight and policy.centre_from == "gradient" and not policy.create_graph:
            raise ValueError(
                f"{name} > 0 for GB-BNAF needs policy_kwargs create_graph=True: its centre 1/2 r^-1 g^T grad_x V "
                "is otherwise a constant of the loss, and the term would have no gradient"
            )


def check_unnormalised(algo_name: str, normalize: Any) -> None:
    """An algorithm that reads the problem's model at the observation needs the raw observation and reward."""
    if normalize is not None and normalize.norm_obs:
        raise ValueError(
            f"{algo_name} evaluates r(t, x), g(t, x) and grad_x V at the observation, which must be "
            "the raw [t, x]: do not normalise observations (VecNormalize norm_obs / the Zoo's normalize)"
        )
    if normalize is not None and normalize.norm_reward:
        # P = r dt and mu~ = 1/2 r^-1 g^T grad_x V hold for the raw reward -(q + u^T r u) dt. VecNormalize
        # divides it by a running std of the return, which changes during training, so no fixed
        # rescaling of r would be exact: refused.
        raise ValueError(
            f"{algo_name} builds Q from the problem's r, which is the scale of the raw reward: do not "
            "normalise rewards (VecNormalize norm_reward=False; in the Zoo, normalize: \"{'norm_reward': False}\")"
        )


def require_problem(policy: Any, option: str) -> None:
    """An option that reads the problem's model needs the problem, Δt_k and observations [t, x]."""
    if policy.problem is None or policy.dt_k is None or not policy.time_in_observation:
        raise ValueError(
            f"{option} needs the problem (f, g, q, r), its step dt_k and observations [t, x]: use an environment "
            "that exposes `problem` and `dt_k` (the sb3_bnaf/... environments) or pass policy_kwargs problem= and dt_k="
        )
