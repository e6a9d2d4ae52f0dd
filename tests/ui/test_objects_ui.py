"""Many objects in the editor (issue 21): the Objects window, the active
object, Tab cycling, locked refusals, copy / paste of whole objects."""
import json

import numpy as np
from imgui_bundle import imgui

from kfeditor.core.scene.model import Scene, load_scene
from kfeditor.ui import imgui_ids as L
from kfeditor.ui import tools
from tests.ui.harness import click, key, needs_display, run_app, screenshot
from tests.ui.objects_scene import three_objects

pytestmark = needs_display
KW = f"//{L.KEYFRAMES_WINDOW}"


def in_list(ctx, label: str) -> None:
    """Open the object drop-down of the Keyframes bar, click ``label`` in it, close it."""
    ctx.item_click(f"{KW}/{L.OBJ_COMBO}")
    ctx.yield_()
    ctx.item_click(f"//$FOCUSED/{label}")
    ctx.yield_()
    ctx.popup_close_all()
    ctx.yield_(2)


def empty_spot(w):
    """A place in the Keyframes view at least 40 px from every object's path and keyframe."""
    x0, y0, x1, y1 = w.canvas.view.world_bounds()
    for fy in np.linspace(0.1, 0.9, 9):
        for fx in np.linspace(0.1, 0.9, 9):
            xy = np.array([x0 + fx * (x1 - x0), y0 + fy * (y1 - y0)])
            local = w.canvas.view.world_to_screen(xy)
            far = all(np.min(np.hypot(*(w.canvas.view.world_to_screen(o.path.polyline(1.0)) - local).T)) > 40
                      for o in w.app.doc.scene.objects if o.path.n_keyframes > 1)
            if far:
                return xy
    raise AssertionError("no empty spot in view")


def names(app) -> list[str]:
    return [o.name for o in app.doc.scene.objects]


def test_object_list_add_duplicate_delete_reorder_each_one_undo_step(tmp_path):
    def body(ctx, app):
        assert names(app) == ["ball", "shadow", "bird"] and app.scene.name == "ball"
        ctx.item_click(f"{KW}/{L.OBJ_ADD_PATH}")
        ctx.yield_(2)
        assert names(app) == ["ball", "object", "shadow", "bird"]      # above the active one
        assert app.scene.name == "object" and app.scene.path.n_keyframes == 3
        in_list(ctx, L.OBJ_DUPLICATE)
        ctx.yield_(2)
        assert names(app) == ["ball", "object", "object 2", "shadow", "bird"] and app.scene.name == "object 2"
        in_list(ctx, L.OBJ_UP)
        ctx.yield_(2)
        assert names(app) == ["ball", "object", "shadow", "object 2", "bird"], app.keyframes.status
        assert names(app) == ["ball", "object", "shadow", "object 2", "bird"] and app.scene.name == "object 2"
        screenshot(ctx, "objects_list_added")
        in_list(ctx, L.OBJ_DELETE)
        ctx.yield_(2)
        assert names(app) == ["ball", "object", "shadow", "bird"]
        assert app.scene.name == "bird"                 # the one that came to its place
        for expect in (["ball", "object", "shadow", "object 2", "bird"],
                       ["ball", "object", "object 2", "shadow", "bird"],
                       ["ball", "object", "shadow", "bird"],
                       ["ball", "shadow", "bird"]):
            key(ctx, imgui.Key.mod_ctrl | imgui.Key.z)
            assert names(app) == expect
        key(ctx, imgui.Key.mod_ctrl | imgui.Key.y)
        assert names(app) == ["ball", "object", "shadow", "bird"]

    app = run_app(body, tmp_path, scene=three_objects())
    assert not app.exceptions


def test_tab_cycles_the_active_object_and_the_canvases_follow(tmp_path):
    def body(ctx, app):
        seen = [app.scene.name]
        ctx.mouse_move_to_pos(imgui.ImVec2(*[float(v) for v in app.keyframes.canvas.rect[:2]]) + imgui.ImVec2(50, 50))
        for _ in range(3):
            key(ctx, imgui.Key.tab)
            seen.append(app.scene.name)
        assert seen == ["ball", "shadow", "bird", "ball"]
        key(ctx, imgui.Key.mod_shift | imgui.Key.tab)
        assert app.scene.name == "bird"
        assert app.speed.curve() is app.doc.scene.object("bird").speed
        screenshot(ctx, "objects_tab_bird")

    app = run_app(body, tmp_path, scene=three_objects())
    assert not app.exceptions


def test_locked_object_refuses_edits_but_hides_and_unlocks(tmp_path):
    def body(ctx, app):
        app.set_active(2)                               # the locked bird
        ctx.yield_()
        before = np.array(app.scene.path.points)
        w = app.keyframes
        click(ctx, w, (0.0, 300.0))                     # a click would insert a keyframe
        assert np.array_equal(app.scene.path.points, before)
        assert "locked" in w.status and w.status_is_error
        r = app.objects.rename(2, "crow")
        assert not r and "locked" in app.objects.status and names(app)[2] == "bird"
        screenshot(ctx, "objects_locked_refused")
        assert app.objects.set_visible(2, False)         # hiding works while locked
        assert not app.doc.scene.objects[2].visible
        assert app.objects.set_locked(2, False)
        click(ctx, w, (0.0, 300.0))
        assert app.scene.path.n_keyframes == before.shape[0] - 1

    app = run_app(body, tmp_path, scene=three_objects(), tool="add")
    assert not app.exceptions


def test_rename_inline_refuses_a_taken_name_and_keeps_everything(tmp_path):
    def body(ctx, app):
        ctx.item_click(f"{KW}/{L.OBJ_COMBO}")           # the drop-down list; double-click "shadow"
        ctx.yield_()
        x0, y0, x1, y1 = next(r for r, i in zip(app.objects.row_rects, (2, 1, 0)) if i == 1)
        ctx.mouse_move_to_pos(imgui.ImVec2(x0 + 0.5 * (x1 - x0), 0.5 * (y0 + y1)))
        ctx.mouse_double_click(0)
        ctx.yield_(2)
        assert app.objects.renaming == 1 and app.scene.name == "shadow"
        ctx.key_chars_replace("ball")
        key(ctx, imgui.Key.enter)
        assert names(app) == ["ball", "shadow", "bird"]
        assert "already" in app.objects.status and app.objects.status_is_error
        screenshot(ctx, "objects_rename_refused")
        ctx.key_chars_replace(" moon ")
        key(ctx, imgui.Key.enter)
        assert names(app) == ["ball", "shadow", "bird"] and "white space" in app.objects.status
        ctx.key_chars_replace("moon")
        key(ctx, imgui.Key.enter)
        assert names(app) == ["ball", "moon", "bird"] and app.objects.renaming is None
        screenshot(ctx, "objects_renamed_list")
        ctx.popup_close_all()
        ctx.yield_()
        key(ctx, imgui.Key.mod_ctrl | imgui.Key.z)
        assert names(app) == ["ball", "shadow", "bird"]

    app = run_app(body, tmp_path, scene=three_objects())
    assert not app.exceptions


def test_copy_and_paste_an_object_under_a_new_name(tmp_path):
    def body(ctx, app):
        app.set_active(1)
        in_list(ctx, L.OBJ_COPY)
        ctx.yield_()
        text = imgui.get_clipboard_text()
        doc = json.loads(text)
        assert doc["fragment"] == "objects" and doc["version"] == 2 and doc["objects"][0]["name"] == "shadow"
        in_list(ctx, L.OBJ_PASTE)
        ctx.yield_(2)
        assert names(app) == ["ball", "shadow", "shadow 2", "bird"] and app.scene.name == "shadow 2"
        pasted, src = app.doc.scene.objects[2], app.doc.scene.objects[1]
        assert np.array_equal(pasted.path.points, src.path.points) and pasted.span == src.span
        screenshot(ctx, "objects_pasted")
        # untagged scene text adds no object
        r = app.objects.paste(Scene.default().to_json())
        assert not r and len(names(app)) == 4 and "no objects" in app.objects.status
        # Ctrl+V on a canvas: the tagged text adds the object there too; a scene's text pastes keyframes
        from kfeditor.ui import clipboard
        assert clipboard.paste(app.speed, text)
        assert names(app) == ["ball", "shadow", "shadow 2", "shadow 3", "bird"]
        n = app.scene.path.n_keyframes
        assert clipboard.paste(app.keyframes, three_objects().to_json())           # its first object's keyframes
        assert app.scene.name == "shadow 3" and app.scene.path.n_keyframes == n + 5

    app = run_app(body, tmp_path, scene=three_objects())
    assert not app.exceptions


def test_canvas_draws_every_visible_object_dimmed_moving_and_a_click_activates(tmp_path):
    def body(ctx, app):
        w = app.keyframes
        assert w.others.drawn == 2                       # shadow and bird, dimmed; ball in full
        app.scrub(0.5)
        ctx.yield_(2)
        at_half = dict((n, p.copy()) for n, p in w.others.discs)
        app.scrub(0.7)
        ctx.yield_(2)
        at_later = dict(w.others.discs)
        assert set(at_half) == {"shadow", "bird"}
        assert all(np.hypot(*(at_later[n] - at_half[n])) > 5 for n in at_half)     # they move with the time
        screenshot(ctx, "objects_canvas_three")
        # the dimmed paths are the renderer's underlay: built once, not again while the active object is dragged
        r = w.painter.renderer
        builds, tess = r._underlay.builds, w.others.tessellations
        ball = app.doc.scene.object("ball")
        k2 = np.array(ball.path.points[2])
        from tests.ui.harness import drag
        drag(ctx, w, k2, k2 + (15.0, 25.0), steps=5)
        assert not np.array_equal(ball.path.points[2], k2)
        assert r._underlay.builds == builds and w.others.tessellations == tess

        # a click on the shadow's keyframe makes it the active object (and inserts nothing)
        sh = app.doc.scene.object("shadow")
        n0 = sh.path.n_keyframes
        click(ctx, w, sh.path.keyframes[1])
        assert app.scene is sh and sh.path.n_keyframes == n0
        assert "shadow" in w.status
        # hide the active one: drawn as a dashed outline, still editable
        assert app.objects.set_visible(1, False)
        ctx.yield_(2)
        assert app.scene is sh and w.others.drawn == 2   # ball and bird dimmed
        screenshot(ctx, "objects_hidden_active_dashed")
        tools.choose(w, tools.ADD)                       # the Add tool: a click inserts into the active object
        ctx.yield_()
        click(ctx, w, (-250.0, 280.0))
        assert sh.path.n_keyframes == n0 + 1, (w.status, w.tool)
        app.set_active(0)
        ctx.yield_(2)
        assert w.others.drawn == 1                       # a hidden inactive object is not drawn

    app = run_app(body, tmp_path, scene=three_objects())
    assert not app.exceptions


def test_clear_and_reset_act_on_the_active_object_and_reset_goes_back_to_the_saved_file(tmp_path):
    f = tmp_path / "three.json"
    three_objects().save(f)

    def body(ctx, app):
        app.set_active(1)
        shadow, ball = app.doc.scene.object("shadow"), app.doc.scene.object("ball")
        saved, ball_pts = np.array(shadow.path.points), np.array(ball.path.points)
        ctx.item_click(f"//{L.KEYFRAMES_WINDOW}/{L.BTN_CLEAR}##path")
        assert shadow.path.n_keyframes == 0 and np.array_equal(ball.path.points, ball_pts)
        assert '"shadow"' in app.keyframes.status and "only this object" in app.keyframes.status
        ctx.item_click(f"//{L.KEYFRAMES_WINDOW}/{L.BTN_RESET}##path")
        assert np.array_equal(shadow.path.points, saved)           # as the file holds it, not the demo path
        assert "as last saved" in app.keyframes.status
        # a new object has no namesake in the file: the start-up path
        app.objects.add(True)
        ctx.item_click(f"//{L.KEYFRAMES_WINDOW}/{L.BTN_RESET}##path")
        assert app.scene.name == "object" and "start-up path" in app.keyframes.status
        screenshot(ctx, "objects_reset_saved")

    app = run_app(body, tmp_path, scene=load_scene(f), filename=str(f))
    assert not app.exceptions


def test_done_when_three_staggered_objects_built_played_saved_and_reopened_as_they_were(tmp_path):
    f = tmp_path / "three.json"

    def body(ctx, app):
        app.new()
        ctx.yield_(2)
        assert app.doc.scene.objects == []
        for _ in range(3):
            ctx.item_click(f"{KW}/{L.OBJ_ADD_PATH}")
            ctx.yield_()
        assert names(app) == ["object", "object 2", "object 3"]
        for k, span in enumerate(((0.0, 0.5), (0.25, 0.75), (0.5, 1.0))):
            app.set_active(k)
            ctx.yield_()
            assert app.speed.set_span(span)
        app.set_active(1)
        ctx.yield_()
        click(ctx, app.keyframes, empty_spot(app.keyframes))   # a keyframe more for "object 2"
        assert app.scene.path.n_keyframes == 4, app.keyframes.status
        app.toggle_play()
        ctx.yield_(20)
        app.toggle_play()
        assert app.time > 0
        screenshot(ctx, "objects_done_when_played")
        app.doc.filename = str(f)
        app.save()
        before = app.doc.scene.to_dict()
        assert json.loads(f.read_text())["objects"][1]["span"] == [0.25, 0.75]
        assert app.open_file(str(f))
        ctx.yield_(2)
        assert app.doc.scene.to_dict() == before and names(app) == ["object", "object 2", "object 3"]
        assert [o.span for o in app.doc.scene.objects] == [(0.0, 0.5), (0.25, 0.75), (0.5, 1.0)]

    app = run_app(body, tmp_path)
    assert not app.exceptions
