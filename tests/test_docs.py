"""The README's examples are tests: every Python block runs, and its stdin CLI example works; the docs'
tolerance table is the core's."""

import json
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import circlecut

ROOT = Path(__file__).parents[1]
README = (ROOT / "README.md").read_text()


def test_readme_python_blocks_run():
    blocks = re.findall(r"```python\n(.*?)```", README, re.S)
    assert len(blocks) >= 2
    namespace = {}
    for block in blocks:
        exec(compile(block, "README.md", "exec"), namespace)
    assert namespace["curve"].shape == (256, 2)


def test_readme_cli_example_runs():
    line = next(t for t in README.splitlines() if t.startswith("echo ") and "circlecut smooth -" in t)
    data, command = line.split(" | ")
    args = command.split(">")[0].split()[1:]
    exe = Path(sys.executable).with_name("circlecut")
    result = subprocess.run([str(exe), *args], input=data[len("echo '") : -1], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    assert len(json.loads(result.stdout)) == 3 * 2**5  # a bare list in, a bare list out


@pytest.mark.slow
def test_every_command_line_example_of_the_readme_runs(tmp_path):
    """Each line of the README's command-line blocks, run as written from a copy of the clone's
    examples, exits 0 (the circlecut of this environment first on the PATH)."""
    import os
    import shutil

    root = Path(__file__).parents[1]
    shutil.copytree(root / "examples", tmp_path / "examples")
    blocks = [b for b in re.findall(r"```sh\n(.*?)```", README, re.S) if "circlecut " in b]
    commands = [
        line for block in blocks for line in block.splitlines() if line.strip().startswith(("circlecut", "echo"))
    ]
    assert len(commands) >= 8
    env = {**os.environ, "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}"}
    for command in commands:
        result = subprocess.run(
            ["bash", "-c", f"set -o pipefail; {command}"],
            cwd=tmp_path,
            env=env,
            capture_output=True,
            text=True,
            timeout=300,
        )
        assert result.returncode == 0, f"{command}\n{result.stderr}"
        assert "Traceback" not in result.stderr, command
    # What the SVG example's comment says: the drawing changes, and its triangle is its incircle.
    from circlecut import formats
    from circlecut.analysis import incircle

    before = formats.read((tmp_path / "examples" / "drawing.svg").read_text(), "svg").curves[0].points
    after = formats.read((tmp_path / "smooth.svg").read_text(), "svg").curves[0].points
    centre, radius = incircle(before)
    assert len(after) > 10 * len(before)
    # Lian's level-5 polygon is tangent to the circle, so its vertices lie just outside it.
    distance = np.hypot(*(after - centre).T)
    assert distance.min() >= radius * (1 - 1e-9) and distance.max() < radius * (1 + 2e-3)


def test_the_tolerance_table_of_the_docs_is_the_core_s():
    text = (ROOT / "docs" / "schemes.md").read_text()
    section = re.split(r"^## \d+\. Tolerances$", text, flags=re.M)[1]
    table = dict(re.findall(r"^\| `([A-Z_]+)` \| ([^|]+) \|", section, re.M))
    spelled = {"2⁻²⁵⁰": 2.0**-250}
    assert set(table) == set(circlecut.TOLERANCES)
    for name, value in circlecut.TOLERANCES.items():
        written = table[name].strip()
        assert spelled.get(written) == value or float(written.replace(",", "")) == value, name
