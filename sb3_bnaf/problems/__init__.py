"""Optimal control problems of the paper's class and the environment that runs them."""

from sb3_bnaf.problems.env import ControlProblemEnv
from sb3_bnaf.problems.paper import DUBINS_CAR, PAPER_PROBLEMS, PENDULUM, TARGET_PROBLEM, VAN_DER_POL
from sb3_bnaf.problems.problem import ControlAffineProblem
from sb3_bnaf.problems.registration import make_env, register_problem

__all__ = [
    "DUBINS_CAR",
    "PAPER_PROBLEMS",
    "PENDULUM",
    "TARGET_PROBLEM",
    "VAN_DER_POL",
    "ControlAffineProblem",
    "ControlProblemEnv",
    "make_env",
    "register_problem",
]
