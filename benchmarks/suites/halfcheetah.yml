# The run set of python -m benchmarks.run --suite halfcheetah (fields: benchmarks/suites/__init__.py)
description: >-
  The thesis's best HalfCheetah variants (Figures 14, 17) at their shipped defaults on HalfCheetah-v5, 3M steps, on 3
  test seeds; TD3 and PPO train as long as the PCVF runs (wall-clock).
runs:
  - env: HalfCheetah-v5
    key: cmp_pcac
    budget: 3000000
    seeds: 3
    first_seed: 100
  - env: HalfCheetah-v5
    key: nstep_pcac
    budget: 3000000
    seeds: 3
    first_seed: 100
  - env: HalfCheetah-v5
    key: cmp_ss_pcac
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
    key: ppo
    budget: 3000000
    seeds: 3
    first_seed: 100
    eval_freq: 25000
    match_wall: true
    why: >-
      As long as the PCVF runs train (wall-clock), evaluated as often as them in env steps.
