"""Every public function and method in the package has type hints on all its
parameters (but self/cls) and its return (``__init__`` and property setters
excepted).  Public: no leading underscore on the function, its class or its
module."""
from __future__ import annotations

import ast
from pathlib import Path

PKG = Path(__file__).resolve().parents[1] / "kfeditor"


def _is_decorated(node: ast.FunctionDef | ast.AsyncFunctionDef, name: str) -> bool:
    return any((isinstance(d, ast.Name) and d.id == name) or (isinstance(d, ast.Attribute) and d.attr == name)
               for d in node.decorator_list)


def _missing_in(node: ast.FunctionDef | ast.AsyncFunctionDef, in_class: bool) -> list[str]:
    """The unannotated parameters of ``node`` (``*args`` as ``*args``) and
    ``return`` when its return is unannotated."""
    args = node.args.posonlyargs + node.args.args + node.args.kwonlyargs
    if in_class and args and args[0].arg in ("self", "cls") and not _is_decorated(node, "staticmethod"):
        args = args[1:]
    bad = [a.arg for a in args if a.annotation is None]
    bad += [f"*{a.arg}" for a in (node.args.vararg, node.args.kwarg) if a is not None and a.annotation is None]
    if node.returns is None and node.name != "__init__" and not _is_decorated(node, "setter"):
        bad.append("return")
    return bad


def _missing_in_body(body: list[ast.stmt], owner: str | None, where: str) -> list[str]:
    out = []
    for node in body:
        if isinstance(node, ast.ClassDef) and not node.name.startswith("_"):
            out += _missing_in_body(node.body, node.name, where)
        elif isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            if node.name.startswith("_") and node.name != "__init__":
                continue
            bad = _missing_in(node, owner is not None)
            if bad:
                name = f"{owner}.{node.name}" if owner else node.name
                out.append(f"{where}:{node.lineno} {name}: {', '.join(bad)}")
    return out


def missing_hints(pkg: Path) -> list[str]:
    """``"kfeditor/mod.py:LINE Class.name: a, b, return"`` for every public
    function of the package ``pkg`` with a parameter or return unannotated."""
    out = []
    for f in sorted(pkg.rglob("*.py")):
        rel = f.relative_to(pkg)
        if any(part.startswith("_") and part != "__init__.py" for part in rel.parts):
            continue
        tree = ast.parse(f.read_text(encoding="utf-8"), filename=str(f))
        out += _missing_in_body(tree.body, None, str(f.relative_to(pkg.parent)))
    return out


# TODO(issue 8 item 10): hint these UI functions.  They were left out while the
# UI modules were being rewritten by others at the same time; the list only
# shrinks: a function hinted since must leave it, and any other function
# without hints (here or anywhere else in the package) fails the test.
NOT_YET_HINTED = {
    "kfeditor/ui/windows.py speed_fit_box",
    "kfeditor/ui/windows.py KeyframesWindow.curve_of",
    "kfeditor/ui/windows.py KeyframesWindow.marker_radius",
    "kfeditor/ui/windows.py SpeedWindow.curve_of",
    "kfeditor/ui/windows.py SpeedWindow.drag_to",
    "kfeditor/ui/windows.py SpeedWindow.axes",
}


def _key(entry: str) -> str:
    """``"kfeditor/m.py:12 C.f: a, return"`` -> ``"kfeditor/m.py C.f"``."""
    where, name = entry.split(": ", 1)[0].split(" ", 1)
    return f"{where.rsplit(':', 1)[0]} {name}"


def test_public_functions_have_type_hints() -> None:
    missing = missing_hints(PKG)
    new = [m for m in missing if _key(m) not in NOT_YET_HINTED]
    assert not new, f"{len(new)} public functions lack hints:\n" + "\n".join(new)
    stale = NOT_YET_HINTED - {_key(m) for m in missing}
    assert not stale, "hinted (or gone) now, remove from NOT_YET_HINTED: " + ", ".join(sorted(stale))


def test_the_checker_sees_a_missing_hint(tmp_path: Path) -> None:
    pkg = tmp_path / "kfeditor"
    (pkg / "sub").mkdir(parents=True)
    (pkg / "m.py").write_text(
        "def f(a: int, b) -> int: ...\n"
        "def _p(x): ...\n"
        "class C:\n"
        "    def __init__(self, z): ...\n"
        "    def g(self) -> None: ...\n"
        "    def h(self, y: int): ...\n"
        "    @staticmethod\n"
        "    def s(self) -> None: ...\n"
        "    @property\n"
        "    def p(self) -> int: ...\n"
        "    @p.setter\n"
        "    def p(self, v: int): ...\n"
        "def v(*args, **kw: int) -> None: ...\n"
        "class _Hidden:\n"
        "    def k(self, q): ...\n")
    (pkg / "_private.py").write_text("def f(a): ...\n")
    (pkg / "sub" / "n.py").write_text("async def g(a: int): ...\n")
    found = missing_hints(pkg)
    assert found == ["kfeditor/m.py:1 f: b", "kfeditor/m.py:4 C.__init__: z",
                     "kfeditor/m.py:6 C.h: return", "kfeditor/m.py:8 C.s: self",
                     "kfeditor/m.py:13 v: *args", "kfeditor/sub/n.py:1 g: return"]
    assert [_key(m) for m in found[:2]] == ["kfeditor/m.py f", "kfeditor/m.py C.__init__"]
