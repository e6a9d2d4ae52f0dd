"""Built-in data: the default speed curve (docs/scene-format.md) and the demo scene a new
user sees when the editor starts without a file."""
from __future__ import annotations

# The format's default: gives distance == time.
DEFAULT_SPEED_POINTS = ((-0.25, -0.25), (0.0, 0.0), (1.0, 1.0), (1.25, 1.25))

# The path that `reset` restores and the demo scene uses: an S-curve with a
# loop-ish bend, in scene units (the default view shows 1 unit as 1 pixel).
DEFAULT_PATH_POINTS = (
    (-380.0, -120.0),   # virtual
    (-300.0, -150.0),
    (-150.0, 60.0),
    (0.0, -40.0),
    (140.0, 120.0),
    (300.0, 20.0),
    (360.0, -140.0),    # virtual
)

# Ease-in / ease-out with a pause-like slow stretch in the middle: visibly
# non-trivial timing, and valid (monotonic) as docs/mathematics.md defines it.
DEMO_SPEED_POINTS = (
    (-0.3, 0.0),   # virtual
    (0.0, 0.0),
    (0.35, 0.3),
    (0.65, 0.7),
    (1.0, 1.0),
    (1.3, 1.0),    # virtual
)

DEFAULT_ANIMATION = {"frames": 120, "fps": 60.0, "loop": "loop"}
LOOP_MODES = ("once", "loop", "pingpong")
