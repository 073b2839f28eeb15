# The run set of python -m benchmarks.run --suite ablation-probes (fields: benchmarks/suites/__init__.py)
description: >-
  The probe questions of the embedding study (thesis 4.5 and 6): Comparing Start State PCAC with 256 learned probe
  states (`cmp_ss_pcac`, Table 6) against 10 learned probes (`probes10`; thesis 4.5 reports that 10 probes suffice to
  solve Pendulum with State PCAC) and 256 probes drawn once from a standard normal and frozen (`random_probes`, the
  thesis's closing suggestion); and State PCAC, with observations and targets standardised (as in
  `pcac-normalized-2M`), at 2M steps with 128 and with 10 learned probes (`pcac-normalized-probes128-2M`,
  `pcac-normalized-probes10-2M`), the probe counts of thesis 4.5, and with the neuron embedding (512 neuron vectors,
  Table 5) instead, its input neuron vectors initialised Xavier-uniform or standard normal
  (`pcac-normalized-neuron-xavier-2M`, `pcac-normalized-neuron-normal-2M`, thesis 4.5's two initialisations); and the
  Comparing variant `cmp_ss_pcac-lin_lr_both-2M` (see `ablation-comparing-2M`, it learns on every seed) with the
  neuron embedding of thesis 4.5 (124-d neuron vectors), both initialisations
  (`cmp_ss_pcac-lin_lr_both-neuron-xavier-2M`, `cmp_ss_pcac-lin_lr_both-neuron-normal-2M`). A variant without a row
  below was not run.
runs:
  - label: cmp_ss_pcac-thesis
    env: Pendulum-v1
    key: cmp_ss_pcac
    budget: 1000000
    seeds: 3
    conf: thesis/cmp_ss_pcac.yml
    why: >-
      Comparing Start State PCAC, the variant that solves Pendulum here, with 256 learned probes (Table 6).
  - label: cmp_ss_pcac-probes10
    env: Pendulum-v1
    key: cmp_ss_pcac
    budget: 1000000
    seeds: 3
    conf: thesis/cmp_ss_pcac.yml
    params:
      embedding_kwargs: "dict(n_probes=10)"
    why: >-
      10 learned probes instead of 256 (thesis 4.5 reports that 10 probes suffice to solve Pendulum with State PCAC).
  - label: cmp_ss_pcac-random_probes
    env: Pendulum-v1
    key: cmp_ss_pcac
    budget: 1000000
    seeds: 3
    conf: thesis/cmp_ss_pcac.yml
    params:
      embedding: "'random_probes'"
    why: >-
      256 probes drawn once and frozen (thesis section 6).
  - label: pcac-normalized-probes128-2M
    env: Pendulum-v1
    key: pcac
    budget: 2000000
    seeds: 3
    conf: thesis/pcac.yml
    params:
      normalize: "dict(norm_obs=True, norm_reward=False)"
      normalize_targets: "True"
      embedding_kwargs: "dict(n_probes=128)"
    why: >-
      The probe counts of thesis 4.5 (128 and 10 learned probes) on State PCAC, with the standardisation it learns
      with here.
  - label: pcac-normalized-probes10-2M
    env: Pendulum-v1
    key: pcac
    budget: 2000000
    seeds: 3
    conf: thesis/pcac.yml
    params:
      normalize: "dict(norm_obs=True, norm_reward=False)"
      normalize_targets: "True"
      embedding_kwargs: "dict(n_probes=10)"
    why: >-
      The probe counts of thesis 4.5 (128 and 10 learned probes) on State PCAC, with the standardisation it learns
      with here.
  - label: pcac-normalized-neuron-xavier-2M
    env: Pendulum-v1
    key: pcac
    budget: 2000000
    seeds: 3
    conf: thesis/pcac.yml
    params:
      normalize: "dict(norm_obs=True, norm_reward=False)"
      normalize_targets: "True"
      embedding: "'neuron'"
      embedding_kwargs: "dict(embedding_dim=512, input_init='xavier')"
    why: >-
      The neuron embedding (Table 5's 512 neuron vectors) on the standardised State PCAC, with both initialisations of
      the input neuron vectors whose probe states thesis 4.5 plots.
  - label: pcac-normalized-neuron-normal-2M
    env: Pendulum-v1
    key: pcac
    budget: 2000000
    seeds: 3
    conf: thesis/pcac.yml
    params:
      normalize: "dict(norm_obs=True, norm_reward=False)"
      normalize_targets: "True"
      embedding: "'neuron'"
      embedding_kwargs: "dict(embedding_dim=512, input_init='normal')"
    why: >-
      The neuron embedding (Table 5's 512 neuron vectors) on the standardised State PCAC, with both initialisations of
      the input neuron vectors whose probe states thesis 4.5 plots.
  - label: cmp_ss_pcac-lin_lr_both-neuron-xavier-2M
    env: Pendulum-v1
    key: cmp_ss_pcac
    budget: 2000000
    seeds: 3
    conf: thesis/cmp_ss_pcac.yml
    params:
      learning_rate: "'lin_1e-4'"
      critic_learning_rate: "'lin_1e-3'"
      embedding: "'neuron'"
      embedding_kwargs: "dict(embedding_dim=124, input_init='xavier')"
    why: >-
      The neuron embedding with thesis 4.5's 124-d neuron vectors on a Comparing variant that learns Pendulum here
      within 2M steps on every seed (the 512-d State PCAC runs had not by then, at four times the cost per step).
  - label: cmp_ss_pcac-lin_lr_both-neuron-normal-2M
    env: Pendulum-v1
    key: cmp_ss_pcac
    budget: 2000000
    seeds: 3
    conf: thesis/cmp_ss_pcac.yml
    params:
      learning_rate: "'lin_1e-4'"
      critic_learning_rate: "'lin_1e-3'"
      embedding: "'neuron'"
      embedding_kwargs: "dict(embedding_dim=124, input_init='normal')"
    why: >-
      The neuron embedding with thesis 4.5's 124-d neuron vectors on a Comparing variant that learns Pendulum here
      within 2M steps on every seed (the 512-d State PCAC runs had not by then, at four times the cost per step).
