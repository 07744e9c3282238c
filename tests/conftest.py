"""Hypothesis profiles, and the markers of the suite.

Profiles: random examples by default, a fixed sequence under CI (CI=true) so that a run there is
reproducible, fewer fixed examples for `make check` (CIRCLECUT_CHECK=1); HYPOTHESIS_PROFILE picks one
explicitly.

Markers (pyproject.toml lists them): ``slow`` (a case of several seconds or more), ``gis`` (needs
the gis extra: shapely, GeoPandas, pyarrow, pyogrio), ``postgres`` (starts a PostGIS server).
`make test` runs every case; `make check` runs the first slow case of each module, so that the
developer's loop stays within a few minutes and still touches every module.
"""

import os

import pytest
from hypothesis import settings

settings.register_profile("ci", derandomize=True, database=None, print_blob=True)
settings.register_profile("dev", print_blob=True)
settings.register_profile("check", max_examples=20, derandomize=True, database=None, print_blob=True)
CHECK = os.environ.get("CIRCLECUT_CHECK") == "1"
settings.load_profile(
    os.environ.get("HYPOTHESIS_PROFILE", "check" if CHECK else "ci" if os.environ.get("CI") else "dev")
)

#: Modules every test of which needs the gis extra.
GIS_MODULES = ("test_datasets.py", "test_geo.py", "test_real_data.py")


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    for item in items:
        if item.path.name in GIS_MODULES:
            item.add_marker(pytest.mark.gis)
    if not CHECK:
        return
    kept, dropped, seen = [], [], set()
    for item in items:
        key = item.path
        if item.get_closest_marker("slow") and key in seen:
            dropped.append(item)
        else:
            if item.get_closest_marker("slow"):
                seen.add(key)
            kept.append(item)
    if dropped:
        config.hook.pytest_deselected(items=dropped)
        items[:] = kept
