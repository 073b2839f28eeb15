# The run set of python -m benchmarks.run --suite ablation-comparing (fields: benchmarks/suites/__init__.py)
description: >-
  Proposed in thesis 5.2, not run there: Comparing Start State PCAC at the thesis's settings (`cmp_ss_pcac`, Table 6)
  against one change each: `symmetric` (an antisymmetric pair critic, f(a, b) = 1 - f(b, a) by construction), `margin`
  (equation 14: a win needs a lead of more than 10 in discounted start-state return, else the target is 0), `bce` (the
  actor minimises the cross-entropy of winning instead of maximising the logit) and `noise_range` (parameter-noise
  scale drawn log-uniformly from [0.01, 0.3] per exploration policy instead of 0.2). A variant without a row below was
  not run.
runs:
  - label: cmp_ss_pcac-thesis
    env: Pendulum-v1
    key: cmp_ss_pcac
    budget: 1000000
    seeds: 3
    conf: thesis/cmp_ss_pcac.yml
    why: >-
      Comparing Start State PCAC at the thesis's settings (Table 6), against the improvements thesis 5.2 proposes and
      one of the State PCAC changes.
  - label: cmp_ss_pcac-symmetric
    env: Pendulum-v1
    key: cmp_ss_pcac
    budget: 1000000
    seeds: 3
    conf: thesis/cmp_ss_pcac.yml
    params:
      symmetric: "True"
  - label: cmp_ss_pcac-margin
    env: Pendulum-v1
    key: cmp_ss_pcac
    budget: 1000000
    seeds: 3
    conf: thesis/cmp_ss_pcac.yml
    params:
      margin: "10.0"
    why: >-
      The margin in units of the discounted start-state return (about -50 to -700 on Pendulum).
  - label: cmp_ss_pcac-bce
    env: Pendulum-v1
    key: cmp_ss_pcac
    budget: 1000000
    seeds: 3
    conf: thesis/cmp_ss_pcac.yml
    params:
      actor_loss: "'bce'"
  - label: cmp_ss_pcac-noise_range
    env: Pendulum-v1
    key: cmp_ss_pcac
    budget: 1000000
    seeds: 3
    conf: thesis/cmp_ss_pcac.yml
    params:
      noise_std: "(0.01, 0.3)"
