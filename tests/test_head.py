"""The shared quadratic head against closed forms written out here (paper (18)-(21), (24))."""

from __future__ import annotations

import numpy as np
import pytest
import torch as th
from gymnasium import spaces

from sb3_bnaf.bnaf.policies import BNAFPolicy
from sb3_bnaf.common.quadratic import QuadraticHead, QuadraticParts
from sb3_bnaf.gb_bnaf.policies import GBBNAFPolicy
from sb3_bnaf.naf.policies import NAFPolicy
from sb3_bnaf.problems import DUBINS_CAR, TARGET_PROBLEM, VAN_DER_POL
from sb3_bnaf.rb_bnaf.policies import RBBNAFPolicy


def make_policy(policy_class, low, high, obs_dim=3, **kwargs):
    obs_space = spaces.Box(-np.inf, np.inf, shape=(obs_dim,), dtype=np.float32)
    act_space = spaces.Box(np.asarray(low, np.float32), np.asarray(high, np.float32), dtype=np.float32)
    return policy_class(obs_space, act_space, lambda _: 1e-3, net_arch=[16, 8], **kwargs)


def raw_outputs(policy, obs):
    """The outputs of the separate V, centre and L networks, via independent nn.Sequential copies."""
    nets = policy.q_net.mlp.unstack()
    return [net(obs).detach().numpy() for net in nets]


def closed_form_q(v, centre, precision, greedy, u):
    """V - (u - c)^T P (u - c) + (mu - c)^T P (mu - c), one sample at a time in numpy."""
    q = np.empty(len(v))
    for i in range(len(v)):
        d, e = u[i] - centre[i], greedy[i] - centre[i]
        q[i] = v[i] - d @ precision[i] @ d + e @ precision[i] @ e
    return q


def cholesky_precision(raw, m):
    out = []
    for row in raw:
        lower = np.zeros((m, m))
        lower[np.tril_indices(m)] = row
        lower[np.diag_indices(m)] = np.exp(np.diag(lower))
        out.append(lower @ lower.T)
    return np.array(out)


def tanh_box(nu, low, high):
    return low + (1 + np.tanh(nu)) * (high - low) / 2


@pytest.mark.parametrize("m", [1, 2])
@pytest.mark.parametrize("policy_class", [NAFPolicy, BNAFPolicy])
@pytest.mark.parametrize("squash", ["tanh", "clip"])
def test_q_matches_closed_form(m, policy_class, squash):
    th.manual_seed(0)
    low, high = np.array([-0.5, -2.0][:m]), np.array([1.0, 3.0][:m])
    policy = make_policy(policy_class, low, high, squash=squash)
    with th.no_grad():  # move the centre network's output so that part of the batch leaves U
        policy.q_net.mlp.biases[-1][1].add_(1.0)
    obs = th.randn(64, 3) * 2
    u = th.as_tensor(np.random.default_rng(0).uniform(low - 0.5, high + 0.5, size=(64, m)), dtype=th.float32)
    v_raw, centre_raw, chol_raw = raw_outputs(policy, obs)
    v = v_raw[:, 0]
    centre_raw = centre_raw[:, :m]
    precision = cholesky_precision(chol_raw[:, : m * (m + 1) // 2], m)
    squash_fn = tanh_box if squash == "tanh" else lambda nu, lo, hi: np.clip(nu, lo, hi)
    if policy_class is NAFPolicy:  # (24): mu = squash(network) in U and the quadratic is centred on it
        centre = greedy = squash_fn(centre_raw, low, high)
    else:  # (19): an unconstrained centre mu~ and mu = squash(mu~)
        centre, greedy = centre_raw, squash_fn(centre_raw, low, high)
    expected = closed_form_q(v, centre, precision, greedy, u.numpy())
    np.testing.assert_allclose(policy.q_values(obs, u).detach().numpy(), expected, rtol=1e-5, atol=1e-5)
    np.testing.assert_allclose(policy.values(obs).detach().numpy(), v, rtol=1e-6, atol=1e-6)
    mu = policy.greedy_actions(obs).detach().numpy()
    np.testing.assert_allclose(mu, greedy, rtol=1e-5, atol=1e-6)
    assert np.all(mu >= low - 1e-6) and np.all(mu <= high + 1e-6)
    if policy_class is BNAFPolicy:  # the offset term (mu - mu~)^T P (mu - mu~) is exercised
        assert np.any((centre < low) | (centre > high))


@pytest.mark.parametrize("m", [1, 2])
@pytest.mark.parametrize("free_centre", [False, True])
def test_same_q_in_real_and_scaled_units(m, free_centre):
    """P_a = S P S and mu~_a = S^-1 (mu~ - c) give the same Q as a function of u = c + S a."""
    th.manual_seed(1)
    low, high = th.tensor([-0.5, -2.0][:m]), th.tensor([1.0, 3.0][:m])
    head = QuadraticHead(low.numpy(), high.numpy(), free_centre=free_centre, squash="tanh")
    raw = th.randn(32, m) * 3
    centre, greedy = head.centre_and_greedy(raw)
    lower = th.tril(th.randn(32, m, m))
    parts = QuadraticParts(th.randn(32), centre, greedy, lower @ lower.transpose(-1, -2) + 0.1 * th.eye(m))
    a = th.rand(32, m) * 2 - 1
    u = (low + high) / 2 + (high - low) / 2 * a
    scaled = head.to_scaled_units(parts)
    q_real = head.q_values(u, parts)
    q_scaled = head.q_values(a, scaled)
    th.testing.assert_close(q_scaled, q_real, rtol=1e-5, atol=1e-5)
    th.testing.assert_close(head.unscale_actions(head.scale_actions(u)), u)
    # The scaled greedy action lies in [-1, 1].
    assert scaled.greedy.abs().max() <= 1 + 1e-6


def test_max_and_argmax_with_clip_and_diagonal_precision():
    """(20): with the exact minimiser (clip, diagonal P), max_u Q = V at u = mu, and Q <= V on U."""
    th.manual_seed(2)
    # RB-BNAF on the target problem: P = r dt = 0.001 dt I is diagonal, m = 2.
    policy = make_policy(RBBNAFPolicy, [-1, -1], [1, 1], obs_dim=7, squash="clip", problem=TARGET_PROBLEM, dt_k=0.1)
    # Push the centre far outside U so that the bound is active.
    with th.no_grad():
        policy.q_net.mlp.biases[-1][1].mul_(0).add_(3.0)
    obs = th.randn(16, 7)
    mu = policy.greedy_actions(obs)
    u = th.rand(200, 2) * 2 - 1
    for i in range(16):
        q = policy.q_values(obs[i].expand(200, 7), u)
        assert th.all(q <= policy.values(obs[i : i + 1]) + 1e-6)
        # ... and mu beats every sampled action (it is the maximiser over the box).
        assert q.max() <= policy.q_values(obs[i : i + 1], mu[i : i + 1]) + 1e-6
    # m = 1 with a Cholesky network (any P > 0 is diagonal).
    policy = make_policy(BNAFPolicy, [-0.5], [1.0], squash="clip")
    obs = th.randn(16, 3) * 3
    mu = policy.greedy_actions(obs)
    grid = th.linspace(-0.5, 1.0, 301).unsqueeze(-1)
    for i in range(16):
        q = policy.q_values(obs[i].expand(301, 3), grid)
        assert q.max() <= policy.values(obs[i : i + 1]) + 1e-6
        assert abs(grid[q.argmax(), 0] - mu[i, 0]) <= 1.5 / 300 + 1e-6


def test_tanh_squash_is_not_the_exact_maximiser():
    """NOTES: with tanh, mu is not the exact argmax of Q(s, .) over U when the centre is inside U."""
    head = QuadraticHead(np.array([-1.0]), np.array([1.0]), free_centre=True, squash="tanh")
    centre, greedy = head.centre_and_greedy(th.tensor([[0.5]]))
    parts = QuadraticParts(th.zeros(1), centre, greedy, th.ones(1, 1, 1))
    # The maximiser of the quadratic is the centre 0.5, but the greedy action is tanh(0.5) = 0.46.
    assert head.q_values(centre, parts) > head.q_values(greedy, parts)


@pytest.mark.parametrize("problem", [VAN_DER_POL, DUBINS_CAR, TARGET_PROBLEM])
def test_rb_curvature_is_minus_two_r_dt(problem):
    dt = 0.1
    policy = make_policy(RBBNAFPolicy, problem.low, problem.high, obs_dim=problem.n + 1, problem=problem, dt_k=dt)
    obs = th.randn(4, problem.n + 1)
    for i in range(4):
        u = th.as_tensor((problem.low + problem.high) / 2, dtype=th.float32)
        state = obs[i : i + 1]
        hessian = th.autograd.functional.hessian(lambda a, s=state: policy.q_values(s, a.unsqueeze(0)).sum(), u)
        r = np.asarray(problem.r(float(obs[i, 0]), obs[i, 1:].double().numpy()))
        np.testing.assert_allclose(hessian.numpy(), -2 * r * dt, rtol=1e-5, atol=1e-8)


@pytest.mark.parametrize("problem", [VAN_DER_POL, DUBINS_CAR, TARGET_PROBLEM])
def test_gb_centre_is_half_r_inverse_g_transpose_grad_v(problem):
    """mu~ = 1/2 r^-1 g^T grad_x V, with grad_x V by central finite differences of the V network."""
    th.manual_seed(3)
    policy = make_policy(GBBNAFPolicy, problem.low, problem.high, obs_dim=problem.n + 1, problem=problem, dt_k=0.1)
    policy.q_net.double()
    obs = th.randn(5, problem.n + 1, dtype=th.float64)
    centre = policy.parts(obs).centre.detach().numpy()
    eps = 1e-6
    for i in range(5):
        grad = np.zeros(problem.n)
        for j in range(problem.n):
            step = th.zeros(problem.n + 1, dtype=th.float64)
            step[1 + j] = eps  # x part only: observation index 0 is the time
            hi = policy.values((obs[i] + step).unsqueeze(0)).item()
            lo = policy.values((obs[i] - step).unsqueeze(0)).item()
            grad[j] = (hi - lo) / (2 * eps)
        t, x = float(obs[i, 0]), obs[i, 1:].numpy()
        g = np.asarray(problem.g(t, x))
        r = np.asarray(problem.r(t, x))
        expected = 0.5 * np.linalg.solve(r, g.T @ grad)
        np.testing.assert_allclose(centre[i], expected, rtol=1e-5, atol=1e-7)


def test_gb_create_graph_lets_the_loss_flow_through_the_gradient():
    problem = VAN_DER_POL
    grads = {}
    for create_graph in (False, True):
        th.manual_seed(4)
        policy = make_policy(GBBNAFPolicy, problem.low, problem.high, problem=problem, dt_k=0.1, create_graph=create_graph)
        obs, u = th.randn(8, 3), th.rand(8, 1) * 2 - 1
        parts = policy.q_net(obs)
        assert parts.centre.requires_grad == create_graph
        policy.head.q_values(u, parts).sum().backward()
        grads[create_graph] = th.cat([p.grad.flatten() for p in policy.q_net.parameters()])
    assert not th.allclose(grads[False], grads[True])


def test_precision_is_positive_definite_and_cholesky():
    th.manual_seed(5)
    policy = make_policy(BNAFPolicy, [-1, -1, -1], [1, 1, 1])
    parts = policy.parts(th.randn(50, 3) * 5)
    eig = th.linalg.eigvalsh(parts.precision)
    assert th.all(eig > 0)
    th.testing.assert_close(parts.precision, parts.precision.transpose(-1, -2))


def test_unknown_squash_and_missing_model_are_errors():
    with pytest.raises(ValueError, match="squash"):
        make_policy(BNAFPolicy, [-1], [1], squash="sigmoid")
    with pytest.raises(ValueError, match="control_cost"):
        make_policy(RBBNAFPolicy, [-1], [1], dt_k=0.1)
    with pytest.raises(ValueError, match="dt"):
        make_policy(RBBNAFPolicy, [-1], [1], control_cost=0.05)
    with pytest.raises(ValueError, match="control_matrix"):
        make_policy(GBBNAFPolicy, [-1], [1], control_cost=0.05, dt_k=0.1)
    with pytest.raises(ValueError, match="positive-definite"):
        make_policy(RBBNAFPolicy, [-1], [1], control_cost=-1.0, dt_k=0.1)
    # Given explicitly, r and g make RB and GB work without a problem.
    policy = make_policy(GBBNAFPolicy, [-1], [1], control_cost=0.05, control_matrix=[[0.0], [1.0]], dt_k=0.1)
    assert policy.greedy_actions(th.randn(2, 3)).shape == (2, 1)


@pytest.mark.parametrize("m", [1, 2])
def test_advantage_does_not_cancel_in_float32_with_the_centre_far_outside_u(m):
    """mu~ a thousand half-ranges outside U = [-1, 1]^m, P = r dt as on the target problem (r = 0.001)."""
    rng = np.random.default_rng(0)
    batch = 64
    head = QuadraticHead(-np.ones(m), np.ones(m), free_centre=True, squash="clip")
    centre = rng.choice([-1.0, 1.0], size=(batch, m)) * rng.uniform(900, 1100, size=(batch, m))
    greedy = np.clip(centre, -1, 1)
    actions = rng.uniform(-1, 1, size=(batch, m))
    lower = np.tril(rng.normal(size=(batch, m, m))) * 1e-2
    precision = lower @ lower.transpose(0, 2, 1) + 1e-4 * np.eye(m)
    # The paper's form in float64 (exact to ~1e-16 relative to its terms of ~1e6 P): the reference.
    exact = closed_form_q(np.zeros(batch), centre, precision, greedy, actions)

    def advantage(dtype):
        parts = QuadraticParts(*(th.as_tensor(a, dtype=dtype) for a in (np.zeros(batch), centre, greedy, precision)))
        return head.advantage(th.as_tensor(actions, dtype=dtype), parts).double().numpy()

    np.testing.assert_allclose(advantage(th.float64), exact, rtol=1e-9)
    # float32: relative to the advantage itself (float32's eps is 1.2e-7; the paper's form, computed
    # in float32, is off by ~eps * |mu~|^2 P, its terms' size: here 4e-4 to 6e-4 of the advantage).
    np.testing.assert_allclose(advantage(th.float32), exact, rtol=2e-6, atol=0)
    with th.no_grad():
        parts32 = QuadraticParts(*(th.as_tensor(a, dtype=th.float32) for a in (np.zeros(batch), centre, greedy, precision)))
        u32 = th.as_tensor(actions, dtype=th.float32)
        d, e = (u32 - parts32.centre).unsqueeze(-1), (parts32.greedy - parts32.centre).unsqueeze(-1)
        paper32 = (-(d.transpose(-1, -2) @ parts32.precision @ d) + e.transpose(-1, -2) @ parts32.precision @ e)[:, 0, 0]
    assert np.max(np.abs(paper32.double().numpy() - exact) / np.abs(exact)) > 1e-4  # what the rearrangement avoids


def test_second_difference_of_q_along_u_is_minus_two_p_in_float32():
    """Q is quadratic in u with curvature -2 P (RB/GB-BNAF: -2 r dt = -2e-4 on the target problem)."""
    head = QuadraticHead(np.array([-1.0]), np.array([1.0]), free_centre=True, squash="clip")
    centre = th.full((32, 1), 1500.0)
    parts = QuadraticParts(th.zeros(32), centre, head.squash(centre), th.full((32, 1, 1), 1e-4))
    u = th.linspace(-0.45, 0.45, 32).unsqueeze(-1)
    h = 0.5  # u +- h stays in U; the second difference is 5e-5, its float32 rounding ~1e-7
    q = [head.q_values(u + k * h, parts).double() for k in (-1, 0, 1)]
    second = (q[0] - 2 * q[1] + q[2]) / h**2
    # The paper's form in float32 rounds terms of |mu~|^2 P = 225: errors of ~1e-5, 20 % of the signal.
    np.testing.assert_allclose(second.numpy(), -2e-4, rtol=1e-2)


def test_models_saved_before_the_control_terms_rename_still_load():
    """Their state dicts hold r and g under ``...source.model.``; the sources read them as ``...source.terms.``."""
    from sb3_bnaf import GBBNAF

    model = GBBNAF(
        "MlpPolicy", "Pendulum-v1", policy_kwargs=dict(control_cost=0.02, control_matrix=[[0.0], [0.0], [3.0]], dt_k=0.05)
    )
    state = model.policy.state_dict()
    renamed = {key.replace(".terms.", ".model."): value for key, value in state.items()}
    assert any(".model.g_constant" in key for key in renamed)
    fresh = GBBNAF(
        "MlpPolicy", "Pendulum-v1", policy_kwargs=dict(control_cost=0.02, control_matrix=[[0.0], [0.0], [9.0]], dt_k=0.05)
    )
    fresh.policy.load_state_dict(renamed)  # strict: every old key found its new place
    assert fresh.q_net.centre_source.terms.g_constant[2, 0].item() == 3.0


def test_the_former_name_dt_of_dt_k_still_works_with_a_warning():
    from sb3_bnaf import RBBNAF

    with pytest.warns(FutureWarning, match="now called 'dt_k'"):
        model = RBBNAF("MlpPolicy", "Pendulum-v1", policy_kwargs=dict(control_cost=0.02, dt=0.05))
    assert model.policy.dt_k == 0.05 and "dt" not in model.policy._get_constructor_parameters()
    with pytest.raises(ValueError, match="former name of dt_k"):
        RBBNAF("MlpPolicy", "Pendulum-v1", policy_kwargs=dict(control_cost=0.02, dt=0.05, dt_k=0.1))


def test_a_model_saved_with_the_former_name_dt_loads_once_with_a_warning(tmp_path):
    import warnings

    from sb3_bnaf import RBBNAF

    model = RBBNAF("MlpPolicy", "Pendulum-v1", policy_kwargs=dict(control_cost=0.02, dt_k=0.05))
    model.policy_kwargs = {key: value for key, value in model.policy_kwargs.items() if key != "dt_k"} | {"dt": 0.05}
    model.save(tmp_path / "old.zip")  # as a model saved before the rename
    with pytest.warns(FutureWarning, match="now called 'dt_k'"):
        loaded = RBBNAF.load(tmp_path / "old.zip")
    assert loaded.policy.dt_k == 0.05 and "dt" not in loaded.policy_kwargs
    loaded.save(tmp_path / "new.zip")
    with warnings.catch_warnings():
        warnings.simplefilter("error", FutureWarning)
        assert RBBNAF.load(tmp_path / "new.zip").policy.dt_k == 0.05  # saved again: the new name, no warning
