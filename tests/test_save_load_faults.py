"""Damaged files, files of another class, and a training process killed mid-way."""

import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest
import stable_baselines3.common.base_class as sb3_base_class
import torch as th
from stable_baselines3 import TD3
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.env_util import make_vec_env

from sb3_pcvf import PCAC, PSSVF, PSVF, ComparingPCAC, NStepPCAC

TINY = dict(
    normalize_obs=False, warmup_episodes=0, policy_kwargs=dict(net_arch=dict(pi=[8], vf=[16])), critic_steps=2, actor_steps=2
)
ROOT = Path(__file__).resolve().parent.parent


@pytest.mark.parametrize(
    "saver, loader",
    [(ComparingPCAC, PCAC), (PCAC, ComparingPCAC), (PCAC, NStepPCAC), (PCAC, PSSVF), (NStepPCAC, PSSVF), (NStepPCAC, PSVF)],
)
def test_loading_a_zip_of_another_class_is_a_clear_error(tmp_path, saver, loader):
    saver("MlpPolicy", "Pendulum-v1", **TINY).save(tmp_path / "model")
    with pytest.raises(ValueError, match=f"saved by {saver.__name__}, not by {loader.__name__}"):
        loader.load(tmp_path / "model")


def test_the_general_class_loads_its_presets(tmp_path):
    # PSSVF is Start State PCAC with other defaults: the same model
    model = PSSVF("MlpPolicy", "Pendulum-v1", **TINY, seed=0)
    model.save(tmp_path / "pssvf")
    obs = np.stack([model.observation_space.sample() for _ in range(4)])
    loaded = PCAC.load(tmp_path / "pssvf")
    assert loaded.value_input == "start_state"
    np.testing.assert_array_equal(loaded.predict(obs)[0], model.predict(obs)[0])
    # Saved again, it is a PCAC model
    loaded.save(tmp_path / "pcac")
    with pytest.raises(ValueError, match="saved by PCAC, not by PSSVF"):
        PSSVF.load(tmp_path / "pcac")


def test_loading_an_sb3_zip_is_a_clear_error(tmp_path):
    TD3("MlpPolicy", "Pendulum-v1", policy_kwargs=dict(net_arch=[8])).save(tmp_path / "td3.zip")
    with pytest.raises(ValueError, match="another algorithm \\(policy class TD3Policy\\), not by PCAC"):
        PCAC.load(tmp_path / "td3.zip")


@pytest.mark.parametrize("keep", [0.5, 0.95])
def test_loading_a_truncated_zip_is_a_clear_error(tmp_path, keep):
    PCAC("MlpPolicy", "Pendulum-v1", **TINY).save(tmp_path / "model.zip")
    content = (tmp_path / "model.zip").read_bytes()
    (tmp_path / "cut.zip").write_bytes(content[: int(len(content) * keep)])
    with pytest.raises(ValueError, match="complete model zip"):
        PCAC.load(tmp_path / "cut.zip")


def test_loading_a_truncated_replay_buffer_is_a_clear_error(tmp_path):
    model = PCAC("MlpPolicy", "Pendulum-v1", **TINY, seed=0).learn(200)
    model.save_replay_buffer(tmp_path / "buffer.pkl")
    content = (tmp_path / "buffer.pkl").read_bytes()
    (tmp_path / "cut.pkl").write_bytes(content[: len(content) // 2])
    with pytest.raises(ValueError, match="damaged or incomplete"):
        model.load_replay_buffer(tmp_path / "cut.pkl")
    assert model.replay_buffer.size() == 200


def test_a_failed_save_leaves_the_previous_file(tmp_path, monkeypatch):
    model = PCAC("MlpPolicy", "Pendulum-v1", **TINY, seed=0)
    model.save(tmp_path / "model")
    before = (tmp_path / "model.zip").read_bytes()

    def fail_half_way(save_path, **kwargs):
        Path(save_path).write_bytes(b"PK\x03\x04 half a zip")
        raise OSError("disk full")

    monkeypatch.setattr(sb3_base_class, "save_to_zip_file", fail_half_way)
    model.learn(200)
    with pytest.raises(OSError, match="disk full"):
        model.save(tmp_path / "model")
    assert (tmp_path / "model.zip").read_bytes() == before
    assert sorted(path.name for path in tmp_path.iterdir()) == ["model.zip"]


TRAIN_SCRIPT = textwrap.dedent(
    """
    import sys
    from stable_baselines3.common.callbacks import CheckpointCallback
    from sb3_pcvf import PCAC

    folder = sys.argv[1]
    model = PCAC("MlpPolicy", "Pendulum-v1", normalize_obs=False, warmup_episodes=0,
                 policy_kwargs=dict(net_arch=dict(pi=[8], vf=[16])), critic_steps=2, actor_steps=2, seed=0)
    checkpoint = CheckpointCallback(200, folder, name_prefix="pcac", save_replay_buffer=True)
    model.learn(10**7, callback=checkpoint)
    """
)


class StopAt(BaseCallback):
    """Stops training once ``num_timesteps`` reaches ``stop_at``."""

    def __init__(self, stop_at: int) -> None:
        super().__init__()
        self.stop_at = stop_at

    def _on_step(self) -> bool:
        return self.num_timesteps < self.stop_at


def checkpoint_steps(folder: Path) -> list[int]:
    """:return: Steps of the checkpoints whose model and replay buffer were both written"""
    models = {int(path.stem.split("_")[-2]) for path in folder.glob("pcac_*_steps.zip")}
    buffers = {int(path.stem.split("_")[-2]) for path in folder.glob("pcac_replay_buffer_*_steps.pkl")}
    return sorted(models & buffers)


def test_a_killed_run_resumes_from_its_last_checkpoint(tmp_path):
    script = tmp_path / "train.py"
    script.write_text(TRAIN_SCRIPT)
    folder = tmp_path / "checkpoints"
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    process = subprocess.Popen([sys.executable, str(script), str(folder)], env=env, stderr=subprocess.PIPE)
    deadline = time.monotonic() + 120
    while len(checkpoint_steps(folder)) < 3 and time.monotonic() < deadline and process.poll() is None:
        time.sleep(0.05)
    # Killed at once, whatever it is doing: possibly in the middle of writing the next checkpoint
    process.send_signal(signal.SIGKILL)
    _, stderr = process.communicate(timeout=30)
    assert process.returncode == -signal.SIGKILL, stderr.decode()[-2000:]
    steps = checkpoint_steps(folder)[-1]
    assert steps >= 600

    resumed = PCAC.load(folder / f"pcac_{steps}_steps.zip", env=make_vec_env("Pendulum-v1"))
    resumed.load_replay_buffer(folder / f"pcac_replay_buffer_{steps}_steps.pkl")
    assert resumed.num_timesteps == steps
    # What the killed process held at that step: the same seed stopped there holds the same buffer and weights
    uninterrupted = PCAC("MlpPolicy", "Pendulum-v1", **TINY, seed=0).learn(10**7, callback=StopAt(steps))
    buffer, expected = resumed.replay_buffer, uninterrupted.replay_buffer
    assert buffer.size() == expected.size() == steps and buffer.n_policies == expected.n_policies == steps // 200
    for name in expected.fields:
        np.testing.assert_array_equal(buffer.data[name][:steps], expected.data[name][:steps])
    np.testing.assert_array_equal(buffer.bank.get(buffer.policy_ids[:steps]), expected.bank.get(expected.policy_ids[:steps]))
    for key, value in uninterrupted.policy.state_dict().items():
        th.testing.assert_close(resumed.policy.state_dict()[key], value, rtol=0.0, atol=0.0)
    # and training goes on from there
    resumed.learn(400, reset_num_timesteps=False)
    assert resumed.num_timesteps == steps + 400 and resumed.replay_buffer.size() == steps + 400


def test_the_old_module_paths_of_the_bootstrapped_base_still_resolve():
    # Zips saved earlier name the policy class by its old module
    import importlib
    import pickle

    import sb3_pcvf.pcac as pcac

    for name, attribute in (("bootstrapped", "BootstrappedPCAC"), ("policies", "BootstrappedPolicy")):
        module = f"sb3_pcvf.pbvf.{name}"
        sys.modules.pop(module, None)
        with pytest.warns(DeprecationWarning, match=f"import {attribute} from sb3_pcvf.pcac"):
            importlib.import_module(module)
        stream = f"c{module}\n{attribute}\n.".encode()  # a protocol-0 reference to the class
        assert pickle.loads(stream) is getattr(pcac, attribute)
