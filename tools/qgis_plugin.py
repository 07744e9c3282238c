"""Builds the QGIS plugin zip (``make qgis-plugin``): ``hosts/qgis/circlecut_qgis`` with the circlecut
package it runs in its ``ext`` folder (the Python sources and the native core built for this
platform), and the crate's version in its metadata. QGIS installs it with *Plugins → Manage and
Install Plugins → Install from ZIP*; nothing else is needed beside QGIS (which brings numpy).

    python tools/qgis_plugin.py out/circlecut-qgis.zip
"""

from __future__ import annotations

import os
import re
import sys
import zipfile
from pathlib import Path

ROOT = Path(__file__).parents[1]
PLUGIN = ROOT / "hosts" / "qgis" / "circlecut_qgis"
PACKAGE = ROOT / "python" / "circlecut"


def files() -> dict[str, bytes]:
    """Every file of the zip by its name in it."""
    import circlecut

    out: dict[str, bytes] = {}
    for path in sorted(PLUGIN.rglob("*")):
        if path.is_file() and "__pycache__" not in path.parts:
            data = path.read_bytes()
            if path.name == "metadata.txt":
                data = re.sub(rb"(?m)^version=.*$", f"version={circlecut.__version__}".encode(), data)
            out[f"circlecut_qgis/{path.relative_to(PLUGIN)}"] = data
    natives = list(PACKAGE.glob("_native*.so")) + list(PACKAGE.glob("_native*.pyd"))
    if not natives:
        raise SystemExit("the native core is not built: run make install first")
    for path in sorted(PACKAGE.rglob("*")):
        kept = path.suffix in (".py", ".pyi", ".so", ".pyd", ".typed")
        if path.is_file() and "__pycache__" not in path.parts and kept:
            out[f"circlecut_qgis/ext/circlecut/{path.relative_to(PACKAGE)}"] = path.read_bytes()
    return out


def main(argv: list[str]) -> int:
    target = Path(argv[0] if argv else ROOT / "out" / "circlecut-qgis.zip")
    target.parent.mkdir(parents=True, exist_ok=True)
    partial = target.with_name(f".{target.name}.{os.getpid()}.tmp")
    with zipfile.ZipFile(partial, "w", zipfile.ZIP_DEFLATED) as archive:
        for name, data in files().items():
            archive.writestr(name, data)
    os.replace(partial, target)  # a whole zip, or the old one
    print(f"the QGIS plugin: {target}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
