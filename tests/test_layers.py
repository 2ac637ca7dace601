"""The layers of docs/architecture.md, enforced: every import in every module (including
the ones inside functions) goes down, never up, and the two model packages never import
each other. A failure names the module, the line and the import."""

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

# layer of each package or module, bottom (0) to top; the command line is the only part of
# the ujoint package above the core
LAYERS = {"ujoint": 0, "reduced_models": 1, "multibody": 1, "comparisons": 2,
          "ujoint.cli": 3, "ujoint.__main__": 3}
PACKAGES = ("ujoint", "reduced_models", "multibody", "comparisons")


def _layer(module: str):
    for name in sorted(LAYERS, key=len, reverse=True):
        if module == name or module.startswith(name + "."):
            return name, LAYERS[name]
    return None, None  # numpy, scipy, exudyn, ...


def _modules():
    for pkg in PACKAGES:
        for path in sorted((ROOT / pkg).rglob("*.py")):
            rel = path.relative_to(ROOT).with_suffix("")
            parts = list(rel.parts)
            if parts[-1] == "__init__":
                parts = parts[:-1]
            yield ".".join(parts), path


def _imports(module, path):
    tree = ast.parse(path.read_text(), filename=str(path))
    is_pkg = path.name == "__init__.py"
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for a in node.names:
                yield node.lineno, a.name
        elif isinstance(node, ast.ImportFrom):
            if node.level:  # relative: resolve against the module's package
                base = module.split(".")
                base = base if is_pkg else base[:-1]
                base = base[:len(base) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module
            yield node.lineno, target
            for a in node.names:  # "from ujoint import cli" imports ujoint.cli
                yield node.lineno, f"{target}.{a.name}"


def _violations():
    bad, seen = [], set()
    for module, path in _modules():
        home, level = _layer(module)
        for line, target in _imports(module, path):
            there, tlevel = _layer(target)
            if there is None or there == home or (path, line, there) in seen:
                continue
            # up is never allowed; sideways only between the two model packages (layer 1)
            if tlevel > level or (tlevel == level == 1):
                seen.add((path, line, there))
                bad.append(f"{path.relative_to(ROOT)}:{line}: {module} ({home}, layer {level}) "
                           f"imports {target} ({there}, layer {tlevel})")
    return bad


def test_imports_only_go_down():
    assert _violations() == []


def test_the_check_catches_an_upward_import(tmp_path, monkeypatch):
    """The rule can fail: a core module that imports the models, and a model package that
    imports the other, are both reported."""
    for pkg in PACKAGES:
        (tmp_path / pkg).mkdir()
        (tmp_path / pkg / "__init__.py").write_text("")
    (tmp_path / "ujoint" / "cases.py").write_text("def f():\n    from reduced_models import x\n")
    (tmp_path / "multibody" / "model.py").write_text("from reduced_models.kinematics import p\n")
    (tmp_path / "comparisons" / "v.py").write_text("from . import points\nimport multibody\n")
    monkeypatch.setattr(__import__(__name__), "ROOT", tmp_path)
    bad = _violations()
    assert len(bad) == 2, bad
    assert any("ujoint.cases" in b and "reduced_models" in b for b in bad)
    assert any("multibody.model" in b and "reduced_models.kinematics" in b for b in bad)


@pytest.mark.parametrize("module", ["ujoint.cases", "ujoint.sweep", "ujoint.results"])
def test_core_modules_import_without_the_models(module):
    """The core imports alone (a fresh interpreter, nothing else loaded first)."""
    import subprocess
    import sys

    code = (f"import sys, {module}; bad = [m for m in sys.modules if m.split('.')[0] in "
            "('reduced_models', 'multibody', 'comparisons')]; print(bad); assert not bad")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 0, r.stdout + r.stderr


def _import_graph():
    """module -> the project modules it imports (``from pkg import mod`` counts as ``pkg.mod``
    alone: the package is already being initialized)."""
    mods = dict(_modules())
    graph = {m: set() for m in mods}
    for m, p in mods.items():
        by_line = {}
        for line, t in _imports(m, p):
            by_line.setdefault(line, []).append(t)
        for targets in by_line.values():
            for t in targets:
                submodule = any(u.startswith(t + ".") and u in mods for u in targets)
                if t in mods and t != m and not submodule:
                    graph[m].add(t)
    return graph


def _cycles(graph):
    """Strongly connected components of more than one module (Tarjan)."""
    index, low, stack, on, out = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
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
                out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def test_no_import_circles():
    """No two modules import each other, even lazily (results and plotting once did)."""
    assert _cycles(_import_graph()) == []


def test_the_circle_check_can_fail():
    assert _cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": set()}) == [["a", "b", "c"]]


MAX_LINES = 600  # a module longer than this holds more than one concept: split it


def _long_modules(root, packages=PACKAGES):
    return [f"{p.relative_to(root)}: {n} lines" for pkg in packages
            for p in sorted((root / pkg).rglob("*.py"))
            if (n := len(p.read_text().splitlines())) > MAX_LINES]


def test_no_module_is_over_600_lines():
    assert _long_modules(ROOT) == []


def test_the_length_check_can_fail(tmp_path):
    (tmp_path / "pkg").mkdir()
    (tmp_path / "pkg" / "m.py").write_text("x = 1\n" * (MAX_LINES + 1))
    assert _long_modules(tmp_path, ("pkg",)) == ["pkg/m.py: 601 lines"]
