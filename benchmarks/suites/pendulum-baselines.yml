# The run set of python -m benchmarks.run --suite pendulum-baselines (fields: benchmarks/suites/__init__.py)
description: >-
  The zoo's baselines at the zoo's Pendulum-v1 budgets and settings, on the test seeds.
runs:
  - env: Pendulum-v1
    key: td3
    budget: 20000
    first_seed: 100
  - env: Pendulum-v1
    key: ddpg
    budget: 20000
    first_seed: 100
  - env: Pendulum-v1
    key: sac
    budget: 20000
    first_seed: 100
  - env: Pendulum-v1
    key: ppo
    budget: 100000
    first_seed: 100
  - env: Pendulum-v1
    key: ars
    budget: 2000000
    first_seed: 100
