"""
The thesis's claims of chapters 4 and 5 on the algorithms, judged on the test seeds at the shipped defaults.

Each claim compares two run labels on one measure over their test seeds: the difference of the means (the
claimed-better label's minus the other's, in return) with a 95% bootstrap interval over seeds (``scipy``'s
BCa bootstrap, the two groups resampled independently). The verdict:

- *confirmed*: the interval lies above 0 (for a claim of no gain: does not lie above 0);
- *refuted*: the interval lies below 0 (for a claim of no gain: lies above 0);
- *not reproducible*: the interval holds 0, so the claimed gain does not show on these seeds;
- *not run*: a label has fewer than two test seeds; the claim names the runs it waits for.

Measures: ``final`` (each seed's last evaluation, the deployed actor), ``curve_mean`` (each seed's mean over all
its evaluations: the area under its learning curve, higher when it learns sooner), ``actors_mean`` (each seed's
mean over all its actors at the last evaluation) and ``reeval`` (each seed's final model with the actor
chosen on 10 other episodes, on 100 episodes: :mod:`benchmarks.final_policies`).
"""

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
from scipy import stats

from benchmarks.figures import Figures, seeds_text
from benchmarks.suites import HALFCHEETAH, PENDULUM, TEST_SEED

MEASURES = ("final", "curve_mean", "actors_mean", "reeval")
CONFIDENCE = 0.95
BOOTSTRAP_RESAMPLES = 5000


@dataclass(frozen=True)
class Claim:
    """
    :param text: The claim, as the thesis makes it
    :param source: Where the thesis makes it
    :param env: Environment id
    :param better: The run label claimed better (or, with ``no_gain``, claimed no better)
    :param worse: The run label it is compared with
    :param measure: One of ``MEASURES``
    :param no_gain: Whether the claim is that ``better`` does not beat ``worse``
    """

    text: str
    source: str
    env: str
    better: str
    worse: str
    measure: str = "final"
    no_gain: bool = False

    def __post_init__(self) -> None:
        if self.measure not in MEASURES:
            raise ValueError(f"measure must be one of {MEASURES}, not {self.measure!r}")


MULTI_ACTOR_KEYS = ("pcac", "nstep_pcac", "cmp_ss_pcac")
CLAIMS = (
    Claim("Comparing Start State PCAC beats State PCAC on Pendulum", "5.2, 5.4", PENDULUM, "cmp_ss_pcac", "pcac"),
    Claim("Comparing State PCAC is best on HalfCheetah: above State PCAC", "5.2", HALFCHEETAH, "cmp_pcac", "pcac"),
    Claim(
        "Comparing State PCAC is best on HalfCheetah: above Comparing Start State PCAC",
        "5.2",
        HALFCHEETAH,
        "cmp_pcac",
        "cmp_ss_pcac",
    ),
    *(
        Claim(
            f"Multi-actor raises the best actor ({key}, 16 actors against 1)",
            "5.3",
            PENDULUM,
            f"{key}-actors16",
            f"{key}-actors1",
            "reeval",
        )
        for key in MULTI_ACTOR_KEYS
    ),
    *(
        Claim(
            f"Multi-actor does not raise the mean over actors ({key}, 16 actors against 1)",
            "5.3",
            PENDULUM,
            f"{key}-actors16",
            f"{key}-actors1",
            "actors_mean",
            no_gain=True,
        )
        for key in MULTI_ACTOR_KEYS
    ),
    Claim("State PCAC beats PSSVF on Pendulum", "5.4", PENDULUM, "pcac", "pssvf"),
    Claim("State PCAC beats PSVF on Pendulum", "5.4", PENDULUM, "pcac", "psvf"),
    Claim(
        "N-step PCAC (n = 50) learns sooner than State PCAC on Pendulum", "5.1", PENDULUM, "nstep_pcac", "pcac", "curve_mean"
    ),
)


def seed_scores(figures: Figures, env: str, label: str, measure: str) -> pd.Series:
    """
    :param figures: The results
    :param env: Environment id
    :param label: Run label
    :param measure: One of ``MEASURES`` (a statistic of :meth:`benchmarks.figures.RunFigure.per_seed`)
    :return: The measure of each test seed of ``label``, indexed by seed
    """
    scores = figures[f"{env}/{label}"].per_seed(measure)
    return scores[scores.index >= TEST_SEED].sort_index()


def difference_interval(better: np.ndarray, worse: np.ndarray) -> tuple[float, float, float]:
    """
    :param better: Scores of the claimed-better label, one per seed
    :param worse: Scores of the other label
    :return: Difference of the means, and the low and high ends of its bootstrap interval
    """
    difference = float(np.mean(better) - np.mean(worse))
    if np.ptp(np.concatenate([better, worse])) == 0:
        return difference, difference, difference
    result = stats.bootstrap(
        (better, worse),
        lambda first, second, axis: np.mean(first, axis=axis) - np.mean(second, axis=axis),
        n_resamples=BOOTSTRAP_RESAMPLES,
        confidence_level=CONFIDENCE,
        rng=np.random.default_rng(0),
    )
    return difference, float(result.confidence_interval.low), float(result.confidence_interval.high)


def verdict(claim: Claim, low: float, high: float) -> str:
    """
    :param claim: The claim
    :param low: Low end of the difference's interval
    :param high: High end
    :return: ``confirmed``, ``refuted`` or ``not reproducible``
    """
    if claim.no_gain:
        return "refuted" if low > 0 else "confirmed"
    if low > 0:
        return "confirmed"
    return "refuted" if high < 0 else "not reproducible"


def claims_table(results: Path, summary: pd.DataFrame) -> str:
    """
    :param results: Results folder
    :param summary: Summary rows (the test seeds are taken from them)
    :return: One markdown row per claim of ``CLAIMS``: the two labels' means and seeds, the difference with its
        interval, and the verdict
    """
    figures = Figures(results, summary)
    header = ["claim", "thesis", "env", "measure", "claimed better", "compared with", "difference [95% CI]", "verdict"]
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for claim in CLAIMS:
        sides = []
        scores = []
        for label in (claim.better, claim.worse):
            values = seed_scores(figures, claim.env, label, claim.measure)
            scores.append(values.to_numpy(dtype=float))
            seeds = f"seed{'s' if len(values) > 1 else ''} {seeds_text(list(values.index))}"
            shown = f"{values.mean():.1f} ({seeds})" if len(values) else "not run"
            sides.append(f"`{label}`: {shown}")
        if min(len(values) for values in scores) < 2:
            short = [
                f"`{label}` {'missing' if len(values) == 0 else '1 seed'}"
                for label, values in zip((claim.better, claim.worse), scores)
                if len(values) < 2
            ]
            result, outcome = "-", f"not judged ({', '.join(short)}; 2 seeds needed)"
        else:
            difference, low, high = difference_interval(*scores)
            result, outcome = f"{difference:+.1f} [{low:+.1f}, {high:+.1f}]", f"**{verdict(claim, low, high)}**"
        lines.append(
            f"| {claim.text} | {claim.source} | {claim.env} | {claim.measure} | "
            f"{sides[0]} | {sides[1]} | {result} | {outcome} |"
        )
    return "\n".join(lines)
