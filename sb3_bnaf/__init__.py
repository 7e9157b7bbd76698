"""sb3-bnaf: normalized advantage functions (NAF, BNAF, RB-BNAF, GB-BNAF) for Stable-Baselines3.

Importing the package registers the paper's four problems as gymnasium environments
(``sb3_bnaf/VanDerPol-v0``, ``sb3_bnaf/Pendulum-v0``, ``sb3_bnaf/DubinsCar-v0``,
``sb3_bnaf/TargetProblem-v0``). Worker processes that have not imported the package (SB3's
``SubprocVecEnv`` starts them from a forkserver or by spawning) find the environments under the
ids ``"sb3_bnaf:sb3_bnaf/VanDerPol-v0"`` and so on: gymnasium imports the module before the id.
"""

from sb3_bnaf.bnaf import BNAF
from sb3_bnaf.common.noise import DecayingOrnsteinUhlenbeckNoise
from sb3_bnaf.gb_bnaf import GBBNAF
from sb3_bnaf.naf import NAF
from sb3_bnaf.problems import PAPER_PROBLEMS, ControlAffineProblem, ControlProblemEnv, register_problem
from sb3_bnaf.rb_bnaf import RBBNAF

for _env_id, _problem in PAPER_PROBLEMS.items():
    register_problem(_env_id, _problem)


__version__ = "0.1.0"

__all__ = [
    "BNAF",
    "GBBNAF",
    "NAF",
    "PAPER_PROBLEMS",
    "RBBNAF",
    "ControlAffineProblem",
    "ControlProblemEnv",
    "DecayingOrnsteinUhlenbeckNoise",
    "__version__",
    "register_problem",
]
