from sb3_bnaf.rb_bnaf.policies import MlpPolicy, RBBNAFPolicy
from sb3_bnaf.rb_bnaf.rb_bnaf import RBBNAF

__all__ = ["RBBNAF", "MlpPolicy", "RBBNAFPolicy"]
