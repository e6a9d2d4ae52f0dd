"""No import cycles inside a package (docs/architecture.md, "Layers").

Every import counts: module level, inside functions (lazy imports), and
under ``if TYPE_CHECKING:`` (a type-only import is still a dependency a
reader has to follow).  A cycle is reported with its modules in order."""
from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PKG = ROOT / "kfeditor"


def module_name(path: Path) -> str:
    rel = path.relative_to(ROOT).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


MODULES = {module_name(p): p for p in PKG.rglob("*.py")}


def imports_of(name: str) -> set[str]:
    """Every kfeditor module ``name`` imports, anywhere in its text."""
    path = MODULES[name]
    tree = ast.parse(path.read_text(encoding="utf-8"))
    is_pkg = path.name == "__init__.py"
    here = name.split(".") if is_pkg else name.split(".")[:-1]
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for a in node.names:
                if a.name in MODULES:
                    out.add(a.name)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = here[: len(here) - node.level + 1]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module or ""
            for a in node.names:
                sub = f"{mod}.{a.name}"
                if sub in MODULES:
                    out.add(sub)
                elif mod in MODULES:
                    out.add(mod)
    out.discard(name)
    return out


def cycles(package: str) -> list[list[str]]:
    """The strongly connected components of more than one module among the
    modules of ``package`` (Tarjan), each in a stable order."""
    nodes = sorted(m for m in MODULES if m.startswith(package + ".") and not MODULES[m].name == "__init__.py")
    graph = {m: sorted(i for i in imports_of(m) if i in nodes) for m in nodes}
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    found = []
    counter = [0]

    def visit(v: str) -> None:
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in graph[v]:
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

    for v in nodes:
        if v not in index:
            visit(v)
    return found


@pytest.mark.parametrize("package", ["kfeditor.core", "kfeditor.render", "kfeditor.export", "kfeditor.ui"])
def test_no_import_cycle_inside_the_package(package):
    assert cycles(package) == [], f"import cycles in {package}: {cycles(package)}"


def test_the_finder_sees_lazy_and_type_only_imports(tmp_path, monkeypatch):
    a = tmp_path / "kfeditor" / "zz" / "a.py"
    a.parent.mkdir(parents=True)
    (a.parent / "__init__.py").write_text("")
    a.write_text("from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from kfeditor.zz import b\n")
    (a.parent / "b.py").write_text("def f():\n    from kfeditor.zz.a import x\n")
    monkeypatch.setattr(__import__(__name__, fromlist=["x"]), "ROOT", tmp_path)
    mods = {module_name(p): p for p in (tmp_path / "kfeditor").rglob("*.py")}
    monkeypatch.setattr(__import__(__name__, fromlist=["x"]), "MODULES", mods)
    assert cycles("kfeditor.zz") == [["kfeditor.zz.a", "kfeditor.zz.b"]]


# The UI's cycle is broken by kfeditor/ui/protocols.py: helpers annotate with
# a protocol instead of importing the concrete class.  mypy is not gated on
# the UI, so this keeps each protocol honest: every member it lists exists on
# the class it stands for (a class attribute, method or property, or an
# attribute the class or a base sets on ``self``).
PROTOCOL_OF = {
    "App": "kfeditor.ui.app.EditorApp",
    "CurveWin": "kfeditor.ui.curve_window.CurveWindow",
    "KeyframesWin": "kfeditor.ui.windows.KeyframesWindow",
    "SpeedWin": "kfeditor.ui.windows.SpeedWindow",
    "PainterLike": "kfeditor.ui.painter.Painter",
    "PreviewLike": "kfeditor.ui.insert_preview.InsertPreview",
    "FileDialogLike": "kfeditor.ui.file_dialog.FileDialog",
    "ExportDialogLike": "kfeditor.ui.export_dialog.ExportDialog",
    "LookWindowLike": "kfeditor.ui.look_window.LookWindow",
    "ObjectBarLike": "kfeditor.ui.object_list.ObjectList",
}


def members_of(cls: type) -> set[str]:
    """``cls``'s class-level names and every ``self.X`` its methods (and its
    bases' methods) assign."""
    import inspect
    import textwrap

    out = set(dir(cls))
    for klass in cls.__mro__:
        if klass.__module__.startswith("kfeditor"):
            tree = ast.parse(textwrap.dedent(inspect.getsource(klass)))
            for node in ast.walk(tree):
                if (isinstance(node, ast.Attribute) and isinstance(node.ctx, ast.Store)
                        and isinstance(node.value, ast.Name) and node.value.id == "self"):
                    out.add(node.attr)
    return out


@pytest.mark.parametrize("protocol", sorted(PROTOCOL_OF))
def test_each_ui_protocol_lists_only_what_its_class_has(protocol):
    import importlib
    import typing

    from kfeditor.ui import protocols

    mod, _, name = PROTOCOL_OF[protocol].rpartition(".")
    cls = getattr(importlib.import_module(mod), name)
    wanted = typing._get_protocol_attrs(getattr(protocols, protocol))
    missing = sorted(wanted - members_of(cls))
    assert not missing, f"protocols.{protocol} lists what {PROTOCOL_OF[protocol]} lacks: {missing}"


def test_every_protocol_is_checked():
    import typing

    from kfeditor.ui import protocols

    declared = {n for n, v in vars(protocols).items()
                if isinstance(v, type) and typing.Protocol in v.__mro__ and v.__module__ == protocols.__name__}
    assert declared == set(PROTOCOL_OF)
