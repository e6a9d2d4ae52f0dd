"""Dependencies point one way: core <- render/export <- ui <- cli.  Parsed
with ast so a violation fails here, naming its file and line."""
import ast
import sys
from pathlib import Path

PKG = Path(__file__).resolve().parents[1] / "kfeditor"
ALLOWED = {
    "core": {"core"},
    "render": {"core", "render"},
    "export": {"core", "export"},
    "ui": {"core", "render", "export", "ui"},
}
THIRD_PARTY_FORBIDDEN = {
    "core": {"OpenGL", "glfw", "imgui_bundle", "PIL"},
    "render": {"imgui_bundle"},
}
#: layers whose only non-stdlib imports may be these (export writes text: numpy only)
THIRD_PARTY_ONLY = {"export": {"numpy"}}


def _imports(path: Path):
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for a in node.names:
                yield a.name, node.lineno
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            yield node.module, node.lineno


def layer_problems(pkg: Path) -> list[str]:
    """Every import in ``pkg`` that breaks the layering, as ``file:line imports mod``."""
    problems = []
    for layer, allowed in ALLOWED.items():
        for f in sorted((pkg / layer).rglob("*.py")):
            for mod, line in _imports(f):
                top = mod.split(".")
                where = f"{f.relative_to(pkg.parent)}:{line} imports {mod}"
                if top[0] == "kfeditor":
                    if len(top) > 1 and top[1] in {"core", "render", "ui", "export", "cli"} and top[1] not in allowed:
                        problems.append(where)
                elif top[0] in THIRD_PARTY_FORBIDDEN.get(layer, ()):
                    problems.append(where)
                elif (layer in THIRD_PARTY_ONLY and top[0] not in sys.stdlib_module_names
                      and top[0] not in THIRD_PARTY_ONLY[layer]):
                    problems.append(where)
    return problems


def test_layers():
    problems = layer_problems(PKG)
    assert not problems, "\n".join(problems)


def test_the_checker_finds_violations(tmp_path):
    # The check must not pass vacuously: a fake package with one violation
    # of each kind is reported line by line.
    pkg = tmp_path / "kfeditor"
    for layer in ALLOWED:
        (pkg / layer).mkdir(parents=True)
    (pkg / "core" / "a.py").write_text("import numpy\nfrom kfeditor.ui import app\nimport OpenGL.GL\n")
    (pkg / "render" / "b.py").write_text("from kfeditor.core import path\nfrom kfeditor.export import svg\n")
    (pkg / "export" / "c.py").write_text("import json\nimport numpy as np\nimport PIL.Image\n")
    (pkg / "ui" / "d.py").write_text("from kfeditor.cli import main\nfrom kfeditor.render import gl\n")
    assert layer_problems(pkg) == [
        "kfeditor/core/a.py:2 imports kfeditor.ui",
        "kfeditor/core/a.py:3 imports OpenGL.GL",
        "kfeditor/render/b.py:2 imports kfeditor.export",
        "kfeditor/export/c.py:3 imports PIL.Image",
        "kfeditor/ui/d.py:1 imports kfeditor.cli",
    ]
