"""The Utah teapot: load Newell's 32 bicubic Bezier patches from the
package data file ``kfeditor/data/teapot.txt`` and tessellate them with
numpy.  No GL here.

The marker mesh is produced in *view space* for our 2D canvas: the teapot is
seen from the side (spout to the right, handle to the left), tilted slightly
towards the viewer so the lid reads as 3D, centred on its projected bounding
box and scaled to width 1.  The renderer then only scales it by a pixel size.
"""
from __future__ import annotations

import functools
import math
from pathlib import Path as _FsPath

import numpy as np

from kfeditor import data

DATA_FILE = "teapot.txt"   # in kfeditor/data/, read with importlib.resources
N_VERTICES = 306
N_PATCHES = 32


def load_teapot(path: str | _FsPath | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Read the teapot file (format documented in its header): ``path``, or
    by default the package's data file.

    Returns ``(vertices, patches)``: ``(306, 3)`` float64 control vertices
    (z up) and ``(32, 16)`` int 0-based indices, row-major per patch.
    Raises ``ValueError`` naming the line on malformed data, and
    ``kfeditor.data.DataFileError`` when the package's file cannot be read.
    """
    if path is None:
        path, text = f"kfeditor/data/{DATA_FILE}", data.read_text(DATA_FILE)
    else:
        text = _FsPath(path).read_text(encoding="utf-8")
    verts, patches = [], []
    want_v = want_p = 0
    section = None
    for lineno, raw in enumerate(text.splitlines(), 1):
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        words = line.split()
        try:
            if words[0] == "vertices":
                section, want_v = "v", int(words[1])
            elif words[0] == "patches":
                section, want_p = "p", int(words[1])
            elif section == "v" and len(words) == 3:
                verts.append([float(w) for w in words])
            elif section == "p" and len(words) == 16:
                patches.append([int(w) for w in words])
            else:
                raise ValueError("unexpected line")
        except (ValueError, IndexError) as exc:
            raise ValueError(f"{path}:{lineno}: bad teapot data ({exc}): {raw!r}") from None
    v = np.array(verts, dtype=np.float64).reshape(-1, 3)
    p = np.array(patches, dtype=np.int64).reshape(-1, 16)
    if len(v) != want_v or len(p) != want_p:
        raise ValueError(f"{path}: expected {want_v} vertices / {want_p} patches, got {len(v)} / {len(p)}")
    if p.size and (p.min() < 0 or p.max() >= len(v)):
        raise ValueError(f"{path}: patch index out of range")
    return v, p


def _bernstein(u):
    """Cubic Bernstein basis and its derivative at ``u`` ``(n,)`` -> two ``(n, 4)``."""
    u = np.asarray(u, dtype=np.float64)[:, None]
    w = 1.0 - u
    b = np.hstack([w**3, 3 * u * w**2, 3 * u**2 * w, u**3])
    db = np.hstack([-3 * w**2, 3 * w**2 - 6 * u * w, 6 * u * w - 3 * u**2, 3 * u**2])
    return b, db


def tessellate(vertices: np.ndarray, patches: np.ndarray, segments: int = 8
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Tessellate every patch into a ``(segments+1)^2`` grid.

    Returns ``(positions, normals, indices)``: ``(V, 3)`` float64 points,
    ``(V, 3)`` unit normals, ``(T, 3)`` int triangle indices.  Normals come
    from the exact partial derivatives; where the patch is degenerate (the
    lid knob and bottom poles collapse a whole patch edge to one point, so the
    cross product vanishes) the normal is taken a little inside the patch,
    which is the limit of the surface normal there.  Orientation is not made
    consistent (the original model mixes both); the shader lights both sides.
    """
    n = int(segments)
    if n < 1:
        raise ValueError("segments must be >= 1")
    ctrl = np.asarray(vertices, dtype=np.float64)[np.asarray(patches)].reshape(-1, 4, 4, 3)
    u = np.linspace(0.0, 1.0, n + 1)
    b, db = _bernstein(u)
    pos = np.einsum("ai,bj,pijk->pabk", b, b, ctrl)
    du = np.einsum("ai,bj,pijk->pabk", db, b, ctrl)
    dv = np.einsum("ai,bj,pijk->pabk", b, db, ctrl)
    nrm = np.cross(du, dv)
    length = np.linalg.norm(nrm, axis=-1)
    bad = length < 1e-9
    if bad.any():
        # Evaluate again a small step inside the patch (u and v pulled towards 0.5).
        eps = 1e-3
        ui = np.clip(u, eps, 1 - eps)
        bi, dbi = _bernstein(ui)
        du2 = np.einsum("ai,bj,pijk->pabk", dbi, bi, ctrl)
        dv2 = np.einsum("ai,bj,pijk->pabk", bi, dbi, ctrl)
        nrm2 = np.cross(du2, dv2)
        nrm[bad] = nrm2[bad]
        length = np.linalg.norm(nrm, axis=-1)
    nrm = nrm / np.maximum(length, 1e-300)[..., None]

    n_patch = ctrl.shape[0]
    grid = np.arange((n + 1) * (n + 1)).reshape(n + 1, n + 1)
    a, bq = grid[:-1, :-1].ravel(), grid[1:, :-1].ravel()
    c, d = grid[1:, 1:].ravel(), grid[:-1, 1:].ravel()
    quad = np.concatenate([np.stack([a, bq, c], 1), np.stack([a, c, d], 1)])
    offs = (np.arange(n_patch) * (n + 1) ** 2)[:, None, None]
    tris = (quad[None] + offs).reshape(-1, 3)
    positions = pos.reshape(-1, 3)
    normals = nrm.reshape(-1, 3)
    # Drop zero-area triangles (the collapsed pole rows).
    e1 = positions[tris[:, 1]] - positions[tris[:, 0]]
    e2 = positions[tris[:, 2]] - positions[tris[:, 0]]
    area = np.linalg.norm(np.cross(e1, e2), axis=1)
    tris = tris[area > 1e-12]
    return positions, normals, tris


def view_rotation(tilt_deg: float, yaw_deg: float) -> np.ndarray:
    """3x3 rotation from model space (x spout, y depth, z up) to view space
    (X right, Y up, Z towards the viewer): turn by ``yaw`` about the vertical
    axis, then tip the top towards the viewer by ``tilt``."""
    # Model -> side view: X = x, Y = z, Z = -y.
    side = np.array([[1.0, 0, 0], [0, 0, 1.0], [0, -1.0, 0]])
    cy, sy = math.cos(math.radians(yaw_deg)), math.sin(math.radians(yaw_deg))
    yaw = np.array([[cy, 0, sy], [0, 1.0, 0], [-sy, 0, cy]])
    ct, st = math.cos(math.radians(tilt_deg)), math.sin(math.radians(tilt_deg))
    tilt = np.array([[1.0, 0, 0], [0, ct, -st], [0, st, ct]])
    return tilt @ yaw @ side


@functools.lru_cache(maxsize=8)
def marker_mesh(segments: int = 8, tilt_deg: float = 22.0, yaw_deg: float = -18.0
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The teapot as a marker: ``(positions, normals, indices)`` in view space,
    float32 / uint32, XY centred on the projected bounding box with width 1,
    depth Z scaled by the same factor and centred (so roughly in [-0.5, 0.5]),
    normals in view space.  Cached: the arrays are read-only."""
    v, p = load_teapot()
    pos, nrm, tris = tessellate(v, p, segments)
    r = view_rotation(tilt_deg, yaw_deg)
    pos = pos @ r.T
    nrm = nrm @ r.T
    lo, hi = pos.min(axis=0), pos.max(axis=0)
    pos = (pos - (lo + hi) / 2) / (hi[0] - lo[0])
    out = (pos.astype(np.float32), nrm.astype(np.float32), tris.astype(np.uint32))
    for a in out:
        a.flags.writeable = False
    return out
