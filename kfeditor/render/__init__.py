"""kfeditor.render: the one drawing code path for the editor canvases, the
``kfeditor render`` command and the golden-image tests.

PyOpenGL (GL 3.3 core); the offscreen context is EGL (no display) or glfw.  Never imports
imgui_bundle: the editor hands us its current GL context and shows the
texture we return.

Modules
-------
``style``     every colour and pixel size in one place.
``teapot``    the Utah teapot: data loader and numpy tessellation (no GL).
``geometry``  primitives: wide-line triangulation, grid steps, bounds, pixel rectangles (no GL).
``canvas_geometry``  what one canvas draws, as arrays: build, in-place drag splice, changed rectangle (no GL).
``canvas_kinds``  ``PathCanvas`` / ``SpeedCanvas``: everything the two canvases differ in (no GL).
``gl``        small GL helpers: shader programs, buffers, framebuffers, blending, state save/restore.
``markers``   ``MarkerPainter``: squares / circles, the keyframe teapot sprite, the blue teapot (GL).
``renderer``  ``CanvasRenderer``: retained VBOs, static layer + dynamic items into a multisampled FBO.
``context``   ``OffscreenContext``: surfaceless EGL with no display, else a hidden glfw window.
``headless``  ``render_frame`` / ``render_frames``: scene -> RGBA arrays.
``command``   ``kfeditor render`` (PNG / GIF / MP4 / PNG directory).
``writers``   the GIF / MP4 / PNG-directory writers: frames streamed to the output.
``look``      which layers on which background (``render --show`` / ``--background``), un-premultiplying (no GL).
``compare``   rendered frames against golden PNGs (``render --expect``, ``kfeditor.testing``; no GL).
``export_job``  the editor's Export: ``kfeditor render`` stepped from a GUI thread.
"""
import os as _os

from kfeditor.render.context import prefer_egl_platform as _prefer_egl_platform

_prefer_egl_platform()   # no display: PyOpenGL loads GL through EGL (before OpenGL.GL is imported)
import OpenGL as _OpenGL  # noqa: E402

# PyOpenGL checks glGetError after every call unless told not to; that costs
# more than the drawing itself for our small per-frame work (about 1 ms of a
# 3 ms frame on llvmpipe).  Shader, link and framebuffer status are checked
# explicitly anyway.  KFEDITOR_GL_DEBUG=1 turns the per-call checks back on.
# (Only effective when set before OpenGL.GL is first imported.)
_OpenGL.ERROR_CHECKING = bool(_os.environ.get("KFEDITOR_GL_DEBUG"))
