"""The README's examples are tests: every Python block runs, and its stdin CLI example works."""

import json
import re
import subprocess
import sys
from pathlib import Path

README = (Path(__file__).parents[1] / "README.md").read_text()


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
