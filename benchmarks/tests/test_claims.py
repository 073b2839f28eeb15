"""The thesis's claims are judged from the test seeds' results, with an interval, and say what they wait for."""

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from benchmarks import claims
from benchmarks.claims import Claim, claims_table, difference_interval, seed_scores, verdict
from benchmarks.figures import Figures

PENDULUM = "Pendulum-v1"


def write_runs(results: Path, finals: dict[str, dict[int, float]]) -> pd.DataFrame:
    """Curves rising linearly to each seed's final return, their summary rows, and 100-episode re-evaluations."""
    rows, again = [], []
    for label, seeds in finals.items():
        for seed, final in seeds.items():
            curve = results / PENDULUM / label / f"seed{seed}.csv"
            curve.parent.mkdir(parents=True, exist_ok=True)
            returns = np.linspace(-1500.0, final, 5)
            pd.DataFrame({"env_steps": np.arange(5) * 1000, "eval_mean": returns, "actors_mean": returns - 100.0}).to_csv(
                curve, index=False
            )
            rows.append(dict(env=PENDULUM, algo=label, seed=seed, eval_mean=final))
            again.append(dict(env=PENDULUM, algo=label, seed=seed, episodes=100, eval_mean=final + 10.0))
    pd.DataFrame(again).to_csv(results / "final_policies.csv", index=False)
    return pd.DataFrame(rows)


def test_each_measure_reads_its_own_figure_of_the_test_seeds_only(tmp_path):
    figures = Figures(tmp_path, write_runs(tmp_path, {"a": {0: -100.0, 100: -200.0, 101: -300.0}}))
    assert seed_scores(figures, PENDULUM, "a", "final").to_dict() == {100: -200.0, 101: -300.0}
    assert seed_scores(figures, PENDULUM, "a", "reeval").to_dict() == {100: -190.0, 101: -290.0}
    assert seed_scores(figures, PENDULUM, "a", "actors_mean").to_dict() == {100: -300.0, 101: -400.0}
    area = seed_scores(figures, PENDULUM, "a", "curve_mean")
    assert area[100] == pytest.approx(np.linspace(-1500.0, -200.0, 5).mean())


def test_interval_of_the_difference_brackets_it_and_decides_the_verdict():
    better, worse = np.array([-150.0, -160.0, -170.0]), np.array([-800.0, -900.0, -1000.0])
    difference, low, high = difference_interval(better, worse)
    assert difference == pytest.approx(740.0) and 0 < low < difference < high
    plain = Claim("a beats b", "5", PENDULUM, "a", "b")
    no_gain = Claim("a no better than b", "5", PENDULUM, "a", "b", no_gain=True)
    assert verdict(plain, low, high) == "confirmed" and verdict(no_gain, low, high) == "refuted"
    _, low, high = difference_interval(worse, better)
    assert verdict(plain, low, high) == "refuted" and verdict(no_gain, low, high) == "confirmed"
    _, low, high = difference_interval(np.array([-100.0, -900.0, -500.0]), np.array([-150.0, -850.0, -450.0]))
    assert low < 0 < high and verdict(plain, low, high) == "not reproducible"


def test_table_gives_verdicts_and_names_the_runs_a_claim_waits_for(tmp_path, monkeypatch):
    runs = {"good": {100: -150.0, 101: -170.0, 102: -160.0}, "bad": {100: -900.0, 101: -1000.0}, "one": {100: -200.0}}
    summary = write_runs(tmp_path, runs)
    monkeypatch.setattr(
        claims,
        "CLAIMS",
        (
            Claim("good beats bad", "5.4", PENDULUM, "good", "bad"),
            Claim("new beats bad", "5.1", PENDULUM, "new", "bad"),
            Claim("one beats new", "5.1", PENDULUM, "one", "new"),
        ),
    )
    good, waiting, single = claims_table(tmp_path, summary).splitlines()[2:]
    assert "`good`: -160.0 (seeds 100-102)" in good and "`bad`: -950.0 (seeds 100,101)" in good
    assert good.endswith("| **confirmed** |") and "+790.0 [" in good
    assert "`new`: not run" in waiting and waiting.endswith("| not judged (`new` missing; 2 seeds needed) |")
    assert "`one`: -200.0 (seed 100)" in single
    assert single.endswith("| not judged (`one` 1 seed, `new` missing; 2 seeds needed) |")


def test_unknown_measure_is_refused():
    with pytest.raises(ValueError, match="measure must be one of"):
        Claim("a beats b", "5", PENDULUM, "a", "b", measure="median")
