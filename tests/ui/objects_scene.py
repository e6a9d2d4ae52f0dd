"""Scenes of several objects for the issue-21 GUI tests and goldens."""
from __future__ import annotations

import numpy as np

from kfeditor.core.curves.path import MotionPath
from kfeditor.core.defaults import DEFAULT_PATH_POINTS, DEMO_SPEED_POINTS
from kfeditor.core.scene.model import Scene, SceneObject
from kfeditor.core.timing.speed import SpeedCurve


def three_objects() -> Scene:
    """"ball" (the demo path), "shadow" (below it, span [0.25, 0.75]) and
    "bird" (above, locked), all visible and unlocked but the bird."""
    base = np.array(DEFAULT_PATH_POINTS)
    ball = SceneObject("ball", MotionPath(base), SpeedCurve(DEMO_SPEED_POINTS))
    shadow = SceneObject("shadow", MotionPath(base * (0.8, 0.5) + (0.0, -200.0)), SpeedCurve(DEMO_SPEED_POINTS),
                         span=(0.25, 0.75))
    bird = SceneObject("bird", MotionPath(base * (0.6, -0.4) + (0.0, 200.0)), locked=True)
    return Scene(objects=[ball, shadow, bird])
