"""Easing presets for the speed curve.

Each preset is a complete set of speed control points (virtual ends
included, ``S[1] == (0, 0)`` and ``S[m-2] == (1, 1)``), valid by the same
exact test every speed curve passes (:func:`kfeditor.core.timing.speed_validity.invalid_segments`,
checked in ``tests/core/test_presets.py``).  The ease comes from the
virtual points: a Catmull-Rom tangent at ``(0, 0)`` is ``(S[2] - S[0]) / 2``,
so a virtual point level with ``S[2]`` starts the motion at zero speed.

Applying one replaces the speed curve's points, so it removes the pins
(:func:`kfeditor.core.editing.timed_edits.set_speed_points`).
"""
from __future__ import annotations

Points = tuple[tuple[float, float], ...]


def _mirror(points: Points) -> Points:
    """Time and distance reversed: an ease in becomes an ease out."""
    return tuple((1.0 - t, 1.0 - d) for t, d in reversed(points))


_EASE_IN: Points = ((-0.4, 0.0), (0.0, 0.0), (0.55, 0.3), (1.0, 1.0), (1.3, 1.6))
_EASE_IN_STRONG: Points = ((-0.5, 0.25), (0.0, 0.0), (0.6, 0.25), (1.0, 1.0), (1.2, 1.8))

PRESETS: dict[str, Points] = {
    "linear": ((-0.25, -0.25), (0.0, 0.0), (1.0, 1.0), (1.25, 1.25)),
    "ease in": _EASE_IN,
    "ease in (strong)": _EASE_IN_STRONG,
    "ease out": _mirror(_EASE_IN),
    "ease out (strong)": _mirror(_EASE_IN_STRONG),
    "ease in-out": ((-0.5, 0.25), (0.0, 0.0), (0.5, 0.5), (1.0, 1.0), (1.5, 0.75)),
    "ease in-out (strong)": ((-0.5, 0.5), (0.0, 0.0), (0.5, 0.5), (1.0, 1.0), (1.5, 0.5)),
    "slow in the middle": ((-0.3, -0.45), (0.0, 0.0), (0.35, 0.42), (0.65, 0.58), (1.0, 1.0), (1.3, 1.45)),
}
"""Name -> speed control points, in the order menus list them."""


def preset_points(name: str) -> Points:
    """The control points of preset ``name``; ``KeyError`` with the known names otherwise."""
    try:
        return PRESETS[name]
    except KeyError:
        raise KeyError(f"unknown preset {name!r} (known: {', '.join(PRESETS)})") from None
