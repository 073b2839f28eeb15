"""
Figures of the committed results, for pages whose prose quotes them: a template names each figure by its run
and statistic, and :class:`Figures` fills it in from the CSVs with ``str.format_map``, so no figure in a page is
typed by hand. In a template, ``{Pendulum-v1/cmp_ss_pcac-thesis:final}`` becomes ``-294.0 +/- 250.7`` (the
final evaluations, mean +/- sample std over the development seeds), and:

- ``final``: final evaluation over the seeds (a single seed: its figure alone);
- ``reeval``: the 100-episode re-evaluation of the final policies (``benchmarks.final_policies``);
- ``initial``: the first evaluation of each curve (the untrained actor, at step 0), then over seeds;
- ``last_quarter``: the mean evaluation over the last quarter of each curve, then over seeds;
- ``actors_mean``: the final mean over all actors of a multi-actor run, then over seeds;
- ``solve_cpu_s``: the median training CPU seconds to the first evaluation at or above the env's solved
  return (:func:`solved_return`), over the seeds that got there (``496 s (2 of 5 seeds)``);
- ``seeds``: the seeds the figure is over (``0-4``);
- ``per_seed``: each seed's final evaluation, in seed order (``-316.0, -883.5, ...``);
- ``<statistic>@<seeds>``: the same over some seeds only, e.g. ``final@0-2`` or ``reeval@0``.

``{critic/<variant>:<column>@<sigma>}`` quotes a column of ``critic_diagnostics.csv`` at a noise scale. Development seeds are
those below ``TEST_SEED``; a figure over test seeds names them (``final@100-104``). A run or statistic without
rows raises a ``KeyError`` naming it, so a page never shows a figure its data does not hold.
"""

from functools import cached_property
from pathlib import Path
from typing import Optional

import gymnasium as gym
import numpy as np
import pandas as pd

from benchmarks.suites import PENDULUM, TEST_SEED

# The return at which an env counts as solved, for ``solve_cpu_s``
SOLVED = {PENDULUM: -200.0}


def solved_return(env: str) -> Optional[float]:
    """
    :param env: Environment id
    :return: The return at which it counts as solved: ``SOLVED``, else its registered ``reward_threshold`` (None if
        it has none)
    """
    if env in SOLVED:
        return SOLVED[env]
    threshold = gym.spec(env).reward_threshold
    return None if threshold is None else float(threshold)


def crossing(curve: pd.DataFrame, threshold: float) -> Optional[tuple[pd.Series, pd.Series]]:
    """
    :param curve: Learning curve of one seed
    :param threshold: Return to reach
    :return: The evaluation just before its first at or above ``threshold`` and that first one, so the run reached
        the threshold between the two (both the first one if it is the curve's first evaluation); None if none
        reaches it
    """
    reached = np.flatnonzero(curve.eval_mean.to_numpy() >= threshold)
    if reached.size == 0:
        return None
    return curve.iloc[max(reached[0] - 1, 0)], curve.iloc[reached[0]]


def first_reaching(curve: pd.DataFrame, threshold: float) -> Optional[pd.Series]:
    """
    :param curve: Learning curve of one seed
    :param threshold: Return to reach
    :return: Its first evaluation at or above ``threshold``, None if none is
    """
    found = crossing(curve, threshold)
    return None if found is None else found[1]


def parse_seeds(text: str) -> list[int]:
    """
    :param text: ``0-4``, ``0,2`` or ``3``
    :return: The seeds
    """
    seeds: list[int] = []
    for part in text.split(","):
        low, _, high = part.partition("-")
        seeds.extend(range(int(low), int(high or low) + 1))
    return seeds


def seeds_text(seeds: list[int]) -> str:
    """:return: ``0-4`` for consecutive seeds, else ``0,2,5``"""
    if len(seeds) > 2 and seeds == list(range(seeds[0], seeds[0] + len(seeds))):
        return f"{seeds[0]}-{seeds[-1]}"
    return ",".join(map(str, seeds))


def mean_std_text(values: np.ndarray) -> str:
    """:return: ``mean +/- std`` (sample std, ddof=1), or the figure alone for one value"""
    if len(values) == 1:
        return f"{values[0]:.1f}"
    return f"{np.mean(values):.1f} +/- {np.std(values, ddof=1):.1f}"


class RunFigure:
    """
    The figures of one run, formatted by statistic (``format(figure, "final@0-2")``).

    :param figures: Where the data comes from
    :param env: Environment id
    :param label: Run label
    """

    def __init__(self, figures: "Figures", env: str, label: str) -> None:
        self.figures = figures
        self.env = env
        self.label = label

    def __format__(self, spec: str) -> str:
        statistic, _, seed_text = spec.partition("@")
        per_seed = self.per_seed(statistic)
        if seed_text:
            per_seed = per_seed[per_seed.index.isin(parse_seeds(seed_text))]
        else:
            per_seed = per_seed[per_seed.index < TEST_SEED]
        if per_seed.empty:
            raise KeyError(
                f"no {statistic!r} figure of {self.env}/{self.label} on seeds {seed_text or 'below ' + str(TEST_SEED)}"
            )
        if statistic == "seeds":
            return seeds_text(sorted(per_seed.index))
        if statistic == "solve_cpu_s":
            reached = per_seed.dropna()
            return f"{np.median(reached):.0f} s ({len(reached)} of {len(per_seed)} seeds)" if len(reached) else "never"
        if statistic == "per_seed":
            return ", ".join(f"{value:.1f}" for value in per_seed.sort_index())
        return mean_std_text(per_seed.to_numpy(dtype=float))

    def per_seed(self, statistic: str) -> pd.Series:
        """
        :param statistic: ``final``, ``reeval``, ``initial``, ``last_quarter``, ``curve_mean`` (the mean over all
            evaluations), ``actors_mean``, ``solve_cpu_s``, ``seeds`` or ``per_seed``
        :return: The statistic of each seed, indexed by seed
        """
        if statistic in ("final", "seeds", "per_seed"):
            rows = self.figures.summary
            rows = rows[(rows.env == self.env) & (rows.algo == self.label)]
            return rows.set_index("seed").eval_mean
        if statistic == "reeval":
            rows = self.figures.final_policies
            rows = rows[(rows.env == self.env) & (rows.algo == self.label)]
            return rows.set_index("seed").eval_mean
        if statistic in ("initial", "last_quarter", "curve_mean", "actors_mean", "solve_cpu_s"):
            solved = solved_return(self.env)
            if statistic == "solve_cpu_s" and solved is None:
                raise KeyError(f"{self.env} has no solved return for solve_cpu_s")
            values = {}
            for path in sorted((self.figures.results / self.env / self.label).glob("seed*.csv")):
                curve = pd.read_csv(path)
                if statistic == "solve_cpu_s":
                    first = first_reaching(curve, solved)
                    values[int(path.stem[4:])] = np.nan if first is None else float(first.cpu_s)
                elif statistic == "initial":
                    values[int(path.stem[4:])] = float(curve.eval_mean.iloc[0])
                elif statistic == "actors_mean":
                    values[int(path.stem[4:])] = float(curve.actors_mean.iloc[-1])
                elif statistic == "curve_mean":
                    values[int(path.stem[4:])] = float(curve.eval_mean.mean())
                else:
                    late = curve[curve.env_steps >= 0.75 * curve.env_steps.iloc[-1]]
                    values[int(path.stem[4:])] = float(late.eval_mean.mean())
            return pd.Series(values, dtype=float)
        raise KeyError(f"unknown statistic {statistic!r} for {self.env}/{self.label}")


class CriticFigure:
    """
    The rows of one variant of ``critic_diagnostics.csv``, formatted by column and noise scale
    (``format(figure, "spearman@0.1")``).

    :param rows: The variant's rows
    :param variant: Its name
    """

    def __init__(self, rows: pd.DataFrame, variant: str) -> None:
        self.rows = rows
        self.variant = variant

    def __format__(self, spec: str) -> str:
        column, _, sigma = spec.partition("@")
        rows = self.rows[np.isclose(self.rows.sigma, float(sigma))] if sigma else self.rows
        if column not in rows.columns or rows.empty:
            raise KeyError(f"critic_diagnostics.csv has no {column!r} of variant {self.variant!r} at sigma {sigma!r}")
        return f"{rows[column].iloc[-1]:.2f}"


class Figures:
    """
    The committed results as a mapping for ``str.format_map``: ``<env>/<label>`` gives a :class:`RunFigure`,
    ``critic/<variant>`` a :class:`CriticFigure`.

    :param results: Results folder (``summary.csv``, ``final_policies.csv``, curves, ``critic_diagnostics.csv``)
    :param summary: The summary, one row per (env, algo, seed)
    """

    def __init__(self, results: Path, summary: pd.DataFrame) -> None:
        self.results = results
        self.summary = summary

    @cached_property
    def final_policies(self) -> pd.DataFrame:
        """``final_policies.csv``, read when a figure first needs it (no rows before any re-evaluation)."""
        path = self.results / "final_policies.csv"
        return pd.read_csv(path) if path.exists() else pd.DataFrame(columns=["env", "algo", "seed", "eval_mean"])

    @cached_property
    def critic_diagnostics(self) -> pd.DataFrame:
        """``critic_diagnostics.csv``, read when a figure first needs it."""
        return pd.read_csv(self.results / "critic_diagnostics.csv")

    def __getitem__(self, key: str) -> object:
        if key.startswith("critic/"):
            variant = key.partition("/")[2]
            return CriticFigure(self.critic_diagnostics[self.critic_diagnostics.variant == variant], variant)
        env, _, label = key.partition("/")
        if not label:
            raise KeyError(f"a figure is named <env>/<label>, got {key!r}")
        return RunFigure(self, env, label)


def fill(template: str, figures: Figures) -> str:
    """
    :param template: Text with ``{<env>/<label>:<statistic>}`` fields (literal braces doubled)
    :param figures: The results
    :return: The text with every figure filled in
    """
    return template.format_map(figures)
