# The thesis as written, for State-Action PCAC: use it with -conf thesis/sa_pcac.yml. Observation and return
# standardisation and warm-up are off, as the thesis's algorithms are written; the shipped
# sa_pcac.yml holds the working defaults.
# State-Action PCAC: sb3_pcvf.PCAC with value_input="state_action" (key sa_pcac), thesis Algorithm 5.
# Not explored in the thesis (section 3.3), so not in its tables: these are State PCAC's settings
# (Table 1, "S PCAC"); the critic also takes the action.
# Policies: 3-64-1 on Pendulum, 17-128-128-6 on HalfCheetah (A.2); gamma 0.99 (A.2).
# n_timesteps: the budgets of State PCAC's curves (Pendulum 2M, HalfCheetah 15M, Figure 17).
# HalfCheetah trains on 300-step rollouts and is evaluated on the full 1000 steps (section 3.1).

Pendulum-v1:
  n_timesteps: !!float 2e6
  policy: 'MlpPolicy'
  embedding: 'fingerprint'
  embedding_kwargs: {n_probes: 512}
  policy_kwargs: "dict(net_arch=dict(pi=[64], vf=[512, 512, 512]))"
  noise_std: 0.1
  epsilon: 0.0
  random_policy_prob: 0.0
  critic_learning_rate: !!float 1e-3
  learning_rate: !!float 1e-4
  buffer_size: 200000
  batch_size: 32
  critic_steps: 10
  actor_steps: 10
  gamma: 0.99
  n_actors: 1
  normalize_obs: False
  warmup_episodes: 0
  normalize_targets: False

HalfCheetah-v5:
  n_timesteps: !!float 15e6
  policy: 'MlpPolicy'
  env_kwargs: {max_episode_steps: 300}
  train_freq: [1, "episode"]
  embedding: 'fingerprint'
  embedding_kwargs: {n_probes: 200}
  policy_kwargs: "dict(net_arch=dict(pi=[128, 128], vf=[1024, 1024, 1024]))"
  noise_std: 0.079
  epsilon: 0.1
  random_policy_prob: 0.1
  critic_learning_rate: !!float 4e-4
  learning_rate: !!float 3e-5
  buffer_size: 300000
  batch_size: 32
  critic_steps: 8
  actor_steps: 7
  gamma: 0.99
  n_actors: 1
  normalize_obs: False
  warmup_episodes: 0
  normalize_targets: False
