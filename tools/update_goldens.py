#!/usr/bin/env python3
"""Regenerate tests/goldens/*.png on purpose (the golden tests never write them).

    xvfb-run -a tools/update_goldens.py                # every case
    xvfb-run -a tools/update_goldens.py path_loop      # just these
    xvfb-run -a tools/update_goldens.py editor_window  # the whole editor window (tests/ui)
    xvfb-run -a tools/update_goldens.py editor_window_objects  # ... with three objects

Look at the new images (and the git diff) before committing them.
"""
from __future__ import annotations

import importlib.util
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
os.environ.setdefault("LIBGL_ALWAYS_SOFTWARE", "1")
EDITOR_CASE = "editor_window"      # tests/ui/test_editor_golden.py, captured by tests/ui/editor_golden.py
EDITOR_CASES = {EDITOR_CASE: [], "editor_window_objects": ["--objects"], "editor_window_2x": ["--2x"]}


def main(argv):
    spec = importlib.util.spec_from_file_location("golden_cases", ROOT / "tests" / "render" / "golden_cases.py")
    cases = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(cases)
    from PIL import Image

    known = [*cases.all_cases(), *EDITOR_CASES]
    names = argv or known
    unknown = sorted(set(names) - set(known))
    if unknown:
        print(f"unknown case(s): {', '.join(unknown)}; known: {', '.join(known)}", file=sys.stderr)
        return 2
    cases.GOLDENS.mkdir(parents=True, exist_ok=True)
    for case, flags in EDITOR_CASES.items():
        if case not in names:
            continue
        # Its own process: hello_imgui starts and terminates glfw, which must
        # not meet the headless renderer's context below.
        out = cases.GOLDENS / f"{case}.png"
        r = subprocess.run([sys.executable, str(ROOT / "tests" / "ui" / "editor_golden.py"), str(out), *flags],
                           cwd=ROOT)
        if r.returncode != 0:
            print(f"could not capture {case} (exit {r.returncode})", file=sys.stderr)
            return 1
        print(f"wrote {out.relative_to(ROOT)}")
        names = [n for n in names if n != case]
    for name in names:
        img = cases.render_case(name)
        out = cases.GOLDENS / f"{name}.png"
        Image.fromarray(img, "RGBA").save(out, format="PNG", optimize=True)
        print(f"wrote {out.relative_to(ROOT)} ({img.shape[1]}x{img.shape[0]})")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
