# The run set of python -m benchmarks.run --suite halfcheetah (fields: benchmarks/suites/__init__.py)
description: >-
  Every PCAC family key and PSSVF at its shipped defaults on HalfCheetah-v5, 3M steps (300-step training rollouts,
  1000-step evaluations), on 3 test seeds; TD3, SAC, PPO and ARS train as long as the PCVF runs (wall-clock), and ARS
  also for the zoo's budget of 12.5M steps.
runs:
  - env: HalfCheetah-v5
    key: pcac
    budget: 3000000
    seeds: 3
    first_seed: 100
  - env: HalfCheetah-v5
    key: ss_pcac
    budget: 3000000
    seeds: 3
    first_seed: 100
  - env: HalfCheetah-v5
    key: sa_pcac
    budget: 3000000
    seeds: 3
    first_seed: 100
  - env: HalfCheetah-v5
    key: nstep_pcac
    budget: 3000000
    seeds: 3
    first_seed: 100
  - env: HalfCheetah-v5
    key: cmp_pcac
    budget: 3000000
    seeds: 3
    first_seed: 100
  - env: HalfCheetah-v5
    key: cmp_ss_pcac
    budget: 3000000
    seeds: 3
    first_seed: 100
  - env: HalfCheetah-v5
    key: pssvf
    budget: 3000000
    seeds: 3
    first_seed: 100
  - env: HalfCheetah-v5
    key: td3
    budget: 3000000
    seeds: 3
    first_seed: 100
    eval_freq: 25000
    match_wall: true
    why: >-
      As long as the PCVF runs train (wall-clock), evaluated as often as them in env steps.
  - env: HalfCheetah-v5
    key: sac
    budget: 3000000
    seeds: 3
    first_seed: 100
    eval_freq: 25000
    match_wall: true
    why: >-
      As long as the PCVF runs train (wall-clock), evaluated as often as them in env steps.
  - env: HalfCheetah-v5
    key: ppo
    budget: 3000000
    seeds: 3
    first_seed: 100
    eval_freq: 25000
    match_wall: true
    why: >-
      As long as the PCVF runs train (wall-clock), evaluated as often as them in env steps.
  - env: HalfCheetah-v5
    key: ars
    budget: 1000000000
    seeds: 3
    first_seed: 100
    eval_freq: 500000
    match_wall: true
    why: >-
      As long as the PCVF runs train (wall-clock): far more env steps than theirs, since its linear policy and
      evaluation-only updates make a step cheap; the budget is only an upper bound.
  - label: ars-12M
    env: HalfCheetah-v5
    key: ars
    budget: 12500000
    seeds: 3
    first_seed: 100
    eval_freq: 500000
    why: >-
      The zoo's own budget (4,815 after 12M in the zoo's benchmark).
