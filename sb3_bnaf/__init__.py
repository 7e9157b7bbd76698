"""sb3-bnaf: normalized advantage functions (NAF, BNAF, RB-BNAF, GB-BNAF) for Stable-Baselines3.

Importing the package registers the paper's four problems as gymnasium environments
(``sb3_bnaf/VanDerPol-v0``, ``sb3_bnaf/Pendulum-v0``, ``sb3_bnaf/DubinsCar-v0``,
``sb3_bnaf/TargetProblem-v0``).
"""

from sb3_bnaf.problems import PAPER_PROBLEMS, ControlAffineProblem, ControlProblemEnv, register_problem

for _env_id, _problem in PAPER_PROBLEMS.items():
    register_problem(_env_id, _problem)

__version__ = "0.1.0"

__all__ = ["PAPER_PROBLEMS", "ControlAffineProblem", "ControlProblemEnv", "__version__", "register_problem"]
