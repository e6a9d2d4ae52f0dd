"""Canvas geometry and the two canvas kinds, without GL: builds, the in-place
splice of a drag, the changed rectangle, markers and the per-frame items."""
import math
import subprocess
import sys

import numpy as np
import pytest

from kfeditor.core.curves.path import MotionPath
from kfeditor.core.scene.model import Scene
from kfeditor.core.timing.speed import SpeedCurve
from kfeditor.core.view import Ortho2D
from kfeditor.render import style
from kfeditor.render.canvas_geometry import CanvasGeometry, changed_rect, marker_instances
from kfeditor.render.canvas_kinds import (
    CIRCLE,
    SQUARE,
    ObjectPose,
    PathCanvas,
    SpeedCanvas,
    Spot,
    canvas_kind,
    object_rotation,
)
from kfeditor.render.geometry import pixel_rect, topmost_per_cell, touched_segments

from .golden_cases import ROOT


def test_geometry_modules_do_not_load_gl():
    code = ("import sys; import kfeditor.render.canvas_kinds, kfeditor.render.canvas_geometry, "
            "kfeditor.render.geometry; print('OpenGL.GL' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "False"


def dense_path(n=400):
    t = np.arange(n + 2) / (n + 1) * 6 * np.pi
    return MotionPath(np.stack([np.linspace(-300, 300, n + 2), 120 * np.sin(t)], axis=1))


def view_for(w=360, h=240, scale=(0.55, 0.55)):
    return Ortho2D(w, h, center=(0.0, 0.0), scale=scale)


def same_geometry(a: CanvasGeometry, b: CanvasGeometry):
    assert np.array_equal(a.vertices, b.vertices)
    assert a.strips == b.strips
    assert np.array_equal(a.instances, b.instances) and a.groups == b.groups
    assert np.array_equal(a.line, b.line) and np.array_equal(a.line_vstart, b.line_vstart)
    assert np.array_equal(a.line_counts, b.line_counts) and np.array_equal(a.line_starts, b.line_starts)


@pytest.mark.parametrize("i, offset", [(200, (0.0, 0.3)), (200, (0.0, 9.0)), (5, (-4.0, 2.5)), (150, (300.0, -80.0))])
def test_drag_splice_equals_a_full_build(i, offset):
    kind, path, view = PathCanvas(), dense_path(), view_for()
    old = kind.build(path, view, CanvasGeometry())
    assert path.move(i, path.points[i] + offset).ok
    spliced = kind.update_in_place(old, path, view)
    assert spliced is not None
    geo, update = spliced
    fresh = kind.build(path, view, old)
    same_geometry(geo, fresh)
    check_updates(old, geo, update)


def check_updates(old: CanvasGeometry, geo: CanvasGeometry, updates):
    """Sub-range uploads must carry exactly those vertices and leave the rest
    of the old buffer right: applied to the old array they give the new one."""
    if updates is None:
        return
    assert len(geo.vertices) == len(old.vertices) and updates
    buf = old.vertices.copy()
    for first, part in updates:
        assert np.array_equal(geo.vertices[first:first + len(part)], part)
        buf[first:first + len(part)] = part
    assert np.array_equal(buf, geo.vertices)


def test_a_new_revision_of_the_same_points_keeps_the_geometry():
    # Path.settle moves the revision on without moving a point (a group drag's end)
    kind, path, view = PathCanvas(), dense_path(), view_for()
    old = kind.build(path, view, CanvasGeometry())
    path.defer_rows = True
    assert path.move_many(np.arange(6, 396, 5), path.points[np.arange(6, 396, 5)] + (0.0, 2.0)).ok
    moved = kind.update_in_place(old, path, view)[0]
    r = path.revision
    path.settle()
    assert path.revision == r + 1
    geo, update = kind.update_in_place(moved, path, view)
    assert geo is moved and update == []
    same_geometry(geo, kind.build(path, view, moved))


def test_splice_declines_what_it_cannot_do():
    kind, view = PathCanvas(), view_for()
    for edit in (lambda p: p.set_alpha(0.5),                       # every segment changes
                 lambda p: p.move(1, p.points[1] + (5.0, 5.0)),     # a handle end
                 lambda p: p.insert_end((400.0, 0.0)),              # the point count
                 lambda p: p.move_many([40, p.n_points - 2], [p.points[40] + 1.0, p.points[-2] + 1.0])):
        path = dense_path()
        old = kind.build(path, view, CanvasGeometry())
        edit(path)
        assert kind.update_in_place(old, path, view) is None
    speed = SpeedCurve()
    assert SpeedCanvas().update_in_place(SpeedCanvas().build(speed, view, CanvasGeometry()), speed, view) is None


def _group_moves():
    n = 402
    return {
        "contiguous": (np.arange(150, 250), lambda k: (0.0, 4.0 * k)),           # one run, counts kept
        "scattered": (np.arange(6, n - 6, 10), lambda k: (3.0 * k, -2.0 * k)),   # many runs, counts change
        "two_far": (np.array([20, 370]), lambda k: (0.5 * k, 0.25)),             # two runs, few uploads
        "close_pair": (np.array([200, 204]), lambda k: (-1.0, 2.0 * k)),        # runs that touch: merged
        "every_other": (np.arange(10, 60, 2), lambda k: (0.0, 7.0 * (-1) ** k)),  # overlapping segments
        "line_ends": (np.array([2, 3, 200, n - 4, n - 3]), lambda k: (1.5 * k, 2.0)),  # first / last segment
    }


@pytest.mark.parametrize("which", list(_group_moves()))
def test_group_drag_splice_equals_a_full_build(which):
    # a selection dragged over several frames: every frame's splice (many
    # runs of touched segments) equals a full build of the same curve
    idx, offset = _group_moves()[which]
    kind, path, view = PathCanvas(), dense_path(), view_for()
    geo = kind.build(path, view, CanvasGeometry())
    p0 = np.array(path.points)
    for k in range(1, 5):
        assert path.move_many(idx, p0[idx] + offset(k)).ok
        spliced = kind.update_in_place(geo, path, view)
        assert spliced is not None, which
        new, update = spliced
        same_geometry(new, kind.build(path, view, geo))
        check_updates(geo, new, update)
        geo = new


@pytest.mark.parametrize("idx, uploads", [([20, 370], 2), ([100, 200, 300], 3), (list(range(10, 390, 12)), None)])
def test_a_nudge_uploads_each_run_or_the_whole_strip(idx, uploads):
    # vertex counts kept (a nudge): one range upload per run, up to MAX_RANGE_UPLOADS runs
    kind, path, view = PathCanvas(), dense_path(), view_for()
    geo = kind.build(path, view, CanvasGeometry())
    idx = np.array(idx)
    assert path.move_many(idx, np.array(path.points)[idx] + (0.0, 0.01)).ok
    new, update = kind.update_in_place(geo, path, view)
    assert len(new.vertices) == len(geo.vertices)
    assert (None if update is None else len(update)) == uploads
    check_updates(geo, new, update)
    same_geometry(new, kind.build(path, view, geo))


def test_path_origin_is_kept_while_inside_the_points():
    kind, path, view = PathCanvas(), dense_path(50), view_for()
    a = kind.build(path, view, CanvasGeometry())
    assert np.allclose(a.origin, [0.0, 0.0], atol=5.0)
    assert path.move(10, path.points[10] + (40.0, 30.0)).ok
    b = kind.build(path, view, a)
    assert np.array_equal(b.origin, a.origin)
    far = MotionPath(np.array(path.points) + (1e5, 0.0))
    c = kind.build(far, view, b)
    assert c.origin[0] > 9e4
    # relative coordinates: the instance positions are the points minus the origin
    assert np.allclose(c.instances[c.groups["virtual"][0]], np.asarray(far.points[0]) - c.origin, atol=1e-2)


def test_speed_geometry_has_the_box_first_and_a_fixed_origin():
    kind = SpeedCanvas()
    view = Ortho2D(300, 200)
    view.fit(-0.3, -0.1, 1.3, 1.1, margin_px=10, uniform=False)
    geo = kind.build(SpeedCurve(), view, CanvasGeometry())
    assert np.array_equal(geo.origin, [0.5, 0.5])
    colors = [c for _, _, c, _ in geo.strips]
    assert colors == [style.BOX_COLOR, style.HANDLE_COLOR, style.HANDLE_COLOR, style.SPEED_COLOR]
    assert geo.line is None and geo.line_vstart is None        # nothing to splice on this canvas
    n = SpeedCurve().n_points
    assert geo.groups == {"interior": (0, n - 2), "virtual": (n - 2, 2)}


def test_changed_rect_covers_the_moved_point_and_nothing_far_away():
    kind, path, view = PathCanvas(), dense_path(), view_for()
    w, h = view.width, view.height
    old = kind.build(path, view, CanvasGeometry())
    i = 200
    p0 = np.array(path.points[i])
    assert path.move(i, p0 + (6.0, 4.0)).ok
    new = kind.update_in_place(old, path, view)[0]
    r = kind.changed_rect(old, new, view, w, h, (40, 30))
    assert r is not None
    x0, y0, x1, y1 = r
    for p in (p0, path.points[i]):
        sx, sy = view.world_to_screen(p)
        assert x0 + 20 <= sx <= x1 - 20 and y0 + 15 <= h - sy <= y1 - 15     # the marker fits
    assert (x1 - x0) * (y1 - y0) < 0.2 * w * h
    assert changed_rect(old, old, view, w, h, 10.0, 5.0, 3.0) == (0, 0, 0, 0)     # nothing moved
    path.set_alpha(0.5)
    assert kind.changed_rect(new, kind.build(path, view, new), view, w, h, (40, 30)) is None
    assert SpeedCanvas().changed_rect(old, new, view, w, h, (40, 30)) is None


def test_changed_rect_of_a_group_is_the_union_or_a_full_redraw():
    kind, path, view = PathCanvas(), dense_path(), view_for()
    w, h = view.width, view.height
    old = kind.build(path, view, CanvasGeometry())
    idx = np.arange(180, 220)                          # 40 keyframes together: one rectangle
    p0 = np.array(path.points)
    assert path.move_many(idx, p0[idx] + (3.0, 5.0)).ok
    new = kind.update_in_place(old, path, view)[0]
    r = kind.changed_rect(old, new, view, w, h, (40, 30))
    assert r is not None and (r[2] - r[0]) * (r[3] - r[1]) < 0.5 * w * h
    for p in np.concatenate([p0[idx], np.array(path.points)[idx], new.line[new.line_starts[178]:new.line_starts[220]]]):
        sx, sy = view.world_to_screen(p)
        assert r[0] + 5 <= sx <= r[2] - 5 and r[1] + 5 <= h - sy <= r[3] - 5     # every moved pixel inside
    two = MotionPath(p0)
    g2 = kind.build(two, view, CanvasGeometry())
    assert two.move_many([20, 380], p0[[20, 380]] + 1.0).ok     # far apart: the union is most of the canvas
    assert kind.changed_rect(g2, kind.update_in_place(g2, two, view)[0], view, w, h, (40, 30)) is None
    # the same with a larger allowance: one rectangle over both ends
    r2 = changed_rect(g2, kind.build(two, view, g2), view, w, h, 20.0, 5.0, 3.0, max_fraction=1.0)
    for i in (20, 380):
        sx, sy = view.world_to_screen(two.points[i])
        assert r2[0] <= sx <= r2[2] and r2[1] <= h - sy <= r2[3]


def test_markers_are_thinned_to_the_topmost_per_cell():
    pts = np.array([[0, 0], [10, 10], [10.4, 10.2], [50, 50], [10.1, 10.1], [90, 0]], float)
    groups, drawn, inst = marker_instances(pts, np.zeros(2), (1.0, 1.0), dedup_px=2.0)
    assert drawn == 2 and groups == {"interior": (0, 2), "virtual": (2, 2)}
    assert np.allclose(inst[:2], [[50, 50], [10.1, 10.1]])     # order kept, the last of the cell drawn
    _, drawn, _ = marker_instances(pts, np.zeros(2), (1.0, 1.0), dedup_px=0.0)
    assert drawn == 4
    assert np.array_equal(topmost_per_cell(pts[1:3], np.array([0.01, 0.01])), pts[1:3])
    assert list(touched_segments(np.array([0, 6]), 5)) == [0, 3, 4]


def test_rings_and_time_items_per_kind():
    scene = Scene.default()
    path_items = PathCanvas().dynamic_items(scene, scene.path, 0.3, selected=2, hover=0)
    hover, sel, obj = path_items
    assert (hover.shape, hover.size, hover.border) == (SQUARE, style.RING_SIZE_PX, style.HOVER_COLOR)
    assert (sel.shape, sel.size, sel.border) == (CIRCLE, style.TEAPOT_SIZE_PX + 10.0, style.SELECTED_COLOR)
    assert isinstance(obj, ObjectPose) and np.allclose(obj.world, scene.sample([0.3])[0])
    assert np.allclose(obj.rotation, object_rotation(float(scene.angle_at([0.3])[0])))
    speed_items = SpeedCanvas().dynamic_items(scene, scene.speed, 0.3, selected=2, hover=None)
    ring, dot = speed_items
    assert isinstance(ring, Spot) and (ring.shape, ring.size) == (CIRCLE, style.RING_SIZE_PX)
    assert isinstance(dot, Spot) and np.allclose(dot.world, [0.3, scene.speed.distance(0.3)])
    for kind in (PathCanvas(), SpeedCanvas()):
        curve = kind.curve_of(scene)
        assert kind.dynamic_items(scene, curve, float("nan"), None, None) == []
        assert kind.dynamic_items(scene, curve, None, 99, -99) == []


def test_a_bare_path_is_drawn_with_time_as_distance():
    path = dense_path(20)
    kind = PathCanvas()
    assert kind.curve_of(path) is path
    (obj,) = kind.dynamic_items(path, path, 0.25, None, None)
    assert np.allclose(obj.world, path.position_at_distance([0.25])[0])


def test_pixel_rect_and_bad_kind():
    view = Ortho2D(100, 80, center=(0.0, 0.0), scale=(2.0, 2.0))
    assert pixel_rect(view, np.array([0.0, 0.0]), 3.0) == (47, 37, 53, 43)
    assert pixel_rect(view, np.array([np.nan, 0.0]), 3.0) is None
    assert isinstance(canvas_kind("speed"), SpeedCanvas)
    with pytest.raises(ValueError, match="kind must be one of"):
        canvas_kind("nope")


@pytest.mark.parametrize("angle", [0.3, 2.0, -2.5])
def test_object_rotation_turns_by_the_heading(angle):
    r = object_rotation(angle)
    assert np.allclose(r @ [1, 0], [math.cos(angle), math.sin(angle)])
    assert np.allclose(object_rotation(angle, keep_upright=False) @ [0, 1], [-math.sin(angle), math.cos(angle)])
