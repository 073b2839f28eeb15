# State PCAC (key pcac) with the neuron embedding: thesis section 4.3, appendix A.2.3, Table 5
# (reinforcement learning embedding comparison), as written: no standardisation, no warm-up. Use it with
#   python -m sb3_pcvf.train --algo pcac --env Pendulum-v1 -conf embeddings/neuron.yml -f logs/embeddings-neuron
# "in states" = probe states (fingerprint) or neuron embedding size, "hidden dims" = critic layers,
# "rb size" = buffer_size (transitions); gamma 0.99 (A.2).
# Policies: 3-64-1 on Pendulum and, for this comparison, 17-64-64-6 on HalfCheetah (A.2).
# Not in the table: n_timesteps, the budgets of the thesis's curves (Pendulum 10M, HalfCheetah 30M, Figure 8).
# HalfCheetah trains on 300-step rollouts and is evaluated on the full 1000 steps (section 3.1).

Pendulum-v1:
  n_timesteps: !!float 1e7
  policy: 'MlpPolicy'
  value_input: 'state'
  embedding: 'neuron'
  embedding_kwargs: {embedding_dim: 512}
  policy_kwargs: "dict(net_arch=dict(pi=[64], vf=[512, 512, 512]))"
  noise_std: 0.2
  epsilon: 0.1
  random_policy_prob: 0.1
  critic_learning_rate: !!float 1e-4
  learning_rate: !!float 1e-4
  buffer_size: 2000000
  batch_size: 32
  critic_steps: 10
  actor_steps: 10
  gamma: 0.99
  n_actors: 1
  normalize_obs: False
  warmup_episodes: 0
  normalize_targets: False

HalfCheetah-v5:
  n_timesteps: !!float 3e7
  policy: 'MlpPolicy'
  env_kwargs: {max_episode_steps: 300}
  train_freq: [1, "episode"]
  value_input: 'state'
  embedding: 'neuron'
  embedding_kwargs: {embedding_dim: 92}
  policy_kwargs: "dict(net_arch=dict(pi=[64, 64], vf=[512, 512]))"
  noise_std: 0.1
  epsilon: 0.1
  random_policy_prob: 0.0
  critic_learning_rate: !!float 8e-5
  learning_rate: !!float 1e-4
  buffer_size: 9000000
  batch_size: 512
  critic_steps: 5
  actor_steps: 5
  gamma: 0.99
  n_actors: 1
  normalize_obs: False
  warmup_episodes: 0
  normalize_targets: False
