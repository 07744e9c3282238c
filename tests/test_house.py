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


def test_every_core_error_kind_has_its_class():
    kinds = [kind for kind, _ in _native.error_templates() if kind != "curve"]
    assert sorted(kinds) == sorted(errors.KINDS)
    for kind in kinds:
        made = errors.from_core(kind, "message", 3, 7)
        assert (made.kind, made.index, made.curve) == (kind, 3, 7)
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
        "circlecut.schemes",
        "circlecut.api",
        "circlecut.arcgraph",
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
        assert not {"circlecut.api", "circlecut.pipeline", "circlecut.schemes"} & imported, path.name
