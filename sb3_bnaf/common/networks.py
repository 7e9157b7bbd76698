"""Several independent MLPs evaluated in one batched pass."""

from __future__ import annotations

import itertools
import math

import torch as th
from torch import nn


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
        for fan_in, fan_out in itertools.pairwise(widths):
            # The same distribution as torch.nn.Linear's default initialisation, per network.
            bound = 1.0 / math.sqrt(fan_in)
            self.weights.append(nn.Parameter(th.empty(num_nets, fan_in, fan_out).uniform_(-bound, bound)))
            self.biases.append(nn.Parameter(th.empty(num_nets, 1, fan_out).uniform_(-bound, bound)))

    @property
    def num_nets(self) -> int:
        return len(self.output_dims)

    def forward(self, x: th.Tensor, nets: slice | None = None) -> th.Tensor:
        """Outputs of the networks ``nets`` (all by default), shape ``(K, batch, max_out)``."""
        nets = slice(None) if nets is None else nets
        weights, biases = self.weights, self.biases
        # The first layer broadcasts the one input against all K weight matrices.
        h = th.matmul(x.unsqueeze(0), weights[0][nets]) + biases[0][nets]
        for w, b in zip(weights[1:], biases[1:]):
            h = th.baddbmm(b[nets], self.activation(h), w[nets])
        return h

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
