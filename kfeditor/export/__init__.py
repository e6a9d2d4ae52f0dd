"""Export: the path as SVG, the animation as Lottie JSON (bodymovin 5.x).

Imports ``kfeditor.core`` only (no GL, no imgui).  Modules:

``svg``       the path as exact cubic Beziers plus keyframe markers.
``lottie``    the teapot as a shape layer moving along the path.
``lottie_keys``  per-frame keys kept as arrays, the JSON text in blocks.
``lottie_replay``  a player-style evaluator of the written keyframes; it
              measures the deviation from kfeditor's own trace.
``teapot``    the 2D teapot silhouette (cubic Bezier outlines).
``bezier``    small pure array helpers (cubic evaluation, easing solve).
``command``   ``kfeditor export`` (``export_command(args) -> int``).
"""
