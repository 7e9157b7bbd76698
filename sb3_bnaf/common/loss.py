"""The Bellman loss of the quadratic Q-network, and its compiled forms (eager, ``torch.compile``, ``torch.func.grad``)."""

from __future__ import annotations

import functools
from collections.abc import Callable

import torch as th
from stable_baselines3.common.type_aliases import ReplayBufferSamples
from torch import nn
from torch.nn import functional as F

from sb3_bnaf.common.hjb import HJBResidual
from sb3_bnaf.common.model_actions import ModelTransitions
from sb3_bnaf.common.q_network import QuadraticQNetwork
from sb3_bnaf.common.quadratic import QuadraticParts

__all__ = [
    "LOSSES",
    "BellmanLoss",
    "bellman_loss",
    "compiled_bellman_loss",
    "compiled_loss_and_gradients",
    "loss_and_gradients",
]

#: The regression losses of Q against the Bellman target.
LOSSES = ("mse", "huber")


def bellman_loss(
    q_net: QuadraticQNetwork,
    q_net_target: QuadraticQNetwork,
    replay_data: ReplayBufferSamples,
    gamma: float,
    loss: str,
    centre_penalty: float = 0.0,
    hjb: HJBResidual | None = None,
    hjb_weight: float = 0.0,
    model_transitions: ModelTransitions | None = None,
    target_value_max: float | None = None,
    centre_smoothness: float = 0.0,
) -> tuple[th.Tensor, QuadraticParts]:
    """The loss of Q(s, u) against y = r + gamma (1 - done) V_target(s'), and the parts of Q at s.

    With several value networks, each Q_k = V_k + A is fitted to the target made of the smallest
    target value (clipped double V). ``centre_penalty`` adds that weight times the mean squared
    distance of the centre outside U, in half-ranges; ``hjb`` with ``hjb_weight`` adds that weight
    times the mean squared HJB residual of V (:class:`~sb3_bnaf.common.hjb.HJBResidual`);
    ``model_transitions`` adds the same loss at K actions per replayed state that the problem's
    model steps (:class:`~sb3_bnaf.common.model_actions.ModelTransitions`), on value network 0.
    ``target_value_max`` clips V_target(s') from above (a known bound on the return to come).
    ``centre_smoothness`` adds that weight times the mean over the batch's non-terminal transitions
    of ||(mu~(s') - mu~(s)) / s_U||^2, the squared step of the centre in half-ranges of U (the
    temporal term of CAPS, Mysore et al. 2021, on the centre: against a greedy control that chatters).

    A function of the networks (not a method) so that one ``torch.compile`` of it serves every
    model with the same architecture: the networks are arguments, not guarded constants.
    """
    discounts = replay_data.discounts if replay_data.discounts is not None else gamma
    with th.no_grad():
        next_values = _bounded(q_net_target.target_value(replay_data.next_observations), target_value_max).unsqueeze(-1)
        targets = (replay_data.rewards + (1 - replay_data.dones) * discounts * next_values).squeeze(-1)
    head = q_net.head
    # The buffer holds SB3's scaled actions; the head works in the environment's units.
    actions = head.unscale_actions(replay_data.actions)
    parts = q_net(replay_data.observations)
    criterion = F.mse_loss if loss == "mse" else F.smooth_l1_loss
    if parts.extra_values is None:
        value = criterion(head.q_values(actions, parts), targets)
    else:
        # The advantage is shared; each value network gets its own mean loss, summed as TD3's critics' are
        # (so train/loss is K times one network's, and max_grad_norm clips that sum).
        values = th.cat([parts.value.unsqueeze(0), parts.extra_values])
        q_values = values + head.advantage(actions, parts)
        value = criterion(q_values, targets.expand_as(q_values)) * values.shape[0]
    if centre_penalty:
        outside = th.relu((parts.centre - head.action_centre).abs() / head.action_half_range - 1)
        value = value + centre_penalty * outside.square().sum(-1).mean()
    if hjb is not None and hjb_weight:
        # On value network 0 (the one GB-BNAF's centre and the greedy action read).
        value = value + hjb_weight * hjb(q_net.value, replay_data.observations).square().mean()
    if model_transitions is not None:
        obs_k, actions_k, rewards_k, next_obs_k, dones_k = model_transitions(replay_data.observations)
        with th.no_grad():
            targets_k = rewards_k + (1 - dones_k) * gamma * _bounded(q_net_target.target_value(next_obs_k), target_value_max)
        value = value + criterion(head.q_values(actions_k, q_net(obs_k)), targets_k)
    if centre_smoothness:
        # On the centre, not on the greedy action tanh(mu~): that step also shrinks as mu~ leaves U, and a penalty on it
        # drove mu~ 9-71 half-ranges out, the action pinned at a bound (benchmarks/results/improved/smoothness.yml).
        step = (q_net.centre_and_greedy(replay_data.next_observations)[0] - parts.centre) / head.action_half_range
        value = value + centre_smoothness * ((1 - replay_data.dones) * step.square().sum(-1, keepdim=True)).mean()
    return value, parts


def _bounded(values: th.Tensor, maximum: float | None) -> th.Tensor:
    return values if maximum is None else values.clamp(max=maximum)


@functools.cache
def compiled_bellman_loss() -> Callable[..., tuple[th.Tensor, QuadraticParts]]:
    """``torch.compile(bellman_loss)``, made once per process on first use."""
    return th.compile(bellman_loss)


class BellmanLoss(nn.Module):
    """:func:`bellman_loss` as a module of the two networks, for ``torch.func.functional_call``."""

    def __init__(
        self, q_net: QuadraticQNetwork, q_net_target: QuadraticQNetwork, model_transitions: ModelTransitions | None = None
    ) -> None:
        super().__init__()
        self.q_net = q_net
        self.q_net_target = q_net_target
        self.model_transitions = model_transitions
        #: The names of the online network's parameters in this module, in ``q_net.parameters()`` order.
        self.online_parameter_names = tuple(f"q_net.{name}" for name, _ in q_net.named_parameters())

    def forward(
        self,
        replay_data: ReplayBufferSamples,
        gamma: float,
        loss: str,
        centre_penalty: float = 0.0,
        target_value_max: float | None = None,
        centre_smoothness: float = 0.0,
    ) -> tuple[th.Tensor, QuadraticParts]:
        """:func:`bellman_loss` of the two networks on a batch."""
        return bellman_loss(
            self.q_net,
            self.q_net_target,
            replay_data,
            gamma,
            loss,
            centre_penalty,
            model_transitions=self.model_transitions,
            target_value_max=target_value_max,
            centre_smoothness=centre_smoothness,
        )


def loss_and_gradients(
    loss_module: BellmanLoss,
    parameters: tuple[th.Tensor, ...],
    replay_data: ReplayBufferSamples,
    gamma: float,
    loss: str,
    centre_penalty: float = 0.0,
    target_value_max: float | None = None,
    centre_smoothness: float = 0.0,
) -> tuple[th.Tensor, QuadraticParts, tuple[th.Tensor, ...]]:
    """The Bellman loss, the parts of Q, and the gradient of the loss by the online network's ``parameters``.

    The same numbers as ``bellman_loss`` followed by ``loss.backward()``. Under ``torch.compile``,
    ``torch.func.grad`` puts the forward and the backward in one graph, with no autograd engine and
    no separate backward function between them (its gain is measured by
    ``benchmarks/experiments/func_grad_ab.py``, in docs/benchmark/THROUGHPUT.md).
    """

    def loss_of(values: tuple[th.Tensor, ...]) -> tuple[th.Tensor, tuple[th.Tensor, dict[str, th.Tensor]]]:
        named = dict(zip(loss_module.online_parameter_names, values))
        arguments = (replay_data, gamma, loss, centre_penalty, target_value_max, centre_smoothness)
        value, parts = th.func.functional_call(loss_module, named, arguments)
        # torch.func returns tensors only: the parts by name, without an absent (None) entry.
        return value, (value, {name: part for name, part in parts._asdict().items() if part is not None})

    gradients, (value, parts) = th.func.grad(loss_of, has_aux=True)(parameters)
    return value, QuadraticParts(**parts), gradients


@functools.cache
def compiled_loss_and_gradients() -> Callable[..., tuple[th.Tensor, QuadraticParts, tuple[th.Tensor, ...]]]:
    """``torch.compile(loss_and_gradients)``, made once per process on first use."""
    return th.compile(loss_and_gradients)
