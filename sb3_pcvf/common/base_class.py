"""Base class of policy-conditioned algorithms: exploration in parameter space, rollouts, bookkeeping."""

import dataclasses
import io
import pathlib
import pickle
import sys
import time
import warnings
import zipfile
from collections import deque
from collections.abc import Iterable
from copy import deepcopy
from typing import Any, NamedTuple, Optional, TypeVar, Union

import gymnasium as gym
import numpy as np
import psutil
import torch as th
from gymnasium import spaces
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.evaluation import evaluate_policy
from stable_baselines3.common.monitor import Monitor
from stable_baselines3.common.save_util import load_from_pkl, save_to_pkl
from stable_baselines3.common.type_aliases import GymEnv, MaybeCallback, Schedule, TrainFreq, TrainFrequencyUnit
from stable_baselines3.common.utils import FloatSchedule, safe_mean, update_learning_rate
from stable_baselines3.common.vec_env import DummyVecEnv, VecEnv, VecNormalize

from sb3_pcvf.common.buffers import FieldSpec, PolicyReplayBuffer
from sb3_pcvf.common.cpu import configure_cpu_for_training
from sb3_pcvf.common.exploration import NoiseStd, ParameterExplorer, check_exploration_options
from sb3_pcvf.common.policies import FlatActor, PCVFPolicy
from sb3_pcvf.common.save_util import atomic_write, check_saved_class
from sb3_pcvf.common.validation import as_train_freq, check_choice, check_non_negative, check_positive

SelfBasePCVF = TypeVar("SelfBasePCVF", bound="BasePCVF")

REPLAY_SAMPLINGS = ("uniform", "recency")
# Options added after models were first saved, with the value that reproduces the older behaviour
OPTIONS_ADDED_SINCE = {
    "normalize_obs": False,
    "warmup_episodes": 0,
    "_warmup_episodes_done": 0,
    "train_freq": TrainFreq(1, TrainFrequencyUnit.EPISODE),
    "_collected_since_training": 0,
}


def options_of_older_save(data: dict[str, Any]) -> dict[str, Any]:
    """
    :param data: The attributes of a saved model
    :return: The options that rebuild it as it was trained, where it was saved before they existed: those of
        ``OPTIONS_ADDED_SINCE`` it lacks, and for a neuron embedding saved by 0.1.0 (no ``normalize_obs``), no
        translation after the output layer (``output_translation=False``) unless its ``embedding_kwargs`` say
    """
    options = {name: value for name, value in OPTIONS_ADDED_SINCE.items() if name not in data}
    if "normalize_obs" not in data and data.get("embedding") == "neuron":
        options["embedding_kwargs"] = {"output_translation": False, **(data.get("embedding_kwargs") or {})}
    return options


class Rollout(NamedTuple):
    """Everything one exploration policy produced before it was replaced."""

    obs: np.ndarray  # (T, obs_dim): observations the policy acted on
    actions: np.ndarray  # (T, action_dim): its actions, in [-1, 1]
    rewards: np.ndarray  # (T,)
    final_obs: np.ndarray  # (obs_dim,): observation after the last action
    terminated: bool  # the env reached a true terminal state (no bootstrapping past it)
    episode_end: bool  # the env episode ended (terminal or time limit), not only this policy's turn
    params: np.ndarray  # (P,): the exploration policy
    actor_index: Optional[int]  # which actor it was made from (None: a freshly initialised network)


class _EnvRollout:
    """
    The exploration policy an env is running, what it has produced so far, and the episode it belongs to.

    :param params: The exploration policy
    :param actor_index: The actor it was made from (None: a freshly initialised network)
    :param episode_actor: The actor the env's episode explores around (every policy of one episode is
        made from it)
    :param episode_return: Return of the episode before this policy took over
    :param episode_fresh: Whether a freshly initialised network acted earlier in the episode
    """

    def __init__(
        self,
        params: np.ndarray,
        actor_index: Optional[int],
        episode_actor: int,
        episode_return: float = 0.0,
        episode_fresh: bool = False,
    ) -> None:
        self.params = params
        self.actor_index = actor_index
        self.episode_actor = episode_actor
        self.episode_return = episode_return
        self.episode_fresh = episode_fresh or actor_index is None
        self.obs: list[np.ndarray] = []
        self.actions: list[np.ndarray] = []
        self.rewards: list[float] = []


class BasePCVF(BaseAlgorithm):
    """
    The loop shared by policy-conditioned algorithms (thesis Algorithm 1 and its variants). Each env of
    the VecEnv runs its own exploration policy, made by parameter noise from an actor chosen uniformly
    for each episode. When a policy's turn ends (its episode ends, or after ``_segment_length()`` steps
    for N-step variants), its :class:`Rollout` goes to ``_store_rollout`` (targets, replay buffer) and
    training phases follow (``train``: ``critic_steps`` and ``actor_steps`` gradient steps), one for every
    ``train_freq`` env steps (or rollouts) stored since the last phase, then the env gets a new
    exploration policy.

    Every stored rollout is exactly one env episode, or one segment of one episode. ``learn`` cannot
    know whether the env was used between two calls (``evaluate_policy`` on the training env, say),
    so each call resets the env and drops the rollouts left unfinished by the previous call: at most
    one partial episode per env and per call is lost. A step on which a callback stops training is
    still recorded, and a rollout it ends is stored, without the training phase that would follow.

    Callbacks are called as by SB3's off-policy algorithms: ``on_training_start``, then
    ``on_rollout_start`` / ``on_rollout_end`` around each collection between two training phases,
    ``on_step`` after every env step (``self.locals`` holds ``new_obs``, ``rewards``, ``dones``,
    ``infos`` and ``actions``), ``on_training_end``.

    Subclasses define ``_buffer_fields``, ``_store_rollout`` and ``train``.

    ``learn`` applies two process-wide settings that each halve the time of a critic step on CPU:
    denormal floats are flushed to zero and glibc's malloc keeps freed memory
    (:func:`~sb3_pcvf.common.cpu.configure_cpu_for_training`).

    With several actors, ``predict`` uses the active actor: by default the one whose last
    ``actor_window`` exploration episodes made from it (episodes in which a fresh network acted, which
    say nothing of it, left out) earned the highest mean return; ``select_actor`` pins one and ``evaluate_actors`` evaluates them all.

    :param policy: The policy model (``"MlpPolicy"`` or a class)
    :param env: The environment (``Box`` observations and actions)
    :param learning_rate: Actor learning rate (float or schedule)
    :param critic_learning_rate: Critic learning rate, embedding included (float or schedule)
    :param buffer_size: Maximum number of replay rows
    :param batch_size: Minibatch size of every gradient step
    :param critic_steps: Critic gradient steps per training phase
    :param actor_steps: Actor gradient steps per training phase
    :param train_freq: How often a training phase runs, as in SB3's off-policy algorithms: every
        ``train_freq`` env steps (an ``int``, or ``(n, "step")``), or every ``n`` finished rollouts
        (``(n, "episode")``: episodes, or segments for N-step variants). Phases run when rollouts finish,
        as many as the steps (or rollouts) stored since the last one hold; the rollout that ends the
        warm-up counts, the earlier warm-up ones do not
    :param gamma: Discount factor
    :param noise_std: Standard deviation of the parameter noise of exploration policies, or a range
        ``(low, high)`` to draw it from log-uniformly for each exploration policy
    :param epsilon: Probability of exploring with the unperturbed actor
    :param random_policy_prob: Probability of exploring with a freshly initialised network
    :param n_actors: Number of actors sharing the critic (thesis 5.3)
    :param normalize_obs: Standardise the observations the policies see, with statistics of the
        warm-up episodes frozen from then on (see :class:`~sb3_pcvf.common.normalization.ObservationNormalizer`)
    :param warmup_episodes: Episodes of freshly initialised networks collected before the first
        update (at least 1 with ``normalize_obs``)
    :param replay_sampling: ``"uniform"`` over rows, or ``"recency"``: policies weighted by
        ``(1 / age) ** recency_exponent``, rows uniform within a policy
    :param recency_exponent: Exponent of recency-weighted sampling
    :param policy_kwargs: Extra arguments of the policy (``net_arch``, ``optimizer_class``, ...)
    :param stats_window_size: Episodes averaged for the rollout logs
    :param tensorboard_log: Tensorboard log folder
    :param verbose: 0 none, 1 training information, 2 debug
    :param seed: Seed of the pseudo random generators
    :param device: Torch device
    :param _init_setup_model: Whether to build the networks at creation
    """

    policy: PCVFPolicy
    replay_buffer: PolicyReplayBuffer
    actor_window = 10

    def __init__(
        self,
        policy: Union[str, type[PCVFPolicy]],
        env: Union[GymEnv, str],
        learning_rate: Union[float, Schedule],
        critic_learning_rate: Union[float, Schedule],
        buffer_size: int,
        batch_size: int,
        critic_steps: int,
        actor_steps: int,
        gamma: float,
        noise_std: NoiseStd,
        epsilon: float,
        random_policy_prob: float,
        n_actors: int = 1,
        train_freq: Union[int, tuple[int, str]] = (1, "episode"),
        normalize_obs: bool = False,
        warmup_episodes: int = 0,
        replay_sampling: str = "uniform",
        recency_exponent: float = 1.1,
        policy_kwargs: Optional[dict[str, Any]] = None,
        stats_window_size: int = 100,
        tensorboard_log: Optional[str] = None,
        verbose: int = 0,
        seed: Optional[int] = None,
        device: Union[th.device, str] = "auto",
        _init_setup_model: bool = True,
    ) -> None:
        for name, value in dict(
            buffer_size=buffer_size, batch_size=batch_size, n_actors=n_actors, recency_exponent=recency_exponent
        ).items():
            check_positive(name, value)
        if normalize_obs and warmup_episodes < 1:
            raise ValueError(
                f"normalize_obs needs warmup_episodes >= 1 (its statistics come from the warm-up), got {warmup_episodes!r}"
            )
        for name, value in dict(critic_steps=critic_steps, actor_steps=actor_steps, warmup_episodes=warmup_episodes).items():
            check_non_negative(name, value)
        if not 0.0 <= gamma <= 1.0:
            raise ValueError(f"gamma must be in [0, 1], got {gamma!r}")
        check_choice("replay_sampling", replay_sampling, REPLAY_SAMPLINGS)
        check_exploration_options(noise_std, epsilon, random_policy_prob)
        super().__init__(
            policy,
            env,
            learning_rate=learning_rate,
            policy_kwargs=policy_kwargs,
            stats_window_size=stats_window_size,
            tensorboard_log=tensorboard_log,
            verbose=verbose,
            device=device,
            support_multi_env=True,
            seed=seed,
        )
        self.critic_learning_rate = critic_learning_rate
        self.buffer_size = buffer_size
        self.batch_size = batch_size
        self.critic_steps = critic_steps
        self.actor_steps = actor_steps
        self.train_freq = as_train_freq(train_freq)
        # Env steps (or rollouts) stored since the last training phase, in train_freq's unit
        self._collected_since_training = 0
        self.gamma = gamma
        self.noise_std = noise_std
        self.epsilon = epsilon
        self.random_policy_prob = random_policy_prob
        self.n_actors = n_actors
        self.normalize_obs = normalize_obs
        self.warmup_episodes = warmup_episodes
        self._warmup_episodes_done = 0
        self.replay_sampling = replay_sampling
        self.recency_exponent = recency_exponent
        self.pinned_actor: Optional[int] = None
        # Saved with the model, so that load() can tell a zip of another class
        self._algorithm_name = type(self).__name__
        self._actor_returns = [deque(maxlen=self.actor_window) for _ in range(n_actors)]
        self._env_rollouts: Optional[list[_EnvRollout]] = None
        self._rollout_layers: Optional[list[tuple[np.ndarray, np.ndarray]]] = None
        if _init_setup_model:
            self._setup_model()

    @staticmethod
    def _wrap_env(env: GymEnv, verbose: int = 0, monitor_wrapper: bool = True) -> VecEnv:
        env = BaseAlgorithm._wrap_env(env, verbose, monitor_wrapper)
        if not isinstance(env.action_space, spaces.Box):
            raise ValueError(f"The action space must be a continuous gymnasium.spaces.Box, got {env.action_space}")
        if not (np.all(np.isfinite(env.action_space.low)) and np.all(np.isfinite(env.action_space.high))):
            raise ValueError(
                f"The action space must be bounded (finite low and high), got {env.action_space}: actions are "
                "rescaled from [-1, 1] to the bounds; clip or rescale an unbounded action space with a wrapper"
            )
        if not isinstance(env.observation_space, spaces.Box) or len(env.observation_space.shape) != 1:
            raise ValueError(
                f"The observation space must be a flat (1-D) gymnasium.spaces.Box, got {env.observation_space}; "
                "dict, image and discrete observations are not supported"
            )
        return env

    def _policy_options(self) -> dict[str, Any]:
        """:return: Arguments of the policy that the algorithm sets (besides ``policy_kwargs``)"""
        return {}

    def _buffer_fields(self) -> FieldSpec:
        """:return: The replay buffer's fields: name -> (shape of a row, dtype)"""
        raise NotImplementedError

    def _segment_length(self) -> Optional[int]:
        """:return: Steps after which an exploration policy hands over within an episode (None: at episode end)"""
        return None

    def _rows_per_rollout(self) -> Optional[int]:
        """
        :return: Replay rows that a rollout run to its full length adds (by default one per step: the
            segment length, or the env's time limit), None if unknown
        """
        segment_length = self._segment_length()
        if segment_length is not None:
            return segment_length
        if self.env is None:
            return None
        return getattr(self.env.get_attr("spec")[0], "max_episode_steps", None)

    def estimate_buffer_nbytes(self) -> int:
        """
        Memory of the replay buffer once full: its rows plus one parameter vector per policy. Rollouts
        are assumed to run their full length (see ``_rows_per_rollout``); episodes that end earlier
        store more policies. With an unknown length, every row is assumed to have its own policy.

        :return: Estimated bytes
        """
        buffer = self.replay_buffer
        row_bytes = sum(int(np.prod(shape)) * dtype.itemsize for shape, dtype in buffer.fields.values())
        row_bytes += np.dtype(np.int64).itemsize  # the row's policy id
        rows_per_rollout = self._rows_per_rollout() or 1
        n_policies = -(-self.buffer_size // rows_per_rollout)
        # A parameter vector (float32) plus its reference count and birth number (int64 each)
        policy_bytes = 4 * self.functional_policy.n_params + 16
        return self.buffer_size * row_bytes + n_policies * policy_bytes

    def _warn_if_buffer_exceeds_memory(self) -> None:
        """Warn when the full replay buffer would not fit in the memory available now."""
        needed = self.estimate_buffer_nbytes()
        available = psutil.virtual_memory().available
        if needed > available:
            warnings.warn(
                f"The replay buffer of {type(self).__name__} (buffer_size={self.buffer_size}) needs about "
                f"{needed / 1e9:.2f} GB when full (rows plus policies of {self.functional_policy.n_params} "
                f"parameters), more than the {available / 1e9:.2f} GB of memory available now: lower buffer_size",
                stacklevel=3,
            )

    def _store_rollout(self, rollout: Rollout) -> None:
        """
        Turn a finished rollout into replay rows.

        :param rollout: What one exploration policy produced
        """
        raise NotImplementedError

    def train(self) -> None:
        """Critic and actor gradient steps, after each finished exploration policy."""
        raise NotImplementedError

    def _setup_model(self) -> None:
        # load() sets its keyword arguments as given (rl-zoo3 passes the yml's train_freq as a tuple)
        self.train_freq = as_train_freq(self.train_freq)
        self._setup_lr_schedule()
        self.critic_lr_schedule = FloatSchedule(self.critic_learning_rate)
        self.set_random_seed(self.seed)
        self.policy = self.policy_class(
            self.observation_space,
            self.action_space,
            self.lr_schedule,
            critic_learning_rate=self.critic_lr_schedule(1.0),
            n_actors=self.n_actors,
            normalize_obs=self.normalize_obs,
            **self._policy_options(),
            **self.policy_kwargs,
        ).to(self.device)
        self.functional_policy = self.policy.functional_policy
        self.explorer = ParameterExplorer(self.functional_policy, self.noise_std, self.epsilon, self.random_policy_prob)
        self.replay_buffer = PolicyReplayBuffer(
            self.buffer_size,
            self._buffer_fields(),
            self.functional_policy.n_params,
            device=self.device,
            recency_exponent=self.recency_exponent if self.replay_sampling == "recency" else None,
        )
        if self.env is not None:
            self._warn_if_buffer_exceeds_memory()
        low, high = self.action_space.low, self.action_space.high  # type: ignore[attr-defined]
        self._action_low = low.astype(np.float32)
        self._action_half_range = ((high - low) / 2.0).astype(np.float32)

    @property
    def actor(self) -> FlatActor:
        """The active actor (the one ``predict`` uses)."""
        return self.policy.actor

    @property
    def actors(self) -> th.nn.ModuleList:
        """All actors."""
        return self.policy.actors

    @property
    def critic(self) -> th.nn.Module:
        """The critic, policy embedding included."""
        return self.policy.critic

    def select_actor(self, index: Optional[int]) -> None:
        """
        Pin the actor that ``predict`` uses, or return to the automatic choice.

        :param index: Actor index in ``[0, n_actors)``, or None for the automatic choice (best mean
            return over each actor's last ``actor_window`` exploration rollouts)
        """
        if index is not None and not 0 <= index < self.n_actors:
            raise ValueError(f"index must be in [0, {self.n_actors}) or None, got {index!r}")
        self.pinned_actor = index
        if index is not None:
            self.policy.active_actor.fill_(index)

    def evaluate_actors(
        self, env: Optional[GymEnv] = None, n_eval_episodes: int = 10, select_best: bool = True
    ) -> list[tuple[float, float]]:
        """
        Evaluate every actor deterministically with SB3's ``evaluate_policy``.

        :param env: Evaluation env (default: a new env made from the training env's spec, so that
            the training env's episodes are left alone; under ``VecNormalize`` it uses the training
            env's observation statistics)
        :param n_eval_episodes: Episodes per actor
        :param select_best: Pin the actor with the best mean return
        :return: (mean, std) of the episode return of each actor
        """
        eval_env = self.make_eval_env() if env is None else env
        previous = int(self.policy.active_actor)
        results = []
        for index in range(self.n_actors):
            self.policy.active_actor.fill_(index)
            mean, std = evaluate_policy(self, eval_env, n_eval_episodes=n_eval_episodes)  # type: ignore[arg-type]
            results.append((float(mean), float(std)))
        self.policy.active_actor.fill_(previous)
        if select_best:
            self.select_actor(int(np.argmax([mean for mean, _ in results])))
        return results

    def make_eval_env(self) -> VecEnv:
        """
        :return: A new single env made from the training env's gymnasium spec (same id and options,
            time limit included, and the wrappers that gymnasium can recreate), monitored; wrapped in a
            frozen ``VecNormalize`` with the training statistics when the training env is normalised
        """
        if self.env is None:
            raise ValueError("This model has no env: pass the evaluation env explicitly")
        spec = self.env.get_attr("spec")[0]
        if spec is None:
            raise ValueError(
                "The training env was not made from a registered gymnasium id, so no evaluation env can be "
                "made from its spec: pass the evaluation env explicitly"
            )
        # Wrappers that record no constructor arguments (SB3's Monitor among them) cannot be recreated
        wrappers = tuple(wrapper for wrapper in spec.additional_wrappers if wrapper.kwargs is not None)
        spec = dataclasses.replace(spec, additional_wrappers=wrappers)
        eval_env: VecEnv = DummyVecEnv([lambda: Monitor(gym.make(spec))])
        train_normalize = self.get_vec_normalize_env()
        if train_normalize is not None:
            eval_env = VecNormalize(
                eval_env,
                training=False,
                norm_obs=train_normalize.norm_obs,
                norm_reward=False,
                clip_obs=train_normalize.clip_obs,
                epsilon=train_normalize.epsilon,
            )
            eval_env.obs_rms = deepcopy(train_normalize.obs_rms)
        return eval_env

    def _excluded_save_params(self) -> list[str]:
        return [
            *super()._excluded_save_params(),
            "replay_buffer",
            "functional_policy",
            "explorer",
            "_env_rollouts",
            "_rollout_layers",
            "_action_low",
            "_action_half_range",
        ]

    def _get_torch_save_params(self) -> tuple[list[str], list[str]]:
        actor_optimizers = [f"policy.actors.{index}.optimizer" for index in range(self.n_actors)]
        return ["policy", "policy.critic.optimizer", *actor_optimizers], []

    def save(
        self,
        path: Union[str, pathlib.Path, io.BufferedIOBase],
        exclude: Optional[Iterable[str]] = None,
        include: Optional[Iterable[str]] = None,
    ) -> None:
        """
        Save the model as a zip file, as SB3 does. A file path is written atomically: a process killed
        while saving leaves the previous file (or none), never a truncated one.

        :param path: Destination (``.zip`` is appended when the path has no suffix)
        :param exclude: Attributes not to save, besides the default ones
        :param include: Attributes to save that are excluded by default
        """
        if isinstance(path, io.BufferedIOBase):
            super().save(path, exclude, include)
            return
        with atomic_write(path, "zip") as tmp_path:
            super().save(tmp_path, exclude, include)

    @classmethod
    def _loadable_class_names(cls) -> set[str]:
        """
        :return: Names of the classes whose models this class loads: itself, and the presets derived from
            it that keep its policy (only defaults or a fixed option differ, as PSSVF from PCAC)
        """
        names = {cls.__name__}
        pending = list(cls.__subclasses__())
        while pending:
            subclass = pending.pop()
            pending.extend(subclass.__subclasses__())
            if subclass.policy_aliases == cls.policy_aliases:
                names.add(subclass.__name__)
        return names

    @classmethod
    def load(  # type: ignore[override]
        cls: type[SelfBasePCVF],
        path: Union[str, pathlib.Path, io.BufferedIOBase],
        env: Optional[GymEnv] = None,
        device: Union[th.device, str] = "auto",
        custom_objects: Optional[dict[str, Any]] = None,
        print_system_info: bool = False,
        force_reset: bool = True,
        **kwargs: Any,
    ) -> SelfBasePCVF:
        """
        Load a model saved by ``save``, as SB3's ``load`` does. A file that is not a complete model zip,
        or a model saved by another algorithm class, raises a ``ValueError`` that says so.

        :param path: The saved model
        :param env: The env to continue training in (None: inference only)
        :param device: Torch device
        :param custom_objects: Objects to replace when loading (see SB3's ``load``)
        :param print_system_info: Print the system info of the save and of this machine
        :param force_reset: Reset the env before the next training
        :param kwargs: Attributes to change on the loaded model
        :return: The loaded model
        """
        data = check_saved_class(path, cls, cls._loadable_class_names())
        if data is not None:
            for name, value in options_of_older_save(data).items():
                kwargs.setdefault(name, value)
        try:
            model = super().load(path, env, device, custom_objects, print_system_info, force_reset, **kwargs)
        except (zipfile.BadZipFile, EOFError, pickle.UnpicklingError, RuntimeError) as error:
            raise ValueError(f"Cannot load {path} as {cls.__name__}: the file is damaged or incomplete ({error})") from error
        # A preset's model loaded by its general class is saved again as one of that class
        model._algorithm_name = cls.__name__
        return model

    def save_replay_buffer(self, path: Union[str, pathlib.Path, io.BufferedIOBase]) -> None:
        """
        Save the replay buffer, with its policy bank, as a pickle file; a file path is written atomically.

        :param path: Destination (folders are created as needed; ``.pkl`` is appended when the path has no suffix)
        """
        if isinstance(path, io.BufferedIOBase):
            save_to_pkl(path, self.replay_buffer, self.verbose)
            return
        with atomic_write(path, "pkl") as tmp_path:
            save_to_pkl(tmp_path, self.replay_buffer, self.verbose)

    def load_replay_buffer(self, path: Union[str, pathlib.Path, io.BufferedIOBase], truncate_last_traj: bool = True) -> None:
        """
        Load a replay buffer saved by ``save_replay_buffer``.

        :param path: Source pickle file
        :param truncate_last_traj: Accepted for compatibility with SB3's off-policy algorithms (rl-zoo3
            passes it); it has no effect, since rows are only stored for finished rollouts
        """
        try:
            replay_buffer = load_from_pkl(path, self.verbose)
        except (EOFError, pickle.UnpicklingError) as error:
            raise ValueError(f"Cannot load the replay buffer {path}: the file is damaged or incomplete ({error})") from error
        if not isinstance(replay_buffer, PolicyReplayBuffer):
            raise ValueError(f"{path} does not hold a PolicyReplayBuffer but a {type(replay_buffer).__name__}")
        if replay_buffer.fields != self.replay_buffer.fields:
            raise ValueError(
                f"The replay buffer in {path} has fields {replay_buffer.fields}, this model needs {self.replay_buffer.fields}"
            )
        replay_buffer.device = self.device
        self.replay_buffer = replay_buffer

    def _setup_learn(
        self,
        total_timesteps: int,
        callback: MaybeCallback = None,
        reset_num_timesteps: bool = True,
        tb_log_name: str = "run",
        progress_bar: bool = False,
    ) -> tuple[int, BaseCallback]:
        # Whatever happened to the env since the last call, every call starts fresh episodes: a
        # rollout is never continued on an env that may have been stepped or reset in between
        self._last_obs = None
        total_timesteps, callback = super()._setup_learn(
            total_timesteps, callback, reset_num_timesteps, tb_log_name, progress_bar
        )
        self._env_rollouts = [self._new_env_rollout() for _ in range(self.n_envs)]
        self._rollout_layers = None
        configure_cpu_for_training()
        return total_timesteps, callback

    @property
    def in_warmup(self) -> bool:
        """Whether the warm-up episodes are still being collected (no update yet)."""
        return self._warmup_episodes_done < self.warmup_episodes

    def _end_warmup(self) -> None:
        """
        Freeze the observation statistics and rewrite what the warm-up stored in their space: the
        buffer's states, its policies, and the rollouts under way.
        """
        normalizer = self.policy.obs_normalizer
        if normalizer is None or normalizer.is_frozen:
            return
        assert self._env_rollouts is not None
        normalizer.freeze()

        def fold(params: np.ndarray) -> np.ndarray:
            return normalizer.fold_into_policies(self.functional_policy, params)

        self.replay_buffer.rewrite(("obs", "next_obs"), normalizer.normalize_numpy, fold)
        for rollout in self._env_rollouts:
            rollout.params = fold(rollout.params[None])[0]
            rollout.obs = list(normalizer.normalize_numpy(np.asarray(rollout.obs)))
        self._rollout_layers = None

    def _policy_input(self, obs: np.ndarray, update: bool = False) -> np.ndarray:
        """
        :param obs: Observations from the env
        :param update: Whether to add them to the warm-up statistics
        :return: The observations as the exploration policies see them (normalised once the statistics are frozen)
        """
        normalizer = self.policy.obs_normalizer
        if normalizer is None:
            return obs
        if not normalizer.is_frozen:
            if update:
                normalizer.update(obs)
            return obs
        return normalizer.normalize_numpy(obs)

    def _new_env_rollout(self, episode: Optional[_EnvRollout] = None) -> _EnvRollout:
        """
        :param episode: The rollout that handed over within its episode (None: a new episode, explored
            around an actor chosen uniformly)
        :return: A new exploration policy for an env
        """
        actor_index = int(np.random.randint(self.n_actors)) if episode is None else episode.episode_actor
        if self.in_warmup:
            params, made_from = self.functional_policy.init_params(1)[0].numpy(), None
        else:
            with th.no_grad():
                exploration = self.explorer(self.policy.actors[actor_index].params)
            params = exploration.params.cpu().numpy()
            made_from = None if exploration.fresh else actor_index
        if episode is None:
            return _EnvRollout(params, made_from, actor_index)
        episode_return = episode.episode_return + float(np.sum(episode.rewards))
        return _EnvRollout(params, made_from, actor_index, episode_return, episode.episode_fresh)

    def learn(
        self: SelfBasePCVF,
        total_timesteps: int,
        callback: MaybeCallback = None,
        log_interval: Optional[int] = 4,
        tb_log_name: Optional[str] = None,
        reset_num_timesteps: bool = True,
        progress_bar: bool = False,
    ) -> SelfBasePCVF:
        """
        Train the model. Each call starts new episodes (see the class docstring).

        :param total_timesteps: Number of env steps
        :param callback: Callback(s) called at every env step
        :param log_interval: Log every ``log_interval`` episodes (None: never)
        :param tb_log_name: Name of the tensorboard run (default: the class name)
        :param reset_num_timesteps: Whether to reset the step counter (False continues the previous run)
        :param progress_bar: Show a progress bar (tqdm and rich)
        :return: The trained model
        """
        total_timesteps, callback = self._setup_learn(
            total_timesteps, callback, reset_num_timesteps, tb_log_name or type(self).__name__, progress_bar
        )
        callback.on_training_start(locals(), globals())
        assert self.env is not None and self._env_rollouts is not None
        callback.on_rollout_start()
        while self.num_timesteps < total_timesteps:
            if not self._env_step(callback, log_interval):
                break
        callback.on_rollout_end()
        callback.on_training_end()
        return self

    def _env_step(self, callback: BaseCallback, log_interval: Optional[int]) -> bool:
        """
        One step of every env with its own exploration policy. The step is recorded, and the rollouts
        it finishes are stored, before ``callback.on_step()``, so that a checkpoint written there holds
        them; the training phases they start follow unless the callback asked to stop.

        :param callback: Called after the step
        :param log_interval: Log every ``log_interval`` episodes
        :return: False if the callback asked to stop
        """
        assert self.env is not None and self._env_rollouts is not None
        assert isinstance(self._last_obs, np.ndarray)
        obs = self._policy_input(self._last_obs, update=True)
        if self._rollout_layers is None:
            # The envs' exploration policies as one batch: rebuilt only when one of them changes
            explore_params = np.stack([rollout.params for rollout in self._env_rollouts])
            self._rollout_layers = self.functional_policy.numpy_layers(explore_params)
        actions = self.functional_policy.apply_numpy_layers(self._rollout_layers, obs[:, None, :].astype(np.float32))[:, 0]
        new_obs, rewards, dones, infos = self.env.step(self._action_low + (actions + 1.0) * self._action_half_range)
        self.num_timesteps += self.env.num_envs
        segment_length = self._segment_length()
        finished = []
        for index, rollout in enumerate(self._env_rollouts):
            rollout.obs.append(obs[index])
            rollout.actions.append(actions[index])
            rollout.rewards.append(float(rewards[index]))
            if dones[index]:
                truncated = infos[index].get("TimeLimit.truncated", False)
                final_obs = self._policy_input(infos[index]["terminal_observation"])
                self._store_env_rollout(index, final_obs, not truncated, True)
                finished.append(index)
            elif segment_length is not None and len(rollout.rewards) >= segment_length:
                self._store_env_rollout(index, self._policy_input(new_obs[index]), False, False)
                finished.append(index)
        if finished and not self.in_warmup:
            self._end_warmup()
        self._last_obs = new_obs
        callback.update_locals(locals())
        continue_training = callback.on_step()
        self._update_info_buffer(infos, dones)
        self._update_current_progress_remaining(self.num_timesteps, self._total_timesteps)
        if not finished:
            return continue_training
        phases = 0
        if continue_training and not self.in_warmup:
            phases = self._training_phases([len(self._env_rollouts[index].rewards) for index in finished])
        if phases:
            callback.on_rollout_end()
            for _ in range(phases):
                self.train()
        for index in finished:
            self._next_env_rollout(index, bool(dones[index]), log_interval)
        if phases:
            callback.on_rollout_start()
        return continue_training

    def _training_phases(self, rollout_lengths: list[int]) -> int:
        """
        Count rollouts just stored towards ``train_freq``.

        :param rollout_lengths: Steps of each rollout that finished on this env step
        :return: The training phases due now
        """
        if self.train_freq.unit == TrainFrequencyUnit.STEP:
            self._collected_since_training += sum(rollout_lengths)
        else:
            self._collected_since_training += len(rollout_lengths)
        phases, self._collected_since_training = divmod(self._collected_since_training, self.train_freq.frequency)
        return phases

    def _store_env_rollout(self, env_index: int, final_obs: np.ndarray, terminated: bool, episode_end: bool) -> None:
        """
        Turn an env's finished rollout into replay rows.

        :param env_index: The env
        :param final_obs: Observation after the rollout's last action
        :param terminated: Whether the env reached a true terminal state
        :param episode_end: Whether the env episode ended (terminal or time limit)
        """
        assert self._env_rollouts is not None
        env_rollout = self._env_rollouts[env_index]
        rollout = Rollout(
            obs=np.asarray(env_rollout.obs, dtype=np.float32),
            actions=np.asarray(env_rollout.actions, dtype=np.float32),
            rewards=np.asarray(env_rollout.rewards, dtype=np.float32),
            final_obs=np.asarray(final_obs, dtype=np.float32),
            terminated=terminated,
            episode_end=episode_end,
            params=env_rollout.params,
            actor_index=env_rollout.actor_index,
        )
        self._store_rollout(rollout)
        if episode_end:
            self._record_episode_return(env_rollout)
            if self.in_warmup:
                self._warmup_episodes_done += 1

    def _next_env_rollout(self, env_index: int, episode_end: bool, log_interval: Optional[int]) -> None:
        """
        Give an env whose rollout was stored its next exploration policy.

        :param env_index: The env
        :param episode_end: Whether its episode ended
        :param log_interval: Log every ``log_interval`` episodes
        """
        assert self._env_rollouts is not None
        self._env_rollouts[env_index] = self._new_env_rollout(None if episode_end else self._env_rollouts[env_index])
        self._rollout_layers = None
        if episode_end:
            self._episode_num += 1
            if log_interval is not None and self._episode_num % log_interval == 0:
                self.dump_logs()

    def _record_episode_return(self, last_rollout: _EnvRollout) -> None:
        """
        Count a finished episode's return for the actor it explored around (not if a fresh network
        acted in it), and make the actor with the best recent mean active.

        :param last_rollout: The episode's last rollout
        """
        if last_rollout.episode_fresh:
            return
        episode_return = last_rollout.episode_return + float(np.sum(last_rollout.rewards))
        self._actor_returns[last_rollout.episode_actor].append(episode_return)
        if self.n_actors > 1 and self.pinned_actor is None:
            means = [np.mean(returns) if returns else -np.inf for returns in self._actor_returns]
            self.policy.active_actor.fill_(int(np.argmax(means)))

    def _update_learning_rates(self) -> None:
        """Set the actors' and the critic's learning rates from their schedules."""
        self._update_learning_rate([actor.optimizer for actor in self.policy.actors])
        critic_lr = self.critic_lr_schedule(self._current_progress_remaining)
        update_learning_rate(self.policy.critic.optimizer, critic_lr)
        self.logger.record("train/critic_learning_rate", critic_lr)

    def _actor_gradient_step(self, loss: th.Tensor) -> None:
        """
        Step every actor on ``loss`` without computing gradients of the critic's weights.

        :param loss: Scalar to minimise, a sum of the actors' individual losses
        """
        actors = list(self.policy.actors)
        grads = th.autograd.grad(loss, [actor.params for actor in actors])
        for actor, grad in zip(actors, grads):
            actor.params.grad = grad
            actor.optimizer.step()

    def _critic_gradient_step(self, loss: th.Tensor) -> None:
        """
        :param loss: Critic loss to minimise
        """
        optimizer = self.policy.critic.optimizer
        optimizer.zero_grad(set_to_none=True)
        loss.backward()
        optimizer.step()

    def dump_logs(self) -> None:
        """Write the rollout, time and train logs."""
        assert self.ep_info_buffer is not None
        time_elapsed = max((time.time_ns() - self.start_time) / 1e9, sys.float_info.epsilon)
        fps = int((self.num_timesteps - self._num_timesteps_at_start) / time_elapsed)
        self.logger.record("time/episodes", self._episode_num, exclude="tensorboard")
        if len(self.ep_info_buffer) > 0:
            self.logger.record("rollout/ep_rew_mean", safe_mean([info["r"] for info in self.ep_info_buffer]))
            self.logger.record("rollout/ep_len_mean", safe_mean([info["l"] for info in self.ep_info_buffer]))
        self.logger.record("time/fps", fps)
        self.logger.record("time/time_elapsed", int(time_elapsed), exclude="tensorboard")
        self.logger.record("time/total_timesteps", self.num_timesteps, exclude="tensorboard")
        self.logger.record("train/n_policies", self.replay_buffer.n_policies)
        self.logger.record("train/buffer_rows", self.replay_buffer.size())
        if self.n_actors > 1:
            self.logger.record("train/active_actor", int(self.policy.active_actor))
        self.logger.dump(step=self.num_timesteps)
