# The thesis as written, for N-step PCAC: use it with -conf thesis/nstep_pcac.yml. Observation and return
# standardisation and warm-up are off, as the thesis's algorithms are written; the shipped
# nstep_pcac.yml holds the working defaults.
# N-step PCAC: sb3_pcvf.NStepPCAC, thesis section 5.1, Algorithm 2.
# Thesis appendix A.2, Table 6 ("N-Step"): "n-step" = n_steps, "in states" = fingerprint probe
# states, "hidden dims" = critic layers, "rb size" = buffer_size (segments); gamma 0.98 (A.2.4).
# Policies: 3-64-1 on Pendulum, 17-128-128-6 on HalfCheetah (A.2).
# Not in the table: tau (0.005: a Polyak target critic updated after every critic step, the thesis
# code's setting; the class default; 1 switches it off, as Algorithm 2 is written) and n_timesteps, the
# budgets of the thesis's curves (Pendulum 2M, HalfCheetah 15M, Figures 13 and 17).
# HalfCheetah trains on 300-step rollouts and is evaluated on the full 1000 steps (section 3.1).

Pendulum-v1:
  n_timesteps: !!float 2e6
  policy: 'MlpPolicy'
  n_steps: 50
  embedding: 'fingerprint'
  embedding_kwargs: {n_probes: 512}
  policy_kwargs: "dict(net_arch=dict(pi=[64], vf=[512, 512, 512]))"
  noise_std: 0.1
  epsilon: 0.0
  random_policy_prob: 0.0
  critic_learning_rate: !!float 1e-3
  learning_rate: !!float 1e-4
  buffer_size: 5000
  batch_size: 32
  critic_steps: 10
  actor_steps: 10
  gamma: 0.98
  tau: 0.005
  normalize_obs: False
  warmup_episodes: 0

HalfCheetah-v5:
  n_timesteps: !!float 15e6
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
  normalize_obs: False
  warmup_episodes: 0
