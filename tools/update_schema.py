#!/usr/bin/env python3
"""Write every declared field's JSON Schema (the ``Field`` declarations of
``Scene`` and ``SceneObject``, kfeditor/core/scene/fields.py) into the published
schema, kfeditor/data/scene.schema.json: a scene field at
``$defs.<section>.properties.<key>`` (``animation.frames``), an object field
at ``$defs.object.properties...`` (``span``; ``speed.pins`` inside
``$defs.speed``, which version 1 files share).

Run after adding or changing a Field; tests/core/test_fields.py fails until
the file and the declarations agree."""
import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from kfeditor.core.scene.fields import fields_of, schema_slot  # noqa: E402
from kfeditor.core.scene.model import Scene, SceneObject  # noqa: E402
from kfeditor.core.scene.validation import generated_schema  # noqa: E402

SCHEMA = ROOT / "kfeditor" / "data" / "scene.schema.json"


def main() -> int:
    doc = json.loads(SCHEMA.read_text(encoding="utf-8"))
    new = generated_schema(Scene, SceneObject)
    changed = []
    for owner in (Scene, SceneObject):
        for f in fields_of(owner):
            holder, key = schema_slot(doc, owner.__name__, f)
            if holder.get(key) != f.schema:
                changed.append(f"{owner.__name__}.{f.name}")
    doc = new
    SCHEMA.write_text(json.dumps(doc, indent=2) + "\n", encoding="utf-8")
    print("updated: " + ", ".join(changed) if changed else "already up to date")
    return 0


if __name__ == "__main__":
    sys.exit(main())
