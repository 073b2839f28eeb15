# The thesis as written, for PSVF: use it with -conf thesis/psvf.yml. Observation and return
# standardisation and warm-up are off, as the thesis's algorithms are written; the shipped
# psvf.yml holds the working defaults.
# Parameter-Based State Value Function: sb3_pcvf.PSVF (Faccio et al. 2021, thesis 2.8.1).
# Thesis appendix A.2, Table 1 ("PSVF"): "hidden dims" = critic layers, "rb size" = buffer_size
# (transitions). The policy is embedded by its flat parameters; gamma 0.99 (A.2).
# Policies: 3-64-1 on Pendulum, 17-128-128-6 on HalfCheetah (A.2).
# Not in the table: tau (1: no target critic, as in the thesis's implementation) and n_timesteps,
# the budgets of the thesis's curves (Pendulum 2M, HalfCheetah 15M, Figures 2 and 17).
# HalfCheetah trains on 300-step rollouts and is evaluated on the full 1000 steps (section 3.1).

Pendulum-v1:
  n_timesteps: !!float 2e6
  policy: 'MlpPolicy'
  embedding: 'flat'
  policy_kwargs: "dict(net_arch=dict(pi=[64], vf=[512, 512, 512]))"
  noise_std: 0.2
  epsilon: 0.0
  random_policy_prob: 0.0
  critic_learning_rate: !!float 1e-4
  learning_rate: !!float 1e-2
  buffer_size: 2000000
  batch_size: 32
  critic_steps: 10
  actor_steps: 10
  gamma: 0.99
  tau: 1.0
  normalize_obs: False
  warmup_episodes: 0

HalfCheetah-v5:
  n_timesteps: !!float 15e6
  policy: 'MlpPolicy'
  env_kwargs: {max_episode_steps: 300}
  train_freq: [1, "episode"]
  embedding: 'flat'
  policy_kwargs: "dict(net_arch=dict(pi=[128, 128], vf=[1024, 1024, 1024]))"
  noise_std: 0.5
  epsilon: 0.0
  random_policy_prob: 0.0
  critic_learning_rate: !!float 1e-5
  learning_rate: !!float 3e-4
  buffer_size: 300000
  batch_size: 32
  critic_steps: 5
  actor_steps: 5
  gamma: 0.99
  tau: 1.0
  normalize_obs: False
  warmup_episodes: 0
