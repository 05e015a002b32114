"""The import rule: floors import only downwards (README, ARCHITECTURE), and the numba
kernels import nothing of the project. Checked statically on the source files.

The floors are subpackages of the one import root (issue 19): ``aeroshell.geometry`` <-
``aeroshell.aero`` <- ``aeroshell.trajectory`` <- ``aeroshell.sizing`` <- ``aeroshell.studies``;
``aeroshell.viewer`` and the ``aeroshell`` package's own modules on top. Their folders stay at
the repository's top level; no source file may import them by their old top-level names.
"""

from __future__ import annotations

import ast
import json
import tomllib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
FLOORS = ("checks", "geometry", "aero", "trajectory", "sizing", "studies", "viewer")

#: What each floor (its folder) may import from the project (besides itself).
ALLOWED = {
    "checks": set(),  # the value and file checks every floor uses (floor 0)
    "geometry": {"checks"},
    "aero": {"checks", "geometry"},
    "trajectory": {"checks", "geometry", "aero"},
    "sizing": {"checks", "geometry", "aero", "trajectory"},
    "studies": {"checks", "geometry", "aero", "trajectory", "sizing"},
    "viewer": {"checks", "geometry", "aero", "trajectory", "sizing"},
    "aeroshell": {"checks", "geometry", "aero", "trajectory", "sizing", "studies", "viewer"},
}
#: Modules that must not import any project package at all.
LEAVES = ["aero/kernels.py", "aero/heating_kernels.py", "checks/validate.py",
          "checks/schema.py", "geometry/files.py", "trajectory/eom.py", "trajectory/eom_tables.py",
          "trajectory/eom_batch.py"]
#: Folders of the repository that hold no project source.
NOT_SOURCE = {".git", ".venv", "venv", "build", "dist", ".numba_cache", ".hypothesis",
              "node_modules", ".ipynb_checkpoints"}


def _module_name(path: Path) -> str | None:
    """The dotted name a file of the repository is imported under (None if no package)."""
    rel = path.resolve().relative_to(ROOT).with_suffix("").parts
    if rel[0] in FLOORS:
        rel = ("aeroshell", *rel)
    elif rel[0] != "aeroshell":
        return None
    return ".".join(rel[:-1] if rel[-1] == "__init__" else rel)


def _imported(tree: ast.AST, module: str | None) -> list[str]:
    """Absolute dotted names of every import in ``tree`` (relative ones resolved)."""
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out += [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level == 0:
                out.append(node.module or "")
            elif module is not None:
                parts = module.split(".")  # a module's package is its name minus the last part
                base = parts[: len(parts) - node.level]
                out.append(".".join(base + ([node.module] if node.module else [])))
    return out


def _floor(name: str) -> str | None:
    """The floor (ALLOWED key) a dotted module name belongs to; None outside the project."""
    parts = name.split(".")
    if parts[0] != "aeroshell":
        return None
    return parts[1] if len(parts) > 1 and parts[1] in FLOORS else "aeroshell"


def project_imports(path: Path, module: str | None = None) -> set[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    if module is None and path.resolve().is_relative_to(ROOT):
        module = _module_name(path)
    if module is not None and path.name == "__init__.py":
        module += ".__init__"  # relative imports count from the package itself
    return {f for n in _imported(tree, module) if (f := _floor(n))}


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
        assert _modules(path) <= {"aeroshell.trajectory.eom_tables"}


def _modules(path: Path) -> set[str]:
    """Project modules (dotted) that ``path`` imports."""
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    return {n for n in _imported(tree, _module_name(path)) if _floor(n)}


def test_the_rule_detects_an_upward_import(tmp_path):
    f = tmp_path / "x.py"
    f.write_text("from aeroshell.viewer.scene import write_html\nimport aeroshell.aero.panel\n"
                 "from aeroshell import cli\n")
    assert project_imports(f) == {"viewer", "aero", "aeroshell"}


def test_the_rule_resolves_a_relative_upward_import(tmp_path):
    f = tmp_path / "x.py"
    f.write_text("from ..aero import panel\nfrom . import validate\n")
    assert project_imports(f, module="aeroshell.geometry.x") == {"aero", "geometry"}


# ---- no old top-level names ----------------------------------------------------------------

#: Calls whose first argument names a module.
_MODULE_CALLS = {"import_module", "__import__", "files", "find_spec", "as_file", "run_module"}


def _old(name: str) -> bool:
    return name.split(".")[0] in FLOORS


def old_name_imports(source: str) -> list[str]:
    """Where ``source`` imports a floor by its old top-level name ``<floor>``: import
    statements, ``importlib.import_module``, ``__import__`` and ``resources.files`` of
    ``"<floor>..."``, ``monkeypatch.setattr("<floor>.module.name", ...)`` and ``"-m",
    "<floor>.module"`` argument lists."""
    tree = ast.parse(source)
    bad = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            bad += [f"import {a.name}" for a in node.names if _old(a.name)]
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and _old(node.module or ""):
            bad.append(f"from {node.module} import")
        elif isinstance(node, ast.Call) and node.args:
            fn = node.func
            name = fn.attr if isinstance(fn, ast.Attribute) else getattr(fn, "id", "")
            arg = node.args[0]
            if not (isinstance(arg, ast.Constant) and isinstance(arg.value, str)):
                continue
            if name in _MODULE_CALLS and _old(arg.value):
                bad.append(f"{name}({arg.value!r})")
            elif (name in ("setattr", "delattr") and "." in arg.value
                  and _old(arg.value.split(":")[0])):
                bad.append(f"{name}({arg.value!r})")
        elif isinstance(node, ast.List | ast.Tuple):
            items = [e.value for e in node.elts if isinstance(e, ast.Constant)]
            bad += [f"-m {m}" for k, m in zip(items, items[1:], strict=False)
                    if k == "-m" and isinstance(m, str) and _old(m)]
    return bad


def _sources():
    for p in sorted(ROOT.rglob("*")):
        rel = p.relative_to(ROOT)
        if set(rel.parts) & NOT_SOURCE or not p.is_file():
            continue
        if p.suffix == ".py":
            yield rel, p.read_text(encoding="utf-8")
        elif p.suffix == ".ipynb":
            cells = json.loads(p.read_text(encoding="utf-8")).get("cells", [])
            for i, c in enumerate(cells):
                if c.get("cell_type") == "code":
                    src = "".join(c.get("source", []))
                    lines = [ln for ln in src.splitlines() if ln.lstrip()[:1] not in ("%", "!")]
                    yield Path(f"{rel}[cell {i}]"), "\n".join(lines)


def test_no_source_file_imports_the_old_top_level_names():
    bad = {}
    for rel, text in _sources():
        found = old_name_imports(text)
        if found:
            bad[str(rel)] = found
    assert bad == {}, f"old top-level names (use aeroshell.<floor>): {bad}"


def test_the_old_name_check_detects_each_form():
    floor = "trajectory"  # spelled apart, so that the import sweep leaves this test alone
    src = "\n".join([
        f"import {floor}.fly as f", f"from {floor} import fly", f"import {floor}",
        f"importlib.import_module('{floor}.fly')", f"resources.files('{floor}')",
        f"monkeypatch.setattr('{floor}.fly.x', 1)",
        f"subprocess.run(['python', '-m', '{floor}.x'])",
        "from aeroshell.trajectory import fly", "import aeroshell.aero.panel",
        "resources.files('aeroshell.trajectory')", "d = {'trajectory': 1}['trajectory']"])
    assert len(old_name_imports(src)) == 7


def test_every_package_folder_is_listed_in_pyproject():
    tool = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
    listed = set(tool["packages"])
    mapping = tool["package-dir"]
    assert {mapping[f"aeroshell.{f}"] for f in FLOORS} == set(FLOORS)
    found = set()
    for top in ("aeroshell", *FLOORS):
        for init in (ROOT / top).rglob("__init__.py"):
            found.add(_module_name(init))
    data = listed - found  # the data folders: listed so that setuptools ships them
    assert found <= listed
    for name in data:
        parts = name.split(".")
        folder = ROOT.joinpath(*(parts[1:] if parts[1] in FLOORS else parts))
        assert folder.is_dir() and not list(folder.glob("*.py")), name
    package_data = tool["package-data"]
    for name in data:  # each one's files are package data of its parent
        parent, _, leaf = name.rpartition(".")
        assert any(g.startswith(leaf + "/") for g in package_data.get(parent, [])), name


# ---- no import circles ---------------------------------------------------------------------


def _module_graph() -> dict[str, set[str]]:
    """Project module -> the project modules it imports (anywhere in it, lazy imports too),
    by their ``aeroshell.<floor>...`` names."""
    mods = {}
    for pkg in ALLOWED:
        for f in (ROOT / pkg).rglob("*.py"):
            mods[_module_name(f)] = f
    graph = {}
    for name, f in mods.items():
        out = set()
        tree = ast.parse(f.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            if isinstance(node, ast.Import):
                out |= {a.name for a in node.names if a.name in mods}
            elif isinstance(node, ast.ImportFrom):
                (base,) = _imported(ast.Module(body=[node], type_ignores=[]),
                                    name + (".__init__" if f.name == "__init__.py" else ""))
                for a in node.names:
                    full = f"{base}.{a.name}"
                    out.add(full if full in mods else base)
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
    """No import circle between modules, lazy imports included (aeroshell.studies.dispersions <->
    aeroshell.studies.evaluators and aeroshell.trajectory.flight_case <-> aeroshell.trajectory.fly
    were two)."""
    graph = _module_graph()
    assert sum(map(len, graph.values())) > 100  # the graph sees the project's imports
    assert _cycles(graph) == []


def test_the_circle_check_finds_a_circle():
    assert _cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]


def test_every_top_level_package_is_a_floor():
    """A new top-level package would install as a top-level name again (and collide)."""
    tops = {d.name for d in ROOT.iterdir() if (d / "__init__.py").is_file()}
    assert tops == {"aeroshell", *FLOORS}
