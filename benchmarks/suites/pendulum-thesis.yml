# The run set of python -m benchmarks.run --suite pendulum-thesis (fields: benchmarks/suites/__init__.py)
description: >-
  The runs of `pendulum-pcvf` and `pendulum-best` at the thesis's settings (`-conf thesis/<key>.yml`, labels
  `<key>-thesis`), on the development seeds: the rows of "thesis settings".
runs:
  - label: pcac-thesis
    env: Pendulum-v1
    key: pcac
    budget: 1000000
    conf: thesis/pcac.yml
  - label: ss_pcac-thesis
    env: Pendulum-v1
    key: ss_pcac
    budget: 1000000
    conf: thesis/ss_pcac.yml
  - label: sa_pcac-thesis
    env: Pendulum-v1
    key: sa_pcac
    budget: 1000000
    conf: thesis/sa_pcac.yml
  - label: nstep_pcac-thesis
    env: Pendulum-v1
    key: nstep_pcac
    budget: 1000000
    conf: thesis/nstep_pcac.yml
  - label: cmp_pcac-thesis
    env: Pendulum-v1
    key: cmp_pcac
    budget: 1000000
    conf: thesis/cmp_pcac.yml
  - label: cmp_ss_pcac-thesis
    env: Pendulum-v1
    key: cmp_ss_pcac
    budget: 1000000
    conf: thesis/cmp_ss_pcac.yml
  - label: pssvf-thesis
    env: Pendulum-v1
    key: pssvf
    budget: 1000000
    conf: thesis/pssvf.yml
  - label: psvf-thesis
    env: Pendulum-v1
    key: psvf
    budget: 1000000
    conf: thesis/psvf.yml
  - label: pavf-thesis
    env: Pendulum-v1
    key: pavf
    budget: 1000000
    conf: thesis/pavf.yml
  - label: cmp_ss_pcac-thesis-2M
    env: Pendulum-v1
    key: cmp_ss_pcac
    budget: 2000000
    conf: thesis/cmp_ss_pcac.yml
  - label: cmp_pcac-thesis-2M
    env: Pendulum-v1
    key: cmp_pcac
    budget: 2000000
    conf: thesis/cmp_pcac.yml
  - label: nstep_pcac-thesis-2M
    env: Pendulum-v1
    key: nstep_pcac
    budget: 2000000
    conf: thesis/nstep_pcac.yml
