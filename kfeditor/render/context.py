"""OffscreenContext: a hidden glfw window whose GL 3.3+ core context we draw
in when there is no editor (``kfeditor render``, tests).  We never draw to the
window itself; CanvasRenderer renders into its own framebuffer objects.

On a machine with no screen run under a virtual X server:
``xvfb-run -a kfeditor render ...`` (Mesa's llvmpipe then gives GL 4.5 core).
"""
from __future__ import annotations

import ctypes
import os


class ContextError(RuntimeError):
    """No OpenGL context could be created; the message says what to do."""


HEADLESS_HINT = ("no OpenGL context: kfeditor render needs an X display (or a virtual one). "
                 "On a machine without a screen install xvfb and Mesa "
                 "(e.g. apt-get install xvfb libgl1-mesa-dri) and run: "
                 "xvfb-run -a kfeditor render SCENE -o OUT")


class OffscreenContext:
    """Context manager owning a hidden glfw window with a current GL context.

    ``with OffscreenContext() as ctx:`` makes the context current; ``ctx.version``
    is the GL version string.  Creating one initialises glfw (once per
    process); ``close()`` destroys the window.  Raises ``ContextError`` with an
    actionable message when no context can be had (no DISPLAY, no GL driver).
    """

    def __init__(self, width=16, height=16):
        try:
            import glfw
        except Exception as exc:  # missing shared library, etc.
            raise ContextError(f"cannot load glfw ({exc}); {HEADLESS_HINT}") from None
        self._glfw = glfw
        glfw.ERROR_REPORTING = "ignore"   # we turn failures into one clear message
        if not os.environ.get("DISPLAY") and not os.environ.get("WAYLAND_DISPLAY"):
            raise ContextError(HEADLESS_HINT)
        if not glfw.init():
            raise ContextError(f"glfw could not initialise; {HEADLESS_HINT}")
        glfw.default_window_hints()
        glfw.window_hint(glfw.VISIBLE, glfw.FALSE)
        glfw.window_hint(glfw.FOCUSED, glfw.FALSE)
        glfw.window_hint(glfw.CONTEXT_VERSION_MAJOR, 3)
        glfw.window_hint(glfw.CONTEXT_VERSION_MINOR, 3)
        glfw.window_hint(glfw.OPENGL_PROFILE, glfw.OPENGL_CORE_PROFILE)
        glfw.window_hint(glfw.OPENGL_FORWARD_COMPAT, glfw.TRUE)
        self.window = glfw.create_window(int(width), int(height), "kfeditor offscreen", None, None)
        if not self.window:
            raise ContextError(f"could not create a GL 3.3 core context; {HEADLESS_HINT}")
        glfw.make_context_current(self.window)
        from OpenGL import GL
        self.version = GL.glGetString(GL.GL_VERSION).decode(errors="replace")
        self.renderer = GL.glGetString(GL.GL_RENDERER).decode(errors="replace")

    def alive(self) -> bool:
        """False once glfw was terminated under us (hello_imgui terminates
        glfw when an editor window closes in the same process), which
        destroys this window too.  Asked through glfwGetError, which works
        whatever error callback another library installed."""
        glfw = self._glfw
        if not self.window:
            return False
        # pyglfw's own callback (honouring ERROR_REPORTING) instead of one a
        # finished hello_imgui left behind, which would print the probe's error.
        glfw.set_error_callback(None)
        glfw.get_error()  # clear
        saved = glfw.ERROR_REPORTING
        glfw.ERROR_REPORTING = "ignore"
        try:
            glfw.get_window_attrib(self.window, glfw.VISIBLE)
        except glfw.GLFWError:
            pass
        finally:
            glfw.ERROR_REPORTING = saved
        code, _ = glfw.get_error()
        if code == 0x00010001:  # GLFW_NOT_INITIALIZED
            self.window = None
            return False
        return True

    def make_current(self):
        self._glfw.make_context_current(self.window)

    def close(self):
        if self.window and self.alive():
            current = self._glfw.get_current_context()
            if current and ctypes.cast(current, ctypes.c_void_p).value == ctypes.cast(self.window, ctypes.c_void_p).value:
                self._glfw.make_context_current(None)
            self._glfw.destroy_window(self.window)
            self.window = None

    def __enter__(self):
        self.make_current()
        return self

    def __exit__(self, *exc):
        self.close()
        return False
