# N-step PCAC (zoo key nstep_pcac): the working defaults; the class's own
# defaults share their normalisation, warm-up and learning rates.
# The thesis's settings as written: thesis/nstep_pcac.yml (-conf thesis/nstep_pcac.yml), whose notes
# say where each value comes from. Changed from them here, for every env: observations
# standardised inside the algorithm, statistics frozen after 10 warm-up episodes of fresh networks;
# the actor's learning rate decayed linearly from 1e-3 to 0 over the budget;
# n_timesteps: the benchmarks' budgets (Pendulum 1M, HalfCheetah 3M).
# How they were chosen, on dev seeds: docs/guide/defaults.rst.

Pendulum-v1:
  n_timesteps: !!float 1e6
  policy: 'MlpPolicy'
  n_steps: 50
  embedding: 'fingerprint'
  embedding_kwargs: {n_probes: 512}
  policy_kwargs: "dict(net_arch=dict(pi=[64], vf=[512, 512, 512]))"
  noise_std: 0.1
  epsilon: 0.0
  random_policy_prob: 0.0
  critic_learning_rate: !!float 1e-3
  learning_rate: 'lin_1e-3'
  buffer_size: 5000
  batch_size: 32
  critic_steps: 10
  actor_steps: 10
  gamma: 0.98
  tau: 0.005
  normalize_obs: True
  warmup_episodes: 10

HalfCheetah-v5:
  n_timesteps: !!float 3e6
  policy: 'MlpPolicy'
  env_kwargs: {max_episode_steps: 300}
  n_steps: 100
  embedding: 'fingerprint'
  embedding_kwargs: {n_probes: 140}
  policy_kwargs: "dict(net_arch=dict(pi=[128, 128], vf=[1024, 1024, 1024]))"
  noise_std: 0.05
  epsilon: 0.1
  random_policy_prob: 0.1
  critic_learning_rate: !!float 3e-6
  learning_rate: !!float 3e-6
  buffer_size: 5000
  batch_size: 32
  critic_steps: 11
  actor_steps: 4
  gamma: 0.98
  tau: 0.005
  normalize_obs: True
  warmup_episodes: 10

# Any other env: the class's own defaults (1M steps unless -n says otherwise)
default:
  n_timesteps: !!float 1e6
  policy: 'MlpPolicy'
