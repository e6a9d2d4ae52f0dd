"""`kfeditor check` and `kfeditor dump` (docs/cli.md).

``check SCENE``
    Prints ``ok`` on stdout and exits 0 for a valid scene.  For an invalid
    one it prints its report, one line per problem
    (``FILE: LOCATION: message``), on stdout and on stderr (once when both
    are the same terminal), and exits 2.  A scene whose image sprites name a
    missing, unreadable or oversized file is invalid (their headers are
    read, never decoded); ``dump`` does not read images.

``dump SCENE [--frames N] [--object NAME ...] [-o FILE]``
    Writes the motion trace (docs/trace.md, version 2) of every object, or
    of the named ones, to stdout or, atomically, to FILE.  Bad input (the
    scene, ``--frames`` outside [2, 10_000_000], an unknown ``--object``, an
    unwritable FILE) raises SceneError / UsageError, which ``cli.main`` turns
    into a message on stderr and exit 2; FILE is then neither created nor
    changed.
"""
from __future__ import annotations

import argparse
import sys

from kfeditor.core.errors import SceneError, UsageError
from kfeditor.core.scene.look import check_images
from kfeditor.core.scene.model import MAX_FRAMES, MIN_FRAMES, load_scene
from kfeditor.core.scene.trace import check_rows, drawn_option, selected  # noqa: F401  (drawn_option: old path)


def check_command(args: argparse.Namespace) -> int:
    try:
        check_images(load_scene(args.scene), args.scene)     # image headers only (docs/looks.md)
    except SceneError as exc:
        # The report goes to stdout (it is check's output) and, like every
        # input problem (docs/cli.md, exit codes), to stderr -- once only when both
        # are the same terminal.
        if not (sys.stdout.isatty() and sys.stderr.isatty()):
            print(str(exc), file=sys.stderr, flush=True)
        _say(str(exc))
        return 2
    _say("ok")
    return 0


def _say(text: str) -> None:
    """``check``'s output line(s) on stdout; a failed write (``> /dev/full``)
    is a one-line UsageError naming standard output (exit 2)."""
    from kfeditor.core.output import writer_error
    try:
        print(text, flush=True)
    except BrokenPipeError:
        raise
    except OSError as exc:
        raise writer_error(None, exc) from None


def dump_command(args: argparse.Namespace) -> int:
    frames = args.frames
    if frames is not None and not (MIN_FRAMES <= frames <= MAX_FRAMES):
        raise UsageError(f"kfeditor dump: --frames must be an integer in [{MIN_FRAMES}, {MAX_FRAMES}], "
                         f"not {frames}")
    output = args.output
    from kfeditor.core.output import check_output, open_output, writer_error
    # Checked before the scene is read: a bad -o (a folder, a name ending in
    # /, the input scene itself through any link) writes nothing.
    target = check_output("-" if output is None else output, inputs=[args.scene])
    scene = load_scene(args.scene)
    names = getattr(args, "objects", None)
    try:
        objs = selected(scene, names)
    except KeyError as exc:
        raise UsageError(f"kfeditor dump: --object: {exc.args[0]}") from None
    why = check_rows(scene.frames if frames is None else frames, len(objs))
    if why:
        raise UsageError(f"kfeditor dump: {why}")
    try:
        with open_output(target, "w") as f:
            scene.write_trace(f, frames, names)
    except BrokenPipeError:  # `kfeditor dump x -o /dev/stdout | head`: not an error
        raise
    except OSError as exc:
        raise writer_error(output, exc) from None
    return 0
