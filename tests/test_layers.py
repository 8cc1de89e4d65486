"""The package's layers: imports only go down, between folders and between modules no circle.

Every ``import``/``from ... import`` in the package is read (module level and inside
functions alike) and resolved to the module it names; an import from a lower layer up
to a higher one, or a circle of modules, fails with the offending files named.
"""

import ast
from pathlib import Path

import stickslip

PKG = Path(stickslip.__file__).resolve().parent

#: layer of each top-level folder or module; a module may import its own folder, or a
#: strictly lower layer, nothing else
RANK = {
    "_compat": -1, "__init__": 0,
    "model": 1,
    "kernels": 2,
    "solve": 3, "records": 3.5,  # records runs solve's multi-contact runner (the building)
    "analysis": 4,
    "continuation": 5,
    "paper": 6,
    "peers": 7,
    "damped": 8,
    "kernel_warmup": 8.5,
    "workflow": 9,
    "warmup": 10, "cli": 11,
}


def _module_name(path):
    rel = path.relative_to(PKG.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def _imports(path):
    """Absolute names of the stickslip modules (or packages) ``path`` imports."""
    mod = _module_name(path)
    pkg = mod if path.name == "__init__.py" else mod.rpartition(".")[0]
    out = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            out.update(a.name for a in node.names if a.name.startswith("stickslip"))
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = pkg.split(".")[: len(pkg.split(".")) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            if not target.startswith("stickslip"):
                continue
            for a in node.names:  # `from pkg import module` names a module
                sub = f"{target}.{a.name}"
                out.add(sub if _exists(sub) else target)
    out.discard(mod)
    return out


def _exists(name):
    p = PKG.parent.joinpath(*name.split("."))
    return p.with_suffix(".py").exists() or (p / "__init__.py").exists()


def _top(name):
    parts = name.split(".")
    return parts[1] if len(parts) > 1 else "__init__"


def _graph():
    return {_module_name(p): _imports(p) for p in PKG.rglob("*.py")}


def test_every_top_level_entry_has_a_layer():
    tops = {p.stem if p.is_file() else p.name for p in PKG.iterdir()
            if (p.suffix == ".py" or (p / "__init__.py").exists())}
    assert tops <= set(RANK), f"no layer declared for {sorted(tops - set(RANK))}"


def test_imports_only_go_down():
    upward = []
    for mod, targets in _graph().items():
        here = _top(mod)
        for t in targets:
            there = _top(t)
            if t == "stickslip" or there == here:
                continue  # the package root (lazy names) or its own folder
            if RANK[there] >= RANK[here]:
                upward.append(f"{mod} -> {t}")
    assert not upward, "imports that do not go down:\n" + "\n".join(sorted(upward))


def test_no_circle_of_modules():
    graph = _graph()
    state, stack, circles = {}, [], []

    def visit(m):
        state[m] = 1
        stack.append(m)
        for t in sorted(graph.get(m, ())):
            if t not in graph:
                continue
            if state.get(t) == 1:
                circles.append(" -> ".join(stack[stack.index(t):] + [t]))
            elif t not in state:
                visit(t)
        stack.pop()
        state[m] = 2

    for m in sorted(graph):
        if m not in state:
            visit(m)
    assert not circles, "import circles:\n" + "\n".join(circles)


def test_the_checker_sees_an_upward_import(tmp_path, monkeypatch):
    """The rule can fail: a kernel importing the classifier is reported."""
    bad = PKG / "kernels" / "engine.py"
    src = bad.read_text(encoding="utf-8")
    fake = tmp_path / "engine.py"
    fake.write_text(src + "\nfrom stickslip.analysis import classification\n")
    real_read = Path.read_text

    def read(self, *a, **k):
        return real_read(fake if self == bad else self, *a, **k)

    monkeypatch.setattr(Path, "read_text", read)
    try:
        test_imports_only_go_down()
    except AssertionError as e:
        assert "stickslip.kernels.engine -> stickslip.analysis.classification" in str(e)
    else:
        raise AssertionError("an upward import went unnoticed")


def test_no_two_public_functions_share_a_name():
    """A public function's name names one function of the package, whichever module."""
    where = {}
    for path in sorted(PKG.rglob("*.py")):
        for node in ast.parse(path.read_text(encoding="utf-8")).body:
            if isinstance(node, ast.FunctionDef) and not node.name.startswith("_"):
                where.setdefault(node.name, []).append(str(path.relative_to(PKG)))
    shared = {name: files for name, files in where.items() if len(files) > 1}
    assert not shared, f"public functions defined in more than one module: {shared}"
