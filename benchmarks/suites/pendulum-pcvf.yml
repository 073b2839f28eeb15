# The run set of python -m benchmarks.run --suite pendulum-pcvf (fields: benchmarks/suites/__init__.py)
description: >-
  The shipped defaults of every PCVF key on Pendulum-v1, 1M steps, on the test seeds (100 on).
runs:
  - env: Pendulum-v1
    key: pcac
    budget: 1000000
    first_seed: 105
    why: >-
      Seeds 105-109: the first frozen default (one actor, pcac-norm_warmup-lin_lr1e-3 of defaults-pendulum) ran on
      100-104 and left two of five seeds near -900; the four actors that replaced it are scored on seeds no choice has
      seen.
  - env: Pendulum-v1
    key: ss_pcac
    budget: 1000000
    first_seed: 100
  - env: Pendulum-v1
    key: sa_pcac
    budget: 1000000
    first_seed: 100
  - env: Pendulum-v1
    key: nstep_pcac
    budget: 1000000
    first_seed: 100
  - env: Pendulum-v1
    key: cmp_pcac
    budget: 1000000
    first_seed: 100
  - env: Pendulum-v1
    key: cmp_ss_pcac
    budget: 1000000
    first_seed: 100
  - env: Pendulum-v1
    key: pssvf
    budget: 1000000
    first_seed: 100
  - env: Pendulum-v1
    key: psvf
    budget: 1000000
    first_seed: 100
  - env: Pendulum-v1
    key: pavf
    budget: 1000000
    first_seed: 100
