"""Define your own control problem and use it as a gymnasium environment.

A double integrator (x1' = x2, x2' = u) that should end at rest at the origin, in a few lines::

    import gymnasium as gym
    from sb3_bnaf import ControlAffineProblem, register_problem

    problem = ControlAffineProblem(
        name="Double integrator",
        horizon=2.0,                                             # T
        low=[-1.0], high=[1.0],                                  # U = [-1, 1]
        initial_state=[1.0, 0.0],                                # z
        drift=lambda t, x, ops: ops.stack([x[1], 0.0]),          # f(t, x)
        control_matrix=lambda t, x, ops: ops.matrix([[0.0], [1.0]]),  # g(t, x)
        control_cost=0.1,                                        # r
        terminal_reward=lambda x, ops: -(x[0] ** 2) - x[1] ** 2,  # sigma(x)
    )
    register_problem("my_project/DoubleIntegrator-v0", problem)
    env = gym.make("my_project/DoubleIntegrator-v0", dt=0.1)

The functions receive the state as its components ``x = (x1, ..., xn)`` and an array namespace
``ops`` (``ops.sin``, ``ops.stack``, ...), so the same definition steps the environment on floats
and runs batched in numpy or torch (with autograd). Any RL Zoo algorithm can then train on the id.
Run this file to step one episode with zero control: the system stays at rest at z = (1, 0), so
the return is sigma(z) = -1.
"""

import gymnasium as gym
import numpy as np

from sb3_bnaf import ControlAffineProblem, register_problem

problem = ControlAffineProblem(
    name="Double integrator",
    horizon=2.0,
    low=[-1.0],
    high=[1.0],
    initial_state=[1.0, 0.0],
    drift=lambda t, x, ops: ops.stack([x[1], 0.0]),
    control_matrix=lambda t, x, ops: ops.matrix([[0.0], [1.0]]),
    control_cost=0.1,
    terminal_reward=lambda x, ops: -(x[0] ** 2) - x[1] ** 2,
)
register_problem("my_project/DoubleIntegrator-v0", problem)

if __name__ == "__main__":
    env = gym.make("my_project/DoubleIntegrator-v0", dt=0.1)
    obs, _ = env.reset(seed=0)
    episode_return, terminated, truncated = 0.0, False, False
    while not (terminated or truncated):
        obs, reward, terminated, truncated, _ = env.step(np.zeros(1, dtype=np.float32))
        episode_return += reward
    print(f"return with zero control: {episode_return:.6f}")
