#!/usr/bin/env python3
"""Regenerate tests/goldens/*.png on purpose (the golden tests never write them).

    xvfb-run -a tools/update_goldens.py            # every case
    xvfb-run -a tools/update_goldens.py path_loop  # just these

Look at the new images (and the git diff) before committing them.
"""
from __future__ import annotations

import importlib.util
import os
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
os.environ.setdefault("LIBGL_ALWAYS_SOFTWARE", "1")


def main(argv):
    spec = importlib.util.spec_from_file_location("golden_cases", ROOT / "tests" / "render" / "golden_cases.py")
    cases = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(cases)
    from PIL import Image

    names = argv or cases.all_cases()
    unknown = sorted(set(names) - set(cases.all_cases()))
    if unknown:
        print(f"unknown case(s): {', '.join(unknown)}; known: {', '.join(cases.all_cases())}", file=sys.stderr)
        return 2
    cases.GOLDENS.mkdir(parents=True, exist_ok=True)
    for name in names:
        img = cases.render_case(name)
        out = cases.GOLDENS / f"{name}.png"
        Image.fromarray(img, "RGBA").save(out, format="PNG", optimize=True)
        print(f"wrote {out.relative_to(ROOT)} ({img.shape[1]}x{img.shape[0]})")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
