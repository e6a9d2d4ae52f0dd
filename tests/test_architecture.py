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


#: the rooms of kfeditor/core in order: a module imports only from its own
#: room, earlier rooms and the root (``kfeditor.core`` and its plain modules)
CORE_ROOMS = ["curves", "timing", "output", "scene", "editing"]


def _core_imports(path: Path):
    """``_imports``, with ``from kfeditor.core import x`` as ``kfeditor.core.x``."""
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.module == "kfeditor.core" and node.level == 0:
            for a in node.names:
                yield f"kfeditor.core.{a.name}", node.lineno
    yield from _imports(path)


def room_problems(pkg: Path) -> list[str]:
    """Every import in ``pkg/core`` that reaches into a later room, as ``file:line imports mod``."""
    core = pkg / "core"
    problems = []
    for f in sorted(core.rglob("*.py")):
        part = f.relative_to(core).parts
        mine = CORE_ROOMS.index(part[0]) if len(part) > 1 else -1     # -1: the root
        for mod, line in _core_imports(f):
            top = mod.split(".")
            if top[:2] != ["kfeditor", "core"] or len(top) < 3:
                continue
            if top[2] in CORE_ROOMS and CORE_ROOMS.index(top[2]) > mine:
                problems.append(f"{f.relative_to(pkg.parent)}:{line} imports {mod}")
            elif top[2] not in CORE_ROOMS and not (core / f"{top[2]}.py").exists():
                problems.append(f"{f.relative_to(pkg.parent)}:{line} imports {mod} (no such root module)")
    return problems


def test_core_rooms():
    assert sorted(p.name for p in (PKG / "core").iterdir() if (p / "__init__.py").exists()) == sorted(CORE_ROOMS)
    problems = room_problems(PKG)
    assert not problems, "\n".join(problems)


def test_the_room_checker_finds_violations(tmp_path):
    core = tmp_path / "kfeditor" / "core"
    for room in CORE_ROOMS:
        (core / room).mkdir(parents=True)
    (core / "errors.py").write_text("from kfeditor.core.curves import path\n")
    (core / "curves" / "path.py").write_text("from kfeditor.core.errors import E\n"
                                             "from kfeditor.core.timing import speed\n")
    (core / "timing" / "speed.py").write_text("from kfeditor.core.curves.path import P\n")
    (core / "scene" / "model.py").write_text("from kfeditor.core.output.files import f\n"
                                             "from kfeditor.core import gone, scene\n"
                                             "import kfeditor.core.editing.history\n")
    assert room_problems(tmp_path / "kfeditor") == [
        "kfeditor/core/curves/path.py:2 imports kfeditor.core.timing",
        "kfeditor/core/errors.py:1 imports kfeditor.core.curves",
        "kfeditor/core/scene/model.py:2 imports kfeditor.core.gone (no such root module)",
        "kfeditor/core/scene/model.py:3 imports kfeditor.core.editing.history",
    ]
