"""
``python -m sb3_pcvf.enjoy``: rl-zoo3's enjoy script (every flag of ``python -m rl_zoo3.enjoy``)
with the sb3-pcvf algorithm keys registered.

Agents run at the env's registered episode length: a ``max_episode_steps`` saved with the run's
``env_kwargs`` (training-only truncation, e.g. HalfCheetah's 300 steps) is dropped unless
``--env-kwargs max_episode_steps:N`` is given here.
"""

import argparse
import sys
from typing import Any, Optional

import rl_zoo3.enjoy as zoo_enjoy
from rl_zoo3.utils import StoreDict
from stable_baselines3.common.vec_env import VecEnv

from sb3_pcvf.exp_manager import evaluation_env_kwargs
from sb3_pcvf.zoo import override, register


def command_line_env_kwargs(argv: list[str]) -> dict[str, Any]:
    """
    :param argv: Command line arguments
    :return: The ``--env-kwargs`` given on it
    """
    parser = argparse.ArgumentParser(add_help=False, allow_abbrev=False)
    parser.add_argument("--env-kwargs", type=str, nargs="+", action=StoreDict, default={})
    return parser.parse_known_args(argv)[0].env_kwargs


def enjoy() -> None:
    """Run a trained agent as ``python -m rl_zoo3.enjoy`` does, with the sb3-pcvf keys."""
    register()
    keep_length = "max_episode_steps" in command_line_env_kwargs(sys.argv[1:])
    create_test_env = zoo_enjoy.create_test_env

    def create_full_length_env(*args: Any, env_kwargs: Optional[dict[str, Any]] = None, **kwargs: Any) -> VecEnv:
        env_kwargs = dict(env_kwargs or {})
        return create_test_env(*args, env_kwargs=env_kwargs if keep_length else evaluation_env_kwargs(env_kwargs), **kwargs)

    with override(zoo_enjoy, "create_test_env", create_full_length_env):
        zoo_enjoy.enjoy()


if __name__ == "__main__":
    enjoy()
