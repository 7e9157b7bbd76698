"""Array namespaces that let a problem's functions be written once.

A problem's functions ``f, g, q, r, sigma`` receive the time ``t``, the state as a *sequence of its
components* ``x = (x1, ..., xn)`` and an ``ops`` namespace, and build their result with
``ops.sin``, ``ops.stack`` and friends. Three backends run the same function:

* :data:`MATH` works on Python floats: the fastest for stepping one environment (no array
  overhead, which dominates at n <= 6);
* :data:`NUMPY` works on arrays with any leading batch shape (dynamic-programming grids);
* :data:`TORCH` works on tensors with any leading batch shape and keeps autograd (the GB-BNAF head
  and the optimal solver differentiate through the problem).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
import torch as th


class MathOps:
    """Scalar backend: components are Python numbers, a vector is a tuple, a matrix a tuple of tuples."""

    name = "math"
    pi = math.pi
    sin = staticmethod(math.sin)
    cos = staticmethod(math.cos)
    exp = staticmethod(math.exp)
    tanh = staticmethod(math.tanh)
    sqrt = staticmethod(math.sqrt)
    abs = staticmethod(abs)

    @staticmethod
    def components(x: Sequence[float]) -> tuple[float, ...]:
        return tuple(x)

    # ``stack`` and ``matrix`` keep the entries as they are (floats, or ints for a literal 0): the
    # integrator calls them 40 times per environment step and a float() per entry halves the
    # speed. ``ControlAffineProblem`` checks once, at construction, that the entries are numbers.
    @staticmethod
    def stack(parts: Sequence[Any]) -> tuple[float, ...]:
        return tuple(parts)

    @staticmethod
    def matrix(rows: Sequence[Sequence[Any]]) -> tuple[tuple[float, ...], ...]:
        return tuple(map(tuple, rows))

    @staticmethod
    def scalar(value: Any, like: Any = None) -> float:
        return float(value)


class NumpyOps:
    """Batched numpy backend: each component has the batch shape, vectors end in ``(n,)``."""

    name = "numpy"
    pi = math.pi
    sin = staticmethod(np.sin)
    cos = staticmethod(np.cos)
    exp = staticmethod(np.exp)
    tanh = staticmethod(np.tanh)
    sqrt = staticmethod(np.sqrt)
    abs = staticmethod(np.abs)

    @staticmethod
    def components(x: np.ndarray) -> list[np.ndarray]:
        return [x[..., i] for i in range(x.shape[-1])]

    @staticmethod
    def stack(parts: Sequence[Any]) -> np.ndarray:
        # Python numbers (e.g. a zero drift component) broadcast against the array components.
        return np.stack(np.broadcast_arrays(*[np.asarray(p, dtype=float) for p in parts]), axis=-1)

    @classmethod
    def matrix(cls, rows: Sequence[Sequence[Any]]) -> np.ndarray:
        # Rows of constants have no batch shape: broadcast them against the rows that do.
        return np.stack(np.broadcast_arrays(*[cls.stack(row) for row in rows]), axis=-2)

    @staticmethod
    def scalar(value: Any, like: Any = None) -> np.ndarray:
        value = np.asarray(value, dtype=float)
        if like is not None:
            value = np.broadcast_to(value, np.shape(like))
        return value


class TorchOps:
    """Batched torch backend: like :class:`NumpyOps`, keeping dtype, device and autograd."""

    name = "torch"
    pi = math.pi
    sin = staticmethod(th.sin)
    cos = staticmethod(th.cos)
    exp = staticmethod(th.exp)
    tanh = staticmethod(th.tanh)
    sqrt = staticmethod(th.sqrt)
    abs = staticmethod(th.abs)

    @staticmethod
    def components(x: th.Tensor) -> tuple[th.Tensor, ...]:
        return x.unbind(-1)

    @staticmethod
    def stack(parts: Sequence[Any], like: th.Tensor | None = None) -> th.Tensor:
        ref = next((p for p in parts if isinstance(p, th.Tensor)), like)
        if ref is None:
            return th.tensor([float(p) for p in parts], dtype=th.get_default_dtype())
        # Constants take the dtype and device of a tensor entry (of this row, or of ``like``).
        tensors = [p if isinstance(p, th.Tensor) else th.full_like(ref, float(p)) for p in parts]
        return th.stack(th.broadcast_tensors(*tensors), dim=-1)

    @classmethod
    def matrix(cls, rows: Sequence[Sequence[Any]]) -> th.Tensor:
        # A row of constants must land on the device of the rows that depend on the state.
        like = next((p for row in rows for p in row if isinstance(p, th.Tensor)), None)
        return th.stack(th.broadcast_tensors(*[cls.stack(row, like) for row in rows]), dim=-2)

    @staticmethod
    def scalar(value: Any, like: Any = None) -> th.Tensor:
        if isinstance(value, th.Tensor):
            return value if like is None else value.expand_as(like)
        if like is None:
            return th.tensor(float(value))
        return th.full_like(like, float(value))


MATH = MathOps()
NUMPY = NumpyOps()
TORCH = TorchOps()


def ops_for(x: Any) -> MathOps | NumpyOps | TorchOps:
    """The backend matching the type of ``x`` (a tensor, an array, or a sequence of floats)."""
    if isinstance(x, th.Tensor):
        return TORCH
    if isinstance(x, np.ndarray):
        return NUMPY
    return MATH
