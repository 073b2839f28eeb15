# The run set of python -m benchmarks.run --suite ablation-halfcheetah (fields: benchmarks/suites/__init__.py)
description: >-
  Not in the thesis, which notes the weakness of the Start State variants on HalfCheetah (chapter 3.2, "if the
  HalfCheetah lies on its back"): Comparing Start State PCAC at the thesis's settings (`cmp_ss_pcac`, Table 6, the run
  of the HalfCheetah-v5 table) against training rollouts of the full 1000 steps instead of 300 with undiscounted
  start-state returns, so that the compared return is the evaluated one, and critic and actor steps per rollout scaled
  by 1000 / 300 to keep the updates per env step (`episodes1000-gamma1`), and against observations standardised by
  VecNormalize for policy and critic (`norm_obs`), and that with four actors sharing the critic (`norm_obs-actors4`,
  thesis 5.3; its final eval is the best actor's on the same 10 episodes, biased upward), and `norm_obs` with
  parameter-noise scales drawn log-uniformly from [0.01, 0.1] per exploration policy instead of 0.1
  (`norm_obs-noise_range`: 0.1 is twice the spread of the actor's initial hidden weights, so the critic saw no policy
  near the actor), and `norm_obs` with the actor's learning rate 1e-4 (the Pendulum variants') instead of 3e-5
  (`norm_obs-lr1e-4`), and `norm_obs` with undiscounted start-state returns of the same 300-step rollouts
  (`norm_obs-gamma1`: at gamma 0.99 step 100 weighs 0.37 and step 200 0.13, the evaluation weighs all 1000 steps
  alike), and `norm_obs` with eight actors sharing the critic (`norm_obs-actors8`, biased upward as
  `norm_obs-actors4`), and `norm_obs` with parameter noise 0.2 instead of 0.1 (`norm_obs-noise0.2`: standardised
  inputs shrink what the same weight noise changes), and `norm_obs` with 32 critic steps per rollout instead of 16
  (`norm_obs-critic32`, the actor's 5 unchanged), and `norm_obs` with both learning rates decayed linearly to 0 from
  Table 6's 3e-5 (actor) and 2e-4 (critic) (`norm_obs-lin_lr_both`, the decays that steadied Pendulum), and `norm_obs`
  with a buffer of the last 200 policies instead of 1000 (`norm_obs-buffer200`: over 1000 rollouts the actor drifts
  further than the parameter noise, over 200 it stays within it, so that the compared policies are perturbations of
  the actor), and `norm_obs` with the last 3000 policies (`norm_obs-buffer3000`: if the older policies steady the
  ranking, more of them should steady it further), and `norm_obs` with the margin of thesis equation 14
  (`norm_obs-margin5`: a win needs a lead of more than 5.0 in discounted start-state return, the share of
  HalfCheetah's span of returns that the Pendulum ablation's 10.0 is of Pendulum's), and `norm_obs` with
  `episodes1000-gamma1` (`norm_obs-episodes1000-gamma1`: the final policies turn over, often past step 300, which
  300-step rollouts never see), and `norm_obs` with the antisymmetric pair critic (`norm_obs-symmetric`, f(a, b) = 1 -
  f(b, a) by construction, which steadied the comparing variant on Pendulum at 1M), and `norm_obs-episodes1000-gamma1`
  with four actors sharing the critic (`norm_obs-episodes1000-gamma1-actors4`, biased upward as `norm_obs-actors4`),
  and `norm_obs` with training episodes that end once the torso pitch passes pi/2 (`norm_obs-turnover_end`: the
  training-only `benchmarks.turnover.EndOnTurnover`, the evaluation unchanged), and `norm_obs` with a linear actor
  (`norm_obs-linear`: 17-6 instead of 17-128-128-6, the policy class ARS searches on HalfCheetah), and that with
  training episodes that end on turning over with a penalty of 3,000 on the reward of that step
  (`norm_obs-linear-turnover_penalty`, about what the rest of an evaluation earns upright from step 250), and
  `norm_obs` with that penalty on Table 6's actor (`norm_obs-turnover_penalty`), and Comparing State PCAC, the
  thesis's best comparing variant on HalfCheetah (chapter 5.2), at its Table 6 settings (`cmp_pcac`, the run of the
  HalfCheetah-v5 table) and with `norm_obs` (`cmp_pcac-norm_obs`). A variant without a row below has no finished run
  (the documentation's ablation history tells of the stopped ones).
runs:
  - label: cmp_ss_pcac-thesis
    env: HalfCheetah-v5
    key: cmp_ss_pcac
    budget: 3000000
    seeds: 3
    conf: thesis/cmp_ss_pcac.yml
  - label: cmp_ss_pcac-episodes1000-gamma1
    env: HalfCheetah-v5
    key: cmp_ss_pcac
    budget: 3000000
    seeds: 3
    conf: thesis/cmp_ss_pcac.yml
    params:
      env_kwargs: "dict()"
      critic_steps: "53"
      actor_steps: "17"
      gamma: "1.0"
    why: >-
      Against the turn-overs of Comparing Start State PCAC on HalfCheetah (`benchmarks.final_policies`: its final
      policies turn over in 17 to 89 of 100 evaluation episodes, seed 0 at a median step of 408, past the thesis's
      300-step training rollouts, whose start-state returns never see what comes after): training rollouts of the
      registered 1000 steps (an empty env_kwargs drops the yml's 300), with the critic and actor steps per rollout
      scaled by 1000 / 300 so that the updates per env step stay those of Table 6 (16 and 5), and undiscounted
      start-state returns, so that the compared return is the evaluated one (at gamma 0.99 the steps past 300 would
      weigh less than 0.05).
  - label: cmp_ss_pcac-norm_obs
    env: HalfCheetah-v5
    key: cmp_ss_pcac
    budget: 3000000
    seeds: 3
    conf: thesis/cmp_ss_pcac.yml
    params:
      normalize: "dict(norm_obs=True, norm_reward=False)"
    why: >-
      Observations standardised by VecNormalize for policy and critic, which helped the comparing variant on Pendulum.
  - label: cmp_ss_pcac-norm_obs-actors4
    env: HalfCheetah-v5
    key: cmp_ss_pcac
    budget: 3000000
    seeds: 3
    conf: thesis/cmp_ss_pcac.yml
    params:
      normalize: "dict(norm_obs=True, norm_reward=False)"
      n_actors: "4"
    why: >-
      With `norm_obs`, each seed settles on one gait and holds it (3,300 / 2,440 / 1,770 over the second half of
      training): four actors sharing the critic (thesis 5.3), the best one evaluated, so that a run keeps the best of
      four gaits.
  - label: cmp_ss_pcac-norm_obs-noise_range
    env: HalfCheetah-v5
    key: cmp_ss_pcac
    budget: 3000000
    seeds: 3
    conf: thesis/cmp_ss_pcac.yml
    params:
      normalize: "dict(norm_obs=True, norm_reward=False)"
      noise_std: "(0.01, 0.1)"
    why: >-
      The `norm_obs` runs plateau from about 1.5M steps on. Parameter noise 0.1 is twice the spread of the actor's
      initial hidden weights (uniform in +-1/sqrt(128), std 0.05), and with epsilon 0 the actor itself is never rolled
      out, so the critic ranks only policies far from the one it improves: noise scales drawn log-uniformly from
      [0.01, 0.1] per exploration policy, so that it also sees the actor's own neighbourhood (worse on seeds 0 and 1,
      and the final policies turn over more often).
  - label: cmp_ss_pcac-norm_obs-lr1e-4
    env: HalfCheetah-v5
    key: cmp_ss_pcac
    budget: 3000000
    seeds: 3
    conf: thesis/cmp_ss_pcac.yml
    params:
      normalize: "dict(norm_obs=True, norm_reward=False)"
      learning_rate: "1e-4"
    why: >-
      If the plateau of `norm_obs` is the actor's pace: Table 6's learning rate 3e-5 was set for raw observations;
      with standardised ones, the Pendulum variants' 1e-4 (worse on seeds 0 and 1: slower, or swinging widely).
  - label: cmp_ss_pcac-norm_obs-gamma1
    env: HalfCheetah-v5
    key: cmp_ss_pcac
    budget: 3000000
    seeds: 3
    conf: thesis/cmp_ss_pcac.yml
    params:
      normalize: "dict(norm_obs=True, norm_reward=False)"
      gamma: "1.0"
    why: >-
      If the plateau of `norm_obs` is the objective: at gamma 0.99 the start-state return of a 300-step rollout weighs
      step 100 at 0.37 and step 200 at 0.13, so the critic ranks policies mostly by how fast they set off, while the
      evaluation sums 1000 steps undiscounted; undiscounted returns of the same 300-step rollouts (cheaper than
      `episodes1000-gamma1`; worse on seed 0, whose final policy turns over in 85 of 100 episodes).
  - label: cmp_ss_pcac-norm_obs-actors8
    env: HalfCheetah-v5
    key: cmp_ss_pcac
    budget: 3000000
    seeds: 3
    conf: thesis/cmp_ss_pcac.yml
    params:
      normalize: "dict(norm_obs=True, norm_reward=False)"
      n_actors: "8"
    why: >-
      Four actors did better than one on two of three seeds, with the spread between seeds grown: eight, as on
      Pendulum (`cmp_ss_pcac-norm_obs-lin_lr_both-actors8-2M`, the best variant there), for more gaits per run (worse
      on seed 0: slower early, as with four, and 1,687 at 3M).
  - label: cmp_ss_pcac-norm_obs-noise0.2
    env: HalfCheetah-v5
    key: cmp_ss_pcac
    budget: 3000000
    seeds: 3
    conf: thesis/cmp_ss_pcac.yml
    params:
      normalize: "dict(norm_obs=True, norm_reward=False)"
      noise_std: "0.2"
    why: >-
      Table 6's noise 0.1 was tuned on raw observations, some of whose velocities spread far beyond 1; standardised
      inputs shrink what the same weight noise does to the first layer, so the explored policies lie closer together
      than the thesis's: twice the noise (the opposite of `norm_obs-noise_range`, which did worse; stopped on seed 0
      at 887k steps: every evaluation below 0, from -299 to -512, and the exploration rollouts' mean return about
      -130).
  - label: cmp_ss_pcac-norm_obs-critic32
    env: HalfCheetah-v5
    key: cmp_ss_pcac
    budget: 3000000
    seeds: 3
    conf: thesis/cmp_ss_pcac.yml
    params:
      normalize: "dict(norm_obs=True, norm_reward=False)"
      critic_steps: "32"
    why: >-
      Near a plateau the actor and its neighbours differ little in return, and 16 classifier steps of 32 pairs per
      rollout may not rank them finely enough to climb on: twice the critic steps, the actor's unchanged (about twice
      the wall per step; stopped on seed 0 at 2.55M steps, never above 1,746).
  - label: cmp_ss_pcac-norm_obs-lin_lr_both
    env: HalfCheetah-v5
    key: cmp_ss_pcac
    budget: 3000000
    seeds: 3
    conf: thesis/cmp_ss_pcac.yml
    params:
      normalize: "dict(norm_obs=True, norm_reward=False)"
      learning_rate: "'lin_3e-5'"
      critic_learning_rate: "'lin_2e-4'"
    why: >-
      The seeds swing by thousands between evaluations (seed 0: 1,640 at 600k, -239 at 750k): both of Table 6's
      learning rates decayed linearly to 0 over the budget, the change that steadied the comparing variant on Pendulum
      (`cmp_ss_pcac-norm_obs-lin_lr_both-2M`; on seed 0 steadier early, then held between 1,115 and 1,987 from 450k to
      2.55M, where it was stopped: worse than `norm_obs`).
  - label: cmp_ss_pcac-norm_obs-buffer200
    env: HalfCheetah-v5
    key: cmp_ss_pcac
    budget: 3000000
    seeds: 3
    conf: thesis/cmp_ss_pcac.yml
    params:
      normalize: "dict(norm_obs=True, norm_reward=False)"
      buffer_size: "200"
    why: >-
      The actor moves about 5 x 3e-5 per weight each rollout (5 Adam steps), so over the 1,000 rollouts of Table 6's
      buffer it drifts up to 0.15, more than the parameter noise 0.1, and the classifier may spend itself ranking old
      policies below new ones, which gives the actor no direction. The last 200 policies lie within about 0.03 of the
      actor, so that they are its perturbations and the comparisons estimate its local improvement (worse on seeds 0
      and 1: 2,202 and 881 at 3M, each ranging over more than 1,600 from 1.5M on).
  - label: cmp_ss_pcac-norm_obs-buffer3000
    env: HalfCheetah-v5
    key: cmp_ss_pcac
    budget: 3000000
    seeds: 3
    conf: thesis/cmp_ss_pcac.yml
    params:
      normalize: "dict(norm_obs=True, norm_reward=False)"
      buffer_size: "3000"
    why: >-
      With the last 200 policies both seeds ranged more widely than with 1000, as if the older policies steadied the
      classifier's ranking rather than wasted it: the last 3000 (of the run's 10,000 rollouts) to test that (worse on
      seeds 0 and 1 as well: 648 and 1,667 at 3M, never above 2,229).
  - label: cmp_ss_pcac-norm_obs-margin5
    env: HalfCheetah-v5
    key: cmp_ss_pcac
    budget: 3000000
    seeds: 3
    conf: thesis/cmp_ss_pcac.yml
    params:
      normalize: "dict(norm_obs=True, norm_reward=False)"
      margin: "5.0"
    why: >-
      The margin of thesis equation 14, the best single change of the Pendulum comparing ablation at 1M, scaled to
      HalfCheetah: the discounted start-state returns of the exploration rollouts span about 280 (the 5th to 95th
      percentile of the 300-step returns, about -140 to 740, times 0.32 for the discount), so 5.0 is the share of that
      span which 10.0 is of Pendulum's (about 650); pairs closer than it no longer teach the classifier a ranking
      (worse on seed 0: steadier than `norm_obs` to 1.2M, 2,239 at 1.05M, then never above 2,373, and 736 at 3M).
  - label: cmp_ss_pcac-norm_obs-episodes1000-gamma1
    env: HalfCheetah-v5
    key: cmp_ss_pcac
    budget: 3000000
    seeds: 3
    conf: thesis/cmp_ss_pcac.yml
    params:
      normalize: "dict(norm_obs=True, norm_reward=False)"
      env_kwargs: "dict()"
      critic_steps: "53"
      actor_steps: "17"
      gamma: "1.0"
    why: >-
      The final policies of most `norm_obs` changes turn over in many evaluation episodes, often past step 300, which
      the 300-step training rollouts never see: `episodes1000-gamma1` (the full 1000 steps, undiscounted, critic and
      actor steps scaled by 1000 / 300) on the standardised observations, so that the ranked return is the evaluated
      one (worse on seed 0: steady and never turning over, but slow to climb, 1,891 at 3M).
  - label: cmp_ss_pcac-norm_obs-symmetric
    env: HalfCheetah-v5
    key: cmp_ss_pcac
    budget: 3000000
    seeds: 3
    conf: thesis/cmp_ss_pcac.yml
    params:
      normalize: "dict(norm_obs=True, norm_reward=False)"
      symmetric: "True"
    why: >-
      The antisymmetric pair critic, f(a, b) = 1 - f(b, a) by construction, which steadied the comparing variant on
      Pendulum at 1M (-266.7 +/- 69.8 on 3 seeds against -294.0 +/- 224.3): a consistent ranking of the two orders of
      a pair, against the swings between evaluations of the `norm_obs` changes (worse on seed 0: between 333 and 2,494
      from 1.5M on, 2,036 at 3M).
  - label: cmp_ss_pcac-norm_obs-episodes1000-gamma1-actors4
    env: HalfCheetah-v5
    key: cmp_ss_pcac
    budget: 3000000
    seeds: 3
    conf: thesis/cmp_ss_pcac.yml
    params:
      normalize: "dict(norm_obs=True, norm_reward=False)"
      env_kwargs: "dict()"
      critic_steps: "53"
      actor_steps: "17"
      gamma: "1.0"
      n_actors: "4"
    why: >-
      `norm_obs-episodes1000-gamma1` never turned over and held each evaluation within a narrow band, but climbed
      slowly; four actors lifted two of three `norm_obs` seeds by keeping the best of four gaits: the two together,
      for a run that keeps the best of four gaits that do not turn over (worse on seeds 0 and 1: steady, never turning
      over, but 1,897 and 1,606 at 3M, and about 6,550 s of training for 3M).
  - label: cmp_ss_pcac-norm_obs-turnover_end
    env: HalfCheetah-v5
    key: cmp_ss_pcac
    budget: 3000000
    seeds: 3
    conf: thesis/cmp_ss_pcac.yml
    params:
      normalize: "dict(norm_obs=True, norm_reward=False)"
      train_env_wrapper: "'benchmarks.turnover.EndOnTurnover'"
    why: >-
      The full rollouts cured the turning over but at a third of the exploration policies per env step: the 300-step
      rollouts instead, ended once the cheetah turns over (a training-only wrapper; the evaluation is unchanged), so
      that the critic ranks a policy that turns over within its rollout by the steps it kept upright (worse on seed 0:
      1,656 at 3M, and its final policy turns over in 38 of 100 re-evaluation episodes, against 5 with `norm_obs`).
  - label: cmp_ss_pcac-norm_obs-linear
    env: HalfCheetah-v5
    key: cmp_ss_pcac
    budget: 3000000
    seeds: 3
    conf: thesis/cmp_ss_pcac.yml
    params:
      normalize: "dict(norm_obs=True, norm_reward=False)"
      policy_kwargs: "dict(net_arch=dict(pi=[], vf=[1024, 1024, 1024]))"
    why: >-
      ARS, the zero-order baseline (4,815 after 12M in the zoo's benchmark), searches a linear policy on standardised
      observations: the actor 17-6 (tanh of one linear layer, 108 parameters) instead of Table 6's 17-128-128-6
      (19,590 parameters), with Table 6's critic, so that the critic ranks policies in a space 180 times smaller, and
      each probe state's action is the tanh of a linear function of the parameters; the rest as `norm_obs` (3,810,
      1,895, 2,522, 261 and 3,431 at 3M on 5 seeds: better than `norm_obs` on seeds 0 and 2, fast gaits that turn over
      on three).
  - label: cmp_ss_pcac-norm_obs-linear-turnover_penalty
    env: HalfCheetah-v5
    key: cmp_ss_pcac
    budget: 3000000
    seeds: 3
    conf: thesis/cmp_ss_pcac.yml
    params:
      normalize: "dict(norm_obs=True, norm_reward=False)"
      policy_kwargs: "dict(net_arch=dict(pi=[], vf=[1024, 1024, 1024]))"
      train_env_wrapper: "{'benchmarks.turnover.EndOnTurnover': dict(penalty=3000.0)}"
    why: >-
      The linear actor's gaits earn about 4 per step upright, but its final policies turn over in 1 to 100 of 100
      episodes, most of them before step 300 (median steps 136 to 297), so within the training rollouts, where the
      discounted start-state return barely feels it (a turned-over cheetah earns about 0 per step, and at gamma 0.99
      step 250 weighs 0.08); ending the episode alone (`norm_obs-turnover_end`) even made turnovers cheaper. So the
      training episodes end on turning over with a penalty of 3,000 on the reward of that step, about what the rest of
      a 1,000-step evaluation earns upright at 4 per step from step 250: weighed 0.05 to 0.08 at steps 250 to 300, it
      is still larger than the start-state returns of most compared policies differ by, so a policy that turns over
      loses (3,291, 5,155, 3,480, 4,626 and 3,491 at 3M on 5 seeds, the best HalfCheetah variant; its final policies
      turn over in 5, 3, 0, 0 and 0 of 100 episodes).
  - label: cmp_ss_pcac-norm_obs-turnover_penalty
    env: HalfCheetah-v5
    key: cmp_ss_pcac
    budget: 3000000
    seeds: 3
    conf: thesis/cmp_ss_pcac.yml
    params:
      normalize: "dict(norm_obs=True, norm_reward=False)"
      train_env_wrapper: "{'benchmarks.turnover.EndOnTurnover': dict(penalty=3000.0)}"
    why: >-
      The penalty alone, on Table 6's 17-128-128-6 actor: whether it, rather than the linear actor, lifts the
      `norm_obs` seeds whose fast gaits turn over (2,092 and 2,786 at 3M on seeds 0 and 1 against 2,979 and 2,396:
      -248 on the paired mean; their final policies still turn over in 17 and 14 of 100 episodes).
  - label: cmp_pcac-thesis
    env: HalfCheetah-v5
    key: cmp_pcac
    budget: 3000000
    seeds: 3
    conf: thesis/cmp_pcac.yml
    why: >-
      The thesis's best comparing variant on HalfCheetah (chapter 5.2: the State variant, whose critic also sees
      states; here 1833.2 on 2 seeds at 3M against 1121.6 for the Start State one).
  - label: cmp_pcac-norm_obs
    env: HalfCheetah-v5
    key: cmp_pcac
    budget: 3000000
    seeds: 3
    conf: thesis/cmp_pcac.yml
    params:
      normalize: "dict(norm_obs=True, norm_reward=False)"
    why: >-
      The State variant with the standardisation that lifted the Start State variant to 2382.2.
