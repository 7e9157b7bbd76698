"""GB-BNAF policy: mu~ = 1/2 r^{-1} g^T grad_x V, so V is the only network."""

from sb3_bnaf.rb_bnaf.policies import RBBNAFPolicy


class GBBNAFPolicy(RBBNAFPolicy):
    """RB-BNAF with mu~ = 1/2 r^{-1}(t, x) g^T(t, x) grad_x V(t, x) by autograd (§5.3)."""

    centre_from = "gradient"


MlpPolicy = GBBNAFPolicy
