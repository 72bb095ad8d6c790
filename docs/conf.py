"""Sphinx configuration: the Markdown pages of docs/ (myst-parser) and the API reference (numpydoc).

Build with ``sphinx-build -W -b html docs docs/_build/html`` (the ``docs`` extra).
"""

import antibend

project = "antibend"
author = "antibend contributors"
copyright = "antibend contributors"
release = antibend.__version__ if hasattr(antibend, "__version__") else "0.1.0"

extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "numpydoc",
]
source_suffix = {".md": "markdown", ".rst": "restructuredtext"}
root_doc = "index"
exclude_patterns = ["_build"]
templates_path = ["_templates"]

# Markdown: heading anchors so that [text](#a-heading) and [text](page.md#a-heading) resolve.
myst_heading_anchors = 3
myst_enable_extensions = ["dollarmath"]

# API reference: one page per public module, generated from the docstrings.
autosummary_generate = True
autosummary_imported_members = False
autodoc_typehints = "none"  # the numpydoc Parameters sections carry the types and units
autodoc_member_order = "bysource"
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False

html_theme = "alabaster"
html_title = "antibend"

# Each object is documented once, in the module that defines it (packages re-export names in
# their __all__; documenting those again would describe one object twice).
autodoc_default_options = {"ignore-module-all": True}
