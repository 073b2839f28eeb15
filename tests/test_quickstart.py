import re
import subprocess
import sys


def test_quickstart_trains_and_prints_evaluation(tmp_path):
    result = subprocess.run(
        [sys.executable, "-m", "sb3_pcvf", "--timesteps", "400", "--eval-episodes", "1", "--save", str(tmp_path / "m")],
        capture_output=True,
        text=True,
        check=True,
        cwd=tmp_path,
    )
    assert re.search(r"evaluation return -?\d+\.\d \+/- \d+\.\d over 1 episodes", result.stdout)
    assert (tmp_path / "m.zip").exists()


def test_quickstart_rejects_bad_budget(tmp_path):
    result = subprocess.run([sys.executable, "-m", "sb3_pcvf", "--timesteps", "0"], capture_output=True, text=True, cwd=tmp_path)
    assert result.returncode != 0 and "--timesteps must be > 0" in result.stderr
