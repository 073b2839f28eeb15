# The run set of python -m benchmarks.run --suite pendulum-baselines-dev (fields: benchmarks/suites/__init__.py)
description: >-
  The runs of `pendulum-baselines` on the development seeds, run beside `pendulum-thesis`.
runs:
  - env: Pendulum-v1
    key: td3
    budget: 20000
  - env: Pendulum-v1
    key: ddpg
    budget: 20000
  - env: Pendulum-v1
    key: sac
    budget: 20000
  - env: Pendulum-v1
    key: ppo
    budget: 100000
  - env: Pendulum-v1
    key: ars
    budget: 2000000
