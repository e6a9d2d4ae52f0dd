"""Dependencies point one way: core <- render <- ui <- cli (and export uses
core only).  Parsed with ast so a violation fails here, with its file."""
import ast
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
    "export": {"OpenGL", "glfw", "imgui_bundle"},
}


def _imports(path: Path):
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for a in node.names:
                yield a.name, node.lineno
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            yield node.module, node.lineno


def test_layers():
    problems = []
    for layer, allowed in ALLOWED.items():
        for f in sorted((PKG / layer).rglob("*.py")):
            for mod, line in _imports(f):
                top = mod.split(".")
                if top[0] == "kfeditor" and len(top) > 1 and top[1] in {"core", "render", "ui", "export", "cli"}:
                    if top[1] not in allowed:
                        problems.append(f"{f.relative_to(PKG.parent)}:{line} imports {mod}")
                if top[0] in THIRD_PARTY_FORBIDDEN.get(layer, ()):
                    problems.append(f"{f.relative_to(PKG.parent)}:{line} imports {mod}")
    assert not problems, "\n".join(problems)


def test_core_is_really_checked():
    # The test above must not pass vacuously.
    assert len(list((PKG / "core").rglob("*.py"))) >= 5
