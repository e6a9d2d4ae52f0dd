"""One recovery file per editor (issue 15 item 3): an editor never offers,
deletes or overwrites a running editor's work; the work of one killed with
``kill -9`` is offered at the next start, named by the file it came from."""
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from kfeditor.core.scene.model import Scene
from kfeditor.ui import imgui_ids as L
from kfeditor.ui.document import LEGACY_RECOVERY, RecoveryStore
from tests.ui.harness import needs_display, run_app, screenshot

ROOT = Path(__file__).resolve().parents[2]

CHILD = """
import sys, time
from kfeditor.core.scene.model import Scene
from kfeditor.ui.document import RecoveryStore
store = RecoveryStore(sys.argv[1])
s = Scene.default()
s.path.move(2, (float(sys.argv[3]), 7.0))
store.write(s, sys.argv[2])
print(store.file.name, flush=True)
if sys.argv[4] == "stay":
    time.sleep(120)
"""


def editor(data, source, x, stay=True) -> tuple[subprocess.Popen, str]:
    """A process that writes its recovery file as an editor does, then runs on."""
    p = subprocess.Popen([sys.executable, "-c", CHILD, str(data), source, str(x), "stay" if stay else "exit"],
                         cwd=ROOT, stdout=subprocess.PIPE, text=True)
    name = p.stdout.readline().strip()
    assert name.startswith("recovery-") and name.endswith(".json")
    return p, name


def test_live_editors_are_not_offered_a_killed_one_is(tmp_path):
    data = tmp_path / "data"
    a, a_name = editor(data, "/work/a/demo.json", 11.0)
    b, b_name = editor(data, "/work/b/other.json", 22.0)
    try:
        assert a_name != b_name                                 # two editors, two files
        mine = RecoveryStore(data)
        mine.write(Scene.default(), None)
        assert RecoveryStore(data).offers() == []               # both still run: nothing offered
        assert mine.offers() == []
        os.kill(a.pid, signal.SIGKILL)
        a.wait(10)
        offers = RecoveryStore(data).offers()
        assert [o.file.name for o in offers] == [a_name]       # only the killed one
        assert offers[0].source == "/work/a/demo.json"
        assert offers[0].scene.path.points[2, 0] == 11.0
        # discarding it deletes that file only; the live editor's stays
        RecoveryStore(data).remove(offers[0].file)
        assert not (data / a_name).exists() and (data / b_name).exists() and mine.exists()
        assert RecoveryStore(data).offers() == []
    finally:
        for p in (a, b):
            if p.poll() is None:
                p.kill()
                p.wait(10)
    # b is gone now (killed above): offered, newest first with a later one
    c, c_name = editor(data, "/work/c/third.json", 33.0, stay=False)
    c.wait(10)
    time.sleep(0.01)
    names = [o.file.name for o in RecoveryStore(data).offers()]
    assert names == [c_name, b_name]


def test_the_old_shared_file_is_offered_too(tmp_path):
    data = tmp_path / "data"
    data.mkdir()
    (data / LEGACY_RECOVERY).write_text(json.dumps({"format": "kfeditor-recovery", "version": 1,
                                                    "source": "/x/y.json", "written_at": 5.0,
                                                    "scene": Scene.default().to_dict()}))
    (data / "recovery-1-2-deadbeef.json").write_text("{not json")          # unusable: skipped
    offers = RecoveryStore(data).offers()
    assert [(o.file.name, o.source) for o in offers] == [(LEGACY_RECOVERY, "/x/y.json")]


@needs_display
def test_start_up_offers_the_killed_editors_work_by_its_file(tmp_path):
    data = tmp_path / "data"
    a, a_name = editor(data, "/work/a/demo.json", 11.0)
    b, _ = editor(data, "/work/b/other.json", 22.0)
    seen = {}
    try:
        os.kill(a.pid, signal.SIGKILL)
        a.wait(10)

        def body(ctx, app):
            ctx.yield_(2)
            seen["offers"] = [o.file.name for o in app.session.recovery_offers]
            screenshot(ctx, "recovery_offer_named")
            ctx.item_click(f"//{L.POPUP_RECOVERY}/{L.BTN_RESTORE}")
            ctx.yield_(2)
            seen["filename"] = app.doc.filename
            seen["x"] = float(app.scene.path.points[2, 0])
            seen["dirty"] = app.doc.dirty
            seen["own"] = app.recovery.exists()

        run_app(body, tmp_path, offer_recovery=True)
        assert seen["offers"] == [a_name]                      # not the running editor's
        assert seen["filename"] == "/work/a/demo.json" and seen["x"] == 11.0 and seen["dirty"]
        assert seen["own"] and not (data / a_name).exists()    # the work moved into this editor's file
        assert b.poll() is None and len(list(data.glob("recovery-*.json"))) == 2
        assert np.isfinite(seen["x"])
    finally:
        for p in (a, b):
            if p.poll() is None:
                p.kill()
                p.wait(10)
