# The run set of python -m benchmarks.run --suite pendulum-best (fields: benchmarks/suites/__init__.py)
description: >-
  The three best keys of the 1M Pendulum table here (mean over 5 seeds: cmp_ss_pcac -294.0, cmp_pcac -349.9;
  nstep_pcac -612.6 on its one seed, the next key ss_pcac -1250.0), continued to 2M steps (labels `<key>-2M`), on the
  test seeds. The thesis's were nstep_pcac, cmp_ss_pcac and pcac (Figures 13, 14, 17), but State PCAC at its settings
  stays at its untrained level by 1M here (its 2M run for the State PCAC target is `pcac-normalized-2M` of
  `ablation-pcac`).
runs:
  - label: cmp_ss_pcac-2M
    env: Pendulum-v1
    key: cmp_ss_pcac
    budget: 2000000
    first_seed: 100
  - label: cmp_pcac-2M
    env: Pendulum-v1
    key: cmp_pcac
    budget: 2000000
    first_seed: 100
  - label: nstep_pcac-2M
    env: Pendulum-v1
    key: nstep_pcac
    budget: 2000000
    first_seed: 100
