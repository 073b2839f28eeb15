# The run set of python -m benchmarks.run --suite halfcheetah-thesis (fields: benchmarks/suites/__init__.py)
description: >-
  The runs of `halfcheetah` at the thesis's settings (`-conf thesis/<key>.yml`, labels `<key>-thesis`) and the
  baselines run beside them, on the development seeds.
runs:
  - label: cmp_pcac-thesis
    env: HalfCheetah-v5
    key: cmp_pcac
    budget: 3000000
    seeds: 3
    conf: thesis/cmp_pcac.yml
  - label: nstep_pcac-thesis
    env: HalfCheetah-v5
    key: nstep_pcac
    budget: 3000000
    seeds: 3
    conf: thesis/nstep_pcac.yml
  - label: cmp_ss_pcac-thesis
    env: HalfCheetah-v5
    key: cmp_ss_pcac
    budget: 3000000
    seeds: 3
    conf: thesis/cmp_ss_pcac.yml
  - env: HalfCheetah-v5
    key: td3
    budget: 3000000
    seeds: 3
    eval_freq: 25000
    match_wall: true
    why: >-
      As long as the PCVF runs train (wall-clock), evaluated as often as them in env steps.
  - env: HalfCheetah-v5
    key: ppo
    budget: 3000000
    seeds: 3
    eval_freq: 25000
    match_wall: true
    why: >-
      As long as the PCVF runs train (wall-clock), evaluated as often as them in env steps.
