"""Base class of policy-conditioned algorithms: exploration in parameter space, rollouts, bookkeeping."""

import io
import pathlib
import sys
import time
from collections import deque
from typing import Any, NamedTuple, Optional, TypeVar, Union

import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.evaluation import evaluate_policy
from stable_baselines3.common.save_util import load_from_pkl, save_to_pkl
from stable_baselines3.common.type_aliases import GymEnv, MaybeCallback, Schedule
from stable_baselines3.common.utils import FloatSchedule, safe_mean, update_learning_rate
from stable_baselines3.common.vec_env import VecEnv

from sb3_pcvf.common.buffers import FieldSpec, PolicyReplayBuffer
from sb3_pcvf.common.cpu import configure_cpu_for_training
from sb3_pcvf.common.exploration import NoiseStd, ParameterExplorer, check_exploration_options
from sb3_pcvf.common.policies import FlatActor, PCVFPolicy

SelfBasePCVF = TypeVar("SelfBasePCVF", bound="BasePCVF")

REPLAY_SAMPLINGS = ("uniform", "recency")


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
    """The exploration policy an env is running and what it has produced so far."""

    def __init__(self, params: np.ndarray, actor_index: Optional[int]) -> None:
        self.params = params
        self.actor_index = actor_index
        self.obs: list[np.ndarray] = []
        self.actions: list[np.ndarray] = []
        self.rewards: list[float] = []


def check_positive(name: str, value: Union[int, float]) -> None:
    """
    :param name: Option name, for the error message
    :param value: Its value
    """
    if value <= 0:
        raise ValueError(f"{name} must be > 0, got {value!r}")


class BasePCVF(BaseAlgorithm):
    """
    The loop shared by policy-conditioned algorithms (thesis Algorithm 1 and its variants). Each env of
    the VecEnv runs its own exploration policy, made from a uniformly chosen actor by parameter noise.
    When a policy's turn ends (its episode ends, or ``segment_length`` steps for N-step variants), its
    :class:`Rollout` goes to ``_store_rollout`` (targets, replay buffer) and ``train`` runs
    (``critic_steps`` and ``actor_steps`` gradient steps), then the env gets a new exploration policy.

    Subclasses define ``_buffer_fields``, ``_store_rollout`` and ``train``.

    ``learn`` applies two process-wide settings that each halve the time of a critic step on CPU:
    denormal floats are flushed to zero and glibc's malloc keeps freed memory
    (:func:`~sb3_pcvf.common.cpu.configure_cpu_for_training`).

    With several actors, ``predict`` uses the active actor: by default the one whose last
    ``actor_window`` exploration rollouts made from it (fresh networks, which carry nothing of it, left
    out) earned the highest mean return; ``select_actor`` pins one and ``evaluate_actors`` evaluates them all.

    :param policy: The policy model (``"MlpPolicy"`` or a class)
    :param env: The environment (``Box`` observations and actions)
    :param learning_rate: Actor learning rate (float or schedule)
    :param critic_learning_rate: Critic learning rate, embedding included (float or schedule)
    :param buffer_size: Maximum number of replay rows
    :param batch_size: Minibatch size of every gradient step
    :param critic_steps: Critic gradient steps per finished exploration policy
    :param actor_steps: Actor gradient steps per finished exploration policy
    :param gamma: Discount factor
    :param noise_std: Standard deviation of the parameter noise of exploration policies, or a range
        ``(low, high)`` to draw it from log-uniformly for each exploration policy
    :param epsilon: Probability of exploring with the unperturbed actor
    :param random_policy_prob: Probability of exploring with a freshly initialised network
    :param n_actors: Number of actors sharing the critic (thesis 5.3)
    :param replay_sampling: ``"uniform"`` over rows, or ``"recency"``: policies weighted by
        ``(1 / age) ** recency_exponent``, rows uniform within a policy
    :param recency_exponent: Exponent of recency-weighted sampling
    :param segment_length: If set, an exploration policy's turn ends after this many steps even if
        the episode goes on (N-step variants)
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
        replay_sampling: str = "uniform",
        recency_exponent: float = 1.1,
        segment_length: Optional[int] = None,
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
        for name, value in dict(critic_steps=critic_steps, actor_steps=actor_steps).items():
            if value < 0:
                raise ValueError(f"{name} must be >= 0, got {value!r}")
        if segment_length is not None:
            check_positive("segment_length", segment_length)
        if not 0.0 <= gamma <= 1.0:
            raise ValueError(f"gamma must be in [0, 1], got {gamma!r}")
        if replay_sampling not in REPLAY_SAMPLINGS:
            raise ValueError(f"replay_sampling must be one of {REPLAY_SAMPLINGS}, got {replay_sampling!r}")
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
        self.gamma = gamma
        self.noise_std = noise_std
        self.epsilon = epsilon
        self.random_policy_prob = random_policy_prob
        self.n_actors = n_actors
        self.replay_sampling = replay_sampling
        self.recency_exponent = recency_exponent
        self.segment_length = segment_length
        self.pinned_actor: Optional[int] = None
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
        self._setup_lr_schedule()
        self.critic_lr_schedule = FloatSchedule(self.critic_learning_rate)
        self.set_random_seed(self.seed)
        self.policy = self.policy_class(
            self.observation_space,
            self.action_space,
            self.lr_schedule,
            critic_learning_rate=self.critic_lr_schedule(1.0),
            n_actors=self.n_actors,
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

        :param env: Evaluation env (default: the training env)
        :param n_eval_episodes: Episodes per actor
        :param select_best: Pin the actor with the best mean return
        :return: (mean, std) of the episode return of each actor
        """
        eval_env = self.env if env is None else env
        assert eval_env is not None, "evaluate_actors needs an env when the model has none"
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

    def save_replay_buffer(self, path: Union[str, pathlib.Path, io.BufferedIOBase]) -> None:
        """
        Save the replay buffer, with its policy bank, as a pickle file.

        :param path: Destination (folders are created as needed)
        """
        save_to_pkl(path, self.replay_buffer, self.verbose)

    def load_replay_buffer(self, path: Union[str, pathlib.Path, io.BufferedIOBase], truncate_last_traj: bool = True) -> None:
        """
        Load a replay buffer saved by ``save_replay_buffer``.

        :param path: Source pickle file
        :param truncate_last_traj: Accepted for compatibility with SB3's off-policy algorithms (rl-zoo3
            passes it); it has no effect, since rows are only stored for finished rollouts
        """
        replay_buffer = load_from_pkl(path, self.verbose)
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
        env_reset = reset_num_timesteps or self._last_obs is None
        total_timesteps, callback = super()._setup_learn(
            total_timesteps, callback, reset_num_timesteps, tb_log_name, progress_bar
        )
        if env_reset or self._env_rollouts is None:
            self._env_rollouts = [self._new_env_rollout() for _ in range(self.n_envs)]
            self._rollout_layers = None
        configure_cpu_for_training()
        return total_timesteps, callback

    def _new_env_rollout(self) -> _EnvRollout:
        actor_index = int(np.random.randint(self.n_actors))
        with th.no_grad():
            exploration = self.explorer(self.policy.actors[actor_index].params)
        return _EnvRollout(exploration.params.cpu().numpy(), None if exploration.fresh else actor_index)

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
        Train the model.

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
        while self.num_timesteps < total_timesteps:
            if not self._env_step(callback, log_interval):
                break
        callback.on_training_end()
        return self

    def _env_step(self, callback: BaseCallback, log_interval: Optional[int]) -> bool:
        """
        One step of every env with its own exploration policy.

        :param callback: Called after the step
        :param log_interval: Log every ``log_interval`` episodes
        :return: False if the callback asked to stop
        """
        assert self.env is not None and self._env_rollouts is not None
        obs = self._last_obs
        assert isinstance(obs, np.ndarray)
        if self._rollout_layers is None:
            # The envs' exploration policies as one batch: rebuilt only when one of them changes
            explore_params = np.stack([rollout.params for rollout in self._env_rollouts])
            self._rollout_layers = self.functional_policy.numpy_layers(explore_params)
        actions = self.functional_policy.apply_numpy_layers(self._rollout_layers, obs[:, None, :].astype(np.float32))[:, 0]
        new_obs, rewards, dones, infos = self.env.step(self._action_low + (actions + 1.0) * self._action_half_range)
        self.num_timesteps += self.env.num_envs
        callback.update_locals(locals())
        if not callback.on_step():
            return False
        self._update_info_buffer(infos, dones)
        self._update_current_progress_remaining(self.num_timesteps, self._total_timesteps)
        for index, rollout in enumerate(self._env_rollouts):
            rollout.obs.append(obs[index])
            rollout.actions.append(actions[index])
            rollout.rewards.append(float(rewards[index]))
            if dones[index]:
                truncated = infos[index].get("TimeLimit.truncated", False)
                self._finish_rollout(index, infos[index]["terminal_observation"], not truncated, True, log_interval)
            elif self.segment_length is not None and len(rollout.rewards) >= self.segment_length:
                self._finish_rollout(index, new_obs[index], False, False, log_interval)
        self._last_obs = new_obs
        return True

    def _finish_rollout(
        self, env_index: int, final_obs: np.ndarray, terminated: bool, episode_end: bool, log_interval: Optional[int]
    ) -> None:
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
        self._record_actor_return(rollout)
        self.train()
        self._env_rollouts[env_index] = self._new_env_rollout()
        self._rollout_layers = None
        if episode_end:
            self._episode_num += 1
            if log_interval is not None and self._episode_num % log_interval == 0:
                self.dump_logs()

    def _record_actor_return(self, rollout: Rollout) -> None:
        if rollout.actor_index is None:
            return
        self._actor_returns[rollout.actor_index].append(float(rollout.rewards.sum()))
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
