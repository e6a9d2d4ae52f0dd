"""File sessions without a window: New / Open / Save / Save As, the
unsaved-changes question, the recovery file and leaving (kfeditor.ui.sessions
imports no imgui)."""
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from kfeditor.core.scene.model import Scene, load_scene
from kfeditor.ui import document
from kfeditor.ui.document import Document, RecentFiles, RecoveryStore
from kfeditor.ui.sessions import FileSession

ROOT = Path(__file__).resolve().parents[2]


class Chooser:
    """Stands in for the file dialog: remembers the request, answers on demand."""

    def __init__(self):
        self.asked = []

    def __call__(self, mode, then, start):
        self.asked.append((mode, then, start))

    def pick(self, path):
        mode, then, _ = self.asked.pop()
        then(str(path))


def make(tmp_path, scene=None, offer_recovery=False):
    doc = Document(scene or Scene.default())
    chooser = Chooser()
    replaced, notes = [], []
    data = tmp_path / "data"
    s = FileSession(doc, RecoveryStore(data), RecentFiles(data), choose_file=chooser,
                    on_replace=lambda: replaced.append(doc.generation), note=notes.append,
                    offer_recovery=offer_recovery)
    return s, doc, chooser, replaced, notes


def edit(doc):
    r = doc.scene.path.move(1, doc.scene.path.points[1] + (5.0, 5.0))
    assert r.ok
    doc.commit("move")


def test_the_module_needs_no_imgui():
    code = ("import sys; sys.modules['imgui_bundle'] = None\n"
            "import kfeditor.ui.sessions, kfeditor.ui.document\n"
            "print(sorted(m for m in sys.modules if m.startswith('imgui_bundle.')))")
    r = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == "[]"          # importing imgui_bundle would have raised, too


def test_new_on_a_clean_document_happens_at_once(tmp_path):
    s, doc, _, replaced, notes = make(tmp_path)
    s.new()
    assert s.question is None and replaced == [1] and notes == ["new scene"]
    assert doc.scene.objects == [] and doc.active.path.n_points == 0 and doc.filename is None and not doc.dirty


def test_unsaved_changes_are_asked_about_cancel_keeps_them(tmp_path):
    s, doc, _, replaced, _ = make(tmp_path)
    edit(doc)
    s.new()
    assert s.question is not None and s.question[0] == "start a new scene" and replaced == []
    s.answer("cancel")
    assert s.question is None and replaced == [] and doc.dirty


def test_discard_runs_the_action_and_drops_the_recovery_copy(tmp_path):
    s, doc, _, replaced, _ = make(tmp_path)
    edit(doc)
    s.write_recovery()
    assert s.recovery.exists()
    s.new()
    s.answer("discard")
    assert replaced == [1] and not doc.dirty and not s.recovery.exists()


def test_save_answer_on_an_untitled_scene_asks_for_a_name_then_continues(tmp_path):
    s, doc, chooser, replaced, notes = make(tmp_path)
    edit(doc)
    points = np.array(doc.scene.path.points)
    s.new()
    s.answer("save")
    assert replaced == [] and chooser.asked[-1][0] == "save"
    target = tmp_path / "walk.json"
    chooser.pick(target)
    assert np.array_equal(load_scene(target).path.points, points)
    assert replaced == [1] and f"saved {target}" in notes and str(target) in s.recent.items


def test_open_a_bad_file_keeps_the_scene_and_says_why(tmp_path):
    s, doc, _, replaced, _ = make(tmp_path)
    bad = tmp_path / "bad.json"
    bad.write_text("{not json")
    before = np.array(doc.scene.path.points)
    assert s.open_file(str(bad)) is False
    assert "bad.json" in s.error_text and s.messages[-1].startswith("error: ")
    assert replaced == [] and np.array_equal(doc.scene.path.points, before)


def test_open_dialog_then_open_a_good_file(tmp_path):
    s, doc, chooser, replaced, _ = make(tmp_path)
    good = tmp_path / "good.json"
    Scene.from_dict({"format": "kfeditor-scene", "version": 1,
                     "path": {"points": [[0, 0], [10, 0], [20, 5], [30, 0]]}}).save(good)
    s.open_dialog()
    assert chooser.asked[-1][0] == "open"
    chooser.pick(good)
    assert doc.filename == str(good) and doc.scene.path.n_keyframes == 2 and replaced == [1]


def test_save_failure_is_an_error_not_an_exception(tmp_path):
    s, doc, _, _, _ = make(tmp_path)
    edit(doc)
    assert s.save_to(str(tmp_path / "no" / "such" / "dir" / "x.json")) is False
    assert s.error_text.startswith("could not save") and doc.dirty


def test_recovery_is_written_when_due_and_cleared_back_at_the_saved_state(tmp_path, monkeypatch):
    monkeypatch.setattr(document, "RECOVERY_DELAY_S", 1.0)
    s, doc, _, _, _ = make(tmp_path)
    edit(doc)
    t = doc.last_change_time
    s.tick(now=t + 0.5)
    assert not s.recovery.exists()
    s.tick(now=t + 1.5)
    assert s.recovery.exists() and doc.recovery_written_for == doc.history.current_id
    doc.undo()                                     # back to the opened state: the copy is stale
    s.tick(now=t + 2.0)
    assert not s.recovery.exists() and doc.recovery_written_for is None


def test_recovery_offer_restore_and_discard(tmp_path):
    RecoveryStore(tmp_path / "data").write(Scene.from_dict({"format": "kfeditor-scene", "version": 1}), "/x/y.json")
    s, doc, _, replaced, notes = make(tmp_path, offer_recovery=True)
    assert s.recovery_offer is not None
    s.restore_recovery()
    assert s.recovery_offer is None and doc.dirty and doc.filename == "/x/y.json"
    assert doc.scene.path.n_points == 0 and replaced == [1]
    s2, _, _, _, _ = make(tmp_path, offer_recovery=True)
    s2.discard_recovery()
    assert s2.recovery_offer is None and not s2.recovery.exists()


def test_leaving(tmp_path):
    s, doc, _, _, _ = make(tmp_path)
    assert s.may_exit()                            # clean: the close button just closes
    edit(doc)
    assert not s.may_exit()
    s.before_exit()                                # a forced exit leaves the work behind
    assert s.recovery.exists()
    s.exit_now()                                   # Quit, Discard
    assert s.may_exit() and not s.recovery.exists()


def test_unknown_answer_is_refused(tmp_path):
    s, doc, _, _, _ = make(tmp_path)
    edit(doc)
    s.new()
    with pytest.raises(ValueError):
        s.answer("maybe")


# -- Document.recovery_due: the rule the session's tick follows -----------------
def test_recovery_due_only_after_resting_unsaved_changes(monkeypatch):
    monkeypatch.setattr(document, "RECOVERY_DELAY_S", 3.0)
    doc = Document(Scene.default())
    assert not doc.recovery_due(now=1e9)               # clean: never
    edit(doc)
    t = doc.last_change_time
    assert not doc.recovery_due(now=t + 2.9)
    assert doc.recovery_due(now=t + 3.1)
    doc.mark_recovery_written()
    assert not doc.recovery_due(now=t + 100.0)         # already in the file
    edit(doc)                                          # a newer step: due again after its own rest
    t2 = doc.last_change_time
    assert not doc.recovery_due(now=t2 + 1.0) and doc.recovery_due(now=t2 + 3.1)


def test_recovery_due_ignores_a_gesture_still_in_progress(monkeypatch):
    monkeypatch.setattr(document, "RECOVERY_DELAY_S", 3.0)
    doc = Document(Scene.default())
    doc.scene.path.move(1, doc.scene.path.points[1] + (5.0, 5.0))   # not committed yet
    assert doc.dirty and not doc.recovery_due(now=1e12)


def test_recovery_due_after_a_restored_unsaved_scene(monkeypatch):
    monkeypatch.setattr(document, "RECOVERY_DELAY_S", 3.0)
    doc = Document(Scene.default())
    doc.replace(Scene.default(), None, dirty=True)
    assert doc.dirty and doc.recovery_due(now=doc.last_change_time + 3.1)


def test_save_refuses_a_read_only_file_and_says_so(tmp_path):
    """Issue 17, item 18: the editor's Save refuses a read-only file (mode
    444, also for root) as the command line does; the file stays."""
    target = tmp_path / "ro.json"
    target.write_text("old")
    target.chmod(0o444)
    try:
        s, doc, chooser, _, _ = make(tmp_path)
        assert s.save_to(str(target)) is False
        assert s.error_text == f"could not save {target}: the file is read-only"
        assert target.read_text() == "old"
    finally:
        target.chmod(0o644)
