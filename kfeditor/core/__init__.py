"""kfeditor core: pure Python + numpy.  No OpenGL, no imgui.

Vocabulary (used everywhere in the project):

``P``      path control points, ``(n, 2)`` float64 scene units.  ``P[0]`` and
           ``P[n-1]`` are the *virtual* keyframes, ``P[1..n-2]`` the
           interpolated keyframes the user places.
``k``      0-based segment index; segment ``k`` runs from ``P[k+1]`` to
           ``P[k+2]`` (docs/mathematics.md numbers it ``i = k + 1``).
``u``      segment parameter in ``[0, 1]``.
``s``      arc length along the path, scene units.
``t``      normalized animation time in ``[0, 1]``.
``d``      normalized distance along the path in ``[0, 1]`` (``s = d * L``).
``S``      speed-curve control points ``(m, 2)``: ``(time, distance)``.

Arrays of points are ``(N, 2)`` float64 here; float32 appears only at the
VBO boundary in ``kfeditor.render``.
"""
