"""Parts shared by the four algorithms: the quadratic Q-head, its networks, the policy, the noise."""
