"""Copy / paste of a selection through the system clipboard.

Ctrl+C puts the selection on the clipboard as scene JSON: a fragment

    {"format": "kfeditor-scene", "version": 1, "fragment": "keyframes",
     "path": {"points": [[x, y], ...]}}

(``"speed points"`` / ``"speed": {"points": ...}`` in the Speed Curve
window).  Ctrl+V reads a fragment or a whole scene file's text (its
keyframes, or its speed points between (0, 0) and (1, 1); of a scene of
several objects, its first object's).  Text tagged ``"fragment": "objects"``
adds whole objects instead (``object_list``).  Keyframes
paste after the selection (or at the end), moved so their box's centre is
at the cursor (the pointer elsewhere: where they were, or the middle of the
view when that is out of view); speed points paste into the segments their
times fall in, validated as one edit.  The pasted points are selected and
in view (the view refits when they are not).  Other text changes nothing
and says so.
"""
from __future__ import annotations

import json
from typing import TYPE_CHECKING

import numpy as np
from imgui_bundle import imgui

from kfeditor.core.editing import group_edits as ge
from kfeditor.core.scene.model import Scene, SceneError
from kfeditor.ui.object_list import parse_objects

if TYPE_CHECKING:
    from kfeditor.ui.protocols import CurveWin

FORMAT = "kfeditor-scene"
FRAGMENT = {"path": "keyframes", "speed": "speed points"}
NOT_A_SCENE = "the clipboard holds no kfeditor scene (copy points with Ctrl+C, or a scene file's text)"


def fragment_text(kind: str, points: np.ndarray) -> str:
    """The clipboard text for ``points`` of curve ``kind`` (``path`` / ``speed``)."""
    doc = {"format": FORMAT, "version": 1, "fragment": FRAGMENT[kind],
           kind: {"points": np.asarray(points, dtype=np.float64).tolist()}}
    return json.dumps(doc)


def _points(value) -> np.ndarray | None:
    try:
        a = np.array(value, dtype=np.float64)
    except (TypeError, ValueError):
        return None
    if a.ndim != 2 or a.shape[1] != 2 or len(a) == 0 or not np.isfinite(a).all():
        return None
    return a


def parse(text: str, kind: str) -> tuple[np.ndarray | None, str]:
    """The points of curve ``kind`` the clipboard ``text`` holds, or
    ``(None, why not)``."""
    try:
        doc = json.loads(text)
    except (ValueError, TypeError, RecursionError):
        return None, NOT_A_SCENE
    if not isinstance(doc, dict) or doc.get("format") != FORMAT:
        return None, NOT_A_SCENE
    if "fragment" in doc:
        part = doc.get(kind)
        if not isinstance(part, dict):
            other = "speed" if kind == "path" else "path"
            if isinstance(doc.get(other), dict):
                where = "Speed Curve" if other == "speed" else "Keyframes"
                return None, f"the clipboard holds {FRAGMENT[other]}: paste them in the {where} window"
            return None, NOT_A_SCENE
        pts = _points(part.get("points"))
        if pts is None:
            return None, f"the clipboard's {kind}.points is not a list of finite [x, y] pairs"
        return pts, ""
    try:
        scene = Scene.from_dict(doc)
    except SceneError as exc:
        return None, f"the clipboard's scene is not valid: {str(exc).splitlines()[0]}"
    if not scene.objects:
        return None, f"the clipboard's scene has no {FRAGMENT[kind]} to paste"
    first = scene.objects[0]                   # a scene of several: its first object's points
    pts = first.path.points[1:-1] if kind == "path" else first.speed.points[2:-2]
    if len(pts) == 0:
        return None, f"the clipboard's scene has no {FRAGMENT[kind]} to paste"
    return np.array(pts), ""


def copy(win: CurveWin) -> str | None:
    """Ctrl+C: the selection's editable points onto the clipboard."""
    P = win.curve().points
    m = len(P)
    lo, hi = (1, m - 2) if win.kind == "path" else (2, m - 3)
    idx = sorted(i for i in win.selection if lo <= i <= hi)
    if not idx:
        win.say("nothing to copy: select keyframes (virtual ones are not copied)" if win.kind == "path"
                else "nothing to copy: select points between (0, 0) and (1, 1)", error=True)
        return None
    text = fragment_text(win.kind, P[idx])
    imgui.set_clipboard_text(text)
    win.say(f"copied {len(idx)} {win.noun}{'s' if len(idx) > 1 else ''}")
    return text


def paste(win: CurveWin, text: str | None = None) -> bool:
    """Ctrl+V: paste what the clipboard (or ``text``) holds; one undo step."""
    if text is None:
        text = imgui.get_clipboard_text() or ""
    objs, why = parse_objects(text)
    if objs is not None:                     # whole objects ("fragment": "objects") paste anywhere
        return bool(win.app.objects.paste(text))
    if why:
        win.say(f"cannot paste: {why}", error=True)
        return False
    pts, why = parse(text, win.kind)
    if pts is None:
        win.say(f"cannot paste: {why}", error=True)
        return False
    win.end_drag()
    if win.kind == "path":
        if win.canvas.hovered:
            pts = pts + (win.canvas.mouse_world - 0.5 * (pts.min(axis=0) + pts.max(axis=0)))
        elif not win.canvas.shows(pts):          # (Ctrl+V over another window) into the middle of the view
            pts = pts + (win.canvas.view.center - 0.5 * (pts.min(axis=0) + pts.max(axis=0)))
        m = len(win.curve().points)
        inner = [i for i in win.selection if 0 < i < m - 1]
        after = max(inner) if inner else None
        r = win.edit("paste keyframes", lambda s: ge.paste_keyframes(s, pts, after), refused="cannot paste")
        if r:
            first = r.index if r.index is not None else 1
            win.set_selection(range(first, first + len(pts)))
    else:
        r = win.edit("paste points", lambda s: ge.paste_speed_points(s, pts), refused="cannot paste")
        if r:
            S = win.curve().points
            hit = np.flatnonzero((S[:, None, :] == pts[None, :, :]).all(axis=2).any(axis=1))
            win.set_selection(hit.tolist())
    if r:
        # the pasted points stay selected and in view (the view refits when they are not)
        P = win.curve().points
        shown = [i for i in win.selection if i < len(P)]
        refit = bool(shown) and not win.canvas.shows(P[shown])
        if refit:
            win.fit()
        said = r.reason or f"pasted {len(pts)} {win.noun}s"
        win.say(f"{said} (selected{'; the view refitted to show them' if refit else ''})")
    return bool(r)
