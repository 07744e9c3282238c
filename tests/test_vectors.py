"""The golden vectors (tests/vectors, written by `make vectors`), replayed through the Python API."""

import json
from pathlib import Path

import numpy as np
import pytest

import circlecut
from support import GOLDEN, SCHEMES

ROOT = Path(__file__).parents[1]

VECTORS = Path(__file__).with_name("vectors")
SCHEMA = json.loads((VECTORS / "schema.json").read_text())


def conforms(value, schema, root=SCHEMA):
    """The subset of JSON Schema that schema.json uses."""
    if "$ref" in schema:
        return conforms(value, root["$defs"][schema["$ref"].split("/")[-1]], root)
    kinds = {"object": dict, "array": list, "string": str, "boolean": bool, "integer": int, "number": (int, float)}
    kind = schema.get("type")
    if kind and (not isinstance(value, kinds[kind]) or (kind in ("number", "integer") and isinstance(value, bool))):
        return False
    if kind == "object":
        props = schema.get("properties", {})
        if any(key not in value for key in schema.get("required", [])):
            return False
        for key, item in value.items():
            sub = props.get(key, schema.get("additionalProperties", {}))
            if sub is False or not conforms(item, sub if isinstance(sub, dict) else {}, root):
                return False
    if kind == "array":
        if len(value) < schema.get("minItems", 0) or len(value) > schema.get("maxItems", len(value)):
            return False
        return all(conforms(item, schema.get("items", {}), root) for item in value)
    return not (kind == "integer" and value < schema.get("minimum", value))


@pytest.mark.parametrize("name", SCHEMES)
def test_golden_vectors(name):
    data = json.loads((VECTORS / f"{name}.json").read_text())
    assert conforms(data, SCHEMA) and data["scheme"] == name
    assert {c["closed"] for c in data["cases"]} == {True, False}
    for case in data["cases"]:
        got = circlecut.subdivide(
            case["input"], name, case["levels"], closed=case["closed"], keep_ends=case["keep_ends"], **case["params"]
        )
        expected = np.array(case["output"])
        assert got.shape == expected.shape, case["name"]
        scale = max(1.0, np.abs(case["input"]).max())
        assert np.abs(got - expected).max() <= GOLDEN * scale, case["name"]


def test_schema_checker_rejects_what_it_should():
    good = json.loads((VECTORS / "chaikin.json").read_text())
    assert conforms(good, SCHEMA)
    assert not conforms({**good, "extra": 1}, SCHEMA)
    bad_point = json.loads(json.dumps(good))
    bad_point["cases"][0]["output"][0] = [1.0]
    assert not conforms(bad_point, SCHEMA)


def test_the_web_port_reads_the_current_registry_and_presets():
    """The golden vectors, web/src/registry.ts, rules/index.ts, presets.json and the npm version are
    written by `make vectors`; they must not go stale."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("make_vectors", ROOT / "tools" / "make_vectors.py")
    tool = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(tool)
    stale = tool.stale(str(VECTORS))
    assert stale == [], f"run make vectors: {stale}"
