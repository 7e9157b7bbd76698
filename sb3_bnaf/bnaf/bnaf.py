"""BNAF: bounded NAF, the paper's family of quadratic functions (Plaksin & Martyanov, 2022, §5.1)."""

from typing import ClassVar

from stable_baselines3.common.policies import BasePolicy

from sb3_bnaf.bnaf.policies import MlpPolicy
from sb3_bnaf.naf.naf import NAF


class BNAF(NAF):
    """Bounded NAF: NAF with the paper's family Q, whose centre mu~ need not lie in U.

    The greedy action is mu = tanh_{alpha,beta}(mu~) (``policy_kwargs=dict(squash="tanh")``, the
    default) or clip_{alpha,beta}(mu~) (``squash="clip"``, the exact maximiser of Q when m = 1
    or P is diagonal). Everything else is :class:`~sb3_bnaf.naf.NAF`.

    Paper: Plaksin & Martyanov, "Continuous Deep Q-Learning in Optimal Control Problems:
    Normalized Advantage Functions Analysis", NeurIPS 2022.
    """

    policy_aliases: ClassVar[dict[str, type[BasePolicy]]] = {"MlpPolicy": MlpPolicy}
