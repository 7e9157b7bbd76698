"""The fast path (stacked networks, fused Adam, Polyak by lerp) computes what the plain formula does."""

from __future__ import annotations

import copy
import os
import shutil
import struct

import numpy as np
import pytest
import torch as th
from stable_baselines3.common.policies import BasePolicy
from stable_baselines3.common.utils import polyak_update
from torch import nn

import sb3_bnaf  # noqa: F401
from sb3_bnaf import BNAF, GBBNAF, NAF, RBBNAF
from sb3_bnaf.common.loss import bellman_loss, compiled_bellman_loss, compiled_loss_and_gradients, loss_and_gradients
from sb3_bnaf.common.numerics import flush_denormals, flushing_denormals


def tanh_box(nu, low, high):
    return low + (1 + th.tanh(nu)) * (high - low) / 2


class PlainQ(nn.Module):
    """The straightforward Q of a NAF-family policy: separate nn.Sequential networks, explicit L L^T."""

    def __init__(self, policy):
        super().__init__()
        self.nets = nn.ModuleList(policy.q_net.mlp.unstack())
        self.policy = policy
        self.low, self.high = th.as_tensor(policy.action_space.low), th.as_tensor(policy.action_space.high)
        self.m = policy.action_space.shape[0]

    def value(self, obs):
        return self.nets[0](obs)[:, 0]

    def forward(self, obs, actions):
        m, policy = self.m, self.policy
        value = self.nets[0](obs)[:, 0]
        if policy.precision_from == "network":
            raw = self.nets[-1](obs)
            lower = th.zeros(len(obs), m, m)
            rows, cols = np.tril_indices(m)
            for j, (a, b) in enumerate(zip(rows, cols)):
                lower[:, a, b] = th.exp(raw[:, j]) if a == b else raw[:, j]
            precision = th.einsum("bij,bkj->bik", lower, lower)
        else:
            precision = th.as_tensor(policy.problem.r(obs[:, 0], obs[:, 1:].double()), dtype=th.float32) * policy.dt_k
        raw_centre = self.nets[1](obs)
        if policy.free_centre:
            centre, greedy = raw_centre, tanh_box(raw_centre, self.low, self.high)
        else:
            centre = greedy = tanh_box(raw_centre, self.low, self.high)
        d, e = actions - centre, greedy - centre
        return value - th.einsum("bi,bij,bj->b", d, precision, d) + th.einsum("bi,bij,bj->b", e, precision, e)


def batch(env_id, n=64, seed=0):
    gen = th.Generator().manual_seed(seed)
    obs_dim = {"sb3_bnaf/VanDerPol-v0": 3, "sb3_bnaf/TargetProblem-v0": 7}[env_id]
    m = {"sb3_bnaf/VanDerPol-v0": 1, "sb3_bnaf/TargetProblem-v0": 2}[env_id]
    return th.randn(n, obs_dim, generator=gen), th.rand(n, m, generator=gen) * 2 - 1


@pytest.mark.parametrize("algo", [NAF, BNAF, RBBNAF])
@pytest.mark.parametrize("env_id", ["sb3_bnaf/VanDerPol-v0", "sb3_bnaf/TargetProblem-v0"])
def test_same_q_values_and_gradients(algo, env_id):
    model = algo("MlpPolicy", env_id, seed=0, policy_kwargs=dict(net_arch=[32, 16]))
    plain = PlainQ(model.policy)
    obs, actions = batch(env_id)
    fast_q = model.policy.q_values(obs, actions)
    plain_q = plain(obs, actions)
    th.testing.assert_close(fast_q, plain_q, rtol=1e-5, atol=1e-6)
    fast_q.square().mean().backward()
    plain_q.square().mean().backward()
    mlp = model.q_net.mlp
    for i, net in enumerate(plain.nets):
        linears = [layer for layer in net if isinstance(layer, nn.Linear)]
        for j, linear in enumerate(linears):
            cols = linear.weight.shape[0]
            th.testing.assert_close(mlp.weights[j].grad[i, :, :cols], linear.weight.grad.T, rtol=1e-4, atol=1e-7)
            th.testing.assert_close(mlp.biases[j].grad[i, 0, :cols], linear.bias.grad, rtol=1e-4, atol=1e-7)


@pytest.mark.parametrize("algo", [NAF, BNAF, RBBNAF, GBBNAF])
def test_predict_gives_the_greedy_action_of_the_plain_formula_and_of_sb3s_predict(algo, tmp_path):
    model = algo("MlpPolicy", "sb3_bnaf/TargetProblem-v0", seed=0, policy_kwargs=dict(net_arch=[32, 16]))
    policy = model.policy
    obs = batch("sb3_bnaf/TargetProblem-v0", n=5)[0].numpy()

    def plain_greedy(observations: np.ndarray) -> np.ndarray:
        # The greedy action from all parts of Q (the training path, with autograd on), not the inference path.
        return policy.parts(th.as_tensor(observations)).greedy.detach().numpy()

    def sb3_predict(observations: np.ndarray) -> np.ndarray:
        return BasePolicy.predict(policy, observations)[0]  # SB3's own, general predict()

    for _ in range(2):  # before and after an optimizer step: the cached views must follow the weights
        actions, state = policy.predict(obs)
        assert state is None and actions.shape == (5, 2)
        np.testing.assert_allclose(actions, plain_greedy(obs), rtol=1e-6, atol=1e-6)
        np.testing.assert_allclose(actions, sb3_predict(obs), rtol=1e-6, atol=1e-6)
        single, _ = model.predict(obs[0], deterministic=True)  # one unbatched observation
        assert single.shape == (2,)
        np.testing.assert_allclose(single, actions[0], rtol=1e-6, atol=1e-6)
        with th.no_grad():
            for parameter in policy.q_net.parameters():
                parameter.add_(0.1 * th.randn_like(parameter))
    model.save(tmp_path / "model")
    loaded = algo.load(tmp_path / "model")
    np.testing.assert_allclose(loaded.predict(obs)[0], plain_greedy(obs), rtol=1e-6, atol=1e-6)
    with pytest.raises(ValueError, match="observation"):
        policy.predict(obs[:, :3])  # SB3's shape error, from its own predict()
    with pytest.raises(RuntimeError, match="no_grad"):
        policy.q_net.mlp.forward_one(th.as_tensor(obs), 1)


@pytest.mark.parametrize("activation_fn", [nn.ReLU, nn.Tanh, nn.SiLU, nn.ELU])
def test_numpy_greedy_action_is_the_torch_one(activation_fn):
    """predict()'s numpy path: the same greedy action as torch's, and torch wherever numpy cannot follow."""
    policy_kwargs = dict(net_arch=[32, 16], activation_fn=activation_fn, squash="clip")
    model = BNAF("MlpPolicy", "sb3_bnaf/TargetProblem-v0", seed=0, policy_kwargs=policy_kwargs)
    q_net = model.q_net
    obs = batch("sb3_bnaf/TargetProblem-v0", n=7)[0]
    with th.no_grad():
        q_net.mlp.weights[-1].mul_(100)  # large outputs: some centres land outside U
        torch_greedy = q_net.greedy(obs).numpy()
        numpy_greedy = q_net.greedy_numpy(obs.numpy())
        if activation_fn is nn.ELU:  # no numpy form of it here: predict() stays in torch
            assert numpy_greedy is None
        else:
            assert isinstance(numpy_greedy, np.ndarray) and numpy_greedy.dtype == np.float32
            np.testing.assert_allclose(numpy_greedy, torch_greedy, rtol=1e-6, atol=1e-6)
            assert np.any(np.abs(numpy_greedy) == 1)  # the clip to U is exercised
            np.testing.assert_allclose(
                q_net.mlp.forward_one(obs.numpy(), 0), q_net.mlp.forward_one(obs, 0).numpy(), rtol=1e-6, atol=1e-6
            )
            with pytest.raises(ValueError, match=r"float64 array for torch\.float32 parameters"):
                q_net.mlp.forward_one(obs.numpy().astype(np.float64), 0)
        predicted = model.policy.predict(obs.numpy())[0]
        np.testing.assert_allclose(predicted, torch_greedy, rtol=1e-6, atol=1e-6)
        if numpy_greedy is not None:  # predict() really takes the numpy path, for float64 observations too
            np.testing.assert_array_equal(predicted, numpy_greedy)
            np.testing.assert_array_equal(model.policy.predict(obs.numpy().astype(np.float64))[0], numpy_greedy)
        model.policy.double()  # another dtype: torch again
        assert q_net.greedy_numpy(obs.numpy()) is None
        np.testing.assert_allclose(model.policy.predict(obs.numpy())[0], torch_greedy, rtol=1e-6, atol=1e-6)
    gb_model = GBBNAF("MlpPolicy", "sb3_bnaf/TargetProblem-v0", seed=0, policy_kwargs=dict(net_arch=[32, 16]))
    assert gb_model.q_net.greedy_numpy(obs.numpy()) is None  # a centre from grad_x V needs torch's autograd


HAS_CXX = shutil.which(os.environ.get("CXX", "g++")) is not None


@pytest.mark.parametrize("algo", [NAF, BNAF, RBBNAF])
def test_torch_func_gradients_are_those_of_backward(algo):
    """loss_and_gradients (torch.func.grad, what the compiled path runs) against bellman_loss and backward()."""
    model = algo("MlpPolicy", "sb3_bnaf/TargetProblem-v0", seed=0, batch_size=32, policy_kwargs=dict(net_arch=[32, 16]))
    model.learn(40)
    data = model.replay_buffer.sample(32)
    loss, parts = bellman_loss(model.q_net, model.q_net_target, data, model.gamma, "huber")
    model.policy.optimizer.zero_grad()
    loss.backward()
    before = [p.detach().clone() for p in model._params]
    func_loss, func_parts, gradients = loss_and_gradients(
        model._bellman_loss_module, tuple(p.detach() for p in model._params), data, model.gamma, "huber"
    )
    th.testing.assert_close(func_loss, loss.detach(), rtol=1e-6, atol=0)
    for a, b in zip(func_parts, parts):
        if b is None:  # extra_values, with one value network
            assert a is None
            continue
        th.testing.assert_close(a, b.detach(), rtol=1e-6, atol=0)
    assert len(gradients) == len(model._params) == 6  # the stacked weights and biases of the three layers
    for gradient, parameter in zip(gradients, model._params):
        assert gradient.abs().sum() > 0  # a real gradient, not the zeros of a stale parameter reference
        th.testing.assert_close(gradient, parameter.grad, rtol=1e-5, atol=1e-7)
    # Nothing is left swapped in the modules.
    for p, b in zip(model._params, before):
        assert isinstance(p, nn.Parameter) and th.equal(p, b)
    assert all(a is b for a, b in zip(model.q_net.parameters(), model._params))
    # train()'s dispatch, with the uncompiled function in place of the compiled one: torch.func sets
    # every gradient; with a frozen parameter, backward() does the step, and the parameter gets none.
    model._loss_and_gradients, model.loss = loss_and_gradients, "huber"
    model.policy.optimizer.zero_grad()
    model._loss_with_gradients(data)
    for gradient, parameter in zip(gradients, model._params):
        th.testing.assert_close(parameter.grad, gradient, rtol=1e-5, atol=1e-7)
    frozen = model.q_net.mlp.biases[0]
    frozen.requires_grad_(False)
    model.policy.optimizer.zero_grad()
    model._loss_with_gradients(data)
    assert frozen.grad is None
    th.testing.assert_close(model.q_net.mlp.weights[0].grad, gradients[0], rtol=1e-5, atol=1e-7)


@pytest.mark.parametrize("algo", [NAF, BNAF, RBBNAF, GBBNAF])
@pytest.mark.parametrize(
    "torch_compile", [False, pytest.param(True, marks=pytest.mark.skipif(not HAS_CXX, reason="torch.compile needs g++"))]
)
@pytest.mark.filterwarnings("ignore:.*torch_compile=True is not used:UserWarning")
def test_same_first_updates_as_the_plain_training_step(algo, torch_compile):
    """Three updates of train() (fused Adam, a lerp per tensor, compiled or not) against plain Adam and SB3's polyak_update."""
    model = algo(
        "MlpPolicy",
        "sb3_bnaf/VanDerPol-v0",
        seed=0,
        batch_size=32,
        learning_starts=32,
        torch_compile=torch_compile,
        policy_kwargs=dict(net_arch=[32, 16]),
    )
    # The compiled path is really the one trained with (one compiled function per process); GB-BNAF,
    # whose centre takes autograd.grad inside the loss, always trains with the eager loss.
    compiled = torch_compile and algo is not GBBNAF
    assert (model._loss_function is compiled_bellman_loss()) is compiled
    assert (model._loss_and_gradients is compiled_loss_and_gradients()) is compiled
    model.learn(40)  # fills the buffer; a few updates happen, which is fine: we start from here
    reference = copy.deepcopy(model.policy)
    reference_target = copy.deepcopy(model.policy.q_net_target)
    optimizer = th.optim.Adam(reference.q_net.parameters(), lr=model.learning_rate)  # per-tensor loop
    # A deep copy: state_dict() hands out the live moment tensors.
    optimizer.load_state_dict(copy.deepcopy(model.policy.optimizer.state_dict()))
    batches = []
    sample = model.replay_buffer.sample

    def recording_sample(*args, **kwargs):
        batches.append(sample(*args, **kwargs))
        return batches[-1]

    model.replay_buffer.sample = recording_sample
    model.train(gradient_steps=3, batch_size=32)
    head = reference.head
    for data in batches:
        with th.no_grad():
            targets = data.rewards[:, 0] + (1 - data.dones[:, 0]) * model.gamma * reference_target.value(
                data.next_observations
            )
        q = head.q_values(head.unscale_actions(data.actions), reference.q_net(data.observations))
        loss = ((q - targets) ** 2).mean()
        optimizer.zero_grad()
        loss.backward()
        optimizer.step()
        polyak_update(reference.q_net.parameters(), reference_target.parameters(), model.tau)
    for fast, plain in zip(model.policy.q_net.parameters(), reference.q_net.parameters()):
        th.testing.assert_close(fast, plain, rtol=1e-5, atol=1e-6)
    for fast, plain in zip(model.policy.q_net_target.parameters(), reference_target.parameters()):
        th.testing.assert_close(fast, plain, rtol=1e-5, atol=1e-6)


def test_the_default_optimizer_is_torchs_fused_adam():
    """Public API only: torch's Adam with fused=True (one kernel for all tensors), unless the user picks another."""
    optimizer = BNAF("MlpPolicy", "sb3_bnaf/VanDerPol-v0").policy.optimizer
    assert type(optimizer) is th.optim.Adam and optimizer.param_groups[0]["fused"] is True
    chosen = BNAF("MlpPolicy", "sb3_bnaf/VanDerPol-v0", policy_kwargs=dict(optimizer_kwargs=dict(fused=False)))
    assert not chosen.policy.optimizer.param_groups[0]["fused"]


def adam_first_moment_after_zero_gradients(steps: int) -> th.Tensor:
    """Adam's exp_avg of a parameter whose gradient was 1 once and exactly 0 afterwards (a dead unit)."""
    weight = nn.Parameter(th.zeros(4))
    optimizer = th.optim.Adam([weight], fused=True)
    for step in range(steps):
        weight.grad = th.ones(4) if step == 0 else th.zeros(4)
        optimizer.step()
    return optimizer.state[weight]["exp_avg"]


def test_adam_moments_of_dead_units_stick_at_a_subnormal_unless_flushed():
    """Why train() flushes subnormals: 0.9 x a subnormal of fewer than 5 ulps rounds back to itself."""
    smallest = struct.unpack("<f", struct.pack("<I", 1))[0]
    assert not flushing_denormals()
    stuck = adam_first_moment_after_zero_gradients(1200)  # 0.1 * 0.9^n passes 1e-44 near n = 940
    assert th.all((stuck > 0) & (stuck < 5 * smallest))
    th.testing.assert_close(adam_first_moment_after_zero_gradients(3000), stuck, rtol=0, atol=0)  # for good
    with flush_denormals():
        assert flushing_denormals()
        flushed = adam_first_moment_after_zero_gradients(1200)
    assert th.all(flushed == 0)
    assert not flushing_denormals()  # restored


def test_training_flushes_during_the_update_and_leaves_the_mode_as_it_was():
    model = BNAF("MlpPolicy", "sb3_bnaf/VanDerPol-v0", seed=0, batch_size=16, policy_kwargs=dict(net_arch=[8]))
    modes = []
    step = model.policy.optimizer.step

    def recording_step(*args, **kwargs):
        modes.append(flushing_denormals())
        return step(*args, **kwargs)

    model.policy.optimizer.step = recording_step
    model.learn(40)
    assert len(modes) == 40 - 16 and all(modes)  # every update (after learning_starts) ran flushed
    assert not flushing_denormals()
    th.set_flush_denormal(True)
    try:
        model.learn(20)
        assert flushing_denormals()  # a caller's own setting is kept
    finally:
        th.set_flush_denormal(False)
