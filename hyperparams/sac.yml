# HalfCheetah-v5: a copy of rl-zoo3's own HalfCheetah-v4 entry in its sac.yml (the zoo has no v5 entry;
# the thesis did the same for v2, appendix A.2.1). Other envs use the zoo's sac.yml.

HalfCheetah-v5:
  n_timesteps: !!float 1e6
  policy: 'MlpPolicy'
  learning_starts: 10000
