# HalfCheetah-v5: a copy of rl-zoo3's own HalfCheetah-v4 entry in its ddpg.yml (the zoo has no v5 entry;
# the thesis did the same for v2, appendix A.2.1). Other envs use the zoo's ddpg.yml.

HalfCheetah-v5:
  n_timesteps: !!float 1e6
  policy: 'MlpPolicy'
  learning_starts: 10000
  noise_type: 'normal'
  noise_std: 0.1
  train_freq: 1
  gradient_steps: 1
  learning_rate: !!float 1e-3
  batch_size: 256
  policy_kwargs: "dict(net_arch=[400, 300])"
