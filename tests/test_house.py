"""The house rules of CONTRIBUTING.md: every registered scheme has its five files, every core error
kind its exception class, and the Python package imports only downwards, without cycles."""

import ast
import re
from pathlib import Path

import pytest

import circlecut
from circlecut import _native, errors

ROOT = Path(__file__).parents[1]
PACKAGE = ROOT / "python" / "circlecut"
SCHEMES = [s["name"] for s in circlecut.schemes()]
DOCS = (ROOT / "docs" / "schemes.md").read_text()


@pytest.mark.parametrize("name", SCHEMES)
def test_every_registered_scheme_has_its_files(name):
    info = next(s for s in circlecut.schemes() if s["name"] == name)
    assert (ROOT / "tests" / "vectors" / f"{name}.json").exists(), "golden vectors: run make vectors"
    assert re.search(rf"^(#+ .*|\| )`{name}`", DOCS, re.M), f"docs/schemes.md has no section or row on `{name}`"
    if not info["linear"]:
        assert (ROOT / "web" / "src" / "rules" / f"{name}.ts").exists(), "the TypeScript rule"
        assert f'"./{name}.js"' in (ROOT / "web" / "src" / "rules" / "index.ts").read_text()
    assert info["caveats"], "the registry entry says which data the scheme does not suit"
    from circlecut.paper.findings import EVIDENCE

    for caveat, evidence in zip(info["caveats"], info["evidence"], strict=True):
        assert evidence in EVIDENCE, f"caveat {caveat!r}: its evidence {evidence!r} is no measurement of the findings"


def test_every_core_error_kind_has_its_class():
    kinds = [kind for kind, _ in _native.error_templates() if kind != "curve"]
    assert sorted(kinds) == sorted(errors.KINDS)
    for kind in kinds:
        made = errors.from_core(kind, "a {thing} at {where}", {"thing": "problem", "where": "x"}, 3, 7)
        assert (made.kind, made.index, made.curve) == (kind, 3, 7)
        assert (made.detail, str(made)) == ("a problem at x", "curve 7: a problem at x")
        assert made.values == {"thing": "problem", "where": "x"}
        assert isinstance(made, errors.InputError) or kind in ("allocation", "interrupted")
    assert issubclass(errors.AllocationError, MemoryError)
    assert not issubclass(errors.InternalError, ValueError)


def _imports(path: Path) -> set[str]:
    """The circlecut modules ``path`` imports, at any depth of the file, as dotted names."""
    module = ".".join(path.relative_to(PACKAGE.parent).with_suffix("").parts).removesuffix(".__init__")
    package = module if path.name == "__init__.py" else module.rsplit(".", 1)[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            names = [f"{target}.{alias.name}" for alias in node.names]
            found.update(n if _is_module(n) else target for n in names)
        elif isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
    return {name.removesuffix(".__init__") for name in found if name.startswith("circlecut")}


def _is_module(dotted: str) -> bool:
    relative = Path(*dotted.split(".")[1:])
    return (
        any((PACKAGE / relative).with_suffix(s).exists() for s in (".py", ".pyi"))
        or (PACKAGE / relative / "__init__.py").exists()
    )


def _modules() -> dict[str, set[str]]:
    graph = {}
    for path in PACKAGE.rglob("*.py"):
        name = ".".join(path.relative_to(PACKAGE.parent).with_suffix("").parts).removesuffix(".__init__")
        graph[name] = _imports(path) - {name}
    return graph


def test_the_package_has_no_import_cycles():
    graph = _modules()
    state: dict[str, int] = {}

    def visit(node, trail):
        if state.get(node) == 1:
            cycle = trail[trail.index(node) :] + [node]
            raise AssertionError("import cycle: " + " -> ".join(cycle))
        if state.get(node) == 2:
            return
        state[node] = 1
        for target in sorted(graph.get(node, ())):
            if target in graph and target != "circlecut":
                visit(target, [*trail, node])
        state[node] = 2

    for node in sorted(graph):
        visit(node, [])


#: Layers from the bottom; a module may import its own layer or those below it.
LAYERS = [
    {"circlecut.errors", "circlecut._native"},
    {
        "circlecut._checks",
        "circlecut.ragged",
        "circlecut.options",
        "circlecut.accuracy",
        "circlecut.corners",
        "circlecut.pipeline",
        "circlecut.subdivision",
        "circlecut.api",
        "circlecut.bordergraph",
        "circlecut.arcs",
        "circlecut.document",
    },
    {"circlecut.formats", "circlecut.integrations"},
    {"circlecut.smoothing", "circlecut.analysis"},
    {"circlecut.cli", "circlecut.paper", "circlecut"},
]


def _layer(module: str) -> int:
    for depth, layer in enumerate(LAYERS):
        if any(module == m or module.startswith(m + ".") for m in layer if m != "circlecut"):
            return depth
    return len(LAYERS) - 1


def test_imports_go_down_the_layers():
    wrong = []
    for module, targets in _modules().items():
        for target in targets:
            if _layer(target) > _layer(module):
                wrong.append(f"{module} imports {target}")
    assert wrong == []


def test_formats_only_convert():
    for path in (PACKAGE / "formats").glob("*.py"):
        imported = _imports(path)
        assert not {"circlecut.api", "circlecut.pipeline", "circlecut.subdivision"} & imported, path.name


CORE = ROOT / "crates" / "circlecut" / "src"


def _core_module(path: Path) -> str:
    """The core's top-level module a file belongs to (``rules`` for ``rules/lian4.rs``)."""
    parts = path.relative_to(CORE).with_suffix("").parts
    return parts[0]


def _core_uses() -> dict[str, set[str]]:
    """Per top-level module of the core, the other modules its shipped code (not its unit tests,
    not its comments) uses: through ``crate::module`` paths and through the names lib.rs re-exports."""
    lib = (CORE / "lib.rs").read_text()
    exported = {}
    for module, names in re.findall(r"^pub use (\w+)(?:::\w+)*::\{?([^;}]*)\}?;", lib, re.M | re.S):
        for name in re.findall(r"\w+", names):
            exported[name] = module
    modules = {_core_module(p) for p in CORE.rglob("*.rs")} - {"lib"}
    uses: dict[str, set[str]] = {m: set() for m in modules}
    for path in CORE.rglob("*.rs"):
        module = _core_module(path)
        if module == "lib":
            continue
        code = re.split(r"\n#\[cfg\(test\)\]\n(?:pub\(crate\) )?mod tests", path.read_text())[0]
        code = "\n".join(line for line in code.splitlines() if not line.lstrip().startswith("//"))
        found = set(re.findall(r"\bcrate::(\w+)", code))
        for group in re.findall(r"\buse crate::\{([^;]*)\};", code, re.S):
            found |= set(re.findall(r"(?<![:\w])(\w+)", group))
        named = {exported.get(name, name) for name in found}
        uses[module] |= {m for m in named if m in modules and m != module}
    return uses


def _dependency_rows() -> list[tuple[set[str], set[str] | None]]:
    """CONTRIBUTING's rows for the core: (its modules, the modules it may use; None: any)."""
    text = (ROOT / "CONTRIBUTING.md").read_text()
    rows = []
    for first, may_use in re.findall(r"^\| (`crates/circlecut/src/[^|]*) \| [^|]* \| ([^|]*) \|$", text, re.M):
        folder = re.match(r"`crates/circlecut/src/(\w*)/?`", first)
        listed = set(re.findall(r"`(\w+)\.rs`", first))
        modules = listed | ({folder[1]} if folder and folder[1] else set())
        if "(the rest)" in first:
            modules = {"*"}
        rows.append((modules, None if "everything" in may_use else set(re.findall(r"`(\w+)`", may_use))))
    return rows


def test_the_core_uses_only_what_contributing_says():
    rows = _dependency_rows()
    assert len(rows) >= 5, "CONTRIBUTING.md's table has the core's rows"
    placed = set().union(*(m for m, _ in rows)) - {"*"}
    wrong = []
    for module, used in sorted(_core_uses().items()):
        row = next((r for r in rows if module in r[0]), None) or next(r for r in rows if "*" in r[0])
        modules, allowed = row
        if allowed is None:
            # The rest may use anything but may not be used by the rows below it.
            continue
        for target in sorted(used - modules - allowed):
            wrong.append(f"{module} uses {target}")
    for modules, allowed in rows:
        for target in (allowed or set()) - placed:
            wrong.append(f"CONTRIBUTING lets {sorted(modules)} use {target}, which has no row of its own")
    assert wrong == []
