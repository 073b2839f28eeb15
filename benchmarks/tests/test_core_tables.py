"""The speed and option tables: figures and targets as the benchmarks recorded them."""

import json
import shutil
from pathlib import Path

from benchmarks.core_tables import RESULTS, options_table, speed_tables


def test_speed_tables_show_the_recorded_targets(tmp_path: Path):
    throughput = json.loads((RESULTS / "throughput.json").read_text())
    throughput.update(pcac_cpu_steps_per_s=1234.4, pcac_cpu_steps_per_s_target=3000.0, speed_ratio_target=50.0)
    (tmp_path / "throughput.json").write_text(json.dumps(throughput))
    text = speed_tables(tmp_path)
    line = next(line for line in text.splitlines() if "State PCAC (Table 1) env steps/s" in line)
    assert line.endswith("| 1234 | >= 3,000 |")
    ratio = next(line for line in text.splitlines() if line.startswith("| PCAC / TD3, training rates in CPU time"))
    assert ratio.endswith(f"| {throughput['speed_ratio_pcac_over_td3_cpu']:.1f}x | >= 50x |")
    assert "MFLOP" not in text

    shutil.copy(RESULTS / "critic_step.json", tmp_path)
    critic_step = json.loads((RESULTS / "critic_step.json").read_text())
    text = speed_tables(tmp_path)
    current = critic_step["current"]
    assert (
        f"computes {critic_step['critic_step_mflop']:.0f} MFLOP (forward and backward, counted analytically) in "
        f"{current['critic_cpu_ms']:.1f} ms of CPU time, {current['critic_cpu_gflop_per_s']:.1f} GFLOP/s" in text
    )


def test_speed_tables_are_empty_without_results(tmp_path: Path):
    assert speed_tables(tmp_path) == ""


def test_options_table_gives_the_sample_std_over_seeds():
    rows = [
        dict(variant="thesis", seed=str(seed), env_steps="100000", eval_mean=str(value), date="2026-12-13")
        for seed, value in ((0, -100.0), (1, -200.0))
    ]
    rows.append(dict(variant="time_feature", seed="0", env_steps="100000", eval_mean="-150.0", date="2026-12-13"))
    table = options_table(rows).splitlines()
    # ddof=1: the two seeds' spread is 70.7, not the population's 50
    assert "| thesis | 100000 | 0, 1 | -150 +/- 71 | 2026-12-13 |" in table
    assert "| time_feature | 100000 | 0 | -150 (one seed) | 2026-12-13 |" in table
