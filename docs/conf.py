"""Sphinx configuration of the pymoo-abc documentation.

Build with ``docs/build.sh`` (``sphinx-build -W --keep-going -b html docs docs/_build/html``).
The gallery runs every ``examples/plot_*.py`` script; other scripts in ``examples/`` (benchmarks,
comparisons) are neither executed nor rendered.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

DOCS = Path(__file__).resolve().parent
sys.path.insert(0, str(DOCS))  # for the local modules sg_scrapers and param_table
os.environ.setdefault("MPLBACKEND", "Agg")

import problems  # noqa: E402,F401
import pymoo_abc  # noqa: E402,F401  (fail early when the package is not installed)

project = "pymoo-abc"
author = "the pymoo-abc authors"
copyright = "2026, the pymoo-abc authors"  # noqa: A001
try:
    from importlib.metadata import version as _version

    release = _version("pymoo-abc")
except Exception:  # pragma: no cover - not installed as a distribution
    release = "0.1.0"
version = ".".join(release.split(".")[:2])

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "sphinx.ext.viewcode",
    "numpydoc",
    "sphinx_gallery.gen_gallery",
    "param_table",  # docs/param_table.py: ``.. parameter-table:: pymoo_abc.AMOABC``
]

templates_path = ["_templates"]
exclude_patterns = ["_build", "Thumbs.db", ".DS_Store", "build.sh", "**/*.md5", "defaults_*.rst",
                    "auto_examples/*.ipynb", "auto_examples/*.py", "auto_examples/*.zip"]
default_role = "obj"
nitpicky = False

# -- autodoc / autosummary / numpydoc -------------------------------------------------------
autosummary_generate = True
autosummary_imported_members = False
autodoc_default_options = {"members": True, "inherited-members": False, "show-inheritance": True}
autodoc_typehints = "none"  # numpydoc sections already give the types
autodoc_preserve_defaults = True  # signatures show FLOAT_RANDOM_SAMPLING, not an object repr
autodoc_member_order = "bysource"
numpydoc_show_class_members = False
numpydoc_show_inherited_class_members = False
numpydoc_class_members_toctree = False
numpydoc_attributes_as_param_list = True
numpydoc_xref_param_type = False


def _public_objects() -> set[int]:
    """ids of the objects documented under their public names in api.rst."""
    import problems.plot
    import pymoo_abc.phi

    objs = [getattr(pymoo_abc, n) for n in pymoo_abc.__all__]
    objs += [getattr(problems, n) for n in problems.__all__]
    objs += [pymoo_abc.phi.get_phi, problems.plot.FrontPlot]
    return {id(o) for o in objs if callable(o)}


_PUBLIC = _public_objects()


def _skip_public_on_module_pages(app, what, name, obj, skip, options):
    """Module pages document only what is not already documented under a public name."""
    if what == "module" and id(obj) in _PUBLIC:
        return True
    return None


def setup(app):
    app.connect("autodoc-skip-member", _skip_public_on_module_pages)


# -- sphinx-gallery -------------------------------------------------------------------------
sphinx_gallery_conf = {
    "examples_dirs": "../examples",
    "gallery_dirs": "auto_examples",
    # Execute only plot_*.py ...
    "filename_pattern": r"/plot_",
    # ... and do not even render the other scripts of examples/ (benchmarks, comparisons).
    "ignore_pattern": r"^(?!plot_).*\.py$",
    "within_subsection_order": "FileNameSortKey",
    "image_scrapers": ("matplotlib", "sg_scrapers"),
    "reset_modules": ("matplotlib",),
    "matplotlib_animations": False,
    "download_all_examples": False,
    "remove_config_comments": True,
    "abort_on_example_error": False,
    "only_warn_on_example_error": False,
    "show_memory": False,
    "plot_gallery": "True",
    "capture_repr": ("_repr_html_", "__repr__"),
    "min_reported_time": 1,
}

# -- HTML -----------------------------------------------------------------------------------
html_theme = "alabaster"
html_theme_options = {
    "description": "Artificial bee colonies for pymoo, and multi-robot path planning",
    "page_width": "1100px",
    "sidebar_width": "230px",
    "fixed_sidebar": True,
    "show_relbars": True,
}
html_static_path: list[str] = ["_static"]
html_title = f"pymoo-abc {release}"
