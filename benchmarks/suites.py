"""
The named run sets of the benchmark, each entry at its budget.

A :class:`Spec` is one (env, algorithm key, options) with its budget; its ``label`` names the result
folder ``benchmarks/results/<env>/<label>/`` and the row's ``algo`` column in ``summary.csv``.
"""

from dataclasses import dataclass, field, replace
from typing import Optional

from sb3_pcvf.embeddings.neuron import INPUT_INITS

PENDULUM = "Pendulum-v1"
HALFCHEETAH = "HalfCheetah-v5"
PCVF_KEYS = ("pcac", "ss_pcac", "sa_pcac", "nstep_pcac", "cmp_pcac", "cmp_ss_pcac", "pssvf", "psvf", "pavf")
# The three best of the 1M Pendulum table here (mean over 5 seeds: cmp_ss_pcac -294.0, cmp_pcac -349.9; nstep_pcac
# -612.6 on its one seed, the next key ss_pcac -1250.0), continued to 2M; the thesis's were nstep_pcac, cmp_ss_pcac and
# pcac (Figures 13, 14, 17), but State PCAC at its settings stays at its untrained level by 1M here (its 2M run for
# the State PCAC target is pcac-normalized-2M of ablation-pcac)
PENDULUM_BEST = ("cmp_ss_pcac", "cmp_pcac", "nstep_pcac")
# Headline runs use seeds from here on, never used to choose a setting; development seeds are 0-4
TEST_SEED = 100
# The thesis's best HalfCheetah variants (Figures 14, 17)
HALFCHEETAH_BEST = ("cmp_pcac", "nstep_pcac", "cmp_ss_pcac")


@dataclass(frozen=True)
class Spec:
    """
    :param env: Environment id
    :param key: Algorithm key of the zoo front end
    :param budget: Env steps (the suite's budget)
    :param label: Name of the run in the results (default: ``key``)
    :param params: Hyperparameters overriding the yml entry (the zoo's ``-params``), as ``name: value`` strings
    :param seeds: Number of seeds (``first_seed .. first_seed + seeds - 1``)
    :param eval_freq: Evaluation period in env steps (default: ``budget // n_evals`` of the runner)
    :param match_wall: Limit the training time to that of the PCVF runs on the same env
    :param conf: Hyperparameter file instead of the shipped ``<key>.yml`` (the zoo's ``-conf``), e.g.
        ``thesis/pcac.yml``
    :param first_seed: First seed: 0 for the development seeds that choices are made on, ``TEST_SEED`` for the
        headline runs of a frozen choice
    """

    env: str
    key: str
    budget: int
    label: str = ""
    params: dict[str, str] = field(default_factory=dict)
    seeds: int = 5
    eval_freq: Optional[int] = None
    match_wall: bool = False
    conf: Optional[str] = None
    first_seed: int = 0

    @property
    def name(self) -> str:
        """:return: The label, or the key when there is none"""
        return self.label or self.key


# Changes to State PCAC, each compared with the thesis's settings (key "pcac"); values are
# the zoo's -params expressions
TIME_FEATURE = {"env_wrapper": "'sb3_contrib.common.wrappers.TimeFeatureWrapper'"}
RECENCY = {"replay_sampling": "'recency'"}
NOISE_RANGE = {"noise_std": "(0.01, 0.3)"}
# What the thesis's code does (replay buffer and environment handler): observations and targets standardised
NORMALIZED = {"normalize": "dict(norm_obs=True, norm_reward=False)", "normalize_targets": "True"}
# The exploration of the Comparing variants that learn Pendulum here (thesis Table 6): more parameter noise, the
# unperturbed actor (thesis 3.3: against the critic's overestimation of the actor) and fresh networks, 10 % each
COMPARING_EXPLORATION = {"noise_std": "0.2", "epsilon": "0.1", "random_policy_prob": "0.1"}
PCAC_CHANGES = {
    "normalized": NORMALIZED,
    "time_feature": TIME_FEATURE,
    "recency": RECENCY,
    "noise_range": NOISE_RANGE,
    "combined": {**TIME_FEATURE, **RECENCY, **NOISE_RANGE},
    "exploration": COMPARING_EXPLORATION,
}

# Comparing Start State PCAC (key "cmp_ss_pcac", thesis Table 6) against the improvements thesis 5.2 proposes and one
# of the State PCAC changes; margin in units of the discounted start-state return (about -50 to -700 on Pendulum)
COMPARING_CHANGES = {
    "symmetric": {"symmetric": "True"},
    "margin": {"margin": "10.0"},
    "bce": {"actor_loss": "'bce'"},
    "noise_range": NOISE_RANGE,
}
# The probe questions of the embedding study: 10 learned probes instead of 256, and 256 probes drawn once
# and frozen (thesis section 6), both on Comparing Start State PCAC, the variant that solves Pendulum here
PROBE_CHANGES = {
    "probes10": {"embedding_kwargs": "dict(n_probes=10)"},
    "random_probes": {"embedding": "'random_probes'"},
}
# The probe counts of thesis 4.5 (128 and 10 learned probes) on State PCAC, with the standardisation it learns with here
NORMALIZED_PROBES = {n: {**NORMALIZED, "embedding_kwargs": f"dict(n_probes={n})"} for n in (128, 10)}

# The actor's learning rate decayed linearly to 0 over the budget (the zoo's "lin_" schedule), so that the late swings
# of Comparing Start State PCAC's returns (several hundred between evaluations, thesis Fig. 14) settle by the end
LINEAR_ACTOR_LR = {"learning_rate": "'lin_1e-4'"}
# The best single change of the 1M comparing ablation (margin) with that decay, toward the best-variant target at 2M
MARGIN_LINEAR_ACTOR_LR = {**COMPARING_CHANGES["margin"], **LINEAR_ACTOR_LR}
# The observation standardisation that State PCAC learns with here (without the target one: the comparison labels
# do not change with the targets' scale) on the best 2M variant, toward the best-variant target
NORM_OBS_LINEAR_ACTOR_LR = {"normalize": NORMALIZED["normalize"], **LINEAR_ACTOR_LR}
# The critic's learning rate (embedding included) decayed linearly to 0 as well, so that the fingerprints and the
# comparisons the actor climbs stop moving by the end too
LINEAR_ACTOR_AND_CRITIC_LR = {**LINEAR_ACTOR_LR, "critic_learning_rate": "'lin_1e-3'"}
# Both: the standardisation that learns early (about 600k steps) and the two decays that hold the end still
NORM_OBS_LINEAR_ACTOR_AND_CRITIC_LR = {"normalize": NORMALIZED["normalize"], **LINEAR_ACTOR_AND_CRITIC_LR}
# That variant with a two-layer actor (64-64 instead of the thesis's 64): its final policies lose most against
# TD3's on swing-ups from below (`benchmarks.final_policies`, by start angle), which a sharper policy may speed up;
# the fingerprints do not depend on the actor's size
TWO_LAYER_ACTOR_NORM_OBS_LINEAR_ACTOR_AND_CRITIC_LR = {
    **NORM_OBS_LINEAR_ACTOR_AND_CRITIC_LR,
    "policy_kwargs": "dict(net_arch=dict(pi=[64, 64], vf=[512, 512, 512]))",
}
# The two-layer actor learns by about 300k steps, then its returns fall back by several hundred from about 1M on
# (seeds 0, 1): the same with half the actor's learning rate, decayed linearly from 5e-5
TWO_LAYER_HALF_ACTOR_LR = {**TWO_LAYER_ACTOR_NORM_OBS_LINEAR_ACTOR_AND_CRITIC_LR, "learning_rate": "'lin_5e-5'"}
# The best variant with undiscounted start-state returns: over Pendulum's fixed 200 steps they are the evaluated
# return itself, where gamma 0.99 weighs the second half of an episode (the end of a slow swing-up from below, where
# the final policies lose most against TD3's) at 0.37 to 0.13
UNDISCOUNTED_NORM_OBS_LINEAR_ACTOR_AND_CRITIC_LR = {**NORM_OBS_LINEAR_ACTOR_AND_CRITIC_LR, "gamma": "1.0"}
# The standardised State PCAC with that decay, against its late swings (2 of 5 seeds of `pcac-normalized-2M`)
NORMALIZED_LINEAR_ACTOR_LR = {**NORMALIZED, **LINEAR_ACTOR_LR}

# Against the turn-overs of Comparing Start State PCAC on HalfCheetah (`benchmarks.final_policies`: its final policies
# turn over in 17 to 89 of 100 evaluation episodes, seed 0 at a median step of 408, past the thesis's 300-step
# training rollouts, whose start-state returns never see what comes after):
# training rollouts of the registered 1000 steps (an empty env_kwargs drops the yml's 300), with the critic and actor
# steps per rollout scaled by 1000 / 300 so that the updates per env step stay those of Table 6 (16 and 5), and
# undiscounted start-state returns, so that the compared return is the evaluated one (at gamma 0.99 the steps past
# 300 would weigh less than 0.05)
FULL_UNDISCOUNTED_EPISODES = {"env_kwargs": "dict()", "critic_steps": "53", "actor_steps": "17", "gamma": "1.0"}
# Training episodes that end once the cheetah has turned over (the evaluation env is not wrapped)
END_ON_TURNOVER = {"train_env_wrapper": "'benchmarks.turnover.EndOnTurnover'"}
# The same with a penalty on the reward of the step that turns the cheetah over
TURNOVER_PENALTY = {"train_env_wrapper": "{'benchmarks.turnover.EndOnTurnover': dict(penalty=3000.0)}"}
# Observations standardised by VecNormalize for policy and critic, which helped the comparing variant on Pendulum
HALFCHEETAH_NORM_OBS = {"normalize": NORMALIZED["normalize"]}
# A linear actor, 17-6 (the tanh of one linear layer), with Table 6's critic
LINEAR_HALFCHEETAH_ACTOR = {"policy_kwargs": "dict(net_arch=dict(pi=[], vf=[1024, 1024, 1024]))"}
# The norm_obs runs plateau from about 1.5M steps on. Parameter noise 0.1 is twice the spread of the actor's
# initial hidden weights (uniform in +-1/sqrt(128), std 0.05), and with epsilon 0 the actor itself is never rolled out,
# so the critic ranks only policies far from the one it improves: noise scales drawn log-uniformly from [0.01, 0.1]
# per exploration policy, so that it also sees the actor's own neighbourhood (worse on seeds 0 and 1, and the final
# policies turn over more often)
HALFCHEETAH_LOCAL_NOISE = {**HALFCHEETAH_NORM_OBS, "noise_std": "(0.01, 0.1)"}
# Or the plateau is the actor's pace: Table 6's learning rate 3e-5 was set for raw observations; with standardised
# ones, the Pendulum variants' 1e-4 (worse on seeds 0 and 1: slower, or swinging widely)
HALFCHEETAH_NORM_OBS_LR = {**HALFCHEETAH_NORM_OBS, "learning_rate": "1e-4"}
# Or the plateau is the objective: at gamma 0.99 the start-state return of a 300-step rollout weighs step 100 at 0.37
# and step 200 at 0.13, so the critic ranks policies mostly by how fast they set off, while the evaluation sums 1000
# steps undiscounted; undiscounted returns of the same 300-step rollouts (cheaper than `episodes1000-gamma1`; worse
# on seed 0, whose final policy turns over in 85 of 100 episodes)
HALFCHEETAH_NORM_OBS_UNDISCOUNTED = {**HALFCHEETAH_NORM_OBS, "gamma": "1.0"}
# With norm_obs, each seed settles on one gait and holds it (3,300 / 2,440 / 1,770 over the second half of training):
# four actors sharing the critic (thesis 5.3), the best one evaluated, so that a run keeps the best of four gaits
HALFCHEETAH_CHANGES = {
    "episodes1000-gamma1": FULL_UNDISCOUNTED_EPISODES,
    "norm_obs": HALFCHEETAH_NORM_OBS,
    "norm_obs-actors4": {**HALFCHEETAH_NORM_OBS, "n_actors": "4"},
    "norm_obs-noise_range": HALFCHEETAH_LOCAL_NOISE,
    "norm_obs-lr1e-4": HALFCHEETAH_NORM_OBS_LR,
    "norm_obs-gamma1": HALFCHEETAH_NORM_OBS_UNDISCOUNTED,
    # Four actors did better than one on two of three seeds, with the spread between seeds grown: eight, as on
    # Pendulum (`cmp_ss_pcac-norm_obs-lin_lr_both-actors8-2M`, the best variant there), for more gaits per run (worse
    # on seed 0: slower early, as with four, and 1,687 at 3M)
    "norm_obs-actors8": {**HALFCHEETAH_NORM_OBS, "n_actors": "8"},
    # Table 6's noise 0.1 was tuned on raw observations, some of whose velocities spread far beyond 1; standardised
    # inputs shrink what the same weight noise does to the first layer, so the explored policies lie closer together
    # than the thesis's: twice the noise (the opposite of `norm_obs-noise_range`, which did worse; stopped on seed 0
    # at 887k steps: every evaluation below 0, from -299 to -512, and the exploration rollouts' mean return about -130)
    "norm_obs-noise0.2": {**HALFCHEETAH_NORM_OBS, "noise_std": "0.2"},
    # Near a plateau the actor and its neighbours differ little in return, and 16 classifier steps of 32 pairs per
    # rollout may not rank them finely enough to climb on: twice the critic steps, the actor's unchanged (about twice
    # the wall per step; on seed 0 never above 1,746 by 2.55M steps, where the session's deadline stopped it and its
    # checkpoints were lost with the machine)
    "norm_obs-critic32": {**HALFCHEETAH_NORM_OBS, "critic_steps": "32"},
    # The seeds swing by thousands between evaluations (seed 0: 1,640 at 600k, -239 at 750k): both of Table 6's
    # learning rates decayed linearly to 0 over the budget, the change that steadied the comparing variant on
    # Pendulum (`cmp_ss_pcac-norm_obs-lin_lr_both-2M`; on seed 0 steadier early, then held between 1,115 and 1,987
    # from 450k to 2.55M, where the session's end stopped it: worse than `norm_obs`)
    "norm_obs-lin_lr_both": {
        **HALFCHEETAH_NORM_OBS,
        "learning_rate": "'lin_3e-5'",
        "critic_learning_rate": "'lin_2e-4'",
    },
    # The actor moves about 5 x 3e-5 per weight each rollout (5 Adam steps), so over the 1,000 rollouts of Table 6's
    # buffer it drifts up to 0.15, more than the parameter noise 0.1, and the classifier may spend itself ranking old
    # policies below new ones, which gives the actor no direction. The last 200 policies lie within about 0.03 of the
    # actor, so that they are its perturbations and the comparisons estimate its local improvement (worse on seeds 0
    # and 1: 2,202 and 881 at 3M, each ranging over more than 1,600 from 1.5M on)
    "norm_obs-buffer200": {**HALFCHEETAH_NORM_OBS, "buffer_size": "200"},
    # With the last 200 policies both seeds ranged more widely than with 1000, as if the older policies steadied
    # the classifier's ranking rather than wasted it: the last 3000 (of the run's 10,000 rollouts) to test that (worse
    # on seeds 0 and 1 as well: 648 and 1,667 at 3M, never above 2,229)
    "norm_obs-buffer3000": {**HALFCHEETAH_NORM_OBS, "buffer_size": "3000"},
    # The margin of thesis equation 14, the best single change of the Pendulum comparing ablation at 1M, scaled to
    # HalfCheetah: the discounted start-state returns of the exploration rollouts span about 280 (the 5th to 95th
    # percentile of the 300-step returns, about -140 to 740, times 0.32 for the discount), so 5.0 is the share of that
    # span which 10.0 is of Pendulum's (about 650); pairs closer than it no longer teach the classifier a ranking
    # (worse on seed 0: steadier than `norm_obs` to 1.2M, 2,239 at 1.05M, then never above 2,373, and 736 at 3M)
    "norm_obs-margin5": {**HALFCHEETAH_NORM_OBS, "margin": "5.0"},
    # The final policies of most `norm_obs` changes turn over in many evaluation episodes, often past step 300, which
    # the 300-step training rollouts never see: `episodes1000-gamma1` (the full 1000 steps, undiscounted, critic and
    # actor steps scaled by 1000 / 300) on the standardised observations, so that the ranked return is the evaluated one
    # (worse on seed 0: steady and never turning over, but slow to climb, 1,891 at 3M)
    "norm_obs-episodes1000-gamma1": {**HALFCHEETAH_NORM_OBS, **FULL_UNDISCOUNTED_EPISODES},
    # The antisymmetric pair critic, f(a, b) = 1 - f(b, a) by construction, which steadied the comparing variant on
    # Pendulum at 1M (-266.7 +/- 69.8 on 3 seeds against -294.0 +/- 224.3): a consistent ranking of the two orders of a
    # pair, against the swings between evaluations of the `norm_obs` changes (worse on seed 0: between 333 and 2,494
    # from 1.5M on, 2,036 at 3M)
    "norm_obs-symmetric": {**HALFCHEETAH_NORM_OBS, "symmetric": "True"},
    # `norm_obs-episodes1000-gamma1` never turned over and held each evaluation within a narrow band, but climbed
    # slowly; four actors lifted two of three `norm_obs` seeds by keeping the best of four gaits: the two together,
    # for a run that keeps the best of four gaits that do not turn over (worse on seeds 0 and 1: steady, never
    # turning over, but 1,897 and 1,606 at 3M, and about 6,550 s of training for 3M)
    "norm_obs-episodes1000-gamma1-actors4": {**HALFCHEETAH_NORM_OBS, **FULL_UNDISCOUNTED_EPISODES, "n_actors": "4"},
    # The full rollouts cured the turning over but at a third of the exploration policies per env step: the 300-step
    # rollouts instead, ended once the cheetah turns over (a training-only wrapper; the evaluation is unchanged), so
    # that the critic ranks a policy that turns over within its rollout by the steps it kept upright (worse on seed 0:
    # 1,656 at 3M, and its final policy turns over in 38 of 100 re-evaluation episodes, against 5 with `norm_obs`)
    "norm_obs-turnover_end": {**HALFCHEETAH_NORM_OBS, **END_ON_TURNOVER},
    # ARS, the zero-order baseline (4,815 after 12M in the zoo's benchmark), searches a linear policy on
    # standardised observations: the actor 17-6 (tanh of one linear layer, 108 parameters) instead of Table 6's
    # 17-128-128-6 (19,590 parameters), so that the critic ranks policies in a space 180 times smaller, and each probe
    # state's action is the tanh of a linear function of the parameters; the rest as `norm_obs` (3,810, 1,895,
    # 2,522, 261 and 3,431 at 3M on 5 seeds: better than `norm_obs` on seeds 0 and 2, fast gaits that turn over on three)
    "norm_obs-linear": {**HALFCHEETAH_NORM_OBS, **LINEAR_HALFCHEETAH_ACTOR},
    # The linear actor's gaits earn about 4 per step upright, but its final policies turn over in 1 to 100 of 100
    # episodes, most of them before step 300 (median steps 136 to 297), so within the training rollouts, where the
    # discounted start-state return barely feels it (a turned-over cheetah earns about 0 per step, and at gamma 0.99
    # step 250 weighs 0.08). With `norm_obs-turnover_end` ending the episode alone even made turnovers cheaper.
    # So the training episodes end on turning over with a penalty of 3,000, about what the rest of a 1,000-step
    # evaluation earns upright at 4 per step from step 250: weighed 0.05 to 0.08 at steps 250 to 300, it is still
    # larger than the start-state returns of most compared policies differ by, so a policy that turns over loses
    # (3,291, 5,155, 3,480, 4,626 and 3,491 at 3M on 5 seeds, the best HalfCheetah variant; its final policies turn
    # over in 5, 3, 0, 0 and 0 of 100 episodes)
    "norm_obs-linear-turnover_penalty": {**HALFCHEETAH_NORM_OBS, **LINEAR_HALFCHEETAH_ACTOR, **TURNOVER_PENALTY},
    # The penalty alone, on Table 6's 17-128-128-6 actor: whether it, rather than the linear actor, lifts the
    # `norm_obs` seeds whose fast gaits turn over (2,092 and 2,786 at 3M on seeds 0 and 1 against 2,979 and 2,396:
    # -248 on the paired mean; their final policies still turn over in 17 and 14 of 100 episodes)
    "norm_obs-turnover_penalty": {**HALFCHEETAH_NORM_OBS, **TURNOVER_PENALTY},
}


def best_comparing_2m(n_actors: int, seeds: int = 5) -> Spec:
    """
    The best comparing variant at 2M steps (``norm_obs-lin_lr_both``) with ``n_actors`` actors sharing its critic
    (thesis 5.3: returns rise and their spread shrinks with the number of actors; the best actor is evaluated).

    :param n_actors: Number of actors (1: the variant itself)
    :param seeds: Number of seeds
    :return: Its spec
    """
    if n_actors == 1:
        label, params = "cmp_ss_pcac-norm_obs-lin_lr_both-2M", NORM_OBS_LINEAR_ACTOR_AND_CRITIC_LR
    else:
        label = f"cmp_ss_pcac-norm_obs-lin_lr_both-actors{n_actors}-2M"
        params = {**NORM_OBS_LINEAR_ACTOR_AND_CRITIC_LR, "n_actors": str(n_actors)}
    return Spec(PENDULUM, "cmp_ss_pcac", 2_000_000, label=label, params=params, seeds=seeds)


def neuron_embedding(params: dict[str, str], embedding_dim: int) -> dict[str, dict[str, str]]:
    """
    :param params: The run's other hyperparameters
    :param embedding_dim: Number of neuron vectors
    :return: ``params`` with the neuron embedding, for each initialisation of its input neuron vectors
    """
    kwargs = "dict(embedding_dim={}, input_init='{}')"
    return {
        init: {**params, "embedding": "'neuron'", "embedding_kwargs": kwargs.format(embedding_dim, init)}
        for init in INPUT_INITS
    }


# The neuron embedding (Table 5's 512 neuron vectors) on the standardised State PCAC, with both initialisations of
# the input neuron vectors whose probe states thesis 4.5 plots
NORMALIZED_NEURON = neuron_embedding(NORMALIZED, 512)
# The neuron embedding with thesis 4.5's 124-d neuron vectors on a Comparing variant that learns Pendulum here within
# 2M steps on every seed (the 512-d State PCAC runs above had not by then, at four times the cost per step)
COMPARING_NEURON = neuron_embedding(LINEAR_ACTOR_AND_CRITIC_LR, 124)

# State PCAC with each policy embedding at the settings the thesis optimised for it (Table 5, Pendulum: thesis 4.3,
# Figure 8, there 10 runs of 10M steps); here at the 2M steps of the State PCAC target
TABLE5_EMBEDDINGS = {
    "flat": {
        "embedding": "'flat'",
        "embedding_kwargs": "dict()",
        "noise_std": "0.4",
        "random_policy_prob": "0.1",
        "critic_learning_rate": "1e-4",
        "buffer_size": "2000000",
    },
    "neuron": {
        "embedding": "'neuron'",
        "embedding_kwargs": "dict(embedding_dim=512)",
        "noise_std": "0.2",
        "epsilon": "0.1",
        "random_policy_prob": "0.1",
        "critic_learning_rate": "1e-4",
        "buffer_size": "2000000",
    },
    "fingerprint": {"buffer_size": "2000000"},
}

# Candidates for working defaults, on the dev seeds: observation statistics gathered over 10 warm-up episodes of
# fresh networks and frozen inside the algorithm (so every stored policy keeps its meaning), standardised Monte
# Carlo targets (-1062 at 1M on seed 0: no better than Table 1); the same with a tenfold actor learning rate,
# against an actor too slow for a 1M budget (-132 at 150k on seed 0, then swings back to -988 and recovers); and
# that rate decayed linearly to 0 over the budget, against the late swings (-208 +/- 43 at 1M on seeds 0-4, last
# quarter -202 +/- 19; -282 on seed 0 without the decay); and the critic's rate decayed too, since a critic that
# keeps moving at full rate re-ranks the stored policies and drags the actor with it (-244 on seed 0: no better)
INTERNAL_NORMALIZATION = {"normalize_obs": "True", "warmup_episodes": "10", "normalize_targets": "True"}
DEFAULT_CANDIDATES = {
    "norm_warmup": (INTERNAL_NORMALIZATION, 1),
    "norm_warmup-lr1e-3": ({**INTERNAL_NORMALIZATION, "learning_rate": "1e-3"}, 5),
    "norm_warmup-lin_lr1e-3": ({**INTERNAL_NORMALIZATION, "learning_rate": "'lin_1e-3'"}, 5),
    "norm_warmup-lin_lr1e-3-lin_critic_lr": (
        {**INTERNAL_NORMALIZATION, "learning_rate": "'lin_1e-3'", "critic_learning_rate": "'lin_1e-3'"},
        5,
    ),
}


def on_thesis_settings(specs: list[Spec]) -> list[Spec]:
    """
    :param specs: Runs of PCVF keys (others are returned unchanged)
    :return: The same runs over the thesis's settings (``hyperparams/thesis/<key>.yml``) instead of the shipped
        defaults; a plain key's label gets ``-thesis`` (``pcac-thesis``, ``cmp_ss_pcac-thesis-2M``)
    """
    converted = []
    for spec in specs:
        if spec.key not in PCVF_KEYS:
            converted.append(spec)
            continue
        label = spec.label
        if not label:
            label = f"{spec.key}-thesis"
        elif label.startswith(f"{spec.key}-") and label[len(spec.key) + 1 :] in ("2M",):
            label = f"{spec.key}-thesis-{label[len(spec.key) + 1 :]}"
        converted.append(replace(spec, label=label, conf=f"thesis/{spec.key}.yml", first_seed=0))
    return converted


ZOO_PENDULUM_BUDGETS = {"td3": 20_000, "ddpg": 20_000, "sac": 20_000, "ppo": 100_000, "ars": 2_000_000}

# The shipped defaults of every PCVF key and the zoo baselines, on the test seeds
PENDULUM_PCVF = [Spec(PENDULUM, key, 1_000_000, first_seed=TEST_SEED) for key in PCVF_KEYS]
PENDULUM_BEST_2M = [Spec(PENDULUM, key, 2_000_000, label=f"{key}-2M", first_seed=TEST_SEED) for key in PENDULUM_BEST]
HALFCHEETAH_PCVF = [Spec(HALFCHEETAH, key, 3_000_000, seeds=3, first_seed=TEST_SEED) for key in HALFCHEETAH_BEST]

SUITES: dict[str, list[Spec]] = {
    "pendulum-pcvf": PENDULUM_PCVF,
    "pendulum-best": PENDULUM_BEST_2M,
    "pendulum-baselines": [Spec(PENDULUM, key, budget, first_seed=TEST_SEED) for key, budget in ZOO_PENDULUM_BUDGETS.items()],
    "halfcheetah": [
        *HALFCHEETAH_PCVF,
        # As long as the PCVF runs train (wall-clock), evaluated as often as them in env steps
        *(
            Spec(HALFCHEETAH, key, 3_000_000, seeds=3, eval_freq=25_000, match_wall=True, first_seed=TEST_SEED)
            for key in ("td3", "ppo")
        ),
    ],
    # The same runs at the thesis's settings, on the development seeds (the rows of "thesis settings"), with the
    # baselines that were run beside them
    "pendulum-thesis": on_thesis_settings(PENDULUM_PCVF + PENDULUM_BEST_2M),
    "pendulum-baselines-dev": [Spec(PENDULUM, key, budget) for key, budget in ZOO_PENDULUM_BUDGETS.items()],
    "halfcheetah-thesis": [
        *on_thesis_settings(HALFCHEETAH_PCVF),
        *(Spec(HALFCHEETAH, key, 3_000_000, seeds=3, eval_freq=25_000, match_wall=True) for key in ("td3", "ppo")),
    ],
    # n = 50 is the yml's (thesis Table 6): the pendulum-pcvf run; the others on 3 seeds, as the other ablations
    "ablation-nstep": [
        Spec(PENDULUM, "nstep_pcac", 1_000_000, label=f"nstep_pcac-n{n}", params={"n_steps": str(n)}, seeds=3)
        if n != 50
        else Spec(PENDULUM, "nstep_pcac", 1_000_000)
        for n in (25, 50, 100, 200)
    ],
    # On the best comparing variant (State PCAC at the thesis's settings does not learn by 1M here); one and four
    # actors are runs of ablation-comparing-2M; eight on 5 seeds, as a candidate for the Pendulum target
    "ablation-actors": [best_comparing_2m(n, seeds=5 if n in (1, 4, 8) else 3) for n in (1, 2, 4, 8, 16)],
    "defaults-pendulum": [
        *(
            Spec(PENDULUM, "pcac", 1_000_000, label=f"pcac-{name}", params=params, seeds=seeds)
            for name, (params, seeds) in DEFAULT_CANDIDATES.items()
        ),
        # The best Comparing variant of the ablations (VecNormalize's running statistics, linear decay of both
        # learning rates) with the statistics frozen after the warm-up inside the algorithm instead: the choice
        # of how statistics relate to stored policies, measured against the committed VecNormalize runs
        Spec(
            PENDULUM,
            "cmp_ss_pcac",
            1_000_000,
            label="cmp_ss_pcac-norm_warmup-lin_lr_both",
            params={"normalize_obs": "True", "warmup_episodes": "10", **LINEAR_ACTOR_AND_CRITIC_LR},
            seeds=3,
        ),
        Spec(
            PENDULUM,
            "cmp_ss_pcac",
            1_000_000,
            label="cmp_ss_pcac-norm_obs-lin_lr_both",
            params=NORM_OBS_LINEAR_ACTOR_AND_CRITIC_LR,
            seeds=3,
        ),
    ],
    "ablation-pcac": [
        Spec(PENDULUM, "pcac", 1_000_000, seeds=3),
        *(
            Spec(PENDULUM, "pcac", 1_000_000, label=f"pcac-{name}", params=params, seeds=3)
            for name, params in PCAC_CHANGES.items()
        ),
        # The one change that moved State PCAC off its untrained level at 1M, at the 2M steps of the State PCAC target
        Spec(PENDULUM, "pcac", 2_000_000, label="pcac-normalized-2M", params=NORMALIZED),
        Spec(PENDULUM, "pcac", 2_000_000, label="pcac-normalized-lin_lr-2M", params=NORMALIZED_LINEAR_ACTOR_LR),
    ],
    "ablation-comparing": [
        Spec(PENDULUM, "cmp_ss_pcac", 1_000_000, seeds=3),
        *(
            Spec(PENDULUM, "cmp_ss_pcac", 1_000_000, label=f"cmp_ss_pcac-{name}", params=params, seeds=3)
            for name, params in COMPARING_CHANGES.items()
        ),
    ],
    "ablation-comparing-2M": [
        Spec(PENDULUM, "cmp_ss_pcac", 2_000_000, label="cmp_ss_pcac-2M"),
        Spec(PENDULUM, "cmp_ss_pcac", 2_000_000, label="cmp_ss_pcac-lin_lr-2M", params=LINEAR_ACTOR_LR),
        Spec(PENDULUM, "cmp_ss_pcac", 2_000_000, label="cmp_ss_pcac-margin-lin_lr-2M", params=MARGIN_LINEAR_ACTOR_LR),
        Spec(PENDULUM, "cmp_ss_pcac", 2_000_000, label="cmp_ss_pcac-norm_obs-lin_lr-2M", params=NORM_OBS_LINEAR_ACTOR_LR),
        Spec(PENDULUM, "cmp_ss_pcac", 2_000_000, label="cmp_ss_pcac-lin_lr_both-2M", params=LINEAR_ACTOR_AND_CRITIC_LR),
        best_comparing_2m(1),
        Spec(
            PENDULUM,
            "cmp_ss_pcac",
            2_000_000,
            label="cmp_ss_pcac-norm_obs-lin_lr_both-actor64x64-2M",
            params=TWO_LAYER_ACTOR_NORM_OBS_LINEAR_ACTOR_AND_CRITIC_LR,
        ),
        Spec(
            PENDULUM,
            "cmp_ss_pcac",
            2_000_000,
            label="cmp_ss_pcac-norm_obs-lin_lr_both-actor64x64-lr5e-5-2M",
            params=TWO_LAYER_HALF_ACTOR_LR,
        ),
        Spec(
            PENDULUM,
            "cmp_ss_pcac",
            2_000_000,
            label="cmp_ss_pcac-norm_obs-lin_lr_both-gamma1-2M",
            params=UNDISCOUNTED_NORM_OBS_LINEAR_ACTOR_AND_CRITIC_LR,
        ),
        # Four actors, against the single seeds that settle far below the others
        best_comparing_2m(4),
    ],
    "ablation-halfcheetah": [
        Spec(HALFCHEETAH, "cmp_ss_pcac", 3_000_000, seeds=3),
        *(
            Spec(HALFCHEETAH, "cmp_ss_pcac", 3_000_000, label=f"cmp_ss_pcac-{name}", params=params, seeds=3)
            for name, params in HALFCHEETAH_CHANGES.items()
        ),
        # The thesis's best comparing variant on HalfCheetah (chapter 5.2: the State variant, whose critic also sees
        # states; here 1833.2 on 2 seeds at 3M against 1121.6 for the Start State one) with the standardisation that
        # lifted the Start State variant to 2382.2
        Spec(HALFCHEETAH, "cmp_pcac", 3_000_000, seeds=3),
        Spec(HALFCHEETAH, "cmp_pcac", 3_000_000, label="cmp_pcac-norm_obs", params=HALFCHEETAH_NORM_OBS, seeds=3),
    ],
    "ablation-embeddings": [
        Spec(PENDULUM, "pcac", 2_000_000, label=f"pcac-{name}-2M", params=params, seeds=3)
        for name, params in TABLE5_EMBEDDINGS.items()
    ],
    "ablation-probes": [
        Spec(PENDULUM, "cmp_ss_pcac", 1_000_000, seeds=3),
        *(
            Spec(PENDULUM, "cmp_ss_pcac", 1_000_000, label=f"cmp_ss_pcac-{name}", params=params, seeds=3)
            for name, params in PROBE_CHANGES.items()
        ),
        *(
            Spec(PENDULUM, "pcac", 2_000_000, label=f"pcac-normalized-probes{n}-2M", params=params, seeds=3)
            for n, params in NORMALIZED_PROBES.items()
        ),
        *(
            Spec(PENDULUM, "pcac", 2_000_000, label=f"pcac-normalized-neuron-{init}-2M", params=params, seeds=3)
            for init, params in NORMALIZED_NEURON.items()
        ),
        *(
            Spec(PENDULUM, "cmp_ss_pcac", 2_000_000, label=f"cmp_ss_pcac-lin_lr_both-neuron-{init}-2M", params=params, seeds=3)
            for init, params in COMPARING_NEURON.items()
        ),
    ],
}
ABLATIONS = (
    "defaults-pendulum",
    "ablation-nstep",
    "ablation-actors",
    "ablation-pcac",
    "ablation-comparing",
    "ablation-comparing-2M",
    "ablation-probes",
    "ablation-embeddings",
    "ablation-halfcheetah",
)
# Every ablation and candidate changes the thesis's settings, on the development seeds
for _suite in ABLATIONS:
    SUITES[_suite] = on_thesis_settings(SUITES[_suite])


def find_spec(env: str, label: str) -> Optional[Spec]:
    """
    :param env: Environment id
    :param label: Run label
    :return: The spec of that run, or None if no suite has it
    """
    return next((spec for specs in SUITES.values() for spec in specs if spec.env == env and spec.name == label), None)


def suite_budget(env: str, label: str) -> Optional[int]:
    """
    :param env: Environment id
    :param label: Run label
    :return: The suite budget in env steps for that run, or None if no suite has it
    """
    spec = find_spec(env, label)
    return None if spec is None else spec.budget


def suite_of(env: str, label: str) -> Optional[str]:
    """
    :param env: Environment id
    :param label: Run label
    :return: The name of the suite that holds the run, or None
    """
    for suite, specs in SUITES.items():
        if any(spec.env == env and spec.name == label for spec in specs):
            return suite
    return None
