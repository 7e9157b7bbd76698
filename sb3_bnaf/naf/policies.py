"""NAF policy: the centre is squashed into U and is the greedy action; P from a Cholesky network."""

from sb3_bnaf.common.policies import QuadraticPolicy


class NAFPolicy(QuadraticPolicy):
    """Q = V - (u - mu)^T P (u - mu), mu = tanh_{alpha,beta}(network) in U (NAF family, (24))."""

    free_centre = False
    precision_from = "network"
    centre_from = "network"


MlpPolicy = NAFPolicy
