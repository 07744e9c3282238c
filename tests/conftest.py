"""Hypothesis profiles: random examples by default, a fixed sequence under CI (CI=true) so that a run
there is reproducible; HYPOTHESIS_PROFILE picks one explicitly."""

import os

from hypothesis import settings

settings.register_profile("ci", derandomize=True, database=None, print_blob=True)
settings.register_profile("dev", print_blob=True)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci" if os.environ.get("CI") else "dev"))
