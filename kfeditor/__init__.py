"""kfeditor: a 2D keyframe animation editor (see README.md and docs/).

Python API (docs/scene-format.md, "Python API")::

    import kfeditor
    scene = kfeditor.load_scene("walk.json")   # raises kfeditor.SceneError
    scene.objects; ball = scene.object("ball") # the objects on the scene's one timeline
    ball.sample(times); ball.distance_at(times); ball.keyframe_times(); scene.save("copy.json")
    scene.sample(times)                        # a scene of exactly one object: version 1's names
"""
from kfeditor.core.errors import SceneError

__all__ = ["Scene", "SceneError", "SceneObject", "load_scene"]
__version__ = "0.2.0"


def __getattr__(name):
    # Lazy, so `import kfeditor.core.curves.path` does not pull in scene/jsonschema.
    if name in ("Scene", "SceneObject", "load_scene"):
        from kfeditor.core.scene import model as scene
        return getattr(scene, name)
    raise AttributeError(name)
