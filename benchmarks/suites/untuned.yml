# The run set of python -m benchmarks.run --suite untuned (fields: benchmarks/suites/__init__.py)
description: >-
  State PCAC at its class defaults (the zoo's default entry: no yml entry of its own, no wrapper) on two tasks no
  PCVF setting was tuned on, both with episodes that end early and tuned rl-zoo3 entries for TD3 and PPO:
  MountainCarContinuous-v0 (episodes end at the goal) and Hopper-v4 (episodes end when the hopper falls); 1M steps,
  3 test seeds. TD3 and PPO, at the zoo's entries, each train as long as State PCAC's runs on the task (wall-clock)
  or to 1M steps, whichever comes first.
runs:
  - env: MountainCarContinuous-v0
    key: pcac
    budget: 1000000
    seeds: 3
    first_seed: 100
    why: >-
      The class defaults learn on a task whose only reward for reaching the goal comes at the episode's end.
  - env: MountainCarContinuous-v0
    key: td3
    budget: 1000000
    seeds: 3
    first_seed: 100
    eval_freq: 10000
    match_wall: true
    why: >-
      As long as State PCAC trains (wall-clock), evaluated often enough for a curve over the steps it reaches.
  - env: MountainCarContinuous-v0
    key: ppo
    budget: 1000000
    seeds: 3
    first_seed: 100
    eval_freq: 50000
    match_wall: true
    why: >-
      As long as State PCAC trains (wall-clock), evaluated as often as it in env steps.
  - env: Hopper-v4
    key: pcac
    budget: 1000000
    seeds: 3
    first_seed: 100
    why: >-
      The class defaults learn on a task whose episodes end early, at a training phase per 200 env steps.
  - env: Hopper-v4
    key: td3
    budget: 1000000
    seeds: 3
    first_seed: 100
    eval_freq: 10000
    match_wall: true
    why: >-
      As long as State PCAC trains (wall-clock), evaluated often enough for a curve over the steps it reaches.
  - env: Hopper-v4
    key: ppo
    budget: 1000000
    seeds: 3
    first_seed: 100
    eval_freq: 50000
    match_wall: true
    why: >-
      As long as State PCAC trains (wall-clock), evaluated as often as it in env steps.
