"""``kfeditor export SCENE -o FILE [--format svg|lottie] [--orient]
[--report FILE] [--size WxH] [--motion frames|bezier]``.

The format comes from ``--format`` or else the output's extension
(``.svg``; ``.json`` for Lottie JSON).  Outputs are written
atomically (temporary file in the same directory, then rename).  For
Lottie a one-line deviation summary goes to stderr and ``--report FILE``
writes it as JSON; for SVG the report gives the largest distance between
the written Beziers and the core's own evaluation.
"""
from __future__ import annotations

import json
import os
import re
import sys

from kfeditor.core.errors import UsageError

EXTENSIONS = {".svg": "svg", ".json": "lottie"}
MAX_SIZE = 16384


def format_for(output: str, explicit: str | None) -> str:
    """``"svg"`` or ``"lottie"`` from ``--format`` or the extension."""
    ext = os.path.splitext(output)[1].lower()
    if explicit:
        implied = EXTENSIONS.get(ext)
        if (implied and implied != explicit) or ext == ".lottie":
            raise UsageError(f"{output}: the {ext} extension does not fit --format {explicit}; "
                             f"name the file {'.svg' if explicit == 'svg' else '.json'}")
        return explicit
    if ext == ".lottie":
        # .lottie names a dotLottie zip archive elsewhere; writing plain JSON
        # under that name would make other tools fail to open it.
        raise UsageError(f"{output}: .lottie is the dotLottie zip format, which kfeditor does not write; "
                         "name the file .json (Lottie JSON)")
    if ext not in EXTENSIONS:
        shown = f"extension {ext!r}" if ext else "no extension"
        raise UsageError(f"{output}: cannot tell the export format from {shown}; "
                         "use .svg or .json, or give --format svg|lottie")
    return EXTENSIONS[ext]


def parse_size(text: str | None) -> tuple[int, int]:
    """``"WxH"`` -> ``(W, H)``, each in ``[16, 16384]``."""
    if text is None:
        return 800, 600
    m = re.fullmatch(r"\s*(\d+)\s*[xX]\s*(\d+)\s*", str(text))
    if not m:
        raise UsageError(f"--size {text!r}: expected WxH, for example 800x600")
    w, h = int(m.group(1)), int(m.group(2))
    if not (16 <= w <= MAX_SIZE and 16 <= h <= MAX_SIZE):
        raise UsageError(f"--size {text}: width and height must be between 16 and {MAX_SIZE}")
    return w, h


def _summary(rep: dict) -> str:
    if rep.get("worst_frame") is None:
        return f"lottie: {rep['frames']} frames, empty path (no object), deviation 0"
    line = (f"lottie: {rep['frames']} frames at {rep['fps']:g} fps, max deviation from the trace "
            f"{rep['max_deviation']:.3g} scene units ({rep['max_deviation_px']:.3g} px) "
            f"at frame {rep['worst_frame']}")
    if "max_angle_deviation_deg" in rep:
        line += f", max angle deviation {rep['max_angle_deviation_deg']:.3g} deg"
    return line


def _same_file(a: str, b: str) -> bool:
    try:
        return os.path.samefile(a, b)
    except OSError:
        return os.path.abspath(a) == os.path.abspath(b)


def export_command(args) -> int:
    from kfeditor.core.scene import load_scene
    from kfeditor.export.files import check_writable, write_atomic

    check_writable(args.output)
    fmt = format_for(args.output, getattr(args, "format", None))
    orient = bool(getattr(args, "orient", False))
    report_file = getattr(args, "report", None)
    if fmt == "svg" and orient:
        raise UsageError("--orient applies to Lottie export only")
    if fmt == "svg" and getattr(args, "motion", None) not in (None, "frames"):
        raise UsageError("--motion applies to Lottie export only")
    size = parse_size(getattr(args, "size", None))
    # Refuse unwritable or clobbering destinations before any work.
    if _same_file(args.output, args.scene):
        raise UsageError(f"{args.output}: is the input scene; choose another output file")
    if report_file:
        check_writable(report_file)
        if _same_file(report_file, args.output) or _same_file(report_file, args.scene):
            raise UsageError(f"--report {report_file}: same file as the output or the scene")
    scene = load_scene(args.scene)
    name = os.path.splitext(os.path.basename(args.scene))[0]

    if fmt == "svg":
        from kfeditor.export.svg import max_bezier_deviation, svg_document
        text = svg_document(scene.path, title=name)
        rep = {"format": "kfeditor-svg-report", "version": 1, "segments": int(scene.path.n_segments),
               "path_length": float(scene.path_length),
               "max_bezier_deviation": max_bezier_deviation(scene.path)}
        write_atomic(args.output, text)
    else:
        from kfeditor.export.lottie import build_lottie, deviation_report
        doc, fit = build_lottie(scene, width=size[0], height=size[1], orient=orient, name=name,
                                motion=getattr(args, "motion", None) or "frames")
        rep = deviation_report(doc, fit, scene, orient)
        rep["keyframes"] = sum(len(p["k"]) for lay in doc["layers"] for p in (lay["ks"]["p"], lay["ks"]["r"])
                               if p.get("a"))
        text = json.dumps(doc, separators=(",", ":"), allow_nan=False)
        rep["bytes"] = write_atomic(args.output, text)
        print(_summary(rep), file=sys.stderr)
    if report_file:
        write_atomic(report_file, json.dumps(rep, indent=2, allow_nan=False) + "\n")
    return 0
