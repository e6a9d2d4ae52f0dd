"""``kfeditor export SCENE -o FILE [--format svg|lottie] [--orient]
[--report FILE] [--size WxH] [--motion frames|bezier] [--object NAME ...]``.

Exports every visible object (one SVG group, or one Lottie layer, each),
or with ``--object NAME`` (repeatable, compared after NFC) the named ones,
hidden or not.  The report is per object.

The format comes from ``--format`` or else the output's extension
(``.svg``; ``.json`` for Lottie JSON).  Outputs are written through
``kfeditor.core.output.files`` (atomic for files; ``-``, ``/dev/stdout``,
devices and FIFOs in place; never onto the input scene).  For
Lottie a one-line deviation summary goes to stderr and ``--report FILE``
writes it as JSON; for SVG the report gives the largest distance between
the written Beziers and the core's own evaluation.
"""
from __future__ import annotations

import argparse
import contextlib
import json
import os
import sys
from collections.abc import Callable, Iterable

from kfeditor.core.errors import UsageError
from kfeditor.core.output import check_output, open_output, same_file, write_output, writer_error
from kfeditor.core.output import parse_size as _parse_size
from kfeditor.core.scene.look import check_images, scene_folder

EXTENSIONS = {".svg": "svg", ".json": "lottie"}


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
    """``--size WxH`` (the one parser, ``kfeditor.core.output.files.parse_size``:
    1 to 8192 px per side, at most 16 Mpx), 800x600 when absent."""
    return _parse_size(text, (800, 600))


def _summary(rep: dict) -> str:
    if rep.get("worst_frame") is None:
        return f"lottie: {rep['frames']} frames, no object with a path (no layer), deviation 0"
    n = len(rep.get("objects", ()))
    where = f"at frame {rep['worst_frame']}"
    if n > 1:
        where += f" of {json.dumps(rep['worst_object'], ensure_ascii=False)}"
    line = (f"lottie: {f'{n} layers, ' if n > 1 else ''}{rep['frames']} frames at {rep['fps']:g} fps, "
            f"max deviation from the trace {rep['max_deviation']:.3g} scene units "
            f"({rep['max_deviation_px']:.3g} px) {where}")
    if "max_angle_deviation_deg" in rep:
        line += f", max angle deviation {rep['max_angle_deviation_deg']:.3g} deg"
    return line


def export_command(args: argparse.Namespace) -> int:
    from kfeditor.core.scene.model import load_scene

    # Refuse unwritable or clobbering destinations before any work.
    target = check_output(args.output, inputs=[args.scene])
    fmt = format_for(args.output, getattr(args, "format", None))
    orient = bool(getattr(args, "orient", False))
    report_file = getattr(args, "report", None)
    if fmt == "svg" and orient:
        raise UsageError("--orient applies to Lottie export only")
    if fmt == "svg" and getattr(args, "motion", None) not in (None, "frames"):
        raise UsageError("--motion applies to Lottie export only")
    size = parse_size(getattr(args, "size", None))
    report = None
    if report_file is not None:
        if same_file(report_file, args.output) or same_file(report_file, args.scene):
            raise UsageError(f"--report {report_file}: same file as the output or the scene")
        report = check_output(report_file, inputs=[args.scene], what="--report ")
    scene = load_scene(args.scene)
    check_images(scene, args.scene)               # image headers, before anything reads them (docs/looks.md)
    from kfeditor.core.scene.trace import drawn_option
    objects = drawn_option(scene, getattr(args, "objects", None), "export")
    name = os.path.splitext(os.path.basename(args.scene))[0]

    if fmt == "svg":
        from kfeditor.export.svg import svg_document
        text = svg_document(objects, title=name)
        rep = svg_report(objects)
        _write_pair(target, [text], report, lambda n: rep)
    else:
        from kfeditor.export.lottie import build_lottie, deviation_report, document_chunks
        # compact: per-frame keys stay arrays, the text is written in blocks
        doc, fit = build_lottie(scene, width=size[0], height=size[1], orient=orient, name=name,
                                motion=getattr(args, "motion", None) or "frames", compact=True,
                                objects=objects, base_dir=scene_folder(args.scene))
        rep = deviation_report(doc, fit, scene, orient)
        rep["keyframes"] = sum(len(p["k"]) for lay in doc["layers"] for p in (lay["ks"]["p"], lay["ks"]["r"])
                               if p.get("a"))

        def lottie_report(n: int) -> dict:
            rep["bytes"] = n
            return rep
        _write_pair(target, document_chunks(doc), report, lottie_report)
        print(_summary(rep), file=sys.stderr)
    return 0


def svg_report(objects: list) -> dict:
    """The SVG fidelity report (version 2): per exported object (those with
    a non-empty path, drawing order) its ``index`` in the scene, ``name``,
    ``segments``, ``path_length`` and ``max_bezier_deviation`` (the written
    Beziers against the core's evaluation); at the top the largest."""
    from kfeditor.export.svg import max_bezier_deviation, svg_objects
    per = [{"index": k, "name": name, "segments": int(path.n_segments), "path_length": float(path.length),
            "max_bezier_deviation": max_bezier_deviation(path)} for k, name, path in svg_objects(objects)]
    return {"format": "kfeditor-svg-report", "version": 2,
            "max_bezier_deviation": max((r["max_bezier_deviation"] for r in per), default=0.0),
            "objects": per}


def _write_pair(target, chunks: Iterable[str], report, make_report: Callable[[int], dict]) -> int:
    """Write text pieces (UTF-8) to ``target`` through ``open_output`` as
    they come and, when ``report`` is given, the report ``make_report(bytes
    written)`` beside it: both files or neither (docs/cli.md).  The output
    is written and fsynced first; the report is written and renamed into
    place inside the output's block, so a report that fails (a full disk)
    leaves the output as it was; the output's own commit is then only a
    rename.  Returns the output's size in bytes."""
    n = 0
    try:
        with open_output(target, "wb") as f:
            for piece in chunks:
                data = piece.encode("utf-8")
                f.write(data)
                n += len(data)
            f.flush()
            with contextlib.suppress(OSError, ValueError):   # a pipe or standard output
                os.fsync(f.fileno())
            rep = make_report(n)
            if report is not None:
                _write(report, json.dumps(rep, indent=2, allow_nan=False) + "\n")
    except BrokenPipeError:
        raise
    except OSError as exc:
        raise writer_error(target.name, exc) from None
    return n


def _write(target, text: str) -> int:
    try:
        return write_output(target, text)
    except BrokenPipeError:
        raise
    except OSError as exc:
        raise writer_error(target.name, exc) from None
