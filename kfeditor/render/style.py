"""Every colour and pixel size the renderer uses, in one place.

Colours are linear-ish sRGB floats ``(r, g, b, a)`` in ``[0, 1]``; sizes are
in screen pixels (markers and line widths do not change with zoom).
"""
from __future__ import annotations

# -- canvas ---------------------------------------------------------------
BACKGROUND = (0.965, 0.960, 0.945, 1.0)        # warm paper white
OUTSIDE_BOX = (0.925, 0.918, 0.900, 1.0)       # speed window: outside [0,1]x[0,1]
GRID_MINOR = (0.0, 0.0, 0.0, 0.055)
GRID_MAJOR = (0.0, 0.0, 0.0, 0.12)
GRID_AXIS = (0.0, 0.0, 0.0, 0.28)
GRID_MIN_SPACING_PX = 24.0                     # minor grid lines at least this far apart

# -- curves ---------------------------------------------------------------
PATH_COLOR = (0.16, 0.20, 0.28, 1.0)           # dark slate
PATH_WIDTH_PX = 3.0
HANDLE_COLOR = (0.16, 0.20, 0.28, 0.35)        # virtual keyframe -> first/last keyframe
HANDLE_WIDTH_PX = 1.5
SPEED_COLOR = (0.78, 0.33, 0.10, 1.0)          # burnt orange
SPEED_WIDTH_PX = 3.0
BOX_COLOR = (0.0, 0.0, 0.0, 0.45)              # the [0,1]x[0,1] frame
BOX_WIDTH_PX = 1.5
MITER_LIMIT = 3.0                              # beyond this (x half width) joins are bevelled
FEATHER_PX = 1.0                               # antialiasing ramp at a line's edge

# -- markers --------------------------------------------------------------
TEAPOT_SIZE_PX = 38.0                          # keyframe teapot width
OBJECT_SIZE_PX = 50.0                          # the animated (blue) teapot width
TEAPOT_COLOR = (0.90, 0.55, 0.28)              # warm orange clay
OBJECT_COLOR = (0.16, 0.42, 0.92)              # blue
TEAPOT_AMBIENT = 0.30
TEAPOT_SPECULAR = 0.35
LIGHT_DIR = (-0.45, 0.65, 0.62)                # view space, towards the light
TEAPOT_TILT_DEG = 22.0                         # look slightly from above
TEAPOT_YAW_DEG = -18.0                         # turn a little so the spout reads as 3D
SPRITE_SEGMENTS = 10                           # keyframe teapot sprite (rendered once): per patch edge
OBJECT_SUPERSAMPLE = 2                         # blue teapot antialiasing: 2x2 samples per pixel (a power of 2)
OBJECT_SEGMENTS = 4                            # blue teapot (drawn every frame): per patch edge

MARKER_DEDUP_PX = 2.0                          # keyframe teapots closer than this: draw only the top one
VIRTUAL_SIZE_PX = 11.0                         # virtual keyframe squares
VIRTUAL_FILL = (0.98, 0.98, 0.97, 1.0)
VIRTUAL_BORDER = (0.16, 0.20, 0.28, 1.0)
SPEED_POINT_SIZE_PX = 11.0                     # speed curve interpolated points (circles)
SPEED_POINT_FILL = (0.98, 0.80, 0.62, 1.0)
SPEED_POINT_BORDER = (0.55, 0.22, 0.05, 1.0)
FIXED_POINT_SIZE_PX = 10.0                     # speed curve (0, 0) and (1, 1): filled squares, they cannot move
FIXED_POINT_FILL = (0.30, 0.13, 0.04, 1.0)
FIXED_POINT_BORDER = (0.98, 0.80, 0.62, 1.0)
NOW_POINT_SIZE_PX = 13.0                       # speed window: (t, d(t)) of the current time
NOW_POINT_FILL = OBJECT_COLOR + (1.0,)
MARKER_BORDER_PX = 1.5

SELECTED_COLOR = (0.95, 0.20, 0.25, 0.95)      # ring around the selected point
HOVER_COLOR = (0.10, 0.55, 0.95, 0.80)         # ring around the hovered point
RING_SIZE_PX = 22.0                            # for squares / circles; teapots use their width

# -- timing marks (kfeditor.render.timing_marks) -----------------------------
FRAME_DOT_SIZE_PX = 4.5                        # one dot per frame on the path: the smallest ...
FRAME_DOT_MAX_PX = 9.0                         # ... and the largest (zoomed in: they grow with their spacing)
FRAME_DOT_FILL = 0.6                           # a dot's size as a part of the spacing between dots
FRAME_DOT_COLOR = (0.86, 0.42, 0.10, 0.95)     # the speed curve's orange, a little deeper
GHOST_COLOR = (0.80, 0.86, 0.97)               # the blue object, faded towards the paper
PIN_COLOR = (0.62, 0.16, 0.72, 1.0)            # purple: a keyframe pinned to a time
PIN_BORDER = (0.30, 0.05, 0.36, 1.0)
PIN_BADGE_SIZE_PX = 15.0                       # diamond beside a pinned keyframe
PIN_BADGE_OFFSET_PX = (17.0, 15.0)             # from the keyframe's centre (x right, y up)
PIN_POINT_SIZE_PX = 15.0                       # speed window: a pinned point's diamond
GUIDE_COLOR = (0.16, 0.20, 0.28, 0.30)         # speed window: a keyframe's distance
PIN_GUIDE_COLOR = (0.62, 0.16, 0.72, 0.55)
TICK_SIZE_PX = (2.0, 10.0)                     # where a guide meets the curve
TICK_COLOR = (0.16, 0.20, 0.28, 0.85)

# -- framebuffer ----------------------------------------------------------
MSAA_SAMPLES = 4
FIT_MARGIN_PX = 40.0                           # headless view: margin around path + virtual points
OBJECT_FOLLOWS_HEADING = True                  # turn the blue teapot along the path (mirrored, never upside down)
