from sb3_bnaf.naf.naf import NAF
from sb3_bnaf.naf.policies import MlpPolicy, NAFPolicy

__all__ = ["NAF", "MlpPolicy", "NAFPolicy"]
