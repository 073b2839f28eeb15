# The run set of python -m benchmarks.run --suite ablation-pcac (fields: benchmarks/suites/__init__.py)
description: >-
  Not in the thesis: State PCAC at the thesis's settings (`pcac`) against one change each: `normalized` (observations
  standardised by VecNormalize for policy and critic, Monte Carlo targets by running statistics, as the thesis's
  published code does), `time_feature` (sb3-contrib's TimeFeatureWrapper tells policy and critic the time left, so
  Monte Carlo targets of late states are no longer truncated without notice), `recency` (policies sampled with weight
  (1/age)^1.1, Faccio et al. 2022), `noise_range` (parameter-noise scale drawn log-uniformly from [0.01, 0.3] per
  exploration policy instead of 0.1, so the critic also sees the actor's own neighbourhood), `combined` (time_feature,
  recency and noise_range together), and `exploration` (the exploration of the Comparing variants, Table 6: noise 0.2,
  the unperturbed actor with probability 0.1 (epsilon, thesis 3.3: against the critic's overestimation of the actor)
  and a fresh network with probability 0.1); `normalized-2M` is `normalized` at 2M steps, the budget of the State PCAC
  target, and `normalized-lin_lr-2M` the same with the actor's learning rate decayed linearly from 1e-4 to 0 (as
  `cmp_ss_pcac-lin_lr-2M`). A variant without a row below was not run.
runs:
  - label: pcac-thesis
    env: Pendulum-v1
    key: pcac
    budget: 1000000
    seeds: 3
    conf: thesis/pcac.yml
    why: >-
      The thesis's settings, which each change is compared with.
  - label: pcac-normalized
    env: Pendulum-v1
    key: pcac
    budget: 1000000
    seeds: 3
    conf: thesis/pcac.yml
    params:
      normalize: "dict(norm_obs=True, norm_reward=False)"
      normalize_targets: "True"
    why: >-
      What the thesis's code does (replay buffer and environment handler): observations and targets standardised.
  - label: pcac-time_feature
    env: Pendulum-v1
    key: pcac
    budget: 1000000
    seeds: 3
    conf: thesis/pcac.yml
    params:
      env_wrapper: "'sb3_contrib.common.wrappers.TimeFeatureWrapper'"
  - label: pcac-recency
    env: Pendulum-v1
    key: pcac
    budget: 1000000
    seeds: 3
    conf: thesis/pcac.yml
    params:
      replay_sampling: "'recency'"
  - label: pcac-noise_range
    env: Pendulum-v1
    key: pcac
    budget: 1000000
    seeds: 3
    conf: thesis/pcac.yml
    params:
      noise_std: "(0.01, 0.3)"
  - label: pcac-combined
    env: Pendulum-v1
    key: pcac
    budget: 1000000
    seeds: 3
    conf: thesis/pcac.yml
    params:
      env_wrapper: "'sb3_contrib.common.wrappers.TimeFeatureWrapper'"
      replay_sampling: "'recency'"
      noise_std: "(0.01, 0.3)"
  - label: pcac-exploration
    env: Pendulum-v1
    key: pcac
    budget: 1000000
    seeds: 3
    conf: thesis/pcac.yml
    params:
      noise_std: "0.2"
      epsilon: "0.1"
      random_policy_prob: "0.1"
    why: >-
      The exploration of the Comparing variants that learn Pendulum here (thesis Table 6): more parameter noise, the
      unperturbed actor (thesis 3.3: against the critic's overestimation of the actor) and fresh networks, 10 % each.
  - label: pcac-normalized-2M
    env: Pendulum-v1
    key: pcac
    budget: 2000000
    conf: thesis/pcac.yml
    params:
      normalize: "dict(norm_obs=True, norm_reward=False)"
      normalize_targets: "True"
    why: >-
      The one change that moved State PCAC off its untrained level at 1M, at the 2M steps of the State PCAC target.
  - label: pcac-normalized-lin_lr-2M
    env: Pendulum-v1
    key: pcac
    budget: 2000000
    conf: thesis/pcac.yml
    params:
      normalize: "dict(norm_obs=True, norm_reward=False)"
      normalize_targets: "True"
      learning_rate: "'lin_1e-4'"
    why: >-
      The standardised State PCAC with the actor's learning rate decayed linearly to 0, against its late swings (2 of
      5 seeds of `pcac-normalized-2M`).
