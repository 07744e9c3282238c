"""The API reference, built by ``make docs`` from the package's own docstrings (numpydoc sections).

The build fails on any warning, and numpydoc checks that every public function documents its
parameters, its return value and an example.
"""

import circlecut

project = "circlecut"
release = version = circlecut.__version__
copyright = "the circlecut authors"
extensions = ["sphinx.ext.autodoc", "sphinx.ext.autosummary", "numpydoc"]
autosummary_generate = False
autodoc_typehints = "none"
autodoc_member_order = "bysource"
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False
# What every documented function must have: no undocumented or unknown parameter, a parameter's
# type and description, a Returns section where something is returned, and an example.
numpydoc_validation_checks = {"GL08", "PR01", "PR02", "PR03", "PR07", "PR10", "RT01", "RT03", "EX01", "SS01"}
# Properties and the error classes are documented by one line each.
numpydoc_validation_exclude = {r"\.errors\.", r"ArcSpline\.(starts|ends|centres|sweeps|is_arc|radii|bulges)$"}
html_theme = "alabaster"
html_title = f"circlecut {release}"
exclude_patterns = ["_build"]
