"""The editor's glue to the window system: the window title, files dropped
on the window, and whether a window can be opened at all.

Everything here goes through glfw (the window hello_imgui opens); with
another backend the title and drops simply do nothing.
"""
from __future__ import annotations

import os
import sys
from typing import Callable, Iterable, Mapping

NO_WINDOW_HINT = ("Run it on a desktop, or under a virtual screen: "
                  "xvfb-run -a -s \"-screen 0 1600x1000x24 -noreset\" kfeditor [SCENE]")


class WindowTitle:
    """Sets the OS window's title when it changes (one glfw call, not one a frame)."""

    def __init__(self) -> None:
        self.text = ""

    def set(self, title: str) -> None:
        if title == self.text:
            return
        self.text = title
        try:
            import glfw
            from imgui_bundle import glfw_utils
            glfw.set_window_title(glfw_utils.glfw_window_hello_imgui(), title)
        except Exception:  # noqa: BLE001 - no glfw window (another backend): the title just does not change
            pass


class FileDrops:
    """Files dropped on the window, collected by glfw's callback (during
    event polling, where no imgui call is allowed) and taken once a frame."""

    def __init__(self) -> None:
        self._paths: list[str] = []
        self._callback = None   # keeps the Python callable alive for the C side

    def on_drop(self, _window: object, paths: Iterable[str | bytes]) -> None:
        self._paths.extend(os.fsdecode(p) for p in paths)

    def install(self) -> None:
        """Register with the hello_imgui window (call after it exists: post_init)."""
        try:
            import glfw
            from imgui_bundle import glfw_utils
            self._callback = self.on_drop
            glfw.set_drop_callback(glfw_utils.glfw_window_hello_imgui(), self._callback)
        except Exception as exc:  # noqa: BLE001
            print(f"kfeditor: drag and drop unavailable: {exc}", file=sys.stderr)

    def take_scene(self) -> str | None:
        """The file to open from what was dropped since the last call: the
        first ``.json`` one, else the first one; None when nothing was."""
        if not self._paths:
            return None
        drops, self._paths = self._paths, []
        scenes = [d for d in drops if d.lower().endswith(".json")] or drops
        return scenes[0]


def display_problem(env: Mapping[str, str] | None = None, probe: bool = True) -> str | None:
    """Why no window can be opened here, or None when one probably can.

    On X11 / Wayland systems a missing ``DISPLAY`` and ``WAYLAND_DISPLAY``
    is answered without touching glfw.  Otherwise (``probe``) glfw is
    initialised once and terminated again, which catches a ``DISPLAY`` that
    names no running server; hello_imgui initialises it again for real.
    """
    env = os.environ if env is None else env
    if sys.platform.startswith(("linux", "freebsd", "openbsd", "netbsd")) \
            and not env.get("DISPLAY") and not env.get("WAYLAND_DISPLAY"):
        return "no display (DISPLAY is not set)"
    if not probe:
        return None
    try:
        import glfw
    except Exception:  # noqa: BLE001 - no pyglfw: let hello_imgui try (and fail loudly) itself
        return None
    errors: list[str] = []
    on_error: Callable[[int, bytes], None] = lambda _code, text: errors.append(os.fsdecode(text))  # noqa: E731
    previous = glfw.set_error_callback(on_error)
    try:
        ok = glfw.init()
        if ok:
            glfw.terminate()
    finally:
        glfw.set_error_callback(previous)
    if ok:
        return None
    return errors[-1] if errors else "the window system could not be initialised (glfwInit failed)"


def no_window_message(reason: str) -> str:
    return f"kfeditor: cannot open a window: {reason}. {NO_WINDOW_HINT}"


MIN_WINDOW_PX = 360.0
"""A canvas window narrower than this (or a third of the app window) gets the default layout back."""


def min_window_width(app_width: float) -> float:
    """The narrowest a docked canvas window may get in an app window ``app_width`` wide."""
    return min(MIN_WINDOW_PX, app_width / 3.0)


class LayoutGuard:
    """Dock sizes are kept in pixels (imgui.ini): a layout saved in a wide
    window, opened in a small one, leaves the Keyframes window a sliver.
    When the window's size has changed and a canvas window is narrower than
    :func:`min_window_width`, the default side-by-side layout comes back
    (checked once per window size, so a splitter the user drags stays)."""

    def __init__(self) -> None:
        self.checked_for: tuple[int, int] | None = None
        self.resets = 0

    def check(self, params: object, titles: list[str]) -> None:
        """Once per window size: restore the default layout (``params``: the
        hello_imgui runner parameters) when a ``titles`` window is too narrow."""
        from imgui_bundle import imgui
        vp = imgui.get_main_viewport().size
        size = (int(vp.x), int(vp.y))
        if size == self.checked_for or params is None:
            return
        found = [imgui.internal.find_window_by_name(t) for t in titles]
        if any(w is None or not (w.active or w.was_active) or not w.dock_id for w in found):
            return          # not both docked (a floating window may be any size)
        if sum(w.size.x for w in found) < 0.9 * vp.x:
            return          # not side by side across the window, or the layout is still being built
        self.checked_for = size
        if min(w.size.x for w in found) < min_window_width(vp.x):
            params.docking_params.layout_reset = True
            self.resets += 1


class SplitKeeper:
    """The split between the two docked windows keeps its proportion when
    the app window is resized.  ImGui keeps a dock split in pixels and gives
    a resize to the central node (the Keyframes window): a wide layout made
    smaller left it a sliver (about 130 px at 900 x 600).  This remembers
    the share of the width the right-hand window has -- the default half,
    or where the user last dragged the splitter -- and, when the window's
    size changes, sets that share again (``dock_builder_set_node_size``)."""

    SETTLE_FRAMES = 2
    """Frames after setting a size before the share is measured again."""

    def __init__(self) -> None:
        self.share: float | None = None      # the right-hand window's part of the two windows' width
        self.size: tuple[int, int] | None = None
        self.gap = 0.0                       # what the splitter takes of the width
        self.applied = 0                     # how many times a resize was given its share back (tests)
        self._settle = 0

    def update(self, titles: list[str]) -> None:
        """Once per frame, with the two windows' titles (left, right)."""
        from imgui_bundle import imgui
        vp = imgui.get_main_viewport().size
        found = [imgui.internal.find_window_by_name(t) for t in titles]
        if any(w is None or not (w.active or w.was_active) or not w.dock_id for w in found):
            return              # not both docked (a floating window may be any size)
        left, right = found
        total = left.size.x + right.size.x
        if left.pos.x >= right.pos.x:
            return              # not side by side across the window
        size = (int(vp.x), int(vp.y))
        if self.size is None or self.share is None:
            if total >= 0.9 * vp.x:
                self.size, self.share, self.gap = size, right.size.x / total, max(vp.x - total, 0.0)
            return
        if size != self.size:
            # (the windows may not have their new sizes yet: the new total is the
            # viewport's width less what the splitter took when things were settled)
            self.size = size
            want = max(1.0, round(self.share * (vp.x - self.gap)))
            imgui.internal.dock_builder_set_node_size(right.dock_id, imgui.ImVec2(want, right.size.y))
            self.applied += 1
            self._settle = self.SETTLE_FRAMES
        elif self._settle > 0:
            self._settle -= 1
        elif total >= 0.9 * vp.x:
            self.share = right.size.x / total    # the user's splitter (or a new layout)
            self.gap = max(vp.x - total, 0.0)
