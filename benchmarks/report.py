"""
Write ``benchmarks/RESULTS.md`` from the committed CSVs of :mod:`benchmarks.run`: the headline table of the
shipped defaults on the test seeds with the time to threshold, the training speed against TD3
(:mod:`benchmarks.core_tables`), then per env a table of the development
runs (final evaluation, mean +/- std over seeds, IQM with a 95% stratified-bootstrap interval by
``rliable``, env steps, training time), the thesis's and rl-zoo3's published figures beside ours, and
learning curves (mean +/- std over seeds) against env steps and against wall-clock as PNG. The ablations
(each with the ``description`` of its suite file, ``benchmarks/suites/<suite>.yml``), critic diagnostics and
final-policy re-evaluations go to ``benchmarks/RESULTS_ablations.md``; ``benchmarks/RESULTS_embeddings.md`` is
linked. The pages' structure and prose are the ``string.Template`` files of ``benchmarks/templates/``, whose
``$placeholders`` this module fills with the tables, plots and figures. The documentation pages that quote results
(the ablation history, the defaults and the algorithm pages' results) are written from
``benchmarks/templates/docs/``, every figure in them named by its run
and filled in by :mod:`benchmarks.figures`. Nothing else is written (the README is not generated)::

    python -m benchmarks.report [--results benchmarks/results] [--output benchmarks/RESULTS.md] [--docs docs]
"""

import argparse
import datetime
import os
import re
from pathlib import Path
from string import Template
from typing import Optional

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from arch.bootstrap import IIDBootstrap  # noqa: E402
from rliable import metrics  # noqa: E402

from benchmarks import claims, figures  # noqa: E402
from benchmarks.core_tables import speed_tables  # noqa: E402
from benchmarks.suites import (  # noqa: E402
    ABLATIONS,
    DESCRIPTIONS,
    FOLDER,
    HALFCHEETAH,
    PCVF_KEYS,
    PENDULUM,
    SUITES,
    TEST_SEED,
    find_spec,
    suite_budget,
    suite_of,
)

BENCHMARKS = Path(__file__).parent
RESULTS = BENCHMARKS / "results"
OUTPUT = BENCHMARKS / "RESULTS.md"
EMBEDDINGS = BENCHMARKS / "RESULTS_embeddings.md"
TEMPLATES = BENCHMARKS / "templates"
# The documentation pages whose figures come from the results, written from templates/docs/<page>
DOCS = BENCHMARKS.parent / "docs"
DOCS_PAGES = (
    "guide/ablations.rst",
    "guide/defaults.rst",
    "modules/pcac.rst",
    "modules/nstep.rst",
    "modules/comparing.rst",
    "modules/pssvf.rst",
    "modules/psvf.rst",
    "modules/pavf.rst",
)
# Written beside the main page
ABLATIONS_PAGE = "RESULTS_ablations.md"
BOOTSTRAP_REPS = 2000
# The run sets of HalfCheetah PCVF runs that the headline ratio against TD3 takes its best variant from
HALFCHEETAH_SUITES = ("halfcheetah", "ablation-halfcheetah")
# The published reference figures with their sources (env, algo, figure, source); "about" figures are read off
# the thesis's plots (+/- 100), the thesis used Pendulum-v0 and HalfCheetah-v2, the zoo HalfCheetah-v3
REFERENCE_FIGURES = BENCHMARKS / "reference_figures.csv"


def load_published(path: Path = REFERENCE_FIGURES) -> dict[tuple[str, str], str]:
    """
    :param path: The reference figures' CSV
    :return: Per (env, algo), its published figures with their sources, as table text
    """
    published: dict[tuple[str, str], list[str]] = {}
    for row in pd.read_csv(path, dtype=str).itertuples():
        published.setdefault((row.env, row.algo), []).append(f"{row.figure} ({row.source})")
    return {key: "; ".join(figures) for key, figures in published.items()}


PUBLISHED = load_published()


def fill(template: str, **values: object) -> str:
    """
    :param template: File name in ``benchmarks/templates/``
    :param values: The text of each of its ``$placeholders``
    :return: The filled template; an empty value drops its paragraph, with the blank lines it would leave
    """
    text = Template((TEMPLATES / template).read_text()).substitute(values)
    return re.sub(r"\n{3,}", "\n\n", text).strip()


def write_page(path: Path, template: str, **values: object) -> str:
    """
    :param path: The markdown file to write
    :param template: Its template in ``benchmarks/templates/``
    :param values: The text of each of the template's ``$placeholders``
    :return: The page as written
    """
    text = fill(template, **values) + "\n"
    path.write_text(text)
    return text


# The targets of the shipped defaults, mean final evaluation over the test seeds (no seed of pcac or cmp_ss_pcac
# below -400 on Pendulum)
HEADLINE_TARGETS: dict[tuple[str, str], float] = {
    **{(PENDULUM, key): -400.0 for key in PCVF_KEYS},
    (PENDULUM, "cmp_ss_pcac"): -170.0,
    (PENDULUM, "pcac"): -200.0,
    (PENDULUM, "nstep_pcac"): -200.0,
    (HALFCHEETAH, "pcac"): 2000.0,
}
HEADLINE_FLOOR = {(PENDULUM, "pcac"): -400.0, (PENDULUM, "cmp_ss_pcac"): -400.0}
# The target of the best PCVF key's mean final evaluation on the test seeds
BEST_KEY_TARGETS = {HALFCHEETAH: 3000.0}
# The baselines drawn on every learning-curve panel
REFERENCE_CURVES = ("td3", "ppo")
REFERENCE_COLORS = ("black", "dimgrey")
# The other curves of a panel: tab10 without its grey, which the references use; one figure holds more only in
# panels
PANEL_PALETTE = tuple(color for index, color in enumerate(plt.get_cmap("tab10").colors) if index != 7)
PANEL_CURVES = len(PANEL_PALETTE)
# Returns at which the time-to-threshold tables measure an env (others: its solved return)
THRESHOLDS = {HALFCHEETAH: (1000.0, 2000.0, 3000.0), "Hopper-v4": (1000.0, 2000.0, 3000.0)}


def thresholds(env: str) -> tuple[float, ...]:
    """
    :param env: Environment id
    :return: The returns at which its time-to-threshold table measures it: ``THRESHOLDS``, else its solved return
        (:func:`benchmarks.figures.solved_return`; none if it has none)
    """
    if env in THRESHOLDS:
        return THRESHOLDS[env]
    solved = figures.solved_return(env)
    return () if solved is None else (solved,)


def load_summary(results: Path) -> pd.DataFrame:
    """
    :param results: Results folder
    :return: One row per (env, algo, seed): its longest run (the latest of equally long ones)
    """
    summary = pd.read_csv(results / "summary.csv")
    summary["order"] = np.arange(len(summary))
    summary = summary.sort_values(["env_steps", "order"], kind="stable")
    return summary.drop_duplicates(["env", "algo", "seed"], keep="last").sort_values(["env", "algo", "seed"])


def load_curves(results: Path, env: str, algo: str, seeds: list[int]) -> list[pd.DataFrame]:
    """
    :param results: Results folder
    :param env: Environment id
    :param algo: Run label
    :param seeds: Seeds
    :return: The learning curve of each seed (those whose CSV exists)
    """
    paths = [results / env / algo / f"seed{seed}.csv" for seed in seeds]
    return [pd.read_csv(path) for path in paths if path.exists()]


def last_quarter_mean(curve: pd.DataFrame) -> float:
    """
    :param curve: Learning curve of one seed
    :return: Mean evaluation return over the last quarter of its env steps (end included), steadier than the
        last evaluation alone where returns swing between evaluations
    """
    late = curve[curve.env_steps >= 0.75 * curve.env_steps.iloc[-1]]
    return float(late.eval_mean.mean())


def iqm_interval(scores: np.ndarray) -> tuple[float, float, float]:
    """
    The IQM of ``rliable`` and its 95% percentile-bootstrap interval over seeds, which is what
    ``rliable``'s stratified bootstrap reduces to for one task. The bootstrap is ``arch``'s, on which
    ``rliable`` builds, called directly with a fixed seed: ``rliable`` 1.2's ``get_interval_estimates``
    passes ``random_state`` to ``arch`` 8, which renamed it (and ``arch`` 7 does not import under pandas 3).

    :param scores: Final evaluation returns, one per seed
    :return: IQM, lower and upper bound of its interval
    """
    point = float(metrics.aggregate_iqm(scores))
    if len(scores) < 2:
        return point, point, point
    bootstrap = IIDBootstrap(scores, seed=0)
    interval = bootstrap.conf_int(
        lambda x: np.array([metrics.aggregate_iqm(x)]), reps=BOOTSTRAP_REPS, method="percentile", size=0.95
    )
    return point, float(interval[0, 0]), float(interval[1, 0])


def seed_list(seeds: list[int]) -> str:
    """:return: ``0-4`` for consecutive seeds, else ``0,2,5``"""
    if seeds == list(range(seeds[0], seeds[0] + len(seeds))) and len(seeds) > 2:
        return f"{seeds[0]}-{seeds[-1]}"
    return ",".join(map(str, seeds))


def steps_text(steps: float) -> str:
    """:return: ``20k``, ``1M``, ``1.5M``"""
    if steps >= 1e6:
        return f"{steps / 1e6:.3g}M"
    return f"{steps / 1e3:.3g}k" if steps >= 1e3 else f"{steps:.0f}"


def table(results: Path, summary: pd.DataFrame, env: str, algos: list[str], actors: bool = False) -> str:
    """
    :param results: Results folder
    :param summary: Output of :func:`load_summary`
    :param env: Environment id
    :param algos: Run labels, in table order
    :param actors: Add the mean over actors (multi-actor runs)
    :return: A markdown table, one line per run label
    """
    header = [
        "algo",
        "seeds",
        "env steps",
        "suite budget",
        "evaluations",
        "final eval, mean +/- std over seeds",
        "IQM [95% CI]",
    ]
    header += ["last quarter, mean +/- std over seeds"]
    header += ["mean over actors"] if actors else []
    header += ["train wall s", "train CPU s", "dates", "published"]
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for algo in algos:
        rows = summary[(summary.env == env) & (summary.algo == algo)]
        seeds = sorted(rows.seed.tolist())
        scores = rows.eval_mean.to_numpy(dtype=float)
        curves = load_curves(results, env, algo, seeds)
        budget = suite_budget(env, algo)
        steps = float(rows.env_steps.median())
        spec = find_spec(env, algo)
        if spec is not None and spec.match_wall:
            budget_text = "wall-clock of the PCVF runs"
        elif budget is None:
            budget_text = "-"
        else:
            budget_text = steps_text(budget) + (" (**shorter run**)" if rows.env_steps.min() < budget else "")
        iqm, low, high = iqm_interval(scores)
        spread, iqm_text = (
            (f" +/- {scores.std(ddof=1):.1f}", f"{iqm:.1f} [{low:.1f}, {high:.1f}]")
            if len(scores) > 1
            else (" (1 seed)", f"{iqm:.1f}")
        )
        evaluations = f"{min(len(curve) for curve in curves)} x {int(rows.eval_episodes.min())} ep" if curves else "-"
        cells = [
            f"`{algo}`",
            seed_list(seeds),
            steps_text(steps),
            budget_text,
            evaluations,
            f"{scores.mean():.1f}{spread}",
            iqm_text,
        ]
        late = np.array([last_quarter_mean(curve) for curve in curves])
        cells.append(
            f"{late.mean():.1f} +/- {late.std(ddof=1):.1f}" if len(late) > 1 else (f"{late.mean():.1f}" if len(late) else "-")
        )
        if actors:
            over_actors = np.array([curve.actors_mean.iloc[-1] for curve in curves])
            cells.append(
                f"{over_actors.mean():.1f} +/- {over_actors.std(ddof=1):.1f}"
                if len(over_actors) > 1
                else f"{over_actors.mean():.1f}"
            )
        cpu = np.mean([curve.cpu_s.iloc[-1] for curve in curves]) if curves else float("nan")
        dates = sorted(set(rows.date))
        cells += [f"{rows.wall_s.mean():.0f}", f"{cpu:.0f}", dates[0] if len(dates) == 1 else f"{dates[0]}..{dates[-1]}"]
        # Variants with their own hyperparameters (ablations) have no published figure of their own
        published = PUBLISHED.get((env, spec.key if spec else algo), "-") if spec is None or not spec.params else "-"
        cells.append(published)
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def commands(summary: pd.DataFrame, env: str, algos: list[str]) -> str:
    """
    :param summary: Output of :func:`load_summary`
    :param env: Environment id
    :param algos: Run labels
    :return: The runner commands that reproduce the runs, as a markdown list
    """
    lines = []
    for algo in algos:
        rows = summary[(summary.env == env) & (summary.algo == algo)]
        suite, budget = suite_of(env, algo), suite_budget(env, algo)
        if suite is None:
            lines.append(f"- `{algo}`: not a run of any set in `benchmarks/suites/`")
            continue
        command = f"python -m benchmarks.run --suite {suite} --algos {algo} --seeds {' '.join(map(str, sorted(rows.seed)))}"
        if budget is not None and rows.env_steps.min() < budget and not find_spec(env, algo).match_wall:  # type: ignore[union-attr]
            command += f" --timesteps {int(rows.env_steps.min())}"
        lines.append(f"- `{command}`")
    return "\n".join(lines)


def mean_curve(curves: list[pd.DataFrame], x: str, column: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """
    Align the seeds' curves by evaluation index (the schedule is the same), cut to the shortest.

    :param curves: Learning curves of the seeds
    :param x: ``env_steps`` or ``wall_s``
    :param column: The return column
    :return: Mean x, mean and std over seeds of the return
    """
    length = min(len(curve) for curve in curves)
    xs = np.stack([curve[x].to_numpy(dtype=float)[:length] for curve in curves])
    ys = np.stack([curve[column].to_numpy(dtype=float)[:length] for curve in curves])
    return xs.mean(axis=0), ys.mean(axis=0), ys.std(axis=0, ddof=1 if len(ys) > 1 else 0)


def curve_family(env: str, label: str) -> str:
    """
    :param env: Environment id
    :param label: Run label
    :return: The panel its curve goes to: ``PCAC``, ``Comparing PCAC``, ``PSSVF / PSVF / PAVF`` or ``zoo baselines``
    """
    spec = find_spec(env, label)
    key = spec.key if spec is not None else label
    if key not in PCVF_KEYS:
        return "zoo baselines"
    if key.startswith("cmp_"):
        return "Comparing PCAC"
    return "PCAC" if key.endswith("pcac") else "PSSVF / PSVF / PAVF"


def plot_panels(env: str, algos: list[str]) -> list[tuple[str, list[str]]]:
    """
    Split the curves of a figure into panels: one panel if they fit one palette, else one per family
    (:func:`curve_family`), in chunks of at most ``PANEL_CURVES``.

    :param env: Environment id
    :param algos: Run labels, without the references
    :return: (panel title, labels) for each panel
    """
    if len(algos) <= PANEL_CURVES:
        return [("", algos)]
    families: dict[str, list[str]] = {}
    for algo in algos:
        families.setdefault(curve_family(env, algo), []).append(algo)
    panels = []
    for family, labels in families.items():
        chunks = [labels[start : start + PANEL_CURVES] for start in range(0, len(labels), PANEL_CURVES)]
        for number, chunk in enumerate(chunks, 1):
            panels.append((family if len(chunks) == 1 else f"{family} ({number} of {len(chunks)})", chunk))
    return panels


def plot(results: Path, summary: pd.DataFrame, env: str, algos: list[str], x: str, path: Path, title: str) -> None:
    """
    Plot each run label's mean +/- std over seeds of the evaluation return: small multiples by family
    when the curves do not fit one panel (:func:`plot_panels`), TD3 and PPO on every panel as the
    reference (black and grey, dotted), zoo baselines dashed, PCVF runs solid, no colour twice in a panel.

    :param results: Results folder
    :param summary: Output of :func:`load_summary`
    :param env: Environment id
    :param algos: Run labels
    :param x: ``env_steps`` or ``wall_s``
    :param path: PNG file
    :param title: Plot title
    """
    rows = summary[summary.env == env]
    references = [algo for algo in REFERENCE_CURVES if algo in set(rows.algo)]
    panels = plot_panels(env, [algo for algo in algos if algo not in references])
    n_columns = 1 if len(panels) == 1 else 2
    n_rows = -(-len(panels) // n_columns)
    figure, axes = plt.subplots(
        n_rows,
        n_columns,
        figsize=(10 if n_columns == 1 else 14, 5 if n_columns == 1 else 4.2 * n_rows),
        squeeze=False,
        sharey=True,
    )
    # Each label's curves read once, the references' drawn on every panel
    curves_of = {algo: load_curves(results, env, algo, sorted(rows[rows.algo == algo].seed)) for algo in {*algos, *references}}
    ends = []
    for axis, (panel_title, labels) in zip(axes.flat, panels):
        for index, algo in enumerate([*labels, *references]):
            curves = curves_of[algo]
            if not curves:
                continue
            xs, mean, std = mean_curve(curves, x, "eval_mean")
            ends.append(xs[-1])
            if algo in references:
                color, linestyle = REFERENCE_COLORS[REFERENCE_CURVES.index(algo)], ":"
            else:
                color, linestyle = PANEL_PALETTE[index], "-" if curve_family(env, algo) != "zoo baselines" else "--"
            label = f"{algo} ({len(curves)} seed{'s' if len(curves) > 1 else ''})"
            axis.plot(xs, mean, color=color, linestyle=linestyle, label=label)
            axis.fill_between(xs, mean - std, mean + std, color=color, alpha=0.12)
        axis.set_title(panel_title, fontsize=10)
        axis.grid(alpha=0.3)
        axis.legend(
            fontsize=7 if n_columns > 1 else 8,
            loc="lower right" if n_columns > 1 else "center left",
            bbox_to_anchor=None if n_columns > 1 else (1.01, 0.5),
        )
        axis.set_xlabel("env steps" if x == "env_steps" else "training wall-clock (s, evaluations excluded)")
    for axis in axes.flat[len(panels) :]:
        axis.set_visible(False)
    # Budgets from 20k to 2M steps: a log axis (the evaluation at step 0 drops out of it)
    if ends and max(ends) > 20 * min(ends):
        for axis in axes.flat:
            axis.set_xscale("log")
    for axis in axes[:, 0]:
        axis.set_ylabel("evaluation return\n(deterministic, mean +/- std over seeds)")
    figure.suptitle(title)
    figure.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(path, dpi=100)
    plt.close(figure)


def return_by_wall(curves: list[pd.DataFrame], wall: float) -> float:
    """
    :param curves: Learning curves, one per seed
    :param wall: Training wall-clock seconds
    :return: Mean over seeds of each seed's last evaluation at or before ``wall`` seconds of training
    """
    return float(np.mean([curve.eval_mean[curve.wall_s <= wall].iloc[-1] for curve in curves]))


def wall_ratio(results: Path, summary: pd.DataFrame, env: str, suites: tuple[str, ...]) -> Optional[str]:
    """
    :param results: Results folder
    :param summary: Output of :func:`load_summary`
    :param env: Environment id
    :param suites: Run sets whose PCVF runs are compared (TD3 is always the ``halfcheetah`` set's), runs with a
        training-only env wrapper left out
    :return: The best PCVF run label's mean return at TD3's training wall-clock over TD3's final one, and the same
        at the end of the PCVF runs, if both ran
    """
    rows = summary[summary.env == env]
    means, seeds = rows.groupby("algo").eval_mean.mean(), rows.groupby("algo").seed.nunique()
    # A training-only env wrapper carries knowledge of the task that TD3 trained without
    labels = dict.fromkeys(
        spec.name
        for suite in suites
        for spec in SUITES[suite]
        if spec.env == env and spec.key in PCVF_KEYS and "train_env_wrapper" not in spec.params
    )
    pcvf = [label for label in labels if label in means]
    if "td3" not in means or not pcvf:
        return None
    sets = ", ".join(f"`{suite}`" for suite in suites)
    td3_wall = float(rows[rows.algo == "td3"].wall_s.median())
    by_wall = {
        algo: return_by_wall(load_curves(results, env, algo, sorted(rows[rows.algo == algo].seed)), td3_wall) for algo in pcvf
    }
    best_by_wall, best = max(pcvf, key=lambda algo: by_wall[algo]), max(pcvf, key=lambda algo: means[algo])
    counts = {algo: f"{seeds[algo]} seed{'s' if seeds[algo] > 1 else ''}" for algo in {best_by_wall, best, "td3"}}
    best_wall = float(rows[rows.algo == best].wall_s.median())
    return fill(
        "wall_ratio.md",
        td3_wall=f"{td3_wall:.0f}",
        sets=sets,
        best_by_wall=best_by_wall,
        by_wall_mean=f"{by_wall[best_by_wall]:.1f}",
        by_wall_seeds=counts[best_by_wall],
        td3_mean=f"{means['td3']:.1f}",
        td3_seeds=counts["td3"],
        by_wall_ratio=f"{by_wall[best_by_wall] / means['td3']:.2f}",
        best_wall=f"{best_wall:.0f}",
        wall_factor=f"{best_wall / td3_wall:.1f}",
        best=best,
        best_mean=f"{means[best]:.1f}",
        best_seeds=counts[best],
        best_ratio=f"{means[best] / means['td3']:.2f}",
    )


def section(results: Path, summary: pd.DataFrame, env: str, algos: list[str], name: str, output: Path, table_text: str) -> str:
    """
    :param results: Results folder
    :param summary: Output of :func:`load_summary`
    :param env: Environment id
    :param algos: Run labels
    :param name: File-name stem of the plots
    :param output: The markdown file (plots are linked relative to it)
    :param table_text: The runs' table (:func:`table`)
    :return: The table, the commands and the two plots, in markdown
    """
    plots = []
    for x, what in (("env_steps", "env steps"), ("wall_s", "wall-clock")):
        path = results / "plots" / f"{name}_{x}.png"
        title = f"{env}, {name} against {what}" if name != env else f"{env} against {what}"
        plot(results, summary, env, algos, x, path, title)
        plots.append(f"![{title}]({os.path.relpath(path, output.parent)})")
    return fill("runs.md", table=table_text, commands=commands(summary, env, algos), plots="\n\n".join(plots))


def in_suite_order(env: str, algos: set[str]) -> list[str]:
    """
    :param env: Environment id
    :param algos: Run labels
    :return: The labels in the order of ``SUITES``, labels of no suite last
    """
    order = [spec.name for specs in SUITES.values() for spec in specs if spec.env == env]
    return sorted(algos, key=lambda algo: (order.index(algo) if algo in order else len(order), algo))


def critic_diagnostics(path: Path) -> str:
    """
    :param path: ``critic_diagnostics.csv`` of :mod:`benchmarks.critic_diagnostics`
    :return: Its section: the rows as a markdown table, with the command that wrote them
    """
    rows = pd.read_csv(path)
    header = ["variant", "seed", "env steps", "sigma", "true return of the perturbed", "critic's value", "rank corr.",
              "actor: true / critic", "after actor steps on the frozen critic: true / critic change", "date"]  # fmt: skip
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for row in rows.itertuples():
        lines.append(
            f"| `{row.variant}` | {row.seed} | {steps_text(row.env_steps)} | {row.sigma} | {row.true_mean:.1f} | "
            f"{row.pred_mean:.1f} | {row.spearman:.2f} | {row.actor_true:.1f} / {row.actor_pred:.1f} | "
            f"{row.ascent_true_change:+.1f} / {row.ascent_pred_change:+.1f} | {row.date} |"
        )
    variants = " ".join(dict.fromkeys(rows.variant))
    seeds = " ".join(str(seed) for seed in sorted(set(rows.seed)))
    command = (
        f"`python -m benchmarks.critic_diagnostics --variants {variants} --seeds {seeds} "
        f"--timesteps {int(rows.env_steps.iloc[0])} --policies {int(rows.n_policies.iloc[0])} "
        f"--start-states {int(rows.start_states.iloc[0])} --ascent-steps {int(rows.ascent_steps.iloc[0])}`"
    )
    return fill("critic_diagnostics.md", command=command, table="\n".join(lines))


def mean_std_text(values: pd.Series) -> str:
    """:return: ``mean +/- std`` over the values (population std), or ``mean (1 seed)`` for one value"""
    return f"{values.mean():.1f} +/- {values.std(ddof=1):.1f}" if len(values) > 1 else f"{values.mean():.1f} (1 seed)"


def configurations_tried(summary: pd.DataFrame, env: str, key: str) -> int:
    """
    :param summary: Summary rows of the development seeds
    :param env: Environment id
    :param key: Zoo key
    :return: How many configurations of ``key`` were run on the development seeds of ``env``, the thesis's
        settings and every ablation and default candidate included
    """
    labels = set(summary[summary.env == env].algo)
    return sum(1 for label in labels if (spec := find_spec(env, label)) is not None and spec.key == key)


def headline(results: Path, test: pd.DataFrame, dev: pd.DataFrame, env: str) -> Optional[str]:
    """
    :param results: Results folder
    :param test: Summary rows of the test seeds
    :param dev: Summary rows of the development seeds
    :param env: Environment id
    :return: The headline table of the shipped defaults on the test seeds, or None without such rows
    """
    rows = test[test.env == env]
    if rows.empty:
        return None
    reevaluated = pd.read_csv(results / "final_policies.csv") if (results / "final_policies.csv").exists() else None
    header = ["key", "test seeds", "env steps", "final eval, mean +/- std", "IQM [95% CI]", "worst seed",
              "re-evaluated on 100 episodes", "target", "configurations tried on dev seeds"]  # fmt: skip
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    # The shipped defaults and the baselines: a run under its plain key (an earlier frozen default keeps its own label)
    shipped = [
        algo for algo in in_suite_order(env, set(rows.algo)) if (spec := find_spec(env, algo)) and spec.name == spec.key
    ]
    for algo in shipped:
        group = rows[rows.algo == algo].sort_values("seed")
        scores = group.eval_mean.to_numpy(dtype=float)
        iqm, low, high = iqm_interval(scores)
        spread = f" +/- {scores.std(ddof=1):.1f}" if len(scores) > 1 else " (1 seed)"
        interval = f"{iqm:.1f} [{low:.1f}, {high:.1f}]" if len(scores) > 1 else "-"
        again = "-"
        if reevaluated is not None:
            match = reevaluated[(reevaluated.env == env) & (reevaluated.algo == algo) & (reevaluated.episodes == 100)]
            match = match[match.seed.isin(group.seed)]
            if len(match):
                again = mean_std_text(match.eval_mean) + (f" ({len(match)} seeds)" if len(match) > 1 else "")
        target = HEADLINE_TARGETS.get((env, algo))
        target_text = "-" if target is None else f">= {target:g}"
        if (env, algo) in HEADLINE_FLOOR:
            target_text += f", no seed < {HEADLINE_FLOOR[(env, algo)]:g}"
        if env in BEST_KEY_TARGETS and algo in PCVF_KEYS:
            best_key = f"best key >= {BEST_KEY_TARGETS[env]:g}"
            target_text = best_key if target is None else f"{target_text}; {best_key}"
        spec = find_spec(env, algo)
        tried = configurations_tried(dev, env, spec.key) if spec is not None and spec.key in PCVF_KEYS else "-"
        lines.append(
            f"| `{algo}` | {seed_list(list(group.seed))} | {steps_text(float(group.env_steps.median()))} | "
            f"**{scores.mean():.1f}**{spread} | {interval} | {scores.min():.1f} | {again} | "
            f"{target_text} | {tried} |"
        )
    return "\n".join(lines)


def time_to_threshold(results: Path, summary: pd.DataFrame, env: str, algos: list[str]) -> Optional[str]:
    """
    :param results: Results folder
    :param summary: Summary rows of the seeds to count
    :param env: Environment id
    :param algos: Run labels
    :return: Per label and threshold, the training CPU seconds and env steps to its first evaluation at or
        above the threshold (median and range over the seeds that reached it), the CPU seconds of the
        evaluation before it (a run reached the threshold between the two), both medians' ratios to TD3's
        median time, or None without TD3 runs
    """
    header = ["algo", "threshold", "seeds that reached it", "CPU s, median [range]", "env steps, median [range]",
              "CPU s / TD3's", "evaluated every", "CPU s one evaluation earlier, median (/ TD3's)"]  # fmt: skip
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    td3_median: dict[float, float] = {}
    for algo in ["td3", *[algo for algo in algos if algo != "td3"]]:
        rows = summary[(summary.env == env) & (summary.algo == algo)]
        if rows.empty:
            continue
        curves = load_curves(results, env, algo, sorted(rows.seed))
        period = steps_text(float(np.median(np.concatenate([np.diff(curve.env_steps) for curve in curves]))))
        for threshold in thresholds(env):
            crossings = [found for curve in curves if (found := figures.crossing(curve, threshold)) is not None]
            if not crossings:
                lines.append(f"| `{algo}` | {threshold:g} | 0 of {len(curves)} | - | - | - | {period} | - |")
                continue
            cpu = np.array([first.cpu_s for _, first in crossings])
            cpu_before = float(np.median([before.cpu_s for before, _ in crossings]))
            steps = np.array([first.env_steps for _, first in crossings])
            if algo == "td3":
                td3_median[threshold] = float(np.median(cpu))
            td3_cpu = td3_median.get(threshold)
            ratio = f"{np.median(cpu) / td3_cpu:.2f}" if td3_cpu else "-"
            ratio_before = f" ({cpu_before / td3_cpu:.2f})" if td3_cpu else ""
            lines.append(
                f"| `{algo}` | {threshold:g} | {len(crossings)} of {len(curves)} | {np.median(cpu):.0f} "
                f"[{cpu.min():.0f}, {cpu.max():.0f}] | {steps_text(float(np.median(steps)))} "
                f"[{steps_text(float(steps.min()))}, {steps_text(float(steps.max()))}] | {ratio} | {period} | "
                f"{cpu_before:.0f}{ratio_before} |"
            )
    if not td3_median:
        return None
    return fill("time_to_threshold.md", table="\n".join(lines))


def final_policies(path: Path, summary: pd.DataFrame) -> str:
    """
    :param path: ``final_policies.csv`` of :mod:`benchmarks.final_policies`
    :param summary: The summary rows (for the runs' own final evaluation of the same seeds)
    :return: Its section: per run label and episode count, the final policies' returns over seeds, with the command
    """
    rows = pd.read_csv(path)
    header = ["env", "variant", "seeds", "episodes per seed", "final eval (own)", "final policy re-evaluated",
              "per seed", "10th percentile (mean over seeds)", "date"]  # fmt: skip
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for (env, algo, episodes), group in rows.groupby(["env", "algo", "episodes"], sort=False):
        group = group.sort_values("seed")
        own = summary[(summary.env == env) & (summary.algo == algo) & summary.seed.isin(group.seed)]
        lines.append(
            f"| {env} | `{algo}` | {seed_list(list(group.seed))} | {episodes} | {mean_std_text(own.eval_mean)} | "
            f"**{mean_std_text(group.eval_mean)}** | "
            f"{', '.join(f'{value:.1f}' for value in group.eval_mean)} | {group.eval_p10.mean():.1f} | {group.date.max()} |"
        )
    commands = ", ".join(
        f"`python -m benchmarks.final_policies --algos {' '.join(dict.fromkeys(group.algo))}"
        f"{'' if env == PENDULUM else f' --env {env}'} --episodes {episodes}`"
        for (env, episodes), group in rows.groupby(["env", "episodes"], sort=False)
    )
    own_episodes = "/".join(str(value) for value in sorted(set(summary[summary.algo.isin(rows.algo)].eval_episodes)))
    return fill(
        "final_policies.md",
        commands=commands,
        eval_seeds=", ".join(str(value) for value in sorted(set(rows.eval_seed))),
        own_episodes=own_episodes,
        table="\n".join(lines),
    )


def final_policy_angles(path: Path) -> str:
    """
    :param path: ``final_policy_episodes.csv`` of :mod:`benchmarks.final_policies` (Pendulum-v1)
    :return: Per run label, the final policies' mean episode return by start angle, and how often a pendulum that
        started above the horizontal went past it
    """
    episodes = pd.read_csv(path)
    quarter = np.minimum((episodes.start_angle.abs() // (np.pi / 4)).astype(int), 3)
    episodes = episodes.assign(quarter=quarter)
    bins = ["abs. start angle < pi/4", "pi/4 - pi/2", "pi/2 - 3pi/4", "3pi/4 - pi"]
    header = ["variant", "seeds", "episodes per seed", "all", *bins, "past the horizontal from above it"]
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for (algo, count), group in episodes.groupby(["algo", "episodes"], sort=False):
        seeds = sorted(set(group.seed))
        cells = []
        for index in range(len(bins)):
            in_bin = group[group.quarter == index]
            cells.append(f"{in_bin.episode_return.mean():.1f} ({len(in_bin) // len(seeds)})" if len(in_bin) else "-")
        above = group[group.start_angle.abs() < np.pi / 2]
        fell = (above.max_abs_angle > np.pi / 2).mean()
        lines.append(
            f"| `{algo}` | {seed_list(seeds)} | {count} | {group.episode_return.mean():.1f} | {' | '.join(cells)} | "
            f"{100 * fell:.0f}% of {len(above) // len(seeds)} |"
        )
    return fill("final_policy_angles.md", table="\n".join(lines))


def final_policy_flips(path: Path) -> str:
    """
    :param path: ``final_policy_flips.csv`` of :mod:`benchmarks.final_policies` (HalfCheetah-v5)
    :return: Per run label and seed, how often the final policy turned the cheetah over and what that cost
    """
    episodes = pd.read_csv(path)
    header = ["variant", "seed", "episodes", "mean return", "turned over", "mean return, turned over",
              "mean return, not turned over", "median step of turning over"]  # fmt: skip
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    runs = [
        (algo, *key, group)
        for algo, rows in episodes.groupby("algo", sort=False)
        for key, group in rows.groupby(["seed", "episodes"])
    ]
    for algo, seed, count, group in runs:
        over = group[group.flip_step >= 0]
        upright = group[group.flip_step < 0]
        lines.append(
            f"| `{algo}` | {seed} | {count} | {group.episode_return.mean():.1f} | {len(over)} | "
            f"{f'{over.episode_return.mean():.1f}' if len(over) else '-'} | "
            f"{f'{upright.episode_return.mean():.1f}' if len(upright) else '-'} | "
            f"{f'{over.flip_step.median():.0f}' if len(over) else '-'} |"
        )
    return fill("final_policy_flips.md", table="\n".join(lines))


def write_docs_pages(results: Path, summary: pd.DataFrame, docs: Path) -> None:
    """
    Write the documentation pages of ``DOCS_PAGES`` from their templates in ``benchmarks/templates/docs/``.

    :param results: Results folder
    :param summary: Output of :func:`load_summary`
    :param docs: Folder of the pages
    """
    results_figures = figures.Figures(results, summary)
    for page in DOCS_PAGES:
        (docs / page).write_text(figures.fill((TEMPLATES / "docs" / page).read_text(), results_figures))


def report(results: Path, output: Path, embeddings: Path, docs: Optional[Path] = None) -> str:
    """
    :param results: Results folder
    :param output: The markdown file to write
    :param embeddings: The embedding studies' markdown, linked when it exists
    :param docs: Folder of the documentation pages that quote results, to write too (None: not written)
    :return: The main page's markdown (the ablations go to ``RESULTS_ablations.md`` beside it)
    """
    summary = everything = load_summary(results)
    if docs is not None:
        write_docs_pages(results, everything, docs)
    today = datetime.date.today().isoformat()
    dates = sorted(set(summary.date))
    sections = []
    envs = sorted(set(summary.env), key=lambda env: (env != PENDULUM, env))
    test, summary = summary[summary.seed >= TEST_SEED], summary[summary.seed < TEST_SEED]
    for env in envs:
        headline_table = headline(results, test, summary, env)
        if headline_table:
            algos = in_suite_order(env, set(test[test.env == env].algo))
            sections.append(
                fill(
                    "test_seeds.md",
                    env=env,
                    test_seed=TEST_SEED,
                    headline=headline_table,
                    runs=section(results, test, env, algos, f"{env}_test", output, table(results, test, env, algos)),
                    time_to_threshold=time_to_threshold(results, test, env, algos) or "",
                )
            )
    if len(test):
        sections.append(fill("claims.md", table=claims.claims_table(results, test)))
    speed = speed_tables(results)
    if speed:
        sections.append(fill("speed.md", tables=speed))
    for env in envs:
        algos = [
            algo for algo in in_suite_order(env, set(summary[summary.env == env].algo)) if suite_of(env, algo) not in ABLATIONS
        ]
        if algos:
            ratio = wall_ratio(results, summary, env, HALFCHEETAH_SUITES) if env == HALFCHEETAH else None
            runs = section(results, summary, env, algos, env, output, table(results, summary, env, algos))
            sections.append(fill("development.md", env=env, runs=runs, wall_ratio=ratio or ""))
    studies = []
    for suite in ABLATIONS:
        env = SUITES[suite][0].env
        labels = [spec.name for spec in SUITES[suite] if spec.name in set(summary[summary.env == env].algo)]
        if labels:
            table_text = table(results, summary, env, labels, actors=suite == "ablation-actors")
            suite_file = FOLDER / f"{suite}.yml"
            ratio = wall_ratio(results, summary, env, (suite,)) if env == HALFCHEETAH else None
            studies.append(
                fill(
                    "ablation.md",
                    suite=suite,
                    env=env,
                    description=DESCRIPTIONS[suite],
                    suite_file=f"benchmarks/suites/{suite_file.name}",
                    suite_link=os.path.relpath(suite_file, output.parent),
                    runs=section(results, summary, env, labels, suite, output, table_text),
                    wall_ratio=ratio or "",
                )
            )
    if (results / "critic_diagnostics.csv").exists():
        studies.append(critic_diagnostics(results / "critic_diagnostics.csv"))
    if (results / "final_policies.csv").exists():
        studies.append(final_policies(results / "final_policies.csv", everything))
        if (results / "final_policy_episodes.csv").exists():
            studies.append(final_policy_angles(results / "final_policy_episodes.csv"))
        if (results / "final_policy_flips.csv").exists():
            studies.append(final_policy_flips(results / "final_policy_flips.csv"))
    write_page(
        output.with_name(ABLATIONS_PAGE),
        "RESULTS_ablations.md",
        today=today,
        main_page=output.name,
        sections="\n\n".join(studies),
    )
    embeddings_link = (
        f"- [{embeddings.name}]({os.path.relpath(embeddings, output.parent)}): the embedding studies"
        if embeddings.exists()
        else ""
    )
    return write_page(
        output,
        "RESULTS.md",
        today=today,
        suites=", ".join(f"`{name}`" for name in SUITES),
        first_date=dates[0],
        last_date=dates[-1],
        sections="\n\n".join(sections),
        ablations_page=ABLATIONS_PAGE,
        embeddings_link=embeddings_link,
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--results", type=Path, default=RESULTS, help="results folder of benchmarks.run")
    parser.add_argument("--output", type=Path, default=OUTPUT, help="markdown file to write")
    parser.add_argument("--embeddings", type=Path, default=EMBEDDINGS, help="markdown of the embedding studies, linked")
    parser.add_argument("--docs", type=Path, default=DOCS, help="folder of the documentation pages that quote results")
    args = parser.parse_args()
    report(args.results, args.output, args.embeddings, args.docs)
    print(f"wrote {args.output}, {args.output.with_name(ABLATIONS_PAGE)} and, in {args.docs}, {', '.join(DOCS_PAGES)}")


if __name__ == "__main__":
    main()
