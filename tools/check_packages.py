"""Checks what `make package` built: the wheel and sdist in OUT/dist and the npm tarball listed in
OUT/npm-pack.json hold what users need (the native module, its stubs and py.typed; the built library
and its types), and all three packages carry the crate's one version.

    .venv/bin/python tools/check_packages.py out
"""

from __future__ import annotations

import json
import re
import sys
import tarfile
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def crate_version() -> str:
    match = re.search(r'^version = "([^"]+)"', (ROOT / "Cargo.toml").read_text(), re.M)
    if not match:
        raise SystemExit("Cargo.toml has no workspace version")
    return match.group(1)


def main(out: Path) -> int:
    version = crate_version()
    problems = []
    wheels = sorted((out / "dist").glob("*.whl"))
    sdists = sorted((out / "dist").glob("*.tar.gz"))
    if len(wheels) != 1 or len(sdists) != 1:
        problems.append(f"expected one wheel and one sdist in {out / 'dist'}, found {wheels + sdists}")
    for wheel in wheels:
        with zipfile.ZipFile(wheel) as archive:
            names = archive.namelist()
        for needed in ("circlecut/py.typed", "circlecut/_native.pyi", "circlecut/formats/geojson.py"):
            if needed not in names:
                problems.append(f"{wheel.name} lacks {needed}")
        if not any(re.fullmatch(r"circlecut/_native\..*(so|pyd)", n) for n in names):
            problems.append(f"{wheel.name} lacks the native module")
        if f"-{version}-" not in wheel.name:
            problems.append(f"{wheel.name} is not version {version}")
    for sdist in sdists:
        with tarfile.open(sdist) as archive:
            names = archive.getnames()
        if not any(n.endswith("crates/circlecut/src/lib.rs") for n in names):
            problems.append(f"{sdist.name} lacks the Rust core")
        if f"-{version}." not in sdist.name:
            problems.append(f"{sdist.name} is not version {version}")
    pack = json.loads((out / "npm-pack.json").read_text())[0]
    files = {f["path"] for f in pack["files"]}
    for needed in ("lib/index.js", "lib/index.d.ts", "lib/registry.js", "package.json", "README.md", "LICENSE"):
        if needed not in files:
            problems.append(f"the npm package lacks {needed}")
    if pack["version"] != version:
        problems.append(f"the npm package is version {pack['version']}, the crate {version}")
    for problem in problems:
        print(f"package: {problem}")
    if not problems:
        print(f"packages: crate, wheel, sdist and npm tarball, all version {version}")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(Path(sys.argv[1] if len(sys.argv) > 1 else "out")))
