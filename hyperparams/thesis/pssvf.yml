# The thesis as written, for PSSVF: use it with -conf thesis/pssvf.yml. Observation and return
# standardisation and warm-up are off, as the thesis's algorithms are written; the shipped
# pssvf.yml holds the working defaults.
# Parameter-Based Start State Value Function: sb3_pcvf.PSSVF (Faccio et al. 2021, thesis 2.8.1).
# Pendulum: thesis appendix A.2, Table 1 ("PSSVF"); "hidden dims" = critic layers, "rb size" =
# buffer_size (episodes). The policy is embedded by its flat parameters; the return is undiscounted
# (class default gamma=1, as in the paper and the thesis's implementation).
# HalfCheetah: not in the table (the thesis tuned only PSVF there, section 3.2): PSVF's HalfCheetah
# settings (Table 1), except buffer_size, counted in episodes: 50000, every episode of the 15M-step
# budget at 300 steps each (the table's 300000 would need about 23.5 GB of policies when full).
# Policies: 3-64-1 on Pendulum, 17-128-128-6 on HalfCheetah (A.2).
# n_timesteps: the budgets of the thesis's curves (Pendulum 2M, HalfCheetah 15M, Figures 2 and 17).
# HalfCheetah trains on 300-step rollouts and is evaluated on the full 1000 steps (section 3.1).

Pendulum-v1:
  n_timesteps: !!float 2e6
  policy: 'MlpPolicy'
  embedding: 'flat'
  policy_kwargs: "dict(net_arch=dict(pi=[64], vf=[512, 512, 512]))"
  noise_std: 0.4
  epsilon: 0.0
  random_policy_prob: 0.0
  critic_learning_rate: !!float 1e-4
  learning_rate: !!float 1e-4
  buffer_size: 2000000
  batch_size: 32
  critic_steps: 10
  actor_steps: 10
  normalize_obs: False
  warmup_episodes: 0
  normalize_targets: False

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
  buffer_size: 50000
  batch_size: 32
  critic_steps: 5
  actor_steps: 5
  normalize_obs: False
  warmup_episodes: 0
  normalize_targets: False
