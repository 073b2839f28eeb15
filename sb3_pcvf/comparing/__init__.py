from sb3_pcvf.comparing.comparing import ComparingPCAC, comparison_targets
from sb3_pcvf.comparing.policies import ComparingPolicy, PairCritic

__all__ = ["ComparingPCAC", "ComparingPolicy", "PairCritic", "comparison_targets"]
