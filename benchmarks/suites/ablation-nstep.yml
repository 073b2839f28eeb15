# The run set of python -m benchmarks.run --suite ablation-nstep (fields: benchmarks/suites/__init__.py)
description: >-
  Thesis Fig. 13 (Pendulum-v0, 100 runs): n = 50 and n = 100 learn faster than State PCAC, n = 25 (8 policies per
  rollout) gains nothing or loses. Here n = 50, the thesis's setting (Table 6), is the `nstep_pcac` run of the
  Pendulum-v1 table.
runs:
  - label: nstep_pcac-n25
    env: Pendulum-v1
    key: nstep_pcac
    budget: 1000000
    seeds: 3
    conf: thesis/nstep_pcac.yml
    params:
      n_steps: "25"
  - label: nstep_pcac-thesis
    env: Pendulum-v1
    key: nstep_pcac
    budget: 1000000
    conf: thesis/nstep_pcac.yml
    why: >-
      n = 50, the thesis's (Table 6): the run of `pendulum-thesis`, on its 5 seeds; the others on 3 seeds, as the
      other ablations.
  - label: nstep_pcac-n100
    env: Pendulum-v1
    key: nstep_pcac
    budget: 1000000
    seeds: 3
    conf: thesis/nstep_pcac.yml
    params:
      n_steps: "100"
  - label: nstep_pcac-n200
    env: Pendulum-v1
    key: nstep_pcac
    budget: 1000000
    seeds: 3
    conf: thesis/nstep_pcac.yml
    params:
      n_steps: "200"
