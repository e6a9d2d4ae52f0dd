import os

import pytest


@pytest.fixture(scope="session")
def gl():
    """The shared offscreen GL context (made current).  Needs a display:
    tools/test.sh runs pytest under xvfb-run."""
    if not os.environ.get("DISPLAY"):
        pytest.skip("GL tests need a display: run under xvfb-run (tools/test.sh does)")
    from kfeditor.render import headless
    headless._renderer()
    yield headless._state["ctx"]
