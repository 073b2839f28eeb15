"""
The hyperparameter files of the rl-zoo3 front ends (``<key>.yml``, ``embeddings/<name>.yml``).

This top-level folder is their only copy. setup.cfg installs it as the package ``sb3_pcvf.hyperparams``
(``package_dir``): the wheel holds the files under ``sb3_pcvf/hyperparams/``, an editable install reads
this folder itself, and the front ends find it with ``importlib.resources.files("sb3_pcvf.hyperparams")``.
This file makes it a regular package, which the editable install's import finder needs.
"""
