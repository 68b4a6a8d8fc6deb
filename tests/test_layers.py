"""The dependency direction of ARCHITECTURE.md, read from the source's imports."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "mjsearch"

# Layer → the project layers it may import (itself always allowed). The top-level
# utilities (gl, paths, signals, provenance) sit below every layer but planning.
UTILITIES = {"gl", "paths", "signals", "provenance"}
ALLOWED = {
    "planning": set(),
    "world": {"planning"} | UTILITIES,
    "robot": {"world", "planning"} | UTILITIES,
    "perception": {"world", "planning"} | UTILITIES,
    "record": {"world", "planning", "perception"} | UTILITIES,
    "sim": {"robot", "perception", "record", "world", "planning"} | UTILITIES,
    "experiments": {"sim", "robot", "perception", "record", "world", "planning"} | UTILITIES,
}
PLANNING_THIRD_PARTY = {"numpy", "scipy", "networkx"}


def _imports(path: Path) -> set[str]:
    """Every module ``path`` imports (absolute names; relative ones resolved)."""
    package = ["mjsearch", *path.parent.relative_to(PACKAGE).parts]
    names = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            names |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            base = package[: len(package) - node.level + 1] if node.level else []
            module = ".".join([*base, *([node.module] if node.module else [])])
            names.add(module)
            if module == "mjsearch" or not node.module:
                names |= {f"{module}.{a.name}" for a in node.names}
    return names


@pytest.mark.parametrize("layer", sorted(ALLOWED))
def test_layers_import_only_downwards(layer):
    for path in sorted((PACKAGE / layer).glob("*.py")):
        for name in _imports(path):
            parts = name.split(".")
            if parts[0] != "mjsearch" or len(parts) < 2:
                continue
            assert parts[1] in ALLOWED[layer] | {layer}, f"{path.name} imports {name}"


def test_planning_uses_only_numpy_scipy_networkx():
    stdlib = set(__import__("sys").stdlib_module_names)
    for path in sorted((PACKAGE / "planning").glob("*.py")):
        for name in _imports(path):
            top = name.split(".")[0]
            assert top in stdlib | PLANNING_THIRD_PARTY | {"mjsearch"}, f"{path.name}: {name}"
