"""RB-BNAF policy: P = r(t, x) Δt_k from the problem instead of a network."""

from sb3_bnaf.bnaf.policies import BNAFPolicy


class RBBNAFPolicy(BNAFPolicy):
    """BNAF with P = r(t, x) Δt_k (Theorem 1, (21)); networks V and mu~ (§5.2)."""

    precision_from = "control_cost"


MlpPolicy = RBBNAFPolicy
