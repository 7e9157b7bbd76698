"""GB-BNAF: gradient-based BNAF (Plaksin & Martyanov, 2022, §5.3)."""

from typing import ClassVar

from stable_baselines3.common.policies import BasePolicy

from sb3_bnaf.gb_bnaf.policies import MlpPolicy
from sb3_bnaf.rb_bnaf.rb_bnaf import RBBNAF


class GBBNAF(RBBNAF):
    """Gradient-based BNAF: RB-BNAF with mu~ = 1/2 r^{-1} g^T grad_x V; one network, V.

    g comes from the environment's problem like r (or ``policy_kwargs=dict(control_matrix=...)``).
    ``policy_kwargs=dict(create_graph=True)`` lets the loss flow through grad_x V.
    """

    policy_aliases: ClassVar[dict[str, type[BasePolicy]]] = {"MlpPolicy": MlpPolicy}
