from sb3_pcvf.common.critics import PairCritic
from sb3_pcvf.comparing.comparing import ComparingPCAC, ComparingStartStatePCAC, comparison_targets
from sb3_pcvf.comparing.policies import ComparingPolicy

__all__ = ["ComparingPCAC", "ComparingPolicy", "ComparingStartStatePCAC", "PairCritic", "comparison_targets"]
