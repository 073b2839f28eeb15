# The run set of python -m benchmarks.run --suite ablation-embeddings (fields: benchmarks/suites/__init__.py)
description: >-
  Thesis 4.3, Figure 8 (Pendulum-v0, 10 runs of 10M steps each): State PCAC with the flat parameter vector (`flat`),
  the neuron embedding (`neuron`, 512 dimensions) and fingerprinting (`fingerprint`, 512 learned probes), each at the
  hyperparameters the thesis optimised for it (Table 5; fingerprint: Table 1 with a 2M buffer). The thesis: flat and
  neuron learn consistently (about -250 at 10M), fingerprinting is volatile (about -550). Here at 2M steps, the budget
  of the State PCAC target. A variant without a row below was not run.
runs:
  - label: pcac-flat-2M
    env: Pendulum-v1
    key: pcac
    budget: 2000000
    seeds: 3
    conf: thesis/pcac.yml
    params:
      embedding: "'flat'"
      embedding_kwargs: "dict()"
      noise_std: "0.4"
      random_policy_prob: "0.1"
      critic_learning_rate: "1e-4"
      buffer_size: "2000000"
    why: >-
      The flat parameter vector at its Table 5 settings.
  - label: pcac-neuron-2M
    env: Pendulum-v1
    key: pcac
    budget: 2000000
    seeds: 3
    conf: thesis/pcac.yml
    params:
      embedding: "'neuron'"
      embedding_kwargs: "dict(embedding_dim=512)"
      noise_std: "0.2"
      epsilon: "0.1"
      random_policy_prob: "0.1"
      critic_learning_rate: "1e-4"
      buffer_size: "2000000"
    why: >-
      The neuron embedding (512 neuron vectors) at its Table 5 settings.
  - label: pcac-fingerprint-2M
    env: Pendulum-v1
    key: pcac
    budget: 2000000
    seeds: 3
    conf: thesis/pcac.yml
    params:
      buffer_size: "2000000"
    why: >-
      Fingerprinting at Table 1's settings with a 2M buffer.
