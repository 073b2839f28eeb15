"""Named presets: a general class with one option fixed, in step with the general class."""

import inspect

import numpy as np
import pytest

from sb3_pcvf import PCAC, ComparingPCAC, ComparingStartStatePCAC, StartStatePCAC, StateActionPCAC

TINY = dict(
    normalize_obs=False,
    warmup_episodes=0,
    policy_kwargs=dict(net_arch=dict(pi=[4], vf=[8])),
    embedding_kwargs=dict(n_probes=2),
    critic_steps=1,
    actor_steps=1,
)
# preset, general class, fixed value_input, the defaults it changes
PRESETS = [
    (StartStatePCAC, PCAC, "start_state", {"buffer_size": 1000}),
    (StateActionPCAC, PCAC, "state_action", {}),
    (ComparingStartStatePCAC, ComparingPCAC, "start_state", {"buffer_size": 1000}),
]


@pytest.mark.parametrize("preset, general, fixed, changed", PRESETS)
def test_presets_take_every_option_of_their_class(preset, general, fixed, changed):
    preset_params = inspect.signature(preset.__init__).parameters
    general_params = inspect.signature(general.__init__).parameters
    assert list(preset_params) == list(general_params)
    for name, param in general_params.items():
        expected = {"value_input": fixed, **changed}.get(name, param.default)
        assert preset_params[name].default == expected, name
    assert all(f":param {name}:" in preset.__doc__ for name in preset_params if name != "self")


@pytest.mark.parametrize("preset, general, fixed, changed", PRESETS)
def test_a_preset_is_its_general_class_with_the_option_fixed(tmp_path, preset, general, fixed, changed):
    model = preset("MlpPolicy", "Pendulum-v1", **TINY, seed=0).learn(200)
    assert model.value_input == fixed and model.buffer_size == changed.get("buffer_size", 200_000)
    reference = general("MlpPolicy", "Pendulum-v1", value_input=fixed, buffer_size=model.buffer_size, **TINY, seed=0).learn(
        200
    )
    np.testing.assert_array_equal(model.actor.params.detach().numpy(), reference.actor.params.detach().numpy())
    model.save(tmp_path / "preset")
    assert general.load(tmp_path / "preset").value_input == fixed
    with pytest.raises(ValueError, match=f"{preset.__name__} fixes value_input='{fixed}'"):
        preset("MlpPolicy", "Pendulum-v1", value_input="state" if fixed != "state" else "start_state")
