"""RB-BNAF: reward-based BNAF (Plaksin & Martyanov, 2022, §5.2)."""

from typing import ClassVar

from stable_baselines3.common.policies import BasePolicy

from sb3_bnaf.bnaf.bnaf import BNAF
from sb3_bnaf.rb_bnaf.policies import MlpPolicy


class RBBNAF(BNAF):
    """Reward-based BNAF: BNAF with P = r(t, x) Δt_k taken from the problem.

    r and Δt_k come from the environment's ``problem`` and ``dt_k`` attributes (the
    ``sb3_bnaf/...`` environments have them); elsewhere pass
    ``policy_kwargs=dict(control_cost=..., dt_k=...)``.
    """

    policy_aliases: ClassVar[dict[str, type[BasePolicy]]] = {"MlpPolicy": MlpPolicy}
