# PSSVF (zoo key pssvf): the working defaults; the class's own
# defaults share their normalisation, warm-up and learning rates.
# The thesis's settings as written: thesis/pssvf.yml (-conf thesis/pssvf.yml), whose notes
# say where each value comes from. Changed from them here, for every env: observations
# standardised inside the algorithm, statistics frozen after 10 warm-up episodes of fresh networks;
# returns standardised;
# the thesis's learning rates kept;
# n_timesteps: the benchmarks' budgets (Pendulum 1M, HalfCheetah 3M).
# How they were chosen, on dev seeds: docs/guide/defaults.rst.

Pendulum-v1:
  n_timesteps: !!float 1e6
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
  normalize_obs: True
  warmup_episodes: 10
  normalize_targets: True

HalfCheetah-v5:
  n_timesteps: !!float 3e6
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
  normalize_obs: True
  warmup_episodes: 10
  normalize_targets: True

# Any other env: the class's own defaults (1M steps unless -n says otherwise)
default:
  n_timesteps: !!float 1e6
  policy: 'MlpPolicy'
