"""Scene: the model (``model``: ``Scene``, ``load_scene``), one object, the
declared fields, looks, validation, the JSON form, the trace and playback.
Imports curves, timing, output and the root of ``kfeditor.core``.

``kfeditor.core.scene`` was one module: what it exported stays importable
from here (``from kfeditor.core.scene import Scene, load_scene``)."""
from kfeditor.core.scene.model import (
    MAX_FPS,
    MAX_FRAMES,
    MAX_OBJECTS,
    MIN_FRAMES,
    Scene,
    SceneObject,
    SceneState,
    load_scene,
)

__all__ = ["Scene", "SceneState", "SceneObject", "load_scene", "MIN_FRAMES", "MAX_FRAMES", "MAX_FPS", "MAX_OBJECTS"]
