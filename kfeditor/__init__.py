"""kfeditor: a 2D keyframe animation editor (see README.md and docs/).

Python API (docs/scene-format.md, "Python API")::

    import kfeditor
    scene = kfeditor.load_scene("walk.json")   # raises kfeditor.SceneError
    scene.path_length; scene.distance_at(times); scene.sample(times); scene.save("copy.json")
"""
from kfeditor.core.errors import SceneError

__all__ = ["Scene", "SceneError", "load_scene"]
__version__ = "0.1.0"


def __getattr__(name):
    # Lazy, so `import kfeditor.core.path` does not pull in scene/jsonschema.
    if name in ("Scene", "load_scene"):
        from kfeditor.core import scene
        return getattr(scene, name)
    raise AttributeError(name)
