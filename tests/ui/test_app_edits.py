"""The one edit entry point, ``EditorApp.edit``: an applied edit is one undo
step, a refusal changes nothing and is said in the status line, a gesture
makes its edits one step.  Plus the canvases' compositor and a failing
renderer, in the real window."""
import numpy as np

from kfeditor.core.edits import EditResult
from kfeditor.core.scene.model import Scene
from kfeditor.ui import imgui_ids as L
from kfeditor.ui.app import EditorApp
from kfeditor.ui.windows import scene_setting
from tests.ui.harness import click, drag, needs_display, run_app


def make_app(tmp_path) -> EditorApp:
    return EditorApp(Scene.default(), data_dir=str(tmp_path / "data"), offer_recovery=False)


def test_an_applied_edit_is_one_undo_step(tmp_path):
    app = make_app(tmp_path)
    target = app.scene.path.points[1] + (5.0, 5.0)
    r = app.edit("move keyframe", lambda s: s.path.move(1, target))
    assert r.ok and np.allclose(app.scene.path.points[1], target)
    assert app.doc.history.position == 1 and app.doc.history.undo_label == "move keyframe"
    assert not app.doc.uncommitted
    app.undo()
    assert not np.allclose(app.scene.path.points[1], target) and not app.doc.dirty


def test_a_refused_edit_changes_nothing_and_says_why(tmp_path):
    app = make_app(tmp_path)
    before = np.array(app.scene.speed.points)
    r = app.edit("remove point", lambda s: s.speed.remove(1), window=app.speed, refused="cannot remove")
    assert not r.ok and np.array_equal(app.scene.speed.points, before)
    assert app.speed.status_is_error and app.speed.status.startswith("cannot remove: ")
    assert app.doc.history.position == 0 and not app.doc.dirty
    r = app.edit("loop mode", scene_setting("loop", "bounce"), window=app.speed)
    assert not r.ok and app.scene.loop == "loop" and app.speed.status.startswith("cannot loop mode: ")


def test_a_gesture_is_one_step_with_its_own_label(tmp_path):
    app = make_app(tmp_path)
    p0 = np.array(app.scene.path.points[2])
    app.begin_gesture("move keyframe")
    for k in range(1, 6):
        assert app.edit("move keyframe", lambda s, k=k: s.path.move(2, p0 + (k, 2 * k))).ok
    assert app.doc.history.position == 0 and app.doc.uncommitted     # still going
    app.end_gesture()
    assert app.doc.history.position == 1 and app.doc.history.undo_label == "move keyframe"
    app.undo()
    assert np.array_equal(app.scene.path.points[2], p0)


def test_a_gesture_without_change_records_nothing(tmp_path):
    app = make_app(tmp_path)
    app.begin_gesture("move point")
    assert not app.edit("move point", lambda s: EditResult.refused("fixed")).ok
    app.end_gesture()
    assert app.doc.history.position == 0 and app.gesture is None


def test_undo_during_a_gesture_ends_it_first(tmp_path):
    app = make_app(tmp_path)
    p0 = np.array(app.scene.path.points[2])
    app.begin_gesture("move keyframe")
    app.edit("move keyframe", lambda s: s.path.move(2, p0 + (9.0, 9.0)))
    app.undo()
    assert app.gesture is None and np.array_equal(app.scene.path.points[2], p0)
    assert app.doc.history.can_redo


def test_the_clock_follows_an_edit_of_the_scene(tmp_path):
    app = make_app(tmp_path)
    app.edit("frames", scene_setting("frames", 11))
    app.playback.seek_frame(10)
    assert app.playback.frames == 11 and app.time == 1.0
    app.undo()                                       # back to 120 frames, same time
    assert app.playback.frames == 120 and app.time == 1.0


@needs_display
def test_docked_canvases_are_blitted_by_the_compositor(tmp_path):
    out = {}

    def body(ctx, app):
        ctx.yield_(3)
        out["drawn"] = app.compositor.drawn
        out["backends"] = [w.painter.backend for w in app.windows()]
        out["pending"] = len(app.compositor.blits)

    app = run_app(body, tmp_path)
    assert out["drawn"] == 2 and out["backends"] == ["gl", "gl"]
    assert out["pending"] <= 2          # collected this frame, drawn (and emptied) by the background
    assert not app.exceptions


@needs_display
def test_a_failing_renderer_is_reported_once_and_the_editor_goes_on(tmp_path, monkeypatch):
    from kfeditor.render import renderer

    real = renderer.CanvasRenderer.render

    def render(self, *args, **kw):
        if self.kind == "speed":
            raise RuntimeError("driver trouble (test)")
        return real(self, *args, **kw)
    monkeypatch.setattr(renderer.CanvasRenderer, "render", render)
    out = {}

    def body(ctx, app):
        ctx.yield_(6)
        out["errors"] = len(app.exceptions)
        out["failure"] = app.speed.painter.failure
        out["drawn"] = app.compositor.drawn                 # the keyframes canvas still is
        ctx.item_click(f"//{L.POPUP_EXCEPTION}/{L.BTN_OK}")
        click(ctx, app.keyframes, (0.0, 150.0))             # still editing
        p = np.array(app.scene.path.points[2])
        drag(ctx, app.keyframes, p, p + (20.0, 0.0))
        out["n"] = app.scene.path.n_keyframes

    app = run_app(body, tmp_path, tool="add")
    assert out["errors"] == 1 and "driver trouble (test)" in app.exceptions[0]
    assert "driver trouble" in out["failure"] and out["drawn"] == 1
    assert out["n"] == 6 and app.speed.painter.backend == "none"


def test_a_refusal_is_said_once(tmp_path):
    # the core says "insert refused: <why>"; the status line says "cannot insert: <why>"
    app = make_app(tmp_path)
    r = app.edit("insert", lambda s: EditResult.refused("insert refused: the curve goes down"), window=app.speed)
    assert not r.ok and app.speed.status == "cannot insert: the curve goes down"


def test_a_save_in_the_middle_of_a_group_drag_stays_saved_after_the_release(tmp_path):
    # Ctrl+S while a group drag still holds the mouse: releasing it completes
    # the deferred arc table (Path.settle), which must not make the saved
    # document dirty again or add an undo step that changes nothing.
    from kfeditor.core.editing import group_edits as ge
    n = 1000
    t = np.linspace(0, 12 * np.pi, n + 2)
    scene = Scene.default()
    assert scene.path.set_points(np.stack([np.linspace(-600, 600, n + 2), 200 * np.sin(t)], axis=1)).ok
    app = EditorApp(scene, data_dir=str(tmp_path / "data"), offer_recovery=False)
    app.doc.save(str(tmp_path / "a.json"))
    assert app.scene.path.length > 0
    idx = list(range(5, n - 3, 5))
    app.begin_gesture("move keyframes")
    assert app.edit("move keyframes", lambda s: ge.drag_keyframes(s, idx, (0.0, 3.0)), defer_rows=True).ok
    assert app.scene.path.arc_table.n_pending > 0              # the drag deferred its rows
    app.session.save()
    assert not app.doc.dirty
    steps = app.doc.history.position
    app.end_gesture()                                          # released without moving further
    assert not app.doc.dirty and app.doc.history.position == steps
    assert app.scene.path.arc_table.n_pending == 0
