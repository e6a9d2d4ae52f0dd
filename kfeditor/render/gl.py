"""Small OpenGL helpers (GL 3.3 core): programs, buffers, framebuffers and a
save/restore of the state we touch, so drawing inside someone else's context
(hello_imgui's) leaves it as it was."""
from __future__ import annotations

import ctypes

import numpy as np
from OpenGL import GL


class GLError(RuntimeError):
    pass


def _compile(kind: int, source: str) -> int:
    sh = GL.glCreateShader(kind)
    GL.glShaderSource(sh, source)
    GL.glCompileShader(sh)
    if not GL.glGetShaderiv(sh, GL.GL_COMPILE_STATUS):
        log = GL.glGetShaderInfoLog(sh).decode(errors="replace")
        GL.glDeleteShader(sh)
        raise GLError(f"shader compile failed:\n{log}")
    return sh


class Program:
    """A linked vertex + fragment program with cached uniform locations."""

    def __init__(self, vertex_src: str, fragment_src: str) -> None:
        vs = _compile(GL.GL_VERTEX_SHADER, vertex_src)
        fs = _compile(GL.GL_FRAGMENT_SHADER, fragment_src)
        self.id = GL.glCreateProgram()
        GL.glAttachShader(self.id, vs)
        GL.glAttachShader(self.id, fs)
        GL.glLinkProgram(self.id)
        GL.glDeleteShader(vs)
        GL.glDeleteShader(fs)
        if not GL.glGetProgramiv(self.id, GL.GL_LINK_STATUS):
            log = GL.glGetProgramInfoLog(self.id).decode(errors="replace")
            raise GLError(f"program link failed:\n{log}")
        self._loc = {}

    def loc(self, name: str) -> int:
        if name not in self._loc:
            self._loc[name] = GL.glGetUniformLocation(self.id, name)
        return self._loc[name]

    def use(self) -> None:
        GL.glUseProgram(self.id)

    def use_on_canvas(self, proj: np.ndarray, w: int, h: int) -> "Program":
        """Use it with the canvas uniforms every canvas program takes: the
        projection ``u_proj`` and the framebuffer size ``u_viewport``
        (``w x h`` pixels); returns the program, for the rest of its uniforms."""
        self.use()
        self.set_mat4("u_proj", proj)
        self.set_f("u_viewport", w, h)
        return self

    # Uniform setters (the program must be in use).
    def set_f(self, name: str, *v: float) -> None:
        loc = self.loc(name)
        if loc < 0:
            return
        (GL.glUniform1f, GL.glUniform2f, GL.glUniform3f, GL.glUniform4f)[len(v) - 1](loc, *map(float, v))

    def set_i(self, name: str, v: int) -> None:
        loc = self.loc(name)
        if loc >= 0:
            GL.glUniform1i(loc, int(v))

    def set_mat4(self, name: str, m: np.ndarray) -> None:
        """``m`` row-major 4x4 (numpy convention); uploaded transposed."""
        loc = self.loc(name)
        if loc >= 0:
            GL.glUniformMatrix4fv(loc, 1, GL.GL_TRUE, np.ascontiguousarray(m, dtype=np.float32))

    def set_mat2(self, name: str, m: np.ndarray) -> None:
        loc = self.loc(name)
        if loc >= 0:
            GL.glUniformMatrix2fv(loc, 1, GL.GL_TRUE, np.ascontiguousarray(m, dtype=np.float32))

    def delete(self) -> None:
        if self.id:
            GL.glDeleteProgram(self.id)
            self.id = 0


class Buffer:
    """A GL buffer that grows as needed; ``upload`` replaces its contents."""

    def __init__(self, target: int = GL.GL_ARRAY_BUFFER) -> None:
        self.target = target
        self.id = GL.glGenBuffers(1)
        self.capacity = 0
        self.nbytes = 0

    def upload(self, data: np.ndarray) -> None:
        data = np.ascontiguousarray(data)
        GL.glBindBuffer(self.target, self.id)
        n = data.nbytes
        if n > self.capacity:
            GL.glBufferData(self.target, max(n, 16), data if n else None, GL.GL_STATIC_DRAW)
            self.capacity = max(n, 16)
        elif n:
            GL.glBufferSubData(self.target, 0, n, data)
        self.nbytes = n

    def update(self, offset_bytes: int, data: np.ndarray) -> None:
        """Overwrite ``data.nbytes`` bytes at ``offset_bytes`` (inside what was uploaded)."""
        data = np.ascontiguousarray(data)
        if offset_bytes < 0 or offset_bytes + data.nbytes > self.nbytes:
            raise ValueError(f"update [{offset_bytes}, {offset_bytes + data.nbytes}) outside {self.nbytes} bytes")
        if data.nbytes:
            GL.glBindBuffer(self.target, self.id)
            GL.glBufferSubData(self.target, offset_bytes, data.nbytes, data)

    def delete(self) -> None:
        if self.id:
            GL.glDeleteBuffers(1, [self.id])
            self.id = 0


def attrib(index: int, size: int, stride_floats: int, offset_floats: int, divisor: int = 0) -> None:
    """Float attribute ``index`` from the bound ARRAY_BUFFER."""
    GL.glEnableVertexAttribArray(index)
    GL.glVertexAttribPointer(index, size, GL.GL_FLOAT, GL.GL_FALSE, stride_floats * 4,
                             ctypes.c_void_p(offset_floats * 4))
    GL.glVertexAttribDivisor(index, divisor)


def new_texture(w: int, h: int, filter: int = GL.GL_LINEAR, rgba: np.ndarray | None = None) -> int:
    """An RGBA8 texture, clamped at the edges, ``filter`` both ways, holding
    ``rgba`` (``(h, w, 4)`` uint8, first row at the texture's origin) or
    undefined; the 2D texture binding is left as it was."""
    bound = int(GL.glGetIntegerv(GL.GL_TEXTURE_BINDING_2D))
    tex = int(GL.glGenTextures(1))
    GL.glBindTexture(GL.GL_TEXTURE_2D, tex)
    data = None if rgba is None else np.ascontiguousarray(rgba, dtype=np.uint8)   # rows of 4w bytes: aligned
    GL.glTexImage2D(GL.GL_TEXTURE_2D, 0, GL.GL_RGBA8, w, h, 0, GL.GL_RGBA, GL.GL_UNSIGNED_BYTE, data)
    for p, v in ((GL.GL_TEXTURE_MIN_FILTER, filter), (GL.GL_TEXTURE_MAG_FILTER, filter),
                 (GL.GL_TEXTURE_WRAP_S, GL.GL_CLAMP_TO_EDGE), (GL.GL_TEXTURE_WRAP_T, GL.GL_CLAMP_TO_EDGE)):
        GL.glTexParameteri(GL.GL_TEXTURE_2D, p, v)
    GL.glBindTexture(GL.GL_TEXTURE_2D, bound)
    return tex


def _check(what: str, w: int, h: int, samples: int = 0) -> None:
    status = GL.glCheckFramebufferStatus(GL.GL_FRAMEBUFFER)
    if status != GL.GL_FRAMEBUFFER_COMPLETE:
        raise GLError(f"{what} framebuffer incomplete (status 0x{int(status):x}, {w}x{h}, {samples} samples)")


class TextureTarget:
    """A single-sample FBO whose colour attachment is an RGBA8 texture
    (optionally with a depth24 renderbuffer)."""

    def __init__(self, width: int, height: int, depth: bool = False, filter: int = GL.GL_LINEAR) -> None:
        self.width, self.height = int(width), int(height)
        self.texture = new_texture(self.width, self.height, filter)
        self.fbo = GL.glGenFramebuffers(1)
        GL.glBindFramebuffer(GL.GL_FRAMEBUFFER, self.fbo)
        GL.glFramebufferTexture2D(GL.GL_FRAMEBUFFER, GL.GL_COLOR_ATTACHMENT0, GL.GL_TEXTURE_2D, self.texture, 0)
        self.depth_rb = 0
        if depth:
            self.depth_rb = GL.glGenRenderbuffers(1)
            GL.glBindRenderbuffer(GL.GL_RENDERBUFFER, self.depth_rb)
            GL.glRenderbufferStorage(GL.GL_RENDERBUFFER, GL.GL_DEPTH_COMPONENT24, self.width, self.height)
            GL.glBindRenderbuffer(GL.GL_RENDERBUFFER, 0)
            GL.glFramebufferRenderbuffer(GL.GL_FRAMEBUFFER, GL.GL_DEPTH_ATTACHMENT, GL.GL_RENDERBUFFER, self.depth_rb)
        _check("texture", self.width, self.height)

    def read(self, x: int = 0, y: int = 0, w: int | None = None, h: int | None = None) -> np.ndarray:
        """Pixels as ``(h, w, 4)`` uint8, top row first (a new array)."""
        w = self.width if w is None else w
        h = self.height if h is None else h
        GL.glBindFramebuffer(GL.GL_READ_FRAMEBUFFER, self.fbo)
        GL.glPixelStorei(GL.GL_PACK_ALIGNMENT, 1)
        buf = np.empty((h, w, 4), np.uint8)
        GL.glReadPixels(x, y, w, h, GL.GL_RGBA, GL.GL_UNSIGNED_BYTE, buf.ctypes.data)
        return buf[::-1].copy()

    def delete(self) -> None:
        if self.fbo:
            GL.glDeleteFramebuffers(1, [self.fbo])
            GL.glDeleteTextures(1, [self.texture])
            if self.depth_rb:
                GL.glDeleteRenderbuffers(1, [self.depth_rb])
            self.fbo = self.texture = self.depth_rb = 0


class MultisampleTarget:
    """A multisampled RGBA8 + depth24 FBO (renderbuffers)."""

    def __init__(self, width: int, height: int, samples: int) -> None:
        self.width, self.height = int(width), int(height)
        max_samples = int(GL.glGetIntegerv(GL.GL_MAX_SAMPLES))
        self.samples = max(0, min(int(samples), max_samples))
        w, h = self.width, self.height
        self.fbo = GL.glGenFramebuffers(1)
        self.color_rb, self.depth_rb = GL.glGenRenderbuffers(2)
        GL.glBindRenderbuffer(GL.GL_RENDERBUFFER, self.color_rb)
        GL.glRenderbufferStorageMultisample(GL.GL_RENDERBUFFER, self.samples, GL.GL_RGBA8, w, h)
        GL.glBindRenderbuffer(GL.GL_RENDERBUFFER, self.depth_rb)
        GL.glRenderbufferStorageMultisample(GL.GL_RENDERBUFFER, self.samples, GL.GL_DEPTH_COMPONENT24, w, h)
        GL.glBindRenderbuffer(GL.GL_RENDERBUFFER, 0)
        GL.glBindFramebuffer(GL.GL_FRAMEBUFFER, self.fbo)
        GL.glFramebufferRenderbuffer(GL.GL_FRAMEBUFFER, GL.GL_COLOR_ATTACHMENT0, GL.GL_RENDERBUFFER, self.color_rb)
        GL.glFramebufferRenderbuffer(GL.GL_FRAMEBUFFER, GL.GL_DEPTH_ATTACHMENT, GL.GL_RENDERBUFFER, self.depth_rb)
        _check("multisampled", w, h, self.samples)

    def delete(self) -> None:
        if self.fbo:
            GL.glDeleteFramebuffers(1, [self.fbo])
            GL.glDeleteRenderbuffers(2, [self.color_rb, self.depth_rb])
            self.fbo = 0


def blit(src_fbo: int, dst_fbo: int, x0: int, y0: int, x1: int, y1: int,
         dst: tuple[int, int, int, int] | None = None, linear: bool = False) -> None:
    """Copy (and resolve, if ``src`` is multisampled) the rectangle [x0, x1) x [y0, y1)
    to the same place, or to the rectangle ``dst`` (scaled; ``linear`` filtering)."""
    GL.glBindFramebuffer(GL.GL_READ_FRAMEBUFFER, src_fbo)
    GL.glBindFramebuffer(GL.GL_DRAW_FRAMEBUFFER, dst_fbo)
    d = dst if dst is not None else (x0, y0, x1, y1)
    GL.glBlitFramebuffer(x0, y0, x1, y1, *d, GL.GL_COLOR_BUFFER_BIT, GL.GL_LINEAR if linear else GL.GL_NEAREST)


def blend_straight() -> None:
    """Blending for straight (non-premultiplied) alpha, the renderer's default."""
    GL.glEnable(GL.GL_BLEND)
    GL.glBlendFuncSeparate(GL.GL_SRC_ALPHA, GL.GL_ONE_MINUS_SRC_ALPHA, GL.GL_ONE, GL.GL_ONE_MINUS_SRC_ALPHA)


def blend_premultiplied() -> None:
    """Blending for premultiplied alpha (sprites, the supersampled object)."""
    GL.glBlendFuncSeparate(GL.GL_ONE, GL.GL_ONE_MINUS_SRC_ALPHA, GL.GL_ONE, GL.GL_ONE_MINUS_SRC_ALPHA)


_CAPS = ("GL_BLEND", "GL_DEPTH_TEST", "GL_SCISSOR_TEST", "GL_CULL_FACE", "GL_MULTISAMPLE")
_INTS = ("GL_DRAW_FRAMEBUFFER_BINDING", "GL_READ_FRAMEBUFFER_BINDING", "GL_CURRENT_PROGRAM", "GL_ACTIVE_TEXTURE",
         "GL_VERTEX_ARRAY_BINDING", "GL_ARRAY_BUFFER_BINDING", "GL_BLEND_SRC_RGB", "GL_BLEND_DST_RGB",
         "GL_BLEND_SRC_ALPHA", "GL_BLEND_DST_ALPHA", "GL_DEPTH_FUNC")


class SavedState:
    """Context manager: remember the GL state the renderer changes, restore it after."""

    def __enter__(self) -> SavedState:
        self.caps = {c: GL.glIsEnabled(getattr(GL, c)) for c in _CAPS}
        self.ints = {n: int(GL.glGetIntegerv(getattr(GL, n))) for n in _INTS}
        GL.glActiveTexture(GL.GL_TEXTURE0)   # we only ever use unit 0
        self.texture0 = int(GL.glGetIntegerv(GL.GL_TEXTURE_BINDING_2D))
        self.viewport = [int(v) for v in GL.glGetIntegerv(GL.GL_VIEWPORT)]
        self.scissor = [int(v) for v in GL.glGetIntegerv(GL.GL_SCISSOR_BOX)]
        self.depth_mask = bool(GL.glGetBooleanv(GL.GL_DEPTH_WRITEMASK))
        self.clear_color = [float(v) for v in GL.glGetFloatv(GL.GL_COLOR_CLEAR_VALUE)]
        return self

    def __exit__(self, *exc: object) -> bool:
        for c, on in self.caps.items():
            (GL.glEnable if on else GL.glDisable)(getattr(GL, c))
        i = self.ints
        GL.glBindFramebuffer(GL.GL_DRAW_FRAMEBUFFER, i["GL_DRAW_FRAMEBUFFER_BINDING"])
        GL.glBindFramebuffer(GL.GL_READ_FRAMEBUFFER, i["GL_READ_FRAMEBUFFER_BINDING"])
        GL.glUseProgram(i["GL_CURRENT_PROGRAM"])
        GL.glBindVertexArray(i["GL_VERTEX_ARRAY_BINDING"])
        GL.glBindBuffer(GL.GL_ARRAY_BUFFER, i["GL_ARRAY_BUFFER_BINDING"])
        GL.glBlendFuncSeparate(i["GL_BLEND_SRC_RGB"], i["GL_BLEND_DST_RGB"],
                               i["GL_BLEND_SRC_ALPHA"], i["GL_BLEND_DST_ALPHA"])
        GL.glDepthFunc(i["GL_DEPTH_FUNC"])
        GL.glActiveTexture(GL.GL_TEXTURE0)
        GL.glBindTexture(GL.GL_TEXTURE_2D, self.texture0)
        GL.glActiveTexture(i["GL_ACTIVE_TEXTURE"])
        GL.glViewport(*self.viewport)
        GL.glScissor(*self.scissor)
        GL.glDepthMask(self.depth_mask)
        GL.glClearColor(*self.clear_color)
        return False
