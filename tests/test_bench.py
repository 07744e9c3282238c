"""The benchmark harness runs (on tiny inputs: speed is measured by `make bench`, never asserted)."""

import subprocess
import sys
from pathlib import Path

import pytest

BENCH = Path(__file__).parents[1] / "bench" / "run.py"


@pytest.mark.slow
def test_the_harness_runs_every_workload_on_tiny_inputs():
    result = subprocess.run([sys.executable, str(BENCH), "--smoke"], capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr
    table = result.stdout
    for workload in ("(a) 1 level", "(a) 5 levels", "(b) 100k × 8, 3 levels", "(c) 10k × 100 open, 4 levels"):
        assert f"| {workload} | circlecut lian4" in table and f"| {workload} | numpy chaikin" in table
    assert table.count("| circlecut chaikin") + table.count("circlecut chaikin, batch") >= 8
