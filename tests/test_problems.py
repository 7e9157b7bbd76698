"""The problems and their dynamics, checked against computations written out here from Table 1."""

from __future__ import annotations

import math

import numpy as np
import pytest
import torch as th
from scipy.integrate import solve_ivp

from sb3_bnaf.problems import (
    DUBINS_CAR,
    PAPER_PROBLEMS,
    PENDULUM,
    TARGET_PROBLEM,
    VAN_DER_POL,
    ControlAffineProblem,
    ControlProblemEnv,
)

# ----------------------------------------------------------------------------------------------
# Table 1 of the paper, written out independently of sb3_bnaf (plain numpy on one state).
# ----------------------------------------------------------------------------------------------


def vdp_f(x):
    return np.array([x[1], (1 - x[0] ** 2) * x[1]])


def vdp_g(x):
    return np.array([[0.0], [-x[0]]])


def pendulum_f(x):
    return np.array([x[1], 14.7 * math.sin(x[0])])


def pendulum_g(x):
    return np.array([[0.0], [3.0]])


def dubins_f(x):
    return np.array([math.cos(x[2]), math.sin(x[2]), 0.0])


def dubins_g(x):
    return np.array([[0.0], [0.0], [1.0]])


def target_f(x):
    return np.array([0.0, 0.0, x[4], x[5], x[0] - x[2], x[1] - x[3]])


def target_g(x):
    g = np.zeros((6, 2))
    g[0, 0] = g[1, 1] = 1.0
    return g


TABLE = {
    "Van der Pol": dict(
        problem=VAN_DER_POL,
        f=vdp_f,
        g=vdp_g,
        r=np.array([[0.05]]),
        sigma=lambda x: -(x[0] ** 2) - x[1] ** 2,
        z=[1.0, 0.0],
        T=11.0,
        low=[-1.0],
        high=[1.0],
        k=110,
    ),
    "Pendulum": dict(
        problem=PENDULUM,
        f=pendulum_f,
        g=pendulum_g,
        r=np.array([[0.01]]),
        sigma=lambda x: -abs(x[0]) - 0.1 * abs(x[1]),
        z=[math.pi, 0.0],
        T=5.0,
        low=[-2.0],
        high=[2.0],
        k=50,
    ),
    "Dubins car": dict(
        problem=DUBINS_CAR,
        f=dubins_f,
        g=dubins_g,
        r=np.array([[0.05]]),
        sigma=lambda x: -abs(x[0] - 4) - abs(x[1]) - abs(x[2] - 0.75 * math.pi),
        z=[0.0, 0.0, 0.0],
        T=2 * math.pi,
        low=[-0.5],
        high=[1.0],
        k=63,
    ),
    "Target problem": dict(
        problem=TARGET_PROBLEM,
        f=target_f,
        g=target_g,
        r=0.001 * np.eye(2),
        sigma=lambda x: -(x[0] ** 2) - x[1] ** 2 - (x[2] - 2) ** 2 - (x[3] - 2) ** 2,
        z=[0.0] * 6,
        T=10.0,
        low=[-1.0, -1.0],
        high=[1.0, 1.0],
        k=100,
    ),
}
NAMES = list(TABLE)


@pytest.fixture(params=NAMES)
def row(request) -> dict:
    return TABLE[request.param]


def random_actions(row: dict, count: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return rng.uniform(row["low"], row["high"], size=(count, len(row["low"]))).astype(np.float32)


def random_states(row: dict, count: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return rng.normal(size=(count, len(row["z"]))) * 1.5


# ---------------------------------------------------------------------------------- the table
def test_paper_problems_match_table_1(row: dict) -> None:
    problem = row["problem"]
    assert problem.n == len(row["z"]) and problem.m == len(row["low"])
    assert problem.horizon == pytest.approx(row["T"], rel=1e-15)
    np.testing.assert_array_equal(problem.low, row["low"])
    np.testing.assert_array_equal(problem.high, row["high"])
    np.testing.assert_array_equal(problem.initial_state, row["z"])
    for x in random_states(row, 5, seed=1):
        np.testing.assert_allclose(problem.f(0.3, x), row["f"](x), rtol=1e-14, atol=1e-14)
        np.testing.assert_allclose(problem.g(0.3, x), row["g"](x), rtol=1e-14, atol=1e-14)
        np.testing.assert_allclose(problem.r(0.3, x), row["r"], rtol=1e-14)
        assert float(problem.q(0.3, x)) == 0.0
        assert float(problem.sigma(x)) == pytest.approx(row["sigma"](x), rel=1e-14)


def test_registered_ids_are_the_four_problems() -> None:
    assert [p.name for p in PAPER_PROBLEMS.values()] == NAMES


# ------------------------------------------------------------------------ dynamics and return
def test_euler_one_substep_is_scheme_13_and_return_is_j_k(row: dict) -> None:
    """x_{i+1} = x_i + (f + g u) dt_k over a whole episode, and the return is J_k of (12)."""
    env = ControlProblemEnv(row["problem"], integrator="euler", substeps=1)
    k, dt_k = row["k"], row["T"] / row["k"]
    actions = random_actions(row, k, seed=2)
    obs, _ = env.reset(seed=0)
    x = np.array(row["z"], dtype=np.float64)
    states, episode_return = [x], 0.0
    for i, u in enumerate(actions):
        obs, reward, terminated, truncated, _ = env.step(u)
        u64 = u.astype(np.float64)
        x = x + (row["f"](x) + row["g"](x) @ u64) * dt_k
        states.append(x)
        np.testing.assert_allclose(env.state, x, rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(obs[1:], x.astype(np.float32), rtol=1e-6, atol=1e-6)
        assert obs[0] == np.float32((i + 1) * dt_k)
        assert terminated == (i == k - 1) and not truncated
        episode_return += reward
    # J_k by hand: sigma(x_k) - sum_i (q + u_i^T r u_i) dt_k, with q = 0 in all four problems.
    running = sum(float(u @ row["r"] @ u) for u in actions.astype(np.float64)) * dt_k
    j_k = row["sigma"](states[-1]) - running
    assert episode_return == pytest.approx(j_k, rel=1e-9, abs=1e-12)


def test_rk4_matches_a_fine_ode_solution(row: dict) -> None:
    """The default integrator (RK4, 10 sub-steps) against solve_ivp, on a chain of 15 steps."""
    env = ControlProblemEnv(row["problem"])
    assert env.integrator == "rk4" and env.substeps == 10
    dt_k = row["T"] / row["k"]
    env.reset(seed=0)
    x = np.array(row["z"], dtype=np.float64)
    for u in random_actions(row, 15, seed=3).astype(np.float64):
        env.step(u)
        solution = solve_ivp(
            lambda t, y, u=u: row["f"](y) + row["g"](y) @ u, (0.0, dt_k), x, method="DOP853", rtol=1e-12, atol=1e-12
        )
        x = solution.y[:, -1]
        # RK4 with h = dt_k / 10 has a global error ~ h^4 = 1e-8 times the problem's derivatives
        # (up to ~1e-7 on the pendulum); a second-order slip would show as ~h^2 = 1e-4.
        np.testing.assert_allclose(env.state, x, rtol=1e-6, atol=1e-6)


def test_rk4_is_fourth_order() -> None:
    """Halving the sub-step divides the error by ~16 (a wrong RK4 coefficient would show here)."""
    x0, u, dt = np.array([2.0, 0.5]), np.array([0.7]), 0.5
    exact = solve_ivp(lambda t, y: vdp_f(y) + vdp_g(y) @ u, (0.0, dt), x0, method="DOP853", rtol=1e-13, atol=1e-13).y[:, -1]
    errors = [np.abs(VAN_DER_POL.integrate(0.0, x0, u, dt, "rk4", s) - exact).max() for s in (4, 8)]
    assert 12 < errors[0] / errors[1] < 20


def test_scalar_and_batched_integration_agree(row: dict) -> None:
    problem = row["problem"]
    xs, us = random_states(row, 4, seed=4), random_actions(row, 4, seed=5).astype(np.float64)
    for integrator, substeps in (("rk4", 10), ("euler", 3)):
        batched = problem.integrate(0.2, xs, us, 0.1, integrator, substeps)
        assert batched.shape == xs.shape
        torch_batched = problem.integrate(0.2, th.as_tensor(xs), th.as_tensor(us), 0.1, integrator, substeps)
        np.testing.assert_allclose(torch_batched.numpy(), batched, rtol=1e-12, atol=1e-12)
        for x, u, b in zip(xs, us, batched):
            scalar = problem.integrate_scalar(0.2, tuple(x), tuple(u), 0.1, integrator, substeps)
            np.testing.assert_allclose(scalar, b, rtol=1e-12, atol=1e-12)


def test_time_dependent_problem_uses_the_substep_times() -> None:
    """x' = t u from 0 with u = 1: x(T) = T^2 / 2 (RK4 is exact on this polynomial)."""
    problem = ControlAffineProblem(
        name="clock",
        horizon=1.0,
        low=[-1.0],
        high=[1.0],
        initial_state=[0.0],
        drift=lambda t, x, ops: ops.stack([0.0 * x[0]]),
        control_matrix=lambda t, x, ops: ops.matrix([[t + 0.0 * x[0]]]),
        control_cost=1.0,
        terminal_reward=lambda x, ops: x[0],
    )
    env = ControlProblemEnv(problem, dt=0.25, substeps=1)
    env.reset()
    for _ in range(4):
        env.step(np.ones(1, dtype=np.float32))
    assert env.state[0] == pytest.approx(0.5, rel=1e-12)
    assert problem.integrate(0.5, np.zeros(1), np.ones(1), 0.5, "rk4", 1)[0] == pytest.approx((1 - 0.25) / 2, rel=1e-12)
    # Euler with 4 sub-steps of h = 0.125 from t = 0.5: sum_j h (0.5 + j h) = 0.125 * 2.75.
    assert problem.integrate(0.5, np.zeros(1), np.ones(1), 0.5, "euler", 4)[0] == pytest.approx(0.34375, rel=1e-12)
    assert problem.integrate_scalar(0.5, (0.0,), (1.0,), 0.5, "euler", 4)[0] == pytest.approx(0.34375, rel=1e-12)


# ------------------------------------------------------------------------- batched evaluation
@pytest.mark.parametrize("batch_shape", [(5,), (2, 3)])
def test_numpy_and_torch_agree_with_the_scalar_path(row: dict, batch_shape: tuple[int, ...]) -> None:
    problem = row["problem"]
    count = int(np.prod(batch_shape))
    xs = random_states(row, count, seed=6).reshape(*batch_shape, problem.n)
    us = random_actions(row, count, seed=7).astype(np.float64).reshape(*batch_shape, problem.m)
    xt, ut = th.as_tensor(xs), th.as_tensor(us)
    results = {
        "f": (problem.f(0.4, xs), problem.f(0.4, xt), (problem.n,)),
        "g": (problem.g(0.4, xs), problem.g(0.4, xt), (problem.n, problem.m)),
        "q": (problem.q(0.4, xs), problem.q(0.4, xt), ()),
        "r": (problem.r(0.4, xs), problem.r(0.4, xt), (problem.m, problem.m)),
        "sigma": (problem.sigma(xs), problem.sigma(xt), ()),
        "velocity": (problem.velocity(0.4, xs, us), problem.velocity(0.4, xt, ut), (problem.n,)),
        "running_cost": (problem.running_cost(0.4, xs, us), problem.running_cost(0.4, xt, ut), ()),
    }
    for name, (numpy_value, torch_value, trailing) in results.items():
        assert np.shape(numpy_value) == (*batch_shape, *trailing), name
        assert tuple(torch_value.shape) == (*batch_shape, *trailing), name
        assert torch_value.dtype == th.float64, name
        np.testing.assert_allclose(torch_value.numpy(), numpy_value, rtol=1e-12, atol=1e-14, err_msg=name)
    flat = {name: np.reshape(v[0], (count, *v[2])) for name, v in results.items()}
    for i, (x, u) in enumerate(zip(xs.reshape(count, -1), us.reshape(count, -1))):
        xm, um = tuple(x.tolist()), tuple(u.tolist())
        np.testing.assert_allclose(problem.f(0.4, xm), flat["f"][i], rtol=1e-12, atol=1e-14)
        np.testing.assert_allclose(problem.g(0.4, xm), flat["g"][i], rtol=1e-12, atol=1e-14)
        np.testing.assert_allclose(problem.q(0.4, xm), flat["q"][i], rtol=1e-12, atol=1e-14)
        np.testing.assert_allclose(problem.r(0.4, xm), flat["r"][i], rtol=1e-12, atol=1e-14)
        np.testing.assert_allclose(problem.sigma(xm), flat["sigma"][i], rtol=1e-12, atol=1e-14)
        cost = problem.running_cost_scalar(0.4, xm, um)
        np.testing.assert_allclose(cost, flat["running_cost"][i], rtol=1e-12, atol=1e-14)
        expected_cost = float(u @ row["r"] @ u)
        assert cost == pytest.approx(expected_cost, rel=1e-12)


def test_float32_tensors_stay_float32() -> None:
    x = th.zeros(3, 2, dtype=th.float32)
    u = th.zeros(3, 1, dtype=th.float32)
    assert PENDULUM.g(0.0, x).dtype == th.float32
    assert PENDULUM.integrate(0.0, x, u, 0.1).dtype == th.float32


def test_autograd_through_integrate_matches_finite_differences(row: dict) -> None:
    problem = row["problem"]
    x0 = th.as_tensor(random_states(row, 1, seed=8)[0]).requires_grad_(True)
    u0 = th.as_tensor(random_actions(row, 1, seed=9)[0], dtype=th.float64).requires_grad_(True)

    def objective(x: th.Tensor, u: th.Tensor) -> th.Tensor:
        # A smooth function of the next state (sigma has |.| kinks, so use a quadratic).
        y = problem.integrate(0.0, x, u, 0.1)
        return (y**2).sum() + problem.running_cost(0.0, x, u)

    grad_x, grad_u = th.autograd.grad(objective(x0, u0), (x0, u0))
    eps = 1e-6
    with th.no_grad():
        for grad, point, other, first in ((grad_x, x0, u0, True), (grad_u, u0, x0, False)):
            for j in range(point.numel()):
                step = th.zeros_like(point)
                step[j] = eps
                args_plus = (point + step, other) if first else (other, point + step)
                args_minus = (point - step, other) if first else (other, point - step)
                fd = (objective(*args_plus) - objective(*args_minus)) / (2 * eps)
                assert grad[j].item() == pytest.approx(fd.item(), rel=1e-5, abs=1e-7)


# -------------------------------------------------------------------------------- validation
def make_problem(**overrides) -> ControlAffineProblem:
    kwargs = dict(
        name="test",
        horizon=1.0,
        low=[-1.0],
        high=[1.0],
        initial_state=[1.0, 0.0],
        drift=lambda t, x, ops: ops.stack([x[1], 0.0]),
        control_matrix=lambda t, x, ops: ops.matrix([[0.0], [1.0]]),
        control_cost=0.1,
        terminal_reward=lambda x, ops: -(x[0] ** 2),
    )
    kwargs.update(overrides)
    return ControlAffineProblem(**kwargs)


def test_valid_problem_builds() -> None:
    problem = make_problem()
    assert (problem.n, problem.m) == (2, 1)


def test_scalar_control_cost_means_a_multiple_of_the_identity() -> None:
    problem = make_problem(low=[-1.0, -1.0], high=[1.0, 1.0], control_matrix=lambda t, x, ops: ops.matrix([[1, 0], [0, 1]]))
    np.testing.assert_array_equal(problem.r(0.0, np.zeros(2)), 0.1 * np.eye(2))


@pytest.mark.parametrize(
    ("overrides", "match"),
    [
        (dict(horizon=0.0), "horizon"),
        (dict(horizon=-1.0), "horizon"),
        (dict(horizon=math.inf), "horizon"),
        (dict(low=[1.0], high=[1.0]), "low"),
        (dict(low=[2.0], high=[1.0]), "low"),
        (dict(low=[-1.0, -1.0]), "low and high"),
        (dict(initial_state=[math.nan, 0.0]), "initial_state"),
        (dict(initial_state=["a", 0.0]), "initial_state"),
        (dict(drift=lambda t, x, ops: ops.stack([x[1], 0.0, 0.0])), "drift"),
        (dict(drift=lambda t, x, ops: ops.stack([x[1]])), "drift"),
        (dict(drift=lambda t, x, ops: x[1]), "drift"),
        (dict(drift=lambda t, x, ops: ops.stack([x[1], x[5]])), "drift"),
        (dict(drift=lambda t, x, ops: ops.stack([x[1], x[0] * math.inf])), "drift"),
        (dict(control_matrix=lambda t, x, ops: ops.matrix([[0.0], [1.0], [2.0]])), "control_matrix"),
        (dict(control_matrix=lambda t, x, ops: ops.matrix([[0.0, 1.0], [1.0, 0.0]])), "control_matrix"),
        (dict(control_matrix=lambda t, x, ops: ops.stack([0.0, 1.0])), "control_matrix"),
        (dict(control_cost=0.0), "control_cost"),
        (dict(control_cost=-1.0), "control_cost"),
        (dict(control_cost=[[0.1, 0.0], [0.0, 0.1]]), "control_cost"),
        (dict(control_cost=lambda t, x, ops: ops.matrix([[-x[0]]])), "control_cost"),
        (dict(control_cost=lambda t, x, ops: ops.stack([0.1, 0.1])), "control_cost"),
        (dict(terminal_reward=lambda x, ops: ops.stack([x[0], x[1]])), "terminal_reward"),
        (dict(state_cost=lambda t, x, ops: ops.stack([x[0], x[1]])), "state_cost"),
        (dict(state_labels=("a",)), "state_labels"),
        (dict(control_labels=("a", "b")), "control_labels"),
    ],
)
def test_invalid_problems_raise_value_error_naming_the_argument(overrides: dict, match: str) -> None:
    with pytest.raises(ValueError, match=match):
        make_problem(**overrides)


def test_non_symmetric_control_cost_is_rejected() -> None:
    with pytest.raises(ValueError, match="control_cost"):
        make_problem(
            low=[-1.0, -1.0],
            high=[1.0, 1.0],
            control_matrix=lambda t, x, ops: ops.matrix([[1, 0], [0, 1]]),
            control_cost=[[1.0, 0.5], [0.0, 1.0]],
        )


def test_scalar_path_must_give_numbers() -> None:
    """A function that builds numpy arrays on the math path would be slow (or wrong): rejected."""
    with pytest.raises(ValueError, match="drift"):
        make_problem(drift=lambda t, x, ops: np.array([x[1], 0.0]) if ops.name == "math" else ops.stack([x[1], 0.0]))


@pytest.mark.parametrize(("integrator", "substeps", "match"), [("midpoint", 1, "integrator"), ("rk4", 0, "substeps")])
def test_integrate_rejects_bad_arguments(integrator: str, substeps: int, match: str) -> None:
    with pytest.raises(ValueError, match=match):
        PENDULUM.integrate(0.0, np.zeros(2), np.zeros(1), 0.1, integrator, substeps)
    if match == "integrator":
        with pytest.raises(ValueError, match=match):
            PENDULUM.integrate_scalar(0.0, (0.0, 0.0), (0.0,), 0.1, integrator, substeps)


def test_models_saved_before_pickle_by_reference_still_load_the_paper_problems():
    import pickle

    from sb3_bnaf.problems import PENDULUM
    from sb3_bnaf.problems.paper import paper_problem

    class Old:  # how a problem of the paper pickled before: paper_problem(name)
        def __reduce__(self):
            return paper_problem, ("PENDULUM",)

    assert pickle.loads(pickle.dumps(Old())) is PENDULUM
    assert pickle.loads(pickle.dumps(PENDULUM)) is PENDULUM  # and now: a reference to the constant
