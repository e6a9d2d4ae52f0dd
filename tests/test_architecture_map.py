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


ROOMS = sorted(p.name for p in (ROOT / "kfeditor").iterdir() if p.is_dir() and (p / "__init__.py").exists()
               and p.name != "data")


@pytest.mark.parametrize("room", ROOMS)
def test_every_module_is_in_the_map(room):
    listed = rooms().get(room)
    assert listed is not None, f"docs/architecture.md has no table for kfeditor/{room}"
    here = {str(p.relative_to(ROOT / "kfeditor" / room)) for p in (ROOT / "kfeditor" / room).rglob("*.py")}
    assert sorted(here - listed) == [], f"kfeditor/{room}: not in docs/architecture.md"
    assert sorted(listed - here) == [], f"kfeditor/{room}: listed in docs/architecture.md but gone"
