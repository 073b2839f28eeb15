# The run set of python -m benchmarks.run --suite ablation-comparing-2M (fields: benchmarks/suites/__init__.py)
description: >-
  Not in the thesis: Comparing Start State PCAC at 2M steps (`cmp_ss_pcac-2M`, Table 6) against the same with the
  actor's learning rate decayed linearly from 1e-4 to 0 over the budget (`lin_lr`, the zoo's `lin_1e-4` schedule; the
  critic's stays constant), to settle the late swings of the returns, and with that decay and the margin of 10
  (`margin-lin_lr`, the best single change of `ablation-comparing`), and with that decay and observations standardised
  by VecNormalize for policy and critic (`norm_obs-lin_lr`, the observation half of State PCAC's `normalized`), and
  with the critic's learning rate (embedding included) decayed linearly from 1e-3 to 0 as well (`lin_lr_both`), and
  with both decays and the observation standardisation (`norm_obs-lin_lr_both`), and that with a two-layer actor of
  64-64 units instead of the thesis's 64 (`norm_obs-lin_lr_both-actor64x64`, toward faster swing-ups from the bottom),
  and that at half the actor's learning rate, decayed linearly from 5e-5 (`norm_obs-lin_lr_both-actor64x64-lr5e-5`),
  and `norm_obs-lin_lr_both` with undiscounted start-state returns (`norm_obs-lin_lr_both-gamma1`, gamma 1 instead of
  0.99: over Pendulum's fixed 200 steps the compared return is then the evaluated one), and `norm_obs-lin_lr_both`
  with four actors sharing the critic (`norm_obs-lin_lr_both-actors4`, thesis 5.3; its final eval is the best actor's,
  chosen on the same 10 episodes as the thesis does, so it is biased upward: the 100-episode figures of its final
  policies below use the actor the model picks itself, the best mean return of its actors' last exploration episodes).
  A variant without a row below was not run.
runs:
  - label: cmp_ss_pcac-thesis-2M
    env: Pendulum-v1
    key: cmp_ss_pcac
    budget: 2000000
    conf: thesis/cmp_ss_pcac.yml
  - label: cmp_ss_pcac-lin_lr-2M
    env: Pendulum-v1
    key: cmp_ss_pcac
    budget: 2000000
    conf: thesis/cmp_ss_pcac.yml
    params:
      learning_rate: "'lin_1e-4'"
    why: >-
      The actor's learning rate decayed linearly to 0 over the budget (the zoo's `lin_` schedule), so that the late
      swings of Comparing Start State PCAC's returns (several hundred between evaluations, thesis Fig. 14) settle by
      the end.
  - label: cmp_ss_pcac-margin-lin_lr-2M
    env: Pendulum-v1
    key: cmp_ss_pcac
    budget: 2000000
    conf: thesis/cmp_ss_pcac.yml
    params:
      margin: "10.0"
      learning_rate: "'lin_1e-4'"
    why: >-
      The best single change of the 1M comparing ablation (margin) with that decay, toward the best-variant target at
      2M.
  - label: cmp_ss_pcac-norm_obs-lin_lr-2M
    env: Pendulum-v1
    key: cmp_ss_pcac
    budget: 2000000
    conf: thesis/cmp_ss_pcac.yml
    params:
      normalize: "dict(norm_obs=True, norm_reward=False)"
      learning_rate: "'lin_1e-4'"
    why: >-
      The observation standardisation that State PCAC learns with here (without the target one: the comparison labels
      do not change with the targets' scale) on the best 2M variant, toward the best-variant target.
  - label: cmp_ss_pcac-lin_lr_both-2M
    env: Pendulum-v1
    key: cmp_ss_pcac
    budget: 2000000
    conf: thesis/cmp_ss_pcac.yml
    params:
      learning_rate: "'lin_1e-4'"
      critic_learning_rate: "'lin_1e-3'"
    why: >-
      The critic's learning rate (embedding included) decayed linearly to 0 as well, so that the fingerprints and the
      comparisons the actor climbs stop moving by the end too.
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
      Both: the standardisation that learns early (about 600k steps) and the two decays that hold the end still.
  - label: cmp_ss_pcac-norm_obs-lin_lr_both-actor64x64-2M
    env: Pendulum-v1
    key: cmp_ss_pcac
    budget: 2000000
    conf: thesis/cmp_ss_pcac.yml
    params:
      normalize: "dict(norm_obs=True, norm_reward=False)"
      learning_rate: "'lin_1e-4'"
      critic_learning_rate: "'lin_1e-3'"
      policy_kwargs: "dict(net_arch=dict(pi=[64, 64], vf=[512, 512, 512]))"
    why: >-
      A two-layer actor (64-64 instead of the thesis's 64): the final policies of `norm_obs-lin_lr_both` lose most
      against TD3's on swing-ups from below (`benchmarks.final_policies`, by start angle), which a sharper policy may
      speed up; the fingerprints do not depend on the actor's size.
  - label: cmp_ss_pcac-norm_obs-lin_lr_both-actor64x64-lr5e-5-2M
    env: Pendulum-v1
    key: cmp_ss_pcac
    budget: 2000000
    conf: thesis/cmp_ss_pcac.yml
    params:
      normalize: "dict(norm_obs=True, norm_reward=False)"
      learning_rate: "'lin_5e-5'"
      critic_learning_rate: "'lin_1e-3'"
      policy_kwargs: "dict(net_arch=dict(pi=[64, 64], vf=[512, 512, 512]))"
    why: >-
      The two-layer actor learns by about 300k steps, then its returns fall back by several hundred from about 1M on
      (seeds 0, 1): the same with half the actor's learning rate, decayed linearly from 5e-5.
  - label: cmp_ss_pcac-norm_obs-lin_lr_both-gamma1-2M
    env: Pendulum-v1
    key: cmp_ss_pcac
    budget: 2000000
    conf: thesis/cmp_ss_pcac.yml
    params:
      normalize: "dict(norm_obs=True, norm_reward=False)"
      learning_rate: "'lin_1e-4'"
      critic_learning_rate: "'lin_1e-3'"
      gamma: "1.0"
    why: >-
      Undiscounted start-state returns: over Pendulum's fixed 200 steps they are the evaluated return itself, where
      gamma 0.99 weighs the second half of an episode (the end of a slow swing-up from below, where the final policies
      lose most against TD3's) at 0.37 to 0.13.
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
      Four actors sharing the critic (thesis 5.3), against the single seeds that settle far below the others.
