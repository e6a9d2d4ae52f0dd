#!/usr/bin/env python3
"""Write every declared scene field's JSON Schema (kfeditor/core/fields.py)
into the published schema, kfeditor/data/scene.schema.json.

Run after adding or changing a Field; tests/core/test_pins_file.py
(test_the_published_schema_declares_every_field) fails until the file and
the declarations agree."""
import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from kfeditor.core.fields import FIELDS  # noqa: E402

SCHEMA = ROOT / "kfeditor" / "data" / "scene.schema.json"


def main() -> int:
    doc = json.loads(SCHEMA.read_text(encoding="utf-8"))
    changed = []
    for f in FIELDS:
        section, key = f.where
        props = doc["properties"][section]["properties"]
        if props.get(key) != f.schema:
            props[key] = f.schema
            changed.append(f.location)
    SCHEMA.write_text(json.dumps(doc, indent=2) + "\n", encoding="utf-8")
    print("updated: " + ", ".join(changed) if changed else "already up to date")
    return 0


if __name__ == "__main__":
    sys.exit(main())
