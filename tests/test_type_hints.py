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


def test_public_functions_have_type_hints() -> None:
    missing = missing_hints(PKG)
    assert not missing, f"{len(missing)} public functions lack hints:\n" + "\n".join(missing)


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
