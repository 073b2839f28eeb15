"""``sb3-pcvf SCRIPT ...``: the sb3-pcvf front ends and rl-zoo3's plot scripts under one command."""

import importlib
import sys

# Script -> (module, function); imported on use, so that training needs no plotting library
SCRIPTS: dict[str, tuple[str, str]] = {
    "train": ("sb3_pcvf.train", "train"),
    "enjoy": ("sb3_pcvf.enjoy", "enjoy"),
    "plot_train": ("rl_zoo3.plots.plot_train", "plot_train"),
    "plot_from_file": ("rl_zoo3.plots.plot_from_file", "plot_from_file"),
    "all_plots": ("rl_zoo3.plots.all_plots", "all_plots"),
}


def main() -> None:
    """Run ``sb3-pcvf SCRIPT ARGS...``, where SCRIPT is one of ``SCRIPTS``."""
    if len(sys.argv) < 2 or sys.argv[1] not in SCRIPTS:
        sys.exit(f"usage: sb3-pcvf {{{','.join(SCRIPTS)}}} [ARGS...]")
    module, function = SCRIPTS[sys.argv.pop(1)]
    getattr(importlib.import_module(module), function)()


if __name__ == "__main__":
    main()
