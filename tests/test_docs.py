"""The README's examples are tests: every Python block runs, and its stdin CLI example works; the docs'
threshold table is the core's."""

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


def test_the_threshold_table_of_the_docs_is_the_core_s():
    text = (ROOT / "docs" / "schemes.md").read_text()
    section = re.split(r"^## \d+\. Thresholds$", text, flags=re.M)[1]
    table = dict(re.findall(r"^\| `([A-Z_]+)` \| ([^|]+) \|", section, re.M))
    spelled = {"2⁻²⁵⁰": 2.0**-250}
    assert set(table) == set(circlecut.THRESHOLDS)
    for name, value in circlecut.THRESHOLDS.items():
        written = table[name].strip()
        assert spelled.get(written) == value or float(written.replace(",", "")) == value, name


REFERENCE = ROOT / "docs" / "reference"
# What every public function and method documents (numpydoc's codes): its parameters, with types
# and descriptions, its return value and an example. The reference build (make docs) checks the
# same; this names what is missing without Sphinx.
REQUIRED = {"GL08", "PR01", "PR02", "PR03", "PR07", "PR10", "RT01", "RT03", "EX01", "SS01"}


def _reference_targets():
    text = "\n".join(p.read_text() for p in sorted(REFERENCE.glob("*.rst")))
    names = re.findall(r"^\.\. auto(?:function|class):: (\S+)", text, re.M)
    current = owner = ""
    targets = []
    for line in text.splitlines():
        module = re.match(r"\.\. currentmodule:: (\S+)", line)
        if module:
            current = module.group(1)
        found = re.match(r"\s*\.\. auto(function|class|method):: (\S+)", line)
        if not found:
            continue
        kind, name = found.groups()
        if kind == "method":
            targets.append(f"{owner}.{name}")
            continue
        full = name if "." in name and name.startswith("circlecut") else f"{current}.{name}"
        targets.append(full)
        if kind == "class":
            owner = full
    return names, targets


def test_the_reference_covers_every_public_callable():
    names, _ = _reference_targets()
    documented = {n.rsplit(".", 1)[-1] for n in names}
    errors = set(circlecut.errors.__all__)
    public = {
        n for n in circlecut.__all__ if callable(getattr(circlecut, n)) and n not in errors and not n.startswith("_")
    }
    public -= {"arcs"}  # the module, whose ArcSpline and fit have their page
    assert public <= documented, sorted(public - documented)


def test_every_documented_function_has_numpydoc_sections():
    validate = pytest.importorskip("numpydoc.validate")
    _, targets = _reference_targets()
    assert len(targets) >= 30
    missing = {}
    for target in targets:
        found = {code for code, _ in validate.validate(target)["errors"]} & REQUIRED
        if found:
            missing[target] = sorted(found)
    assert not missing, missing
