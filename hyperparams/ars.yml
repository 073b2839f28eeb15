# HalfCheetah-v5: a copy of rl-zoo3's own HalfCheetah-v4 entry in its ars.yml (the zoo has no v5 entry;
# the thesis did the same for v2, appendix A.2.1). Other envs use the zoo's ars.yml.

HalfCheetah-v5:
  n_envs: 1
  policy: 'LinearPolicy'
  n_timesteps: !!float 1.25e7
  learning_rate: !!float 0.02
  delta_std: !!float 0.03
  n_delta: 32
  n_top: 4
  alive_bonus_offset: 0
  normalize: "dict(norm_obs=True, norm_reward=False)"
