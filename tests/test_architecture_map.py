"""docs/architecture.md maps every module: a module missing from its room's
table ("### `kfeditor/<room>`") fails here, naming it."""
from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
DOC = (ROOT / "docs" / "architecture.md").read_text(encoding="utf-8")


def rooms() -> dict[str, set[str]]:
    """The modules each ``### `kfeditor/...` `` table lists."""
    out: dict[str, set[str]] = {}
    for m in re.finditer(r"^### `kfeditor/([\w/]+)`\n(.*?)(?=^#)", DOC, flags=re.S | re.M):
        out[m.group(1)] = set(re.findall(r"^\| `([\w/.]+\.py)` \|", m.group(2), flags=re.M))
    return out


PKG = ROOT / "kfeditor"
#: every package under kfeditor/ (nested ones too: ``core/curves``), as its path below kfeditor/
ROOMS = sorted(str(p.parent.relative_to(PKG)) for p in PKG.rglob("__init__.py")
               if p.parent != PKG and "data" not in p.parent.relative_to(PKG).parts)


def modules_of(room: str) -> set[str]:
    """The files of ``room``, less those of the rooms nested in it (they have tables of their own)."""
    here = PKG / room
    nested = [r for r in ROOMS if r.startswith(room + "/")]
    return {str(p.relative_to(here)) for p in here.rglob("*.py")
            if not any(p.is_relative_to(PKG / r) for r in nested)}


def test_nested_rooms_are_found():
    assert {"core", "core/curves", "core/timing", "core/scene", "core/output", "core/editing"} <= set(ROOMS)
    assert "curves/path.py" not in modules_of("core") and "path.py" in modules_of("core/curves")


@pytest.mark.parametrize("room", ROOMS)
def test_every_module_is_in_the_map(room):
    listed = rooms().get(room)
    assert listed is not None, f"docs/architecture.md has no table for kfeditor/{room}"
    here = modules_of(room)
    assert sorted(here - listed) == [], f"kfeditor/{room}: not in docs/architecture.md"
    assert sorted(listed - here) == [], f"kfeditor/{room}: listed in docs/architecture.md but gone"
