"""The classes' own defaults and the shipped yml agree on what makes them learn."""

import pytest
import yaml
from rl_zoo3.utils import linear_schedule
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.utils import FloatSchedule

from sb3_pcvf import PCAC
from sb3_pcvf.exp_manager import HYPERPARAMS_DIR
from sb3_pcvf.zoo import PCVF_ALGOS

GENERIC_OPTIONS = ("normalize_obs", "warmup_episodes", "normalize_targets")
SCHEDULES = ("learning_rate", "critic_learning_rate")


def shipped(key: str, env_id: str = "Pendulum-v1") -> dict:
    with open(HYPERPARAMS_DIR / f"{key}.yml") as file:
        return yaml.safe_load(file)[env_id]


def as_schedule(value):
    """The zoo's reading of a learning rate in a yml file."""
    if isinstance(value, str) and value.startswith("lin_"):
        return linear_schedule(value[len("lin_") :])
    return FloatSchedule(float(value))


@pytest.mark.parametrize("key", sorted(PCVF_ALGOS))
def test_class_defaults_follow_the_shipped_yml(key):
    model = PCVF_ALGOS[key]("MlpPolicy", "Pendulum-v1", **_value_input(key), seed=0)
    hyperparams = shipped(key)
    for name in GENERIC_OPTIONS:
        # normalize_targets: False where the class does not regress on the stored returns
        assert getattr(model, name) == hyperparams.get(name, False), name
    assert model.n_actors == hyperparams.get("n_actors", 1)
    for name in SCHEDULES:
        expected, actual = as_schedule(hyperparams[name]), FloatSchedule(getattr(model, name))
        for progress_remaining in (1.0, 0.5, 0.0):
            assert actual(progress_remaining) == pytest.approx(expected(progress_remaining)), (name, progress_remaining)


@pytest.mark.parametrize("key", sorted(PCVF_ALGOS))
def test_thesis_set_switches_the_additions_off(key):
    default_actors = PCVF_ALGOS[key]("MlpPolicy", "Pendulum-v1", **_value_input(key), seed=0).n_actors
    with open(HYPERPARAMS_DIR / "thesis" / f"{key}.yml") as file:
        for env_id, hyperparams in yaml.safe_load(file).items():
            assert hyperparams["normalize_obs"] is False and hyperparams["warmup_episodes"] == 0, env_id
            assert not isinstance(hyperparams["learning_rate"], str), env_id
            # The thesis trains one actor (its multi-actor runs are their own experiment)
            assert hyperparams.get("n_actors", default_actors) == 1, env_id


class RecordActorLearningRate(BaseCallback):
    def __init__(self) -> None:
        super().__init__()
        self.rates: list[float] = []

    def _on_step(self) -> bool:
        self.rates.append(self.model.policy.actors[0].optimizer.param_groups[0]["lr"])
        return True


@pytest.mark.parametrize("continued", [False, True])
def test_default_learning_rate_decays_over_the_learn_budget(continued):
    tiny = dict(policy_kwargs=dict(net_arch=dict(pi=[8], vf=[16])), embedding_kwargs=dict(n_probes=4))
    model = PCAC("MlpPolicy", "Pendulum-v1", warmup_episodes=1, critic_steps=1, actor_steps=1, **tiny, seed=0)
    if continued:
        model.learn(1000)
    recorder = RecordActorLearningRate()
    model.learn(2000, callback=recorder, reset_num_timesteps=not continued)
    # Each update sets the rate from SB3's progress: the steps done of all the calls' budget so far
    start, total = (1000, 3000) if continued else (0, 2000)
    updated = recorder.rates[200:]
    assert all(later <= earlier for earlier, later in zip(updated, updated[1:]))
    assert updated[0] == pytest.approx(1e-3 * (1 - (start + 200) / total), rel=1e-6)
    assert updated[-1] == pytest.approx(1e-3 * 200 / total, rel=1e-6)
    # The update after the last episode, with none of the budget left
    assert model.policy.actors[0].optimizer.param_groups[0]["lr"] == pytest.approx(0.0, abs=1e-12)


def _value_input(key: str) -> dict:
    """The value_input a key's yml names, for the general classes."""
    value_input = shipped(key).get("value_input")
    return {} if value_input is None else {"value_input": value_input}
