"""The critic diagnostics benchmark on a tiny State PCAC."""

import gymnasium as gym
import numpy as np
import pytest
from stable_baselines3.common.env_util import make_vec_env

from benchmarks.critic_diagnostics import SIGMAS, FrozenCriticProbe, run, spearman
from sb3_pcvf import PCAC


def tiny_model(**kwargs):
    model = PCAC(
        "MlpPolicy",
        make_vec_env("Pendulum-v1", seed=0),
        policy_kwargs=dict(net_arch=dict(pi=[8], vf=[16])),
        embedding_kwargs=dict(n_probes=4),
        seed=0,
        **kwargs,
    )
    return model.learn(400)


def test_spearman_is_a_rank_correlation():
    x = np.array([1.0, 2.0, 3.0, 4.0])
    assert spearman(x, x**3) == pytest.approx(1.0)
    assert spearman(x, -x) == pytest.approx(-1.0)


def test_true_return_is_the_discounted_return_of_the_deterministic_actor():
    model = tiny_model()
    probe = FrozenCriticProbe(model, start_seeds=[5])
    env = gym.make("Pendulum-v1")
    obs, _ = env.reset(seed=5)
    total, discount, done = 0.0, 1.0, False
    while not done:
        action, _ = model.predict(obs, deterministic=True)
        obs, reward, terminated, truncated, _ = env.step(action)
        total += discount * float(reward)
        discount *= model.gamma
        done = terminated or truncated
    params = model.policy.actor_params()[0].detach().numpy()
    assert probe.true_return(params) == pytest.approx(total, rel=1e-4)


@pytest.mark.parametrize("normalize_targets", [False, True])
def test_predicted_return_is_in_return_units(normalize_targets):
    model = tiny_model(normalize_targets=normalize_targets)
    probe = FrozenCriticProbe(model, start_seeds=[1, 2])
    params = model.policy.actor_params()[0].detach().numpy()
    prediction = probe.predicted_return(params)
    if normalize_targets:
        model.normalize_targets = False
        raw = probe.predicted_return(params)
        rms = model.target_rms
        assert prediction == pytest.approx(raw * np.sqrt(rms.var + 1e-8) + rms.mean, rel=1e-4)
    assert np.isfinite(prediction)


def test_run_writes_one_row_per_sigma():
    rows = run("noise_range", seed=0, timesteps=400, n_policies=3, start_states=2, ascent_steps=2)
    assert [row["sigma"] for row in rows] == list(SIGMAS)
    for row in rows:
        assert row["env_steps"] == 400 and row["n_policies"] == 3
        assert -1.0 <= row["spearman"] <= 1.0
        # Pendulum's reward is in [-16.3, 0]: discounted returns lie in [-16.3 / (1 - gamma), 0]
        assert -1630 <= row["true_mean"] <= 0 and -1630 <= row["actor_true"] <= 0


def test_report_tabulates_the_diagnostics(tmp_path):
    import csv

    from benchmarks import report
    from benchmarks.critic_diagnostics import COLUMNS

    rows = run("thesis", seed=0, timesteps=400, n_policies=3, start_states=2, ascent_steps=2)
    path = tmp_path / "critic_diagnostics.csv"
    with open(path, "w", newline="") as file:
        writer = csv.DictWriter(file, fieldnames=COLUMNS)
        writer.writeheader()
        writer.writerows(rows)
    text = report.critic_diagnostics(path)
    assert "--variants thesis --seeds 0 --timesteps 400 --policies 3 --start-states 2 --ascent-steps 2" in text
    assert len([line for line in text.splitlines() if line.startswith("| `thesis` |")]) == len(SIGMAS)
    assert f"{rows[0]['actor_true']:.1f} / {rows[0]['actor_pred']:.1f}" in text
