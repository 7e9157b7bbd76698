"""Several independent MLPs evaluated in one batched pass."""

from __future__ import annotations

import itertools
import math
import operator
from collections.abc import Callable
from typing import Any

import numpy as np
import torch as th
from torch import nn


def _silu(h: np.ndarray) -> np.ndarray:
    """x / (1 + exp(-x)), as torch computes SiLU (where exp(-x) overflows to inf, -0.0, as torch gives)."""
    with np.errstate(over="ignore"):
        return h / (1 + np.exp(-h))


# The activations forward_one can also apply to numpy arrays (the same values as torch's).
NUMPY_ACTIVATIONS: dict[type[nn.Module], Callable[[np.ndarray], np.ndarray]] = {
    nn.ReLU: lambda h: np.maximum(h, 0),
    nn.Tanh: np.tanh,
    nn.SiLU: _silu,
}


class StackedMLP(nn.Module):
    """``K`` independent MLPs with the same hidden layers, evaluated together.

    Mathematically these are ``K`` separate networks (no shared parameter); their weights are
    stacked so that one ``matmul`` / ``baddbmm`` per layer computes all of them. On small
    networks the per-call framework overhead, not the arithmetic, dominates a training step, so
    three networks cost about as much as one.

    Parameters
    ----------
    input_dim:
        Size of the (flat) input.
    net_arch:
        Hidden layer sizes, shared by all networks (e.g. ``[256, 128]``).
    output_dims:
        Output size of each network; outputs are padded to the largest and sliced by the caller.
    activation_fn:
        Activation between layers.
    """

    def __init__(
        self, input_dim: int, net_arch: list[int], output_dims: list[int], activation_fn: type[nn.Module] = nn.ReLU
    ) -> None:
        super().__init__()
        if not output_dims:
            raise ValueError("output_dims must name at least one network")
        self.input_dim = input_dim
        self.net_arch = list(net_arch)
        self.output_dims = list(output_dims)
        self.activation = activation_fn()
        widths = [input_dim, *self.net_arch, max(self.output_dims)]
        num_nets = len(self.output_dims)
        self.weights = nn.ParameterList()
        self.biases = nn.ParameterList()
        #: Whether :meth:`forward_one` can compute in numpy (it knows the activation's numpy form).
        self.numpy_inference = type(self.activation) in NUMPY_ACTIVATIONS
        # net -> [the parameters the views were taken of, their data pointers, the per-network views,
        # numpy views of them or None until needed], for forward_one.
        self._inference_cache: dict[int, list[Any]] = {}
        for fan_in, fan_out in itertools.pairwise(widths):
            # The same distribution as torch.nn.Linear's default initialisation, per network.
            bound = 1.0 / math.sqrt(fan_in)
            self.weights.append(nn.Parameter(th.empty(num_nets, fan_in, fan_out).uniform_(-bound, bound)))
            self.biases.append(nn.Parameter(th.empty(num_nets, 1, fan_out).uniform_(-bound, bound)))

    @property
    def dtype(self) -> th.dtype:
        return self._first_weight.dtype

    @property
    def _first_weight(self) -> th.Tensor:
        return self.weights[0]

    @property
    def num_nets(self) -> int:
        return len(self.output_dims)

    def forward(self, x: th.Tensor, nets: slice | None = None) -> th.Tensor:
        """Outputs of the networks ``nets`` (all by default), shape ``(K, batch, max_out)``."""
        layers = self._layers
        if nets is not None:
            layers = tuple((w[nets], b[nets]) for w, b in layers)
        (w, b), *hidden = layers
        # The first layer broadcasts the one input against all K weight matrices.
        h = th.matmul(x.unsqueeze(0), w) + b
        for w, b in hidden:
            h = th.baddbmm(b, self.activation(h), w)
        return h

    def forward_one(self, x: th.Tensor | np.ndarray, net: int) -> th.Tensor | np.ndarray:
        """Output of network ``net`` alone, shape ``(batch, max_out)``, without autograd.

        The same layers as :meth:`forward`, as 2-D products on cached per-network views: the
        greedy action of one observation is then about 8 kernels instead of about 20. On the CPU,
        ``x`` may be a numpy array of the parameters' dtype (with :attr:`numpy_inference`): numpy
        then computes the same layers on views of the same memory, at a few microseconds less per
        kernel than torch, which is most of one observation's time.
        """
        if th.is_grad_enabled():
            raise RuntimeError("StackedMLP.forward_one is for inference: call it under torch.no_grad()")
        sources = tuple(itertools.chain.from_iterable(self._layers))
        pointers = tuple(p.data_ptr() for p in sources)
        cached = self._inference_cache.get(net)
        if cached is None or cached[1] != pointers or not all(map(operator.is_, cached[0], sources)):
            # Views share the parameters' storage, so optimizer steps and load_state_dict(copy) show
            # through. New parameter objects (load_state_dict(assign=True), torch.func.functional_call)
            # fail the identity check, new storage (``p.data = ...``, .to(), .double()) the pointer check.
            views = tuple((w[net], b[net, 0]) for w, b in self._layers)
            cached = self._inference_cache[net] = [sources, pointers, views, None]
        if isinstance(x, np.ndarray):
            if not self.accepts_numpy(x.dtype):
                raise ValueError(
                    "StackedMLP.forward_one computes numpy inputs only for CPU parameters of the same dtype and "
                    f"a ReLU, Tanh or SiLU activation; got a {x.dtype} array for {sources[0].dtype} parameters on "
                    f"{sources[0].device} with {type(self.activation).__name__}"
                )
            if cached[3] is None:  # numpy views of the same memory, made on first use
                cached[3] = tuple((w.numpy(), b.numpy()) for w, b in cached[2])
            activation = NUMPY_ACTIVATIONS[type(self.activation)]
            (w, b), *hidden = cached[3]
            h = x @ w + b
            for w, b in hidden:
                h = activation(h) @ w + b
            return h
        (w, b), *hidden = cached[2]
        h = th.matmul(x, w) + b
        activation = self.activation.forward  # no hooks on this internal module: skip Module.__call__
        for w, b in hidden:
            h = th.addmm(b, activation(h), w)
        return h

    def accepts_numpy(self, dtype: np.dtype | type = np.float32) -> bool:
        """Whether :meth:`forward_one` can compute a numpy array of ``dtype``: a ReLU, Tanh or SiLU
        activation and parameters of that dtype (float32 or float64) on the CPU."""
        weight = self._first_weight
        numpy_dtype = {th.float32: np.float32, th.float64: np.float64}.get(weight.dtype)
        on_cpu = weight.device.type == "cpu"
        return self.numpy_inference and on_cpu and numpy_dtype is not None and np.dtype(dtype) == numpy_dtype

    @property
    def _layers(self) -> tuple[tuple[th.Tensor, th.Tensor], ...]:
        # The (weight, bias) pairs, read on every call, never cached, so that whatever holds the
        # parameters now is what is used (torch.func.functional_call swaps them).
        return tuple(zip(self.weights, self.biases))

    def __setstate__(self, state: dict) -> None:
        super().__setstate__(state)
        self._inference_cache = {}  # deep copies and unpickled copies must not share views

    def unstack(self) -> list[nn.Sequential]:
        """The same networks as separate ``nn.Sequential`` of ``nn.Linear`` (copies, for checks)."""
        nets = []
        for i, out_dim in enumerate(self.output_dims):
            layers: list[nn.Module] = []
            for j, (w, b) in enumerate(zip(self.weights, self.biases)):
                last = j == len(self.weights) - 1
                cols = out_dim if last else w.shape[-1]
                linear = nn.Linear(w.shape[1], cols)
                with th.no_grad():
                    linear.weight.copy_(w[i, :, :cols].T)
                    linear.bias.copy_(b[i, 0, :cols])
                layers.append(linear)
                if not last:
                    layers.append(type(self.activation)())
            nets.append(nn.Sequential(*layers))
        return nets
