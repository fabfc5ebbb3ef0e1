"""The package's structure: imports point one way, and every docstring reference resolves.

Layers, bottom up: the shared helpers (``rsn.io``, ``rsn.images``, ``rsn.imagestore``,
``rsn.figures``, ``rsn.seeding``, ``rsn.stats``, ``rsn.memo``); the paper's sections in the
paper's order (dataset, augment, segmentation, grasp, recognition); the report; the pipeline's
plumbing. A module imports from its own layer or below. Inside ``rsn.grasp`` the roles are
layered the same way (analysis, sim, perception, control, studies, figures; the stage modules on
top), and ``rsn.grasp.analysis`` imports no pybullet, so that it runs on a real robot's logs.
"""

from __future__ import annotations

import ast
import dataclasses
import importlib
import re
import subprocess
import sys
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src"
HELPERS = ("io", "images", "imagestore", "figures", "seeding", "stats", "memo")
LAYERS = (
    HELPERS,
    ("dataset",),
    ("augment",),
    ("segmentation",),
    ("grasp",),
    ("recognition",),
    ("report",),
    ("pipeline",),
)
GRASP_ROLES = ("analysis", "sim", "perception", "control", "studies", "figures")
REFERENCE = re.compile(r":(?:mod|func|class|data|meth|attr):`~?(\.?[A-Za-z_][A-Za-z0-9_.]*)`")


def _modules() -> dict[str, Path]:
    modules = {}
    for path in (SRC / "rsn").rglob("*.py"):
        name = ".".join(path.relative_to(SRC).with_suffix("").parts)
        modules[name.removesuffix(".__init__")] = path
    return modules


MODULES = _modules()


def _imports(path: Path) -> set[str]:
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names = [f"{node.module}.{alias.name}" for alias in node.names]
            found |= {name for name in names if name in MODULES} or {node.module}
        elif isinstance(node, ast.Import):
            found |= {alias.name for alias in node.names}
    return {name for name in found if name.startswith("rsn.") and name in MODULES}


def _layer(module: str) -> int:
    top = module.split(".")[1]
    return next(rank for rank, names in enumerate(LAYERS) if top in names)


def _grasp_rank(module: str) -> int:
    parts = module.split(".")
    if len(parts) > 3 or (len(parts) == 3 and parts[2] in GRASP_ROLES):
        return GRASP_ROLES.index(parts[2])
    return len(GRASP_ROLES)  # a stage module, or the package itself


def _arrows() -> list[tuple[str, str]]:
    return [
        (module, used)
        for module, path in MODULES.items()
        for used in _imports(path)
        if module != "rsn"
    ]


def test_no_module_imports_from_a_layer_above_its_own() -> None:
    upward = [(module, used) for module, used in _arrows() if _layer(used) > _layer(module)]
    assert not upward, f"imports from a higher layer: {upward}"


def test_the_memo_imports_only_the_file_helpers() -> None:
    # rsn.memo wraps the science's units; it must not depend on any of them.
    assert _imports(MODULES["rsn.memo"]) == {"rsn.io"}


def test_grasp_roles_import_only_their_own_role_or_those_below() -> None:
    grasp = [
        (m, u) for m, u in _arrows() if m.startswith("rsn.grasp.") and u.startswith("rsn.grasp.")
    ]
    assert len(grasp) > 50  # the check sees the package's arrows
    upward = [(m, u) for m, u in grasp if _grasp_rank(u) > _grasp_rank(m)]
    assert not upward, f"grasp imports against the roles' order: {upward}"


def test_no_cycle_between_subpackages() -> None:
    def package(module: str) -> str:
        parts = module.split(".")
        return (
            ".".join(parts[:3]) if parts[1] == "grasp" and len(parts) > 3 else ".".join(parts[:2])
        )

    graph: dict[str, set[str]] = {}
    for module, used in _arrows():
        if package(module) != package(used):
            graph.setdefault(package(module), set()).add(package(used))
    state: dict[str, int] = {}

    def visit(node: str, trail: list[str]) -> None:
        state[node] = 1
        for nxt in sorted(graph.get(node, ())):
            assert state.get(nxt) != 1, f"import cycle: {' -> '.join([*trail, node, nxt])}"
            if nxt not in state:
                visit(nxt, [*trail, node])
        state[node] = 2

    for node in sorted(graph):
        if node not in state:
            visit(node, [])


def test_grasp_analysis_runs_without_pybullet() -> None:
    analysis = sorted(m for m in MODULES if m.startswith("rsn.grasp.analysis"))
    code = "import sys\n" + "".join(f"import {m}\n" for m in analysis)
    code += "assert 'pybullet' not in sys.modules, 'pybullet imported'\n"
    subprocess.run([sys.executable, "-c", code], check=True, env={"PYTHONPATH": str(SRC)})


def _resolves(reference: str, module: str) -> bool:
    if reference.startswith("."):
        package = module if MODULES[module].name == "__init__.py" else module.rsplit(".", 1)[0]
        reference = package + reference
    parts = reference.split(".")
    for split in range(len(parts), 0, -1):
        name = ".".join(parts[:split])
        if name not in MODULES:
            continue
        target = importlib.import_module(name)
        for attribute in parts[split:]:
            fields = dataclasses.fields(target) if dataclasses.is_dataclass(target) else ()
            if attribute in {field.name for field in fields}:
                return attribute == parts[-1]
            if not hasattr(target, attribute):
                return False
            target = getattr(target, attribute)
        return True
    return False


def test_every_docstring_reference_resolves() -> None:
    references = [
        (module, match.group(1))
        for module, path in MODULES.items()
        for match in REFERENCE.finditer(path.read_text())
        if match.group(1).startswith(("rsn.", "."))
    ]
    assert len(references) > 100  # the pattern finds the project's references
    broken = [(module, ref) for module, ref in references if not _resolves(ref, module)]
    assert not broken, f"references to nothing: {broken}"


@pytest.mark.parametrize("reference", ["rsn.grasp.sensing", "rsn.stats.no_such_test", ".search"])
def test_a_reference_to_nothing_is_caught(reference: str) -> None:
    assert not _resolves(reference, "rsn.recognition")
