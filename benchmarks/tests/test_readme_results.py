"""The README's results table quotes the generated benchmarks/RESULTS.md, figure for figure."""

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
HEADLINE = "## Pendulum-v1: the defaults on test seeds"


def table_rows(text: str) -> dict[str, list[str]]:
    """
    :param text: Markdown holding tables whose rows start with a backquoted key
    :return: Each key's first row, as its cells (the key cell left out)
    """
    rows: dict[str, list[str]] = {}
    for line in text.splitlines():
        match = re.match(r"\| `([^`]+)`[^|]*\|(.*)\|$", line)
        if match:
            rows.setdefault(match.group(1), [cell.strip().replace("**", "") for cell in match.group(2).split("|")])
    return rows


def test_readme_table_quotes_the_generated_pendulum_headline():
    results = (ROOT / "benchmarks" / "RESULTS.md").read_text()
    section = results.split(HEADLINE)[1].split("\n## ")[0]
    headline_table, _, rest = section.partition("\n\n| algo |")
    headline = table_rows(headline_table)
    threshold = table_rows(rest.split("Time to threshold")[1])
    readme = table_rows((ROOT / "README.md").read_text().split("## Results")[1].split("\n## ")[0])
    assert set(readme) == set(headline) and readme
    for key, cells in readme.items():
        # README: steps, final eval, IQM, re-evaluated, seeds that reached -200, CPU s to -200, target
        # RESULTS: seeds, env steps, final eval, IQM, worst seed, re-evaluated, target, configurations tried
        _, steps, final, iqm, _, again, *_ = headline[key]
        assert cells[:3] == [steps, final, iqm], key
        assert cells[3].split(" (")[0] == again.split(" (")[0], key
        # time to threshold: threshold, seeds that reached it, CPU s median [range], ...
        reached, cpu = threshold[key][1], threshold[key][2].split(" [")[0]
        assert cells[4:6] == [reached, cpu], key
