"""
Checkpoints of a benchmark run, so that a run stopped mid-way (a session that ends, Ctrl-C) resumes
where it was instead of training again from step 0.

A checkpoint folder holds ``checkpoint-<env steps>/`` subfolders laid out as rl-zoo3's
``--trained-agent`` expects them, which is how a run resumes (:mod:`benchmarks.zoo_train`):

- ``model.zip`` (``model.save``: weights, optimisers, step count, so schedules continue);
- ``replay_buffer.pkl`` (``model.save_replay_buffer``, for models with a replay buffer);
- ``<env id>/vecnormalize.pkl`` (the training env's normalisation statistics, when normalised);
- ``random_state.pkl`` (the Python, NumPy and torch generators).

``checkpoint.json`` names the latest complete one with the training time it had reached; it is
replaced atomically after the subfolder is written, so a process stopped while saving leaves the
previous checkpoint in force. A resumed run is not bit-identical to an uninterrupted one: its envs
start new episodes (the one in progress is lost).
"""

import json
import os
import random
import shutil
from dataclasses import dataclass
from pathlib import Path
from typing import Optional

import numpy as np
import torch as th
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.save_util import load_from_pkl, save_to_pkl

POINTER = "checkpoint.json"
MODEL = "model.zip"
REPLAY_BUFFER = "replay_buffer.pkl"
RANDOM_STATE = "random_state.pkl"
# Least training seconds between two checkpoints of a run, unless told otherwise
CHECKPOINT_INTERVAL_S = 600.0


@dataclass(frozen=True)
class Checkpoint:
    """
    :param folder: The checkpoint's own folder (``checkpoint-<env steps>``)
    :param env_steps: Env steps the model had taken
    :param wall_s: Training wall-clock seconds reached (evaluations excluded)
    :param cpu_s: Training CPU seconds reached (evaluations excluded)
    """

    folder: Path
    env_steps: int
    wall_s: float
    cpu_s: float

    @property
    def model_path(self) -> Path:
        """:return: The saved model, the zoo's ``--trained-agent``"""
        return self.folder / MODEL

    def restore_random_state(self) -> None:
        """Set the Python, NumPy and torch generators to their state when the checkpoint was written."""
        state = load_from_pkl(self.folder / RANDOM_STATE)
        random.setstate(state["python"])
        np.random.set_state(state["numpy"])
        th.set_rng_state(state["torch"])


def save_checkpoint(root: Path, model: BaseAlgorithm, env_id: str, wall_s: float, cpu_s: float) -> Checkpoint:
    """
    Write a checkpoint of ``model`` under ``root`` and make it the latest; older ones are removed.

    :param root: Checkpoint folder of the run
    :param model: The model being trained
    :param env_id: Env id (the zoo looks for ``<env id>/vecnormalize.pkl`` beside the model)
    :param wall_s: Training wall-clock seconds so far
    :param cpu_s: Training CPU seconds so far
    :return: The checkpoint written
    """
    checkpoint = Checkpoint(root / f"checkpoint-{model.num_timesteps}", model.num_timesteps, wall_s, cpu_s)
    shutil.rmtree(checkpoint.folder, ignore_errors=True)
    checkpoint.folder.mkdir(parents=True)
    model.save(checkpoint.model_path)
    if getattr(model, "replay_buffer", None) is not None:
        model.save_replay_buffer(checkpoint.folder / REPLAY_BUFFER)  # type: ignore[attr-defined]
    vec_normalize = model.get_vec_normalize_env()
    if vec_normalize is not None:
        (checkpoint.folder / env_id).mkdir()
        vec_normalize.save(str(checkpoint.folder / env_id / "vecnormalize.pkl"))
    random_state = {"python": random.getstate(), "numpy": np.random.get_state(), "torch": th.get_rng_state()}
    save_to_pkl(checkpoint.folder / RANDOM_STATE, random_state)
    pointer = dict(folder=checkpoint.folder.name, env_steps=checkpoint.env_steps, wall_s=wall_s, cpu_s=cpu_s)
    tmp = root / f".{POINTER}.tmp"
    tmp.write_text(json.dumps(pointer))
    os.replace(tmp, root / POINTER)
    for old in root.glob("checkpoint-*"):
        if old != checkpoint.folder:
            shutil.rmtree(old, ignore_errors=True)
    return checkpoint


def latest_checkpoint(root: Path) -> Optional[Checkpoint]:
    """
    :param root: Checkpoint folder of a run
    :return: Its latest complete checkpoint, or None when there is none
    """
    pointer = root / POINTER
    if not pointer.exists():
        return None
    fields = json.loads(pointer.read_text())
    checkpoint = Checkpoint(root / fields["folder"], int(fields["env_steps"]), float(fields["wall_s"]), float(fields["cpu_s"]))
    return checkpoint if checkpoint.model_path.exists() else None
