"""sb3-bnaf: normalized advantage functions (NAF, BNAF, RB-BNAF, GB-BNAF) for Stable-Baselines3.

Importing the package registers the paper's four problems as gymnasium environments
(``sb3_bnaf/VanDerPol-v0``, ``sb3_bnaf/Pendulum-v0``, ``sb3_bnaf/DubinsCar-v0``,
``sb3_bnaf/TargetProblem-v0``).
"""

from sb3_bnaf.bnaf import BNAF
from sb3_bnaf.common.noise import DecayingOrnsteinUhlenbeckNoise
from sb3_bnaf.gb_bnaf import GBBNAF
from sb3_bnaf.naf import NAF
from sb3_bnaf.problems import PAPER_PROBLEMS, ControlAffineProblem, ControlProblemEnv, register_problem
from sb3_bnaf.rb_bnaf import RBBNAF

for _env_id, _problem in PAPER_PROBLEMS.items():
    register_problem(_env_id, _problem)


def _preload_in_forkserver() -> None:
    # SubprocVecEnv starts its workers from a forkserver, whose fresh interpreter has not imported
    # this package and so has not registered the environments. Preloading it there fixes that.
    # (With the "spawn" start method, use the id "sb3_bnaf:sb3_bnaf/VanDerPol-v0", which imports it.)
    import multiprocessing.forkserver

    preload = list(getattr(multiprocessing.forkserver._forkserver, "_preload_modules", []))
    if __name__ not in preload:
        multiprocessing.forkserver.set_forkserver_preload([*preload, __name__])


_preload_in_forkserver()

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
