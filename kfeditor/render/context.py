"""The offscreen GL 3.3+ core context that ``kfeditor render`` and the tests
draw in when there is no editor.  CanvasRenderer renders into its own
framebuffer objects, so the context needs no window or surface of its own.

Two ways to get one, chosen by :func:`backend`:

* ``egl``: with no display (no ``DISPLAY`` and no ``WAYLAND_DISPLAY``), a
  surfaceless EGL context (Mesa's surfaceless platform, else the EGL device
  platform, else the default display): no X server at all.  Needs the
  packages ``libegl1 libegl-mesa0 libgl1-mesa-dri`` (Debian names).
* ``glfw``: on a machine with a display, a hidden glfw window, as the editor
  uses.

``KFEDITOR_GL=egl`` or ``KFEDITOR_GL=glfw`` overrides the choice.  Pixels are
the same either way on the same GL driver (the golden tests check the EGL
path; see tools/test.sh).

PyOpenGL loads GL entry points through the platform chosen when
``OpenGL.GL`` is first imported; :func:`prefer_egl_platform` (called by
``kfeditor.render`` before it imports OpenGL) selects EGL there when there is
no display.  Should ``OpenGL.GL`` have been imported with GLX first, the GL
calls still reach the EGL context through glvnd's libGL dispatch.
"""
from __future__ import annotations

import ctypes
import os
import sys
from collections.abc import Mapping


class ContextError(RuntimeError):
    """No OpenGL context could be created; the message says what to do."""


EGL_PACKAGES = "libegl1 libegl-mesa0 libgl1-mesa-dri"
EGL_HINT = f"install Mesa's EGL and OpenGL drivers (Debian/Ubuntu: apt-get install {EGL_PACKAGES})"
GLFW_HINT = ("check that the display works, or render without it: "
             "env -u DISPLAY kfeditor render ... (draws through EGL)")
# Kept for callers that print the general advice.

_PLATFORM_SURFACELESS_MESA = 0x31DD
_PLATFORM_DEVICE_EXT = 0x313F
_CONTEXT_MAJOR_VERSION = 0x3098
_CONTEXT_MINOR_VERSION = 0x30FB
_CONTEXT_OPENGL_PROFILE_MASK = 0x30FD
_CONTEXT_OPENGL_CORE_PROFILE_BIT = 0x1
_CONTEXT_FLAGS_KHR = 0x30FC
_CONTEXT_OPENGL_FORWARD_COMPATIBLE_BIT_KHR = 0x2


def has_display(env: Mapping[str, str] | None = None) -> bool:
    """Whether a window system is named in ``env`` (default ``os.environ``)."""
    env = os.environ if env is None else env
    return bool(env.get("DISPLAY") or env.get("WAYLAND_DISPLAY"))


def backend(env: Mapping[str, str] | None = None) -> str:
    """``"egl"`` or ``"glfw"``: ``KFEDITOR_GL`` when set, else glfw where
    there is a display (and always off Linux-like systems), EGL where not."""
    env = os.environ if env is None else env
    forced = env.get("KFEDITOR_GL", "").strip().lower()
    if forced in ("egl", "glfw"):
        return forced
    if not sys.platform.startswith(("linux", "freebsd", "openbsd", "netbsd")):
        return "glfw"
    return "glfw" if has_display(env) else "egl"


def prefer_egl_platform() -> None:
    """Tell PyOpenGL to load GL through EGL when :func:`backend` is EGL.
    Only effective before ``OpenGL.GL`` is first imported; never overrides a
    ``PYOPENGL_PLATFORM`` the user set."""
    if backend() == "egl" and "PYOPENGL_PLATFORM" not in os.environ \
            and "OpenGL.platform" not in sys.modules:
        os.environ["PYOPENGL_PLATFORM"] = "egl"


def OffscreenContext(width: int = 16, height: int = 16) -> "EglContext | GlfwContext":
    """A current offscreen GL 3.3+ core context from :func:`backend`.

    The object has ``version`` and ``renderer`` (GL strings), ``alive()``,
    ``make_current()``, ``close()`` and is a context manager.  Raises
    :class:`ContextError` with a one-line, actionable message when no
    context can be had.
    """
    if backend() == "egl":
        return EglContext()
    return GlfwContext(width, height)


def _gl_strings(hint: str) -> tuple[str, str]:
    """GL version and renderer of the current context; ContextError when
    below 3.3 or when GL cannot be called."""
    try:
        from OpenGL import GL
        version = GL.glGetString(GL.GL_VERSION)
        renderer = GL.glGetString(GL.GL_RENDERER)
    except Exception as exc:  # noqa: BLE001 - a broken driver raises anything
        raise ContextError(f"no OpenGL context: GL calls fail ({type(exc).__name__}: {exc}); {hint}") from None
    if not version:
        raise ContextError(f"no OpenGL context: glGetString returned nothing; {hint}")
    version = version.decode(errors="replace")
    renderer = (renderer or b"?").decode(errors="replace")
    try:
        major, minor = (int(x) for x in version.split()[0].split(".")[:2])
    except ValueError:
        major = minor = 0
    if (major, minor) < (3, 3):
        raise ContextError(f"no OpenGL context: got OpenGL {version} ({renderer}), "
                           f"kfeditor needs 3.3 core; {hint}")
    return version, renderer


class EglContext:
    """A surfaceless EGL context with desktop OpenGL 3.3+ core current.

    Nothing is drawn to a surface (there is none: ``eglMakeCurrent`` with
    ``EGL_NO_SURFACE``); the renderer uses its own framebuffers.
    """

    def __init__(self) -> None:
        self._ctx = None
        self._dpy = None
        try:
            # PyOpenGL 3.1.7 with error checking off (kfeditor.render turns it
            # off) forgets to define this name, and OpenGL.EGL cannot import.
            from OpenGL.raw.EGL import _errors
            if not hasattr(_errors, "_error_checker"):
                _errors._error_checker = None
            from OpenGL import EGL
        except Exception as exc:  # noqa: BLE001 - missing libEGL, broken PyOpenGL
            raise ContextError(f"no OpenGL context: cannot load EGL ({exc}); {EGL_HINT}") from None
        self._egl = EGL
        try:
            self._create()
        except ContextError:
            raise
        except Exception as exc:  # noqa: BLE001 - EGL reports failure in many shapes
            raise ContextError(f"no OpenGL context: EGL failed ({type(exc).__name__}: {exc}); {EGL_HINT}") from None
        self.version, self.renderer = _gl_strings(EGL_HINT)

    def _fail(self, what: str) -> ContextError:
        try:
            code = f" (EGL error 0x{int(self._egl.eglGetError()):04x})"
        except Exception:  # noqa: BLE001
            code = ""
        return ContextError(f"no OpenGL context: {what}{code}; {EGL_HINT}")

    def _displays(self):
        """Candidate displays, best first: Mesa surfaceless, each EGL device,
        the default display (surfaceless too, through ``EGL_PLATFORM``)."""
        EGL = self._egl
        try:
            client = (EGL.eglQueryString(EGL.EGL_NO_DISPLAY, EGL.EGL_EXTENSIONS) or b"").decode().split()
        except Exception:  # noqa: BLE001 - no client extensions (EGL 1.4)
            client = []
        if "EGL_MESA_platform_surfaceless" in client:
            yield EGL.eglGetPlatformDisplayEXT(_PLATFORM_SURFACELESS_MESA, EGL.EGL_DEFAULT_DISPLAY, None)
        if "EGL_EXT_platform_device" in client and "EGL_EXT_device_enumeration" in client:
            from OpenGL.EGL.EXT.device_enumeration import eglQueryDevicesEXT
            devices = (EGL.EGLDeviceEXT * 8)()
            count = EGL.EGLint()
            if eglQueryDevicesEXT(8, devices, ctypes.pointer(count)):
                for k in range(count.value):
                    yield EGL.eglGetPlatformDisplayEXT(_PLATFORM_DEVICE_EXT, devices[k], None)
        # Mesa's eglGetDisplay picks its platform from EGL_PLATFORM (else X11,
        # which needs a display): also the way in where the extension
        # functions above are unusable (PyOpenGL 3.1 on its GLX platform
        # resolves them to glvnd's GLX stubs).
        os.environ.setdefault("EGL_PLATFORM", "surfaceless")
        yield EGL.eglGetDisplay(EGL.EGL_DEFAULT_DISPLAY)

    def _create(self) -> None:
        EGL = self._egl
        major, minor = EGL.EGLint(), EGL.EGLint()
        for dpy in self._displays():
            if dpy and EGL.eglInitialize(dpy, ctypes.pointer(major), ctypes.pointer(minor)):
                self._dpy = dpy
                break
        else:
            raise self._fail("no EGL display could be initialised")
        if not EGL.eglBindAPI(EGL.EGL_OPENGL_API):
            raise self._fail("this EGL has no desktop OpenGL")
        attrs = (EGL.EGLint * 5)(EGL.EGL_RENDERABLE_TYPE, EGL.EGL_OPENGL_BIT, EGL.EGL_SURFACE_TYPE, 0, EGL.EGL_NONE)
        config, n = EGL.EGLConfig(), EGL.EGLint()
        if not EGL.eglChooseConfig(self._dpy, attrs, ctypes.pointer(config), 1, ctypes.pointer(n)) or n.value < 1:
            raise self._fail("no EGL config supports desktop OpenGL")
        ctx_attrs = (EGL.EGLint * 9)(
            _CONTEXT_MAJOR_VERSION, 3, _CONTEXT_MINOR_VERSION, 3,
            _CONTEXT_OPENGL_PROFILE_MASK, _CONTEXT_OPENGL_CORE_PROFILE_BIT,
            _CONTEXT_FLAGS_KHR, _CONTEXT_OPENGL_FORWARD_COMPATIBLE_BIT_KHR,
            EGL.EGL_NONE)
        ctx = EGL.eglCreateContext(self._dpy, config, EGL.EGL_NO_CONTEXT, ctx_attrs)
        if not ctx:
            raise self._fail("could not create an OpenGL 3.3 core context")
        self._ctx = ctx
        if not EGL.eglMakeCurrent(self._dpy, EGL.EGL_NO_SURFACE, EGL.EGL_NO_SURFACE, ctx):
            raise self._fail("could not make the context current without a surface")
        # PyOpenGL keeps per-context data keyed on its platform's idea of the
        # current context: one set up for GLX only (PyOpenGL 3.1 with
        # PYOPENGL_PLATFORM=glx, or OpenGL.GL imported before kfeditor with a
        # DISPLAY set) cannot see an EGL context.  PyOpenGL 4 asks both.
        from OpenGL import platform as gl_platform
        try:
            seen = gl_platform.GetCurrentContext()
        except Exception:  # noqa: BLE001
            seen = None
        if not seen:
            raise ContextError(
                "no OpenGL context: PyOpenGL was set up for GLX before the EGL context was made "
                f"(PYOPENGL_PLATFORM={os.environ.get('PYOPENGL_PLATFORM', '')!r}); "
                "set PYOPENGL_PLATFORM=egl (or leave it unset) or upgrade PyOpenGL to 4.x")

    def alive(self) -> bool:
        """True until :meth:`close` (nothing else can destroy it)."""
        return self._ctx is not None

    def make_current(self) -> None:
        EGL = self._egl
        if not EGL.eglMakeCurrent(self._dpy, EGL.EGL_NO_SURFACE, EGL.EGL_NO_SURFACE, self._ctx):
            raise self._fail("could not make the context current")

    def close(self) -> None:
        if self._ctx is None:
            return
        EGL = self._egl
        try:
            current = EGL.eglGetCurrentContext()
            if ctypes.cast(current, ctypes.c_void_p).value == ctypes.cast(self._ctx, ctypes.c_void_p).value:
                EGL.eglMakeCurrent(self._dpy, EGL.EGL_NO_SURFACE, EGL.EGL_NO_SURFACE, EGL.EGL_NO_CONTEXT)
            EGL.eglDestroyContext(self._dpy, self._ctx)
        finally:
            # The display is left initialised: EGL displays are per process
            # and another context may still use it.
            self._ctx = None

    def __enter__(self) -> "EglContext":
        self.make_current()
        return self

    def __exit__(self, *exc) -> bool:
        self.close()
        return False


class GlfwContext:
    """A hidden glfw window with a current GL 3.3+ core context.

    Creating one initialises glfw (once per process); ``close()`` destroys the
    window.  Raises :class:`ContextError` with an actionable message when no
    context can be had (no display, no GL driver).
    """

    def __init__(self, width: int = 16, height: int = 16) -> None:
        try:
            import glfw
        except Exception as exc:  # missing shared library, etc.
            raise ContextError(f"no OpenGL context: cannot load glfw ({exc}); {GLFW_HINT}") from None
        self._glfw = glfw
        glfw.ERROR_REPORTING = "ignore"   # we turn failures into one clear message
        if not glfw.init():
            raise ContextError(f"no OpenGL context: glfw could not initialise; {GLFW_HINT}")
        glfw.default_window_hints()
        glfw.window_hint(glfw.VISIBLE, glfw.FALSE)
        glfw.window_hint(glfw.FOCUSED, glfw.FALSE)
        glfw.window_hint(glfw.CONTEXT_VERSION_MAJOR, 3)
        glfw.window_hint(glfw.CONTEXT_VERSION_MINOR, 3)
        glfw.window_hint(glfw.OPENGL_PROFILE, glfw.OPENGL_CORE_PROFILE)
        glfw.window_hint(glfw.OPENGL_FORWARD_COMPAT, glfw.TRUE)
        self.window = glfw.create_window(int(width), int(height), "kfeditor offscreen", None, None)
        if not self.window:
            raise ContextError(f"no OpenGL context: could not create a GL 3.3 core context; {GLFW_HINT}")
        glfw.make_context_current(self.window)
        self.version, self.renderer = _gl_strings(GLFW_HINT)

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

    def make_current(self) -> None:
        self._glfw.make_context_current(self.window)

    def close(self) -> None:
        if self.window and self.alive():
            current = self._glfw.get_current_context()
            as_address = lambda p: ctypes.cast(p, ctypes.c_void_p).value
            if current and as_address(current) == as_address(self.window):
                self._glfw.make_context_current(None)
            self._glfw.destroy_window(self.window)
            self.window = None

    def __enter__(self) -> "GlfwContext":
        self.make_current()
        return self

    def __exit__(self, *exc) -> bool:
        self.close()
        return False
