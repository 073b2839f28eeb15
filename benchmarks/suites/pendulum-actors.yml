# The run set of python -m benchmarks.run --suite pendulum-actors (fields: benchmarks/suites/__init__.py)
description: >-
  Thesis 5.3 (Figures 15 and 16) at the shipped defaults, on test seeds: 1, 2, 4, 8 and 16 actors sharing one critic
  in State PCAC, N-step PCAC and Comparing Start State PCAC, Pendulum-v1, 1M steps, 3 seeds each. The thesis found
  the best actor rising with the number of actors and the mean over actors not; the final evaluation here scores the
  actor each model deploys, `benchmarks.final_policies` the actor chosen on 10 other episodes, re-evaluated on 100,
  and the curves' `actors_mean` the mean over actors.
runs:
  - label: pcac-actors1
    env: Pendulum-v1
    key: pcac
    budget: 1000000
    seeds: 3
    first_seed: 100
    params:
      n_actors: "1"
  - label: pcac-actors2
    env: Pendulum-v1
    key: pcac
    budget: 1000000
    seeds: 3
    first_seed: 100
    params:
      n_actors: "2"
  - label: pcac-actors4
    env: Pendulum-v1
    key: pcac
    budget: 1000000
    seeds: 3
    first_seed: 100
    params:
      n_actors: "4"
  - label: pcac-actors8
    env: Pendulum-v1
    key: pcac
    budget: 1000000
    seeds: 3
    first_seed: 100
    params:
      n_actors: "8"
  - label: pcac-actors16
    env: Pendulum-v1
    key: pcac
    budget: 1000000
    seeds: 3
    first_seed: 100
    params:
      n_actors: "16"
  - label: nstep_pcac-actors1
    env: Pendulum-v1
    key: nstep_pcac
    budget: 1000000
    seeds: 3
    first_seed: 100
    params:
      n_actors: "1"
  - label: nstep_pcac-actors2
    env: Pendulum-v1
    key: nstep_pcac
    budget: 1000000
    seeds: 3
    first_seed: 100
    params:
      n_actors: "2"
  - label: nstep_pcac-actors4
    env: Pendulum-v1
    key: nstep_pcac
    budget: 1000000
    seeds: 3
    first_seed: 100
    params:
      n_actors: "4"
  - label: nstep_pcac-actors8
    env: Pendulum-v1
    key: nstep_pcac
    budget: 1000000
    seeds: 3
    first_seed: 100
    params:
      n_actors: "8"
  - label: nstep_pcac-actors16
    env: Pendulum-v1
    key: nstep_pcac
    budget: 1000000
    seeds: 3
    first_seed: 100
    params:
      n_actors: "16"
  - label: cmp_ss_pcac-actors1
    env: Pendulum-v1
    key: cmp_ss_pcac
    budget: 1000000
    seeds: 3
    first_seed: 100
    params:
      n_actors: "1"
  - label: cmp_ss_pcac-actors2
    env: Pendulum-v1
    key: cmp_ss_pcac
    budget: 1000000
    seeds: 3
    first_seed: 100
    params:
      n_actors: "2"
  - label: cmp_ss_pcac-actors4
    env: Pendulum-v1
    key: cmp_ss_pcac
    budget: 1000000
    seeds: 3
    first_seed: 100
    params:
      n_actors: "4"
  - label: cmp_ss_pcac-actors8
    env: Pendulum-v1
    key: cmp_ss_pcac
    budget: 1000000
    seeds: 3
    first_seed: 100
    params:
      n_actors: "8"
  - label: cmp_ss_pcac-actors16
    env: Pendulum-v1
    key: cmp_ss_pcac
    budget: 1000000
    seeds: 3
    first_seed: 100
    params:
      n_actors: "16"
