"""The import rule: floors import only downwards (README, ARCHITECTURE), and the numba
kernels import nothing of the project. Checked statically on the source files."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]

#: What each package may import from the project (besides itself).
ALLOWED = {
    "geometry": set(),
    "aero": {"geometry"},
    "trajectory": {"geometry", "aero"},
    "sizing": {"geometry", "aero", "trajectory"},
    "studies": {"geometry", "aero", "trajectory", "sizing"},
    "viewer": {"geometry", "aero", "trajectory", "sizing"},
    "aeroshell": {"geometry", "aero", "trajectory", "sizing", "studies", "viewer"},
}
#: Modules that must not import any project package at all.
LEAVES = ["aero/kernels.py", "aero/heating_kernels.py", "geometry/validate.py",
          "geometry/files.py", "trajectory/eom.py", "trajectory/eom_tables.py",
          "trajectory/eom_batch.py"]


def project_imports(path: Path) -> set[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            names = [node.module]
        else:
            continue
        found |= {n.split(".")[0] for n in names if n.split(".")[0] in ALLOWED}
    return found


@pytest.mark.parametrize("package", sorted(ALLOWED))
def test_packages_import_only_downwards(package):
    bad = {}
    for f in sorted((ROOT / package).rglob("*.py")):
        wrong = project_imports(f) - ALLOWED[package] - {package}
        if wrong:
            bad[str(f.relative_to(ROOT))] = sorted(wrong)
    assert bad == {}, f"imports from a floor above: {bad}"


@pytest.mark.parametrize("module", LEAVES)
def test_kernels_and_leaves_know_nothing_of_the_project(module):
    path = ROOT / module
    own = path.parent.name
    assert project_imports(path) - {own} == set()
    if module in ("aero/kernels.py", "aero/heating_kernels.py", "trajectory/eom_tables.py"):
        assert project_imports(path) == set()
    if module == "trajectory/eom.py":  # its own table lookups, a leaf themselves, and no more
        assert _modules(path) <= {"trajectory.eom_tables"}


def _modules(path: Path) -> set[str]:
    """Project modules (dotted) that ``path`` imports."""
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    out = set()
    for node in ast.walk(tree):
        names = ([a.name for a in node.names] if isinstance(node, ast.Import) else
                 [node.module] if isinstance(node, ast.ImportFrom) and node.level == 0
                 and node.module else [])
        out |= {n for n in names if n.split(".")[0] in ALLOWED}
    return out


def test_the_rule_detects_an_upward_import(tmp_path):
    f = tmp_path / "x.py"
    f.write_text("from viewer.scene import write_html\nimport aero.panel\n")
    assert project_imports(f) == {"viewer", "aero"}


def _module_graph() -> dict[str, set[str]]:
    """Project module -> the project modules it imports (anywhere in it, lazy imports too)."""
    mods = {}
    for pkg in ALLOWED:
        for f in (ROOT / pkg).rglob("*.py"):
            parts = list(f.relative_to(ROOT).with_suffix("").parts)
            mods[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = f
    graph = {}
    for name, f in mods.items():
        out = set()
        for node in ast.walk(ast.parse(f.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Import):
                out |= {a.name for a in node.names if a.name in mods}
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                for a in node.names:
                    full = f"{node.module}.{a.name}"
                    out.add(full if full in mods else node.module)
        graph[name] = (out & set(mods)) - {name}
    return graph


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan)."""
    index, low, stack, on, found, counter = {}, {}, [], set(), [], [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                found.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return found


def test_no_module_imports_itself_round_a_circle():
    """No import circle between modules, lazy imports included (studies.dispersions <->
    studies.evaluators and trajectory.flight_case <-> trajectory.fly were two)."""
    assert _cycles(_module_graph()) == []


def test_the_circle_check_finds_a_circle():
    assert _cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
