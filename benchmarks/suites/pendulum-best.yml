# The run set of python -m benchmarks.run --suite pendulum-best (fields: benchmarks/suites/__init__.py)
description: >-
  The three keys whose shipped defaults ended best at 1M steps in the Pendulum test table (`pendulum-pcvf`, mean
  final evaluation over the test seeds, 2026-12-24: `pcac`, `nstep_pcac`, `cmp_ss_pcac`), trained for 2M steps (labels
  `<key>-2M`; schedules tied to the budget decay over the 2M) on fresh test seeds 110-114, since the 1M test seeds
  chose them. The thesis's three at 2M were nstep_pcac, cmp_ss_pcac and pcac (Figures 13, 14, 17).
runs:
  - label: pcac-2M
    env: Pendulum-v1
    key: pcac
    budget: 2000000
    first_seed: 110
  - label: nstep_pcac-2M
    env: Pendulum-v1
    key: nstep_pcac
    budget: 2000000
    first_seed: 110
  - label: cmp_ss_pcac-2M
    env: Pendulum-v1
    key: cmp_ss_pcac
    budget: 2000000
    first_seed: 110
