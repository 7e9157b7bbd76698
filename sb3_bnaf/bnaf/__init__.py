from sb3_bnaf.bnaf.bnaf import BNAF
from sb3_bnaf.bnaf.policies import BNAFPolicy, MlpPolicy

__all__ = ["BNAF", "BNAFPolicy", "MlpPolicy"]
