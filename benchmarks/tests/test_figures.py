"""Figures quoted by pages are filled in from the results, never typed."""

from pathlib import Path

import pandas as pd
import pytest

from benchmarks.figures import Figures, fill, parse_seeds


@pytest.fixture
def results(tmp_path: Path) -> Path:
    pd.DataFrame(
        {
            "env": ["Pendulum-v1"] * 5,
            "algo": ["run"] * 3 + ["single", "run"],
            "seed": [0, 1, 2, 0, 100],
            "eval_mean": [-100.0, -200.0, -300.0, -150.0, -900.0],
        }
    ).to_csv(tmp_path / "summary.csv", index=False)
    pd.DataFrame({"env": ["Pendulum-v1"] * 2, "algo": ["run"] * 2, "seed": [0, 1], "eval_mean": [-110.0, -130.0]}).to_csv(
        tmp_path / "final_policies.csv", index=False
    )
    pd.DataFrame({"variant": ["thesis", "thesis"], "sigma": [0.03, 0.1], "spearman": [0.653, 0.535]}).to_csv(
        tmp_path / "critic_diagnostics.csv", index=False
    )
    curves = tmp_path / "Pendulum-v1" / "run"
    curves.mkdir(parents=True)
    for seed, late in [(0, -100.0), (1, -300.0)]:
        pd.DataFrame(
            {
                "env_steps": [0, 50, 80, 100],
                "eval_mean": [-1000.0, -500.0, late, late],
                "actors_mean": [0, 0, 0, late * 2],
                "cpu_s": [0.0, 5.0, 8.0, 10.0],
            }
        ).to_csv(curves / f"seed{seed}.csv", index=False)
    return tmp_path


def test_figures_are_filled_from_the_results(results):
    figures = Figures(results, pd.read_csv(results / "summary.csv"))
    template = (
        "{Pendulum-v1/run:final} on {Pendulum-v1/run:seeds}; {Pendulum-v1/run:final@0-1}; {Pendulum-v1/single:final}; "
        "{Pendulum-v1/run:reeval}; {Pendulum-v1/run:initial}; {Pendulum-v1/run:last_quarter}; {Pendulum-v1/run:actors_mean}; "
        "{Pendulum-v1/run:per_seed@100}; {Pendulum-v1/run:solve_cpu_s}; {critic/thesis:spearman@0.1}; {{literal}}"
    )
    # Sample std (ddof=1) over the development seeds; test seeds only where named
    assert fill(template, figures) == (
        "-200.0 +/- 100.0 on 0-2; -150.0 +/- 70.7; -150.0; -120.0 +/- 14.1; -1000.0 +/- 0.0; -200.0 +/- 141.4; -400.0 +/- 282.8; "
        "-900.0; 8 s (1 of 2 seeds); 0.54; {literal}"
    )


@pytest.mark.parametrize(
    "field, message",
    [
        ("{Pendulum-v1/missing:final}", "no 'final' figure of Pendulum-v1/missing"),
        ("{Pendulum-v1/run:final@7}", "no 'final' figure of Pendulum-v1/run on seeds 7"),
        ("{Pendulum-v1/run:median}", "unknown statistic 'median'"),
        ("{Pendulum-v1:final}", "a figure is named <env>/<label>"),
        ("{critic/thesis:spearman@0.3}", "no 'spearman' of variant 'thesis' at sigma '0.3'"),
    ],
)
def test_a_figure_without_data_is_an_error(results, field, message):
    figures = Figures(results, pd.read_csv(results / "summary.csv"))
    with pytest.raises(KeyError, match=message):
        fill(field, figures)


def test_seed_ranges():
    assert parse_seeds("0-2,5") == [0, 1, 2, 5]
    assert parse_seeds("100") == [100]


def test_committed_docs_pages_are_their_templates_filled():
    # A page edited by hand, or results committed without rerunning the report, would differ
    pytest.importorskip("rliable", reason="the bench extra is not installed: pip install -e .[bench]")
    from benchmarks import report

    summary = report.load_summary(report.RESULTS)
    results_figures = Figures(report.RESULTS, summary)
    for page in report.DOCS_PAGES:
        expected = fill((report.TEMPLATES / "docs" / page).read_text(), results_figures)
        assert (report.DOCS / page).read_text() == expected, f"docs/{page}: run python -m benchmarks.report"
