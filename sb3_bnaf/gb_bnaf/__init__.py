from sb3_bnaf.gb_bnaf.gb_bnaf import GBBNAF
from sb3_bnaf.gb_bnaf.policies import GBBNAFPolicy, MlpPolicy

__all__ = ["GBBNAF", "GBBNAFPolicy", "MlpPolicy"]
