"""BNAF policy: the paper's family Q (18)-(19), with an unconstrained centre mu~ and mu = squash(mu~)."""

from sb3_bnaf.naf.policies import NAFPolicy


class BNAFPolicy(NAFPolicy):
    """Q = V - (u - mu~)^T P (u - mu~) + (mu - mu~)^T P (mu - mu~), networks V, mu~ and L (§5.1)."""

    free_centre = True


MlpPolicy = BNAFPolicy
