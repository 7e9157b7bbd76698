"""Shapes of a problem's function values: batched results from functions that ignore the batch."""

from __future__ import annotations

import numbers
from typing import Any

import numpy as np
import torch as th

__all__ = ["conform", "is_nested_numbers"]


def conform(value: Any, x: Any, trailing: tuple[int, ...]) -> Any:
    """``value`` with the batch shape of ``x`` (and, for torch, its dtype and device).

    A function whose result does not depend on x (a constant g, say) builds it from Python
    numbers only, so the backend cannot know the batch shape, dtype or device: restore them here,
    so that batched results always have shape ``(*batch, *trailing)`` and mix with ``x``.
    Shapes that do not broadcast are left as they are (construction-time validation reports them).
    """
    shape = (*x.shape[:-1], *trailing)
    if isinstance(x, th.Tensor):
        if not isinstance(value, th.Tensor):
            value = th.as_tensor(value)
        if value.dtype != x.dtype or value.device != x.device:
            value = value.to(dtype=x.dtype, device=x.device)
        if value.shape != shape:
            try:
                value = value.expand(shape)
            except RuntimeError:
                pass
        return value
    value = np.asarray(value, dtype=np.float64)
    if value.shape != shape:
        try:
            value = np.broadcast_to(value, shape)
        except ValueError:
            pass
    return value


def is_nested_numbers(value: Any, depth: int) -> bool:
    """Whether ``value`` is a number (depth 0) or a tuple/list nesting of numbers ``depth`` deep."""
    if depth == 0:
        return isinstance(value, numbers.Real) and not isinstance(value, bool)
    return isinstance(value, (tuple, list)) and all(is_nested_numbers(v, depth - 1) for v in value)
