# The run set of python -m benchmarks.run --suite defaults-pendulum (fields: benchmarks/suites/__init__.py)
description: >-
  Not in the thesis: candidates for working defaults, on the development seeds only (0-4): observation statistics of
  10 warm-up episodes frozen inside the algorithm (`normalize_obs`, `warmup_episodes`) and standardised Monte Carlo
  targets, then a tenfold actor learning rate, its linear decay, and the critic's decay too; and the best Comparing
  variant of the ablations with the frozen statistics against VecNormalize's running ones; Start State PCAC at the
  defaults it shares with State PCAC, against Comparing Start State PCAC's exploration and rates. Not headline
  figures: those come from fresh test seeds once the defaults are frozen.
runs:
  - label: pcac-norm_warmup
    env: Pendulum-v1
    key: pcac
    budget: 1000000
    seeds: 1
    conf: thesis/pcac.yml
    params:
      normalize_obs: "True"
      warmup_episodes: "10"
      normalize_targets: "True"
    why: >-
      Observation statistics gathered over 10 warm-up episodes of fresh networks and frozen inside the algorithm (so
      every stored policy keeps its meaning), standardised Monte Carlo targets (-1062 at 1M on seed 0: no better than
      Table 1).
  - label: pcac-norm_warmup-lr1e-3
    env: Pendulum-v1
    key: pcac
    budget: 1000000
    conf: thesis/pcac.yml
    params:
      normalize_obs: "True"
      warmup_episodes: "10"
      normalize_targets: "True"
      learning_rate: "1e-3"
    why: >-
      The same with a tenfold actor learning rate, against an actor too slow for a 1M budget (-132 at 150k on seed 0,
      then swings back to -988 and recovers).
  - label: pcac-norm_warmup-lin_lr1e-3
    env: Pendulum-v1
    key: pcac
    budget: 1000000
    conf: thesis/pcac.yml
    params:
      normalize_obs: "True"
      warmup_episodes: "10"
      normalize_targets: "True"
      learning_rate: "'lin_1e-3'"
    why: >-
      That rate decayed linearly to 0 over the budget, against the late swings (-208 +/- 43 at 1M on seeds 0-4, last
      quarter -202 +/- 19; -282 on seed 0 without the decay).
  - label: pcac-norm_warmup-lin_lr1e-3-lin_critic_lr
    env: Pendulum-v1
    key: pcac
    budget: 1000000
    conf: thesis/pcac.yml
    params:
      normalize_obs: "True"
      warmup_episodes: "10"
      normalize_targets: "True"
      learning_rate: "'lin_1e-3'"
      critic_learning_rate: "'lin_1e-3'"
    why: >-
      The critic's rate decayed too, since a critic that keeps moving at full rate re-ranks the stored policies and
      drags the actor with it (-244 on seed 0: no better).
  - label: pcac-norm_warmup-lin_lr1e-3-actors4
    env: Pendulum-v1
    key: pcac
    budget: 1000000
    conf: thesis/pcac.yml
    params:
      normalize_obs: "True"
      warmup_episodes: "10"
      normalize_targets: "True"
      learning_rate: "'lin_1e-3'"
      n_actors: "4"
    why: >-
      Four actors sharing the critic (thesis 5.3), the deployed one chosen on its recent exploration returns: against
      the seeds whose single actor settles near -900.
  - label: cmp_ss_pcac-norm_warmup-lin_lr_both
    env: Pendulum-v1
    key: cmp_ss_pcac
    budget: 1000000
    seeds: 3
    conf: thesis/cmp_ss_pcac.yml
    params:
      normalize_obs: "True"
      warmup_episodes: "10"
      learning_rate: "'lin_1e-4'"
      critic_learning_rate: "'lin_1e-3'"
    why: >-
      The best Comparing variant of the ablations (VecNormalize's running statistics, linear decay of both learning
      rates) with the statistics frozen after the warm-up inside the algorithm instead: the choice of how statistics
      relate to stored policies, measured against the VecNormalize runs.
  - label: cmp_ss_pcac-norm_obs-lin_lr_both
    env: Pendulum-v1
    key: cmp_ss_pcac
    budget: 1000000
    seeds: 3
    conf: thesis/cmp_ss_pcac.yml
    params:
      normalize: "dict(norm_obs=True, norm_reward=False)"
      learning_rate: "'lin_1e-4'"
      critic_learning_rate: "'lin_1e-3'"
    why: >-
      The same with VecNormalize's running statistics, which the frozen statistics are measured against.
  - label: ss_pcac-norm_warmup-lin_lr1e-3-actors4
    env: Pendulum-v1
    key: ss_pcac
    budget: 1000000
    conf: thesis/ss_pcac.yml
    params:
      normalize_obs: "True"
      warmup_episodes: "10"
      normalize_targets: "True"
      learning_rate: "'lin_1e-3'"
      n_actors: "4"
    why: >-
      Start State PCAC with the State PCAC defaults it ships with, which were carried over untried: their
      development-seed figure, the reference for the candidate below.
  - label: ss_pcac-norm_warmup-actors4-cmp_explore
    env: Pendulum-v1
    key: ss_pcac
    budget: 1000000
    seeds: 3
    conf: thesis/ss_pcac.yml
    params:
      normalize_obs: "True"
      warmup_episodes: "10"
      normalize_targets: "True"
      n_actors: "4"
      learning_rate: "'lin_1e-4'"
      critic_learning_rate: "'lin_1e-3'"
      noise_std: "0.2"
      epsilon: "0.1"
      random_policy_prob: "0.1"
    why: >-
      The exploration and rates of Comparing Start State PCAC, which learns from the same data (one row per episode):
      against a start-state critic that sees 200 times fewer targets than a state critic and cannot follow a tenfold
      actor rate, wider parameter noise, fresh and unperturbed policies to cover the policy space, and an actor ten
      times slower. Stopped after three seeds: none learned, each below the reference's mean.
  - label: ss_pcac-norm_warmup-lin_lr1e-3-actors1
    env: Pendulum-v1
    key: ss_pcac
    budget: 1000000
    conf: thesis/ss_pcac.yml
    params:
      normalize_obs: "True"
      warmup_episodes: "10"
      normalize_targets: "True"
      learning_rate: "'lin_1e-3'"
      n_actors: "1"
    why: >-
      The shipped defaults with one actor instead of four: a start-state critic gets one target per episode, and four
      actors split those episodes, so each actor's neighbourhood of the policy space gets a quarter of them (at the
      shipped defaults most actors never learned); Comparing Start State PCAC, which learns from the same one row
      per episode, does so with one actor. Stopped after three seeds (0, 1 and 3), each below the reference on the
      same seed.
