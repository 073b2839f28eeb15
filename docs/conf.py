"""Sphinx configuration of the sb3-pcvf documentation."""

import os
import sys

# Document the checkout these docs belong to, whether or not the package is installed from it
sys.path.insert(0, os.path.abspath(".."))

import sb3_pcvf  # noqa: E402

project = "sb3-pcvf"
author = "The sb3-pcvf developers"
copyright = "2026, The sb3-pcvf developers"
release = sb3_pcvf.__version__
version = ".".join(release.split(".")[:2])

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.viewcode",
]

templates_path: list[str] = []
exclude_patterns = ["_build"]
root_doc = "index"
language = "en"

# The docstrings use reST ``:param x:`` fields; types come from the annotations
autodoc_member_order = "bysource"
autodoc_typehints = "description"
autodoc_class_signature = "mixed"
autoclass_content = "class"

pygments_style = "sphinx"
html_theme = "sphinx_rtd_theme"
html_title = f"sb3-pcvf {release}"
html_show_sourcelink = False
