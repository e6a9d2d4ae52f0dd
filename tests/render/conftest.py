import os

import pytest


@pytest.fixture(scope="session")
def gl():
    """The shared offscreen GL context (made current).  With no display it
    is a surfaceless EGL context (tools/test.sh runs these tests without
    DISPLAY, so the goldens check that path), with one a hidden glfw window.
    No context at all fails under CI (the set-up installs what it needs) and
    skips elsewhere, with the one-line reason either way."""
    from kfeditor.render import headless
    from kfeditor.render.context import ContextError
    try:
        headless._renderer()
    except ContextError as exc:
        if os.environ.get("CI"):
            pytest.fail(str(exc))
        pytest.skip(str(exc))
    yield headless._state["ctx"]
