"""kfeditor: a 2D keyframe animation editor (see README.md and SPEC)."""
from kfeditor.core.errors import SceneError
from kfeditor.core.scene import Scene, load_scene

__all__ = ["Scene", "SceneError", "load_scene"]
__version__ = "0.1.0"
