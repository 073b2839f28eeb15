# The thesis as written, for Comparing Start State PCAC: use it with -conf thesis/cmp_ss_pcac.yml. Observation and return
# standardisation and warm-up are off, as the thesis's algorithms are written; the shipped
# cmp_ss_pcac.yml holds the working defaults.
# Comparing Start State PCAC: sb3_pcvf.ComparingPCAC with value_input="start_state" (key cmp_ss_pcac),
# thesis section 5.2, Algorithm 6.
# Thesis appendix A.2, Table 6 ("Comp Start State"): "in states" = fingerprint probe states,
# "hidden dims" = critic layers, "rb size" = buffer_size (episodes). gamma 0.99 (A.2).
# Policies: 3-64-1 on Pendulum, 17-128-128-6 on HalfCheetah (A.2).
# Not in the table: symmetric, margin, actor_loss (the thesis's comparison: a plain pair critic,
# no margin, logit actor loss) and n_timesteps, the budgets of the thesis's curves
# (Pendulum 2M, HalfCheetah 15M, Figures 14 and 17).
# HalfCheetah trains on 300-step rollouts and is evaluated on the full 1000 steps (section 3.1).

Pendulum-v1:
  n_timesteps: !!float 2e6
  policy: 'MlpPolicy'
  symmetric: False
  margin: 0.0
  actor_loss: 'logit'
  embedding: 'fingerprint'
  embedding_kwargs: {n_probes: 256}
  policy_kwargs: "dict(net_arch=dict(pi=[64], vf=[512, 512, 512]))"
  noise_std: 0.2
  epsilon: 0.1
  random_policy_prob: 0.1
  critic_learning_rate: !!float 1e-3
  learning_rate: !!float 1e-4
  buffer_size: 1000
  batch_size: 32
  critic_steps: 10
  actor_steps: 10
  gamma: 0.99
  normalize_obs: False
  warmup_episodes: 0

HalfCheetah-v5:
  n_timesteps: !!float 15e6
  policy: 'MlpPolicy'
  env_kwargs: {max_episode_steps: 300}
  train_freq: [1, "episode"]
  symmetric: False
  margin: 0.0
  actor_loss: 'logit'
  embedding: 'fingerprint'
  embedding_kwargs: {n_probes: 100}
  policy_kwargs: "dict(net_arch=dict(pi=[128, 128], vf=[1024, 1024, 1024]))"
  noise_std: 0.1
  epsilon: 0.0
  random_policy_prob: 0.0
  critic_learning_rate: !!float 2e-4
  learning_rate: !!float 3e-5
  buffer_size: 1000
  batch_size: 32
  critic_steps: 16
  actor_steps: 5
  gamma: 0.99
  normalize_obs: False
  warmup_episodes: 0
