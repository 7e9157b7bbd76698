"""The options beyond the paper (issue #17): clipped double V, the centre penalty, the HJB residual, smoothness.

Each is checked against an independent computation of what it adds to the loss, and each is off
by default (the paper's algorithms are unchanged: the other test files cover them).
"""

from __future__ import annotations

import numpy as np
import pytest
import torch as th
from theorem3 import THEOREM3
from torch.nn import functional as F

from sb3_bnaf import BNAF, GBBNAF, NAF, RBBNAF
from sb3_bnaf.common import loss as loss_module
from sb3_bnaf.common.hjb import HJBResidual
from sb3_bnaf.common.loss import bellman_loss, compiled_loss_and_gradients
from sb3_bnaf.common.model_actions import ModelTransitions
from sb3_bnaf.problems import ControlAffineProblem
from sb3_bnaf.problems.paper import PAPER_PROBLEMS, VAN_DER_POL

ENV_ID = "sb3_bnaf/VanDerPol-v0"


def lq_value(obs: th.Tensor, scale: float = 1.0) -> th.Tensor:
    """scale * V*(t, x) of Theorem 3's problem where the bound is inactive: -x^2 / (1 + T - t)."""
    return -scale * obs[:, 1] ** 2 / (2.0 - obs[:, 0])


def filled_model(algo, policy_kwargs=None, **kwargs):
    model = algo("MlpPolicy", ENV_ID, seed=0, learning_starts=64, batch_size=64, policy_kwargs=policy_kwargs, **kwargs)
    model.learn(200)
    return model, model.replay_buffer.sample(64)


# ---------------------------------------------------------------------------------- HJB residual
def test_hjb_residual_vanishes_on_the_optimal_value_and_matches_a_hand_computation():
    hjb = HJBResidual(THEOREM3, dt_k=0.1)
    t = th.linspace(0.0, 0.9, 10, dtype=th.float64)
    x = th.linspace(-0.9, 0.9, 10, dtype=th.float64)  # |u*| = |x| / (2 - t) < 1: the bound is inactive
    obs = th.stack(th.meshgrid(t, x, indexing="ij"), -1).reshape(-1, 2)
    assert hjb(lq_value, obs).abs().max().item() < 1e-12
    # V = 3 V*: V_t = -3x^2/tau^2, V_x = -6x/tau (tau = 2 - t); u = clip(V_x / 2, -1, 1); R = V_t + V_x u - u^2.
    tt, xx = obs[:, 0].numpy(), obs[:, 1].numpy()
    tau = 2 - tt
    v_t, v_x = -3 * xx**2 / tau**2, -6 * xx / tau
    u = np.clip(v_x / 2, -1, 1)
    expected = 0.1 * (v_t + v_x * u - u**2)
    np.testing.assert_allclose(hjb(lambda o: lq_value(o, 3.0), obs).detach().numpy(), expected, rtol=1e-12, atol=1e-14)
    assert (np.abs(u) == 1).any() and (np.abs(u) < 1).any()  # both branches of the clip are checked


def test_hjb_residual_on_van_der_pol_with_a_state_dependent_g():
    # V = sin(t) x1^2 + x1 x2: f = (x2, (1 - x1^2) x2), g = (0, -x1), q = 0, r = 0.05, U = [-1, 1].
    hjb = HJBResidual(VAN_DER_POL, dt_k=0.1)
    rng = np.random.default_rng(0)
    obs = th.as_tensor(np.c_[rng.uniform(0, 11, 50), rng.uniform(-2, 2, (50, 2))])
    t, x1, x2 = (obs[:, i].numpy() for i in range(3))
    v_t, v_x1, v_x2 = np.cos(t) * x1**2, 2 * np.sin(t) * x1 + x2, x1
    slope = -x1 * v_x2
    u = np.clip(slope / (2 * 0.05), -1, 1)
    expected = 0.1 * (v_t + v_x1 * x2 + v_x2 * (1 - x1**2) * x2 + slope * u - 0.05 * u**2)
    residual = hjb(lambda o: th.sin(o[:, 0]) * o[:, 1] ** 2 + o[:, 1] * o[:, 2], obs)
    np.testing.assert_allclose(residual.detach().numpy(), expected, rtol=1e-10, atol=1e-12)


def test_hjb_term_is_its_weight_times_the_mean_squared_residual_and_has_gradients():
    model, batch = filled_model(RBBNAF, hjb_weight=2.0)
    without, _ = bellman_loss(model.q_net, model.q_net_target, batch, 1.0, "mse")
    model.q_net.zero_grad()
    with_hjb, _ = bellman_loss(model.q_net, model.q_net_target, batch, 1.0, "mse", hjb=model._hjb, hjb_weight=2.0)
    residual = HJBResidual(VAN_DER_POL, model.policy.dt_k)(model.q_net.value, batch.observations)
    th.testing.assert_close(with_hjb - without, 2.0 * residual.square().mean(), rtol=1e-5, atol=1e-9)
    (with_hjb - without).backward()
    assert model.q_net.mlp.weights[0].grad.abs().sum() > 0  # the residual trains V


def test_hjb_needs_a_problem_and_a_diagonal_r():
    with pytest.raises(ValueError, match="hjb_weight > 0 needs the problem"):
        NAF("MlpPolicy", "Pendulum-v1", hjb_weight=1.0)
    coupled = ControlAffineProblem(
        name="coupled r",
        horizon=1.0,
        low=[-1.0, -1.0],
        high=[1.0, 1.0],
        initial_state=[0.0, 0.0],
        drift=lambda t, x, ops: ops.stack([0.0, 0.0]),
        control_matrix=lambda t, x, ops: ops.matrix([[1.0, 0.0], [0.0, 1.0]]),
        control_cost=[[1.0, 0.5], [0.5, 1.0]],
        terminal_reward=lambda x, ops: -(x[0] ** 2),
    )
    with pytest.raises(ValueError, match="diagonal control cost"):
        HJBResidual(coupled, 0.1)
    for weight in (-1.0, float("nan"), True):
        with pytest.raises(ValueError, match="hjb_weight must be a finite number >= 0"):
            RBBNAF("MlpPolicy", ENV_ID, hjb_weight=weight)
    for dt_k in (0.0, -0.1, float("inf"), True):
        with pytest.raises(ValueError, match=r"dt_k \(the environment step\) must be a finite number > 0"):
            HJBResidual(VAN_DER_POL, dt_k)


def test_hjb_refuses_a_discount_and_normalised_observations_or_rewards():
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import VecNormalize

    with pytest.raises(ValueError, match="hjb_weight > 0 needs gamma = 1"):
        BNAF("MlpPolicy", ENV_ID, hjb_weight=1.0, gamma=0.99)
    for norm_obs, norm_reward, match in ((True, False, "must be the raw"), (False, True, "do not normalise rewards")):
        env = VecNormalize(make_vec_env(ENV_ID), norm_obs=norm_obs, norm_reward=norm_reward)
        with pytest.raises(ValueError, match=match):
            BNAF("MlpPolicy", env, hjb_weight=1.0)
        BNAF("MlpPolicy", env)  # the paper's BNAF reads no model: normalising is the user's choice


# ------------------------------------------------------------------------------ clipped double V
def test_twin_value_target_is_the_smaller_value_and_each_network_is_fitted():
    model, batch = filled_model(BNAF, policy_kwargs=dict(n_value_networks=2))
    q_net, target = model.q_net, model.q_net_target
    with th.no_grad():
        target.mlp.biases[-1][1] += 5.0  # the second target value network now always says more
        first, second = (target.mlp(target.features(batch.next_observations))[k, :, 0] for k in (0, 1))
        assert (second > first).all()
        th.testing.assert_close(target.target_value(batch.next_observations), first)
        target.mlp.biases[-1][1] -= 10.0  # and now always less
        second = target.mlp(target.features(batch.next_observations))[1, :, 0]
        th.testing.assert_close(target.target_value(batch.next_observations), second)
    loss, parts = bellman_loss(q_net, target, batch, 1.0, "mse")
    y = (batch.rewards + (1 - batch.dones) * second.unsqueeze(-1)).squeeze(-1)  # gamma = 1
    advantage = q_net.head.advantage(q_net.head.unscale_actions(batch.actions), parts)
    expected = F.mse_loss(parts.value + advantage, y) + F.mse_loss(parts.extra_values[0] + advantage, y)
    th.testing.assert_close(loss, expected)
    assert parts.extra_values.shape == (1, 64)


def test_one_value_network_is_the_paper_and_the_option_survives_save_and_load(tmp_path):
    model, _ = filled_model(GBBNAF, policy_kwargs=dict(n_value_networks=2))
    assert model.q_net.mlp.num_nets == 2  # V and V2 (GB-BNAF has no other network)
    model.save(tmp_path / "m.zip")
    loaded = GBBNAF.load(tmp_path / "m.zip")
    assert loaded.policy.n_value_networks == 2
    obs = th.as_tensor(model.replay_buffer.sample(8).observations)
    th.testing.assert_close(loaded.q_net_target.target_value(obs), model.q_net_target.target_value(obs))
    assert BNAF("MlpPolicy", ENV_ID).q_net.mlp.num_nets == 3  # the default: V, centre, L
    for bad in (0, 1.5, True):
        with pytest.raises(ValueError, match="n_value_networks must be an integer >= 1"):
            BNAF("MlpPolicy", ENV_ID, policy_kwargs=dict(n_value_networks=bad))


# ---------------------------------------------------------------------------------- centre penalty
@pytest.mark.parametrize("algo, policy_kwargs", [(BNAF, None), (RBBNAF, None), (GBBNAF, dict(create_graph=True))])
def test_centre_penalty_is_the_mean_squared_distance_outside_u_in_half_ranges(algo, policy_kwargs):
    model, batch = filled_model(algo, policy_kwargs=policy_kwargs, centre_penalty=0.5)
    with th.no_grad():  # push some centres outside U = [-1, 1] (V's slope for GB-BNAF)
        model.q_net.mlp.biases[-1].mul_(0).add_(3.0)
        model.q_net.mlp.weights[-1].mul_(3.0)
    without, parts = bellman_loss(model.q_net, model.q_net_target, batch, 1.0, "mse")
    with_penalty, _ = bellman_loss(model.q_net, model.q_net_target, batch, 1.0, "mse", centre_penalty=0.5)
    centre = parts.centre.detach().numpy()[:, 0]  # U = [-1, 1]: c = 0, s = 1
    outside = np.maximum(np.abs(centre) - 1, 0)
    assert (outside > 0).any()
    np.testing.assert_allclose((with_penalty - without).item(), 0.5 * np.mean(outside**2), rtol=1e-5)
    model.q_net.zero_grad()
    (with_penalty - without).backward()
    assert sum(p.grad.abs().sum() for p in model.q_net.parameters() if p.grad is not None) > 0


def test_centre_penalty_errors():
    with pytest.raises(ValueError, match="NAF's centre is squashed into U"):
        NAF("MlpPolicy", ENV_ID, centre_penalty=1.0)
    with pytest.raises(ValueError, match="create_graph=True"):
        GBBNAF("MlpPolicy", ENV_ID, centre_penalty=1.0)
    with pytest.raises(ValueError, match="centre_penalty must be a finite number >= 0"):
        BNAF("MlpPolicy", ENV_ID, centre_penalty=-0.1)


def recorded_penalties(model, attribute: str, function) -> list[tuple[int, float]]:
    """Make ``model.<attribute>`` call ``function`` and note (environment steps so far, the penalty it got) per update.

    Both loss paths take the penalty as their sixth argument: bellman_loss(q_net, q_net_target, batch, gamma, loss,
    penalty, ...) and loss_and_gradients(module, parameters, batch, gamma, loss, penalty, ...).
    """
    weights = []

    def recording(*args):
        weights.append((model.num_timesteps, args[5]))
        return function(*args)

    setattr(model, attribute, recording)
    return weights


def test_centre_penalty_start_keeps_the_penalty_off_for_that_fraction_of_the_run():
    model = BNAF("MlpPolicy", ENV_ID, seed=0, learning_starts=64, batch_size=64, centre_penalty=0.5, centre_penalty_start=0.5)
    weights = recorded_penalties(model, "_loss_function", model._loss_function)
    model.learn(200)
    # One update after each step from learning_starts on; on from half of learn(200)'s steps, i.e. from step 100.
    assert weights == [(step, 0.0 if step < 100 else 0.5) for step in range(65, 201)]
    assert model._active_centre_penalty() == 0.5
    model.learn(200)  # a new run (reset_num_timesteps, learning_starts again): the fraction counts from its own start
    assert weights[136:] == weights[:136]


def test_centre_penalty_start_reaches_the_compiled_update_and_is_saved(tmp_path):
    # torch_compile=True takes the torch.func.grad path; recorded here around its uncompiled form (no compile).
    model = BNAF(
        "MlpPolicy", ENV_ID, seed=0, learning_starts=64, batch_size=64, centre_penalty=0.5, centre_penalty_start=0.5,
        torch_compile=True,
    )  # fmt: skip
    weights = recorded_penalties(model, "_loss_and_gradients", loss_module.loss_and_gradients)
    model.learn(200)
    assert weights == [(step, 0.0 if step < 100 else 0.5) for step in range(65, 201)]
    model.save(tmp_path / "model")
    assert BNAF.load(tmp_path / "model").centre_penalty_start == 0.5


def test_centre_penalty_start_errors():
    for bad in (-0.1, 1.0, float("nan"), True):
        with pytest.raises(ValueError, match=r"centre_penalty_start must be a fraction of the run in \[0, 1\)"):
            BNAF("MlpPolicy", ENV_ID, centre_penalty=1e-3, centre_penalty_start=bad)
    with pytest.raises(ValueError, match=r"centre_penalty_start=0\.5 delays a penalty that is off: set centre_penalty > 0"):
        BNAF("MlpPolicy", ENV_ID, centre_penalty_start=0.5)


# ---------------------------------------------------------------------------------- centre smoothness
def centre_steps(model, batch) -> np.ndarray:
    """||mu~(s') - mu~(s)||^2 in half-ranges of U per transition, from the full forward pass and the action space."""
    # With autograd on: GB-BNAF's centre differentiates V.
    now, after = (model.q_net(obs).centre.detach().double().numpy() for obs in (batch.observations, batch.next_observations))
    half_range = (model.action_space.high - model.action_space.low) / 2
    return np.square((after - now) / half_range).sum(-1)


@pytest.mark.parametrize("algo, policy_kwargs", [(NAF, None), (BNAF, None), (GBBNAF, dict(create_graph=True))])
def test_centre_smoothness_is_the_mean_squared_step_of_the_centre(algo, policy_kwargs):
    model, batch = filled_model(algo, policy_kwargs=policy_kwargs, centre_smoothness=0.5)
    done = batch.dones.numpy()[:, 0]
    batch.dones[:3] = 1.0  # terminal transitions do not count
    without, _ = bellman_loss(model.q_net, model.q_net_target, batch, 1.0, "mse")
    with_term, _ = bellman_loss(model.q_net, model.q_net_target, batch, 1.0, "mse", centre_smoothness=0.5)
    steps = centre_steps(model, batch)
    mask = 1 - np.maximum(done, np.arange(len(done)) < 3)
    assert (steps * mask > 0).any()
    np.testing.assert_allclose((with_term - without).item(), 0.5 * np.mean(mask * steps), rtol=1e-4)
    model.q_net.zero_grad()
    (with_term - without).backward()
    assert sum(p.grad.abs().sum() for p in model.q_net.parameters() if p.grad is not None) > 0
    if algo is NAF:  # NAF's centre is its greedy action: predict()'s scaled action (u - c) / s
        greedy, _ = model.predict(batch.next_observations.numpy(), deterministic=True)
        np.testing.assert_allclose(greedy, model.q_net(batch.next_observations).centre.detach().numpy(), atol=1e-6)


def test_centre_smoothness_makes_the_centre_smoother_and_its_errors():
    steps = []
    for weight in (0.0, 10.0):
        model, _ = filled_model(BNAF, centre_smoothness=weight)
        model.learn(300, reset_num_timesteps=False)
        steps.append(centre_steps(model, model.replay_buffer.sample(256)).mean())
    assert steps[1] < 0.1 * steps[0]  # measured on this machine: 1e-4 of it (7.9e-8 against 7.6e-4)
    with pytest.raises(ValueError, match="create_graph=True"):
        GBBNAF("MlpPolicy", ENV_ID, centre_smoothness=1.0)
    for bad in (-0.1, float("nan"), True):
        with pytest.raises(ValueError, match="centre_smoothness must be a finite number >= 0"):
            NAF("MlpPolicy", ENV_ID, centre_smoothness=bad)


def test_options_train_under_torch_compile_with_the_eager_numbers():
    # The compiled loss gets the penalty and the twin values as the eager one does (HJB: eager, with a warning).
    losses = []
    for compiled in (False, True):
        model = BNAF(
            "MlpPolicy",
            ENV_ID,
            seed=0,
            learning_starts=64,
            batch_size=64,
            centre_penalty=1e-2,
            target_value_max=-0.05,
            centre_smoothness=1e-2,
            torch_compile=compiled,
            policy_kwargs=dict(n_value_networks=2),
        )
        model.learn(150)
        losses.append(model.logger.name_to_value["train/loss"])
    np.testing.assert_allclose(losses[0], losses[1], rtol=1e-3)
    with pytest.warns(UserWarning, match="hjb_weight"):
        RBBNAF("MlpPolicy", ENV_ID, hjb_weight=1.0, torch_compile=True)


@pytest.mark.parametrize("policy_kwargs", [None, dict(n_value_networks=2)])
def test_compiled_gradient_path_with_and_without_extra_values(policy_kwargs):
    # The default compiled path (torch.func.grad) returns the parts as its auxiliary output.
    model = BNAF(
        "MlpPolicy", ENV_ID, seed=0, learning_starts=32, batch_size=32, torch_compile=True, policy_kwargs=policy_kwargs
    )
    model.learn(60)
    assert model._loss_and_gradients is not None
    assert (model._last_parts.extra_values is None) == (policy_kwargs is None)


# ------------------------------------------------------------------------------ averaged acting policy
def test_policy_acts_with_the_polyak_average_of_the_online_network(tmp_path):
    model = BNAF("MlpPolicy", ENV_ID, seed=0, learning_starts=32, batch_size=32, policy_kwargs=dict(average_tau=0.2))
    model.learn(40)  # fills the buffer (and trains 9 steps)
    average = [p.detach().clone() for p in model.policy.q_net_average.parameters()]
    for _ in range(5):
        model.train(gradient_steps=1, batch_size=32)
        average = [(1 - 0.2) * a + 0.2 * p.detach() for a, p in zip(average, model.q_net.parameters())]
    for a, p in zip(average, model.policy.q_net_average.parameters()):
        th.testing.assert_close(p, a, rtol=1e-5, atol=1e-7)
    obs = model.replay_buffer.sample(8).observations
    with th.no_grad():
        expected = model.policy.q_net_average.greedy(obs)
        assert not th.allclose(expected, model.q_net.greedy(obs))  # the online network would act otherwise
    actions, _ = model.predict(obs.numpy(), deterministic=True)  # the numpy fast path acts with the average
    np.testing.assert_allclose(actions, expected.numpy(), rtol=1e-5, atol=1e-6)
    model.save(tmp_path / "m.zip")
    loaded = BNAF.load(tmp_path / "m.zip")
    np.testing.assert_allclose(loaded.predict(obs.numpy(), deterministic=True)[0], actions, rtol=1e-6)
    assert BNAF("MlpPolicy", ENV_ID).policy.q_net_average is None  # off by default: the online network acts
    gb = GBBNAF("MlpPolicy", ENV_ID, seed=0, learning_starts=32, batch_size=32, policy_kwargs=dict(average_tau=0.2))
    gb.learn(40)  # GB-BNAF's greedy action is grad_x V of the averaged V
    with th.enable_grad():
        gb_expected = gb.policy.q_net_average.greedy(obs).detach().numpy()
    np.testing.assert_allclose(gb.predict(obs.numpy(), deterministic=True)[0], np.clip(gb_expected, -1, 1), rtol=1e-5)
    for bad in (0.0, 1.5, True, "0.1"):
        with pytest.raises(ValueError, match="average_tau must be in"):
            BNAF("MlpPolicy", ENV_ID, policy_kwargs=dict(average_tau=bad))
    assert BNAF("MlpPolicy", ENV_ID, policy_kwargs=dict(average_tau=np.float32(0.5))).policy.average_tau == 0.5


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(n_steps=0), "n_steps must be an integer >= 1"),
        (dict(n_steps=2.5), "n_steps must be an integer >= 1"),
        (dict(n_steps=True), "n_steps must be an integer >= 1"),
        (dict(n_steps=3, optimize_memory_usage=True), "n_steps > 1 needs optimize_memory_usage=False"),
    ],
)
def test_n_steps_errors(kwargs, match):
    with pytest.raises(ValueError, match=match):
        BNAF("MlpPolicy", ENV_ID, **kwargs)


# ------------------------------------------------------------------------------ the time input scaled
@pytest.mark.parametrize("algo", [BNAF, GBBNAF])
def test_scale_time_is_the_same_network_with_its_time_weights_divided_by_the_horizon(tmp_path, algo):
    """Q, V's gradient in x (GB-BNAF's centre) and predict() equal a plain network whose first-layer time weights are /T."""
    scaled = algo("MlpPolicy", ENV_ID, seed=0, policy_kwargs=dict(scale_time=True))
    plain = algo("MlpPolicy", ENV_ID, seed=1)
    plain.policy.load_state_dict(scaled.policy.state_dict(), strict=False)  # the same weights, no scale buffer
    with th.no_grad():
        for net in (plain.policy.q_net, plain.policy.q_net_target):
            net.mlp.weights[0][:, 0, :] /= VAN_DER_POL.horizon  # input 0 is the time t
    rng = np.random.default_rng(0)
    obs = th.as_tensor(np.column_stack([rng.uniform(0, 11, 16), rng.normal(size=(16, 2))]), dtype=th.float32)
    actions = th.as_tensor(rng.uniform(-1, 1, (16, 1)), dtype=th.float32)
    with th.enable_grad():  # GB-BNAF's centre is grad_x V
        for a, b in ((scaled.policy.q_net, plain.policy.q_net), (scaled.policy.q_net_target, plain.policy.q_net_target)):
            pa, pb = a(obs), b(obs)
            th.testing.assert_close(pa.value, pb.value, rtol=1e-5, atol=1e-6)
            th.testing.assert_close(pa.centre, pb.centre, rtol=1e-4, atol=1e-5)
            th.testing.assert_close(a.head.q_values(actions, pa), b.head.q_values(actions, pb), rtol=1e-5, atol=1e-6)
    # predict() (the numpy fast path for BNAF) plays the same actions, also after a save and a load.
    expected, _ = plain.predict(obs.numpy(), deterministic=True)
    np.testing.assert_allclose(scaled.predict(obs.numpy(), deterministic=True)[0], expected, rtol=1e-5, atol=1e-6)
    scaled.save(tmp_path / "m.zip")
    loaded = algo.load(tmp_path / "m.zip")
    assert loaded.policy.scale_time
    np.testing.assert_allclose(loaded.predict(obs.numpy(), deterministic=True)[0], expected, rtol=1e-5, atol=1e-6)
    # Off by default; a non-boolean or a missing problem is refused.
    assert plain.policy.q_net.observation_scale is None and not plain.policy.scale_time
    with pytest.raises(ValueError, match="scale_time must be True or False"):
        algo("MlpPolicy", ENV_ID, policy_kwargs=dict(scale_time=11.0))
    with pytest.raises(ValueError, match="time_in_observation"):
        algo("MlpPolicy", ENV_ID, policy_kwargs=dict(scale_time=True, time_in_observation=False))


# ------------------------------------------------------------------------------ model actions
@pytest.mark.parametrize("env_id", list(PAPER_PROBLEMS))
def test_model_transitions_are_the_environments_steps(env_id):
    """The same next state, reward and termination as the environment's step, also at the last step (sigma)."""
    import gymnasium as gym

    env = gym.make(env_id).unwrapped
    transitions = ModelTransitions(env.problem, env.dt_k, 3, env.integrator, env.substeps)
    rng = np.random.default_rng(0)
    steps = np.array([0, 1, env.num_steps - 2, env.num_steps - 1])  # the last one ends the episode
    states = rng.normal(scale=0.7, size=(len(steps), env.problem.n))
    obs = th.as_tensor(np.column_stack([steps * env.dt_k, states]), dtype=th.float64)
    obs_k, actions, rewards, next_obs, dones = transitions(obs)
    assert obs_k.shape == (12, env.problem.n + 1) and th.equal(obs_k[::3], obs)  # each observation 3 times in a row
    low, high = th.tensor(np.array(env.problem.low)), th.tensor(np.array(env.problem.high))
    assert ((actions >= low) & (actions <= high)).all() and actions.unique().numel() > 6  # drawn, not constant
    for i in range(12):
        env.reset()
        env._step_index, env._state = int(steps[i // 3]), tuple(states[i // 3])
        expected_obs, expected_reward, terminated, _, _ = env.step(actions[i].numpy())
        np.testing.assert_allclose(next_obs[i].numpy(), expected_obs, rtol=1e-6, atol=1e-6)
        assert float(rewards[i]) == pytest.approx(expected_reward, rel=1e-9, abs=1e-9)
        assert float(dones[i]) == float(terminated) == float(i >= 9)


def test_model_actions_add_the_bellman_loss_at_the_models_transitions(tmp_path):
    model, batch = filled_model(BNAF, model_actions=2)
    assert model._model_transitions.num_actions == 2 and model.model_integrator == ("rk4", 10)
    without, _ = bellman_loss(model.q_net, model.q_net_target, batch, 1.0, "mse")
    th.manual_seed(3)
    with_model, _ = bellman_loss(
        model.q_net, model.q_net_target, batch, 1.0, "mse", model_transitions=model._model_transitions
    )
    # Independently: the same draws (same seed), the targets r + (1 - done) V_target(s'), the squared error of Q.
    th.manual_seed(3)
    obs_k, actions, rewards, next_obs, dones = model._model_transitions(batch.observations)
    with th.no_grad():
        q = model.q_net.head.q_values(actions, model.q_net(obs_k))
        y = rewards + (1 - dones) * model.q_net_target.value(next_obs)
    th.testing.assert_close(with_model - without, ((q - y) ** 2).mean(), rtol=1e-5, atol=1e-9)
    # Saved and loaded: the option and the environment's integrator come back; off by default.
    model.save(tmp_path / "m.zip")
    loaded = BNAF.load(tmp_path / "m.zip")
    assert loaded.model_actions == 2 and loaded._model_transitions.substeps == 10
    assert BNAF("MlpPolicy", ENV_ID)._model_transitions is None
    for bad in (-1, 1.5, True):
        with pytest.raises(ValueError, match="model_actions must be an integer >= 0"):
            BNAF("MlpPolicy", ENV_ID, model_actions=bad)
    with pytest.raises(ValueError, match=r"model_actions > 0 \(it steps the problem's model\) needs the problem"):
        BNAF("MlpPolicy", "Pendulum-v1", model_actions=1)


def test_model_actions_train_under_torch_compile_with_the_eager_gradients():
    # U collapsed to one point makes the drawn actions deterministic, so the compiled torch.func.grad
    # path (its own random numbers) and the eager loss see the same model transitions.
    assert BNAF("MlpPolicy", ENV_ID, model_actions=1, torch_compile=True)._loss_and_gradients is not None
    model, batch = filled_model(BNAF, model_actions=2)
    model._model_transitions.low.fill_(0.3)
    model._model_transitions.high.fill_(0.3)
    results = []
    for loss_and_gradients in (None, compiled_loss_and_gradients()):
        model._loss_and_gradients = loss_and_gradients
        loss, _ = model._loss_with_gradients(batch)
        results.append((loss.item(), [p.grad.clone() for p in model.q_net.parameters()]))
    without, _ = bellman_loss(model.q_net, model.q_net_target, batch, 1.0, "mse")
    assert results[0][0] != pytest.approx(without.item(), rel=1e-3)  # the model's transitions count
    assert results[1][0] == pytest.approx(results[0][0], rel=1e-4)
    for compiled_gradient, eager_gradient in zip(results[1][1], results[0][1]):
        th.testing.assert_close(compiled_gradient, eager_gradient, rtol=1e-3, atol=1e-6)


@pytest.mark.parametrize("env_id", ["sb3_bnaf/VanDerPol-v0", "sb3_bnaf/DubinsCar-v0"])
def test_model_states_are_drawn_on_the_time_grid_in_the_batchs_box_and_stepped_by_the_model(env_id):
    import gymnasium as gym

    env = gym.make(env_id).unwrapped
    transitions = ModelTransitions(env.problem, env.dt_k, 2, env.integrator, env.substeps, num_states=400)
    rng = np.random.default_rng(1)
    steps = rng.integers(0, env.num_steps, size=16)
    batch = th.as_tensor(np.column_stack([steps * env.dt_k, rng.normal(size=(16, env.problem.n))]), dtype=th.float64)
    th.manual_seed(0)
    obs_k, actions, rewards, next_obs, dones = transitions(batch)
    assert obs_k.shape[0] == (16 + 400) * 2 and th.equal(obs_k[: 16 * 2 : 2], batch)  # the replayed ones first
    drawn = obs_k[16 * 2 :: 2]
    indices = drawn[:, 0] / env.dt_k
    th.testing.assert_close(indices, indices.round(), rtol=0, atol=1e-9)  # on the episode's time grid
    assert indices.min() == 0 and indices.max() == env.num_steps - 1  # all of it (400 draws of num_steps values)
    low, high = batch[:, 1:].amin(0), batch[:, 1:].amax(0)
    assert ((drawn[:, 1:] >= low) & (drawn[:, 1:] <= high)).all()
    assert (drawn[:, 1:].amin(0) < low + 0.1 * (high - low)).all() and (drawn[:, 1:].amax(0) > high - 0.1 * (high - low)).all()
    # A drawn observation's transitions are the environment's steps, the terminal one with sigma.
    for i in (16 * 2, 16 * 2 + 1, int(th.argmax(obs_k[:, 0]))):
        env.reset()
        env._step_index, env._state = round(float(obs_k[i, 0]) / env.dt_k), tuple(obs_k[i, 1:].numpy())
        expected_obs, expected_reward, terminated, _, _ = env.step(actions[i].numpy())
        np.testing.assert_allclose(next_obs[i].numpy(), expected_obs, rtol=1e-6, atol=1e-6)
        assert float(rewards[i]) == pytest.approx(expected_reward, rel=1e-9, abs=1e-9)
        assert float(dones[i]) == float(terminated)
    assert dones[int(th.argmax(obs_k[:, 0]))] == 1


def test_model_states_option_errors_and_save(tmp_path):
    model = BNAF("MlpPolicy", ENV_ID, model_actions=1, model_states=32)
    assert model._model_transitions.num_states == 32
    model.save(tmp_path / "m.zip")
    assert BNAF.load(tmp_path / "m.zip")._model_transitions.num_states == 32
    assert BNAF("MlpPolicy", ENV_ID, model_actions=1)._model_transitions.num_states == 0  # off by default
    for bad in (-1, 2.5, True):
        with pytest.raises(ValueError, match="model_states must be an integer >= 0"):
            BNAF("MlpPolicy", ENV_ID, model_actions=1, model_states=bad)
    with pytest.raises(ValueError, match=r"model_states > 0 \(got 8\) needs model_actions >= 1"):
        BNAF("MlpPolicy", ENV_ID, model_states=8)
    with pytest.raises(ValueError, match="num_states"):
        ModelTransitions(model.policy.problem, 0.1, 1, num_states=-2)


# ------------------------------------------------------------------------------ a bound on the target value
def test_target_value_max_clips_the_targets_value_of_the_next_state():
    model, batch = filled_model(BNAF, target_value_max=0.0)
    with th.no_grad():
        next_values = model.q_net_target.value(batch.next_observations)
        bound = float(next_values.median())  # half of the batch's next values are above it
        clipped, _ = bellman_loss(model.q_net, model.q_net_target, batch, 1.0, "mse", target_value_max=bound)
        plain, _ = bellman_loss(model.q_net, model.q_net_target, batch, 1.0, "mse")
        q = model.q_net.head.q_values(model.q_net.head.unscale_actions(batch.actions), model.q_net(batch.observations))
        rewards, dones = batch.rewards.squeeze(-1), batch.dones.squeeze(-1)
        expected = ((q - rewards - (1 - dones) * th.minimum(next_values, th.tensor(bound))) ** 2).mean()
        unclipped = ((q - rewards - (1 - dones) * next_values) ** 2).mean()
    assert (next_values > bound).any() and (dones < 1).any()
    th.testing.assert_close(clipped, expected, rtol=1e-5, atol=1e-9)
    th.testing.assert_close(plain, unclipped, rtol=1e-5, atol=1e-9)
    assert clipped.item() != pytest.approx(plain.item(), rel=1e-3)
    assert model.target_value_max == 0.0 and BNAF("MlpPolicy", ENV_ID).target_value_max is None  # off by default
    for bad in (float("nan"), float("inf"), "0", True):
        with pytest.raises(ValueError, match="target_value_max must be a finite number or None"):
            BNAF("MlpPolicy", ENV_ID, target_value_max=bad)
