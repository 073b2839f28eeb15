# The run set of python -m benchmarks.run --suite ablation-actors (fields: benchmarks/suites/__init__.py)
description: >-
  Thesis Fig. 15 (Pendulum-v0): returns rise and their spread shrinks with the number of actors, 8-16 actors about
  -200 (best actor); Fig. 16: the mean over actors does not improve. Here on the best comparing variant at 2M steps
  (`cmp_ss_pcac-norm_obs-lin_lr_both-2M`, see `ablation-comparing-2M`; State PCAC at the thesis's settings does not
  learn by 1M here) with 1, 2, 4, 8 and 16 actors sharing its critic, every actor updated at each actor step; the
  final eval is the best actor's on the same 10 episodes (as in the thesis, biased upward), beside the mean over
  actors.
runs:
  - label: cmp_ss_pcac-norm_obs-lin_lr_both-2M
    env: Pendulum-v1
    key: cmp_ss_pcac
    budget: 2000000
    conf: thesis/cmp_ss_pcac.yml
    params:
      normalize: "dict(norm_obs=True, norm_reward=False)"
      learning_rate: "'lin_1e-4'"
      critic_learning_rate: "'lin_1e-3'"
    why: >-
      One actor: the variant itself, a run of `ablation-comparing-2M`.
  - label: cmp_ss_pcac-norm_obs-lin_lr_both-actors2-2M
    env: Pendulum-v1
    key: cmp_ss_pcac
    budget: 2000000
    seeds: 3
    conf: thesis/cmp_ss_pcac.yml
    params:
      normalize: "dict(norm_obs=True, norm_reward=False)"
      learning_rate: "'lin_1e-4'"
      critic_learning_rate: "'lin_1e-3'"
      n_actors: "2"
  - label: cmp_ss_pcac-norm_obs-lin_lr_both-actors4-2M
    env: Pendulum-v1
    key: cmp_ss_pcac
    budget: 2000000
    conf: thesis/cmp_ss_pcac.yml
    params:
      normalize: "dict(norm_obs=True, norm_reward=False)"
      learning_rate: "'lin_1e-4'"
      critic_learning_rate: "'lin_1e-3'"
      n_actors: "4"
    why: >-
      A run of `ablation-comparing-2M`.
  - label: cmp_ss_pcac-norm_obs-lin_lr_both-actors8-2M
    env: Pendulum-v1
    key: cmp_ss_pcac
    budget: 2000000
    conf: thesis/cmp_ss_pcac.yml
    params:
      normalize: "dict(norm_obs=True, norm_reward=False)"
      learning_rate: "'lin_1e-4'"
      critic_learning_rate: "'lin_1e-3'"
      n_actors: "8"
    why: >-
      On 5 seeds, as a candidate for the Pendulum target.
  - label: cmp_ss_pcac-norm_obs-lin_lr_both-actors16-2M
    env: Pendulum-v1
    key: cmp_ss_pcac
    budget: 2000000
    seeds: 3
    conf: thesis/cmp_ss_pcac.yml
    params:
      normalize: "dict(norm_obs=True, norm_reward=False)"
      learning_rate: "'lin_1e-4'"
      critic_learning_rate: "'lin_1e-3'"
      n_actors: "16"
