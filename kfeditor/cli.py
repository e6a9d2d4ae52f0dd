"""Command-line front door (docs/cli.md).  The GUI is one subcommand.

Exit codes: 0 success, 2 bad input (scene file, option), 1 internal error,
3 ``render --expect`` found a difference, 130 / 143 interrupted.
Bad input never prints a traceback; it prints one line per problem naming
the file and the JSON location.
"""
from __future__ import annotations

import argparse
import re
import sys

from kfeditor.core.errors import SceneError, UsageError

SUBCOMMANDS = ("check", "dump", "render", "export", "edit")


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # argparse exits 2 already; one line, as every problem
        self.exit(2, usage_error_line(self.prog, message) + "\n")


_ARGUMENT = re.compile(r"argument (\S+): (.*)", re.S)
_INVALID = re.compile(r"invalid (\w+) value: (.*)", re.S)
_TYPE_WORDS = {"int": "an integer", "float": "a number"}


def usage_error_line(prog: str, message: str) -> str:
    """argparse's ``message`` as the one line kfeditor prints for a bad
    option: ``kfeditor render: --time: expected a number, not '0x1'``
    (``--help`` shows the usage)."""
    message = " ".join(message.split())
    m = _ARGUMENT.fullmatch(message)
    if m:
        name, rest = m.groups()
        name = name.split("/")[-1]                   # -o/--output: --output
        inv = _INVALID.fullmatch(rest)
        if inv:
            rest = f"expected {_TYPE_WORDS.get(inv.group(1), inv.group(1))}, not {inv.group(2)}"
        elif rest.startswith("not allowed with argument "):
            rest = f"not allowed with {rest[len('not allowed with argument '):].split('/')[-1]}"
        return f"{prog}: {name}: {rest}"
    if message.startswith("the following arguments are required: "):
        missing = message.split(": ", 1)[1]
        return f"{prog}: missing {missing} (see {prog} --help)"
    return f"{prog}: {message}"


def _ascii_number(kind: str, convert):
    """An argparse ``type``: ASCII digits only (``٣`` and ``１２０`` are
    refused, as ``1_000`` and ``0x1`` are), said in one line."""
    pattern = _INT_TEXT if kind == "integer" else _FLOAT_TEXT

    def parse(text: str):
        if kind == "integer" and re.fullmatch(r"[+-]?[0-9]{13,}", text):
            raise argparse.ArgumentTypeError(f"{text[:24]}{'...' if len(text) > 24 else ''} is too large "
                                             f"(at most 12 digits)")
        if not pattern.fullmatch(text):
            shown = repr(text if len(text) <= 24 else text[:24] + "...")
            if any(c.isdigit() and not c.isascii() for c in text):
                raise argparse.ArgumentTypeError(f"expected {'an' if kind == 'integer' else 'a'} {kind} "
                                                 f"in ASCII digits (0-9), not {shown}")
            raise argparse.ArgumentTypeError(f"expected {'an' if kind == 'integer' else 'a'} {kind}, "
                                             f"not {shown}")
        value = convert(text)
        return _AsWritten(text) if kind == "number" else value

    parse.__name__ = kind
    return parse


class _AsWritten(float):
    """A float option that messages show as the user wrote it (``1e400``,
    not ``inf``)."""

    def __new__(cls, text: str):
        self = super().__new__(cls, text)
        self.text = text
        return self

    def __str__(self) -> str:
        return self.text

    __repr__ = __str__


_INT_TEXT = re.compile(r"[+-]?[0-9]{1,12}", re.ASCII)
# (nan and inf pass, for the command's range check to refuse with its range)
_FLOAT_TEXT = re.compile(r"[+-]?(?:(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]{1,4})?|nan|inf|infinity)",
                         re.ASCII | re.IGNORECASE)
ascii_int = _ascii_number("integer", int)
ascii_float = _ascii_number("number", float)


def version() -> str:
    """The installed distribution's version (package metadata), else the
    source tree's ``kfeditor.__version__``."""
    from importlib import metadata
    try:
        return metadata.version("kfeditor")
    except metadata.PackageNotFoundError:
        import kfeditor
        return kfeditor.__version__


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(prog="kfeditor", description="2D keyframe animation editor. Run 'kfeditor COMMAND --help' "
                                             "for a command's options; docs/cli.md has them all.")
    p.add_argument("--version", action="version", version=f"kfeditor {version()}",
                   help="print 'kfeditor X.Y.Z' and exit")
    sub = p.add_subparsers(dest="command", parser_class=_Parser, metavar="COMMAND")
    scene_help = "the scene file (JSON, docs/scene-format.md)"

    c = sub.add_parser("check", help="validate a scene file: prints ok, or one line per problem (exit 2)",
                       description="Validate SCENE: print 'ok' (exit 0) or one line per problem, "
                                   "FILE: LOCATION: message (exit 2).")
    c.add_argument("scene", help=scene_help)

    d = sub.add_parser("dump", help="write the motion trace as JSON (stdout or -o FILE)",
                       description="Write the motion trace (docs/trace.md, version 2: every object, or the "
                                   "--object ones) as JSON to standard output or, whole or not at all, to FILE.")
    d.add_argument("scene", help=scene_help)
    d.add_argument("--frames", type=ascii_int, default=None, metavar="N",
                   help="override animation.frames (an integer in [2, 10000000])")
    d.add_argument("--object", action="append", default=None, metavar="NAME", dest="objects",
                   help="dump only this object (repeatable; names compared after NFC); default: every object")
    d.add_argument("-o", "--output", default=None, metavar="FILE",
                   help="output file (default stdout; - or /dev/stdout also mean stdout; never the input scene)")

    r = sub.add_parser("render", help="render one PNG, a GIF, an MP4 or a PNG-sequence folder",
                       description="Render SCENE headless with the editor's renderer: FILE.png one frame, "
                                   "FILE.gif / FILE.mp4 the whole animation, a folder (FOLDER/ or a name "
                                   "without extension) numbered PNGs frame_00000.png ...")
    r.add_argument("scene", help=scene_help)
    r.add_argument("-o", "--output", required=True, metavar="OUT",
                   help="FILE.png, FILE.gif, FILE.mp4 or a folder for a PNG sequence (written whole or not at all)")
    g = r.add_mutually_exclusive_group()
    g.add_argument("--time", type=ascii_float, default=None, metavar="T",
                   help="PNG only: the normalized time in [0, 1] to draw (default 0)")
    g.add_argument("--frame", type=ascii_int, default=None, metavar="K",
                   help="PNG only: the frame to draw, in [0, frames - 1] (t = K / (frames - 1))")
    r.add_argument("--size", default="800x600", metavar="WxH",
                   help="WxH in px (default 800x600), 1 to 8192 per side, at most 16 Mpx in all")
    r.add_argument("--quiet", action="store_true", help="no progress bar")
    _add_render_look_options(r)
    r.add_argument("--object", action="append", default=None, metavar="NAME", dest="objects",
                   help="draw only this object, even when hidden (repeatable; names compared after NFC); "
                        "default: every visible object")

    e = sub.add_parser("export", help="write the path as SVG or the animation as Lottie JSON",
                       description="Export SCENE: the path as SVG (cubic Beziers) or the animation as "
                                   "Lottie JSON, with an optional deviation report.")
    e.add_argument("scene", help=scene_help)
    e.add_argument("-o", "--output", required=True, metavar="FILE",
                   help="output file, FILE.svg or FILE.json (written whole or not at all)")
    e.add_argument("--format", choices=("svg", "lottie"), default=None,
                   help="svg or lottie (default: from the extension of -o, .svg or .json)")
    e.add_argument("--orient", action="store_true", help="Lottie: orient the object along the path")
    e.add_argument("--report", default=None, metavar="FILE",
                   help="write the deviation report (JSON) here (Lottie: motion vs trace; SVG: Beziers vs path)")
    e.add_argument("--size", default=None, metavar="WxH",
                   help="Lottie: composition WxH in px (default 800x600), 1 to 8192 per side, at most 16 Mpx")
    e.add_argument("--motion", choices=("frames", "bezier"), default="frames",
                   help="Lottie: one keyframe per frame (exact in any player, the default) or "
                        "spatial Bezier keys at segment joins (compact; players approximate arc length)")
    e.add_argument("--object", action="append", default=None, metavar="NAME", dest="objects",
                   help="export only this object, even when hidden (repeatable; names compared after NFC); "
                        "default: every visible object")

    ed = sub.add_parser("edit", help="open the editor (same as giving just SCENE)",
                        description="Open the editor on SCENE (the built-in demo scene without one).")
    ed.add_argument("scene", nargs="?", help="the scene file to open (default: the demo scene)")
    return p


def _add_render_look_options(r: argparse.ArgumentParser) -> None:
    """``render``'s picture and regression-test options (docs/cli.md); their
    values are checked by ``kfeditor.render.command`` (one-line exit 2)."""
    r.add_argument("--show", default=None, metavar="LIST", action="append",
                   help="layers to draw, comma-separated (or repeated): grid,path,keyframes,objects "
                        "(default all four)")
    r.add_argument("--background", default=None, metavar="COLOR",
                   help="#rrggbb, or transparent (PNG, PNG folder, GIF; not MP4); default the editor's paper")
    r.add_argument("--expect", default=None, metavar="GOLDEN",
                   help="compare the rendered pixels with a golden PNG (a folder of frame_*.png for "
                        "a GIF, MP4 or folder render); exit 3 when they differ")
    r.add_argument("--tolerance", default=None, metavar="N",
                   help="with --expect: largest per-channel difference allowed, 0 to 255 (default 0)")
    r.add_argument("--diff", default=None, metavar="DIFF",
                   help="with --expect: write an image of the differences (a folder of them for several frames)")


def _unknown_command(word: str) -> None:
    """``kfeditor chek walk.json``: say it is not a command (and which one was
    meant) instead of taking the typo for a scene file to edit."""
    import difflib
    import os
    if os.path.exists(word) or word.lower().endswith(".json") or os.sep in word:
        return
    close = difflib.get_close_matches(word, [c for c in SUBCOMMANDS if c != "edit"], n=1, cutoff=0.6)
    if close:
        raise UsageError(f"kfeditor: unknown command {word!r}; did you mean {close[0]!r}? "
                         f"(commands: {', '.join(SUBCOMMANDS)})")


def _run(argv: list[str]) -> int:
    # `kfeditor [SCENE]` opens the editor; route it through the `edit` subcommand.
    if not argv or (argv[0] not in SUBCOMMANDS and not argv[0].startswith("-")):
        if argv:
            _unknown_command(argv[0])
        argv = ["edit", *argv]
    args = build_parser().parse_args(argv)
    if args.command is None:
        args = build_parser().parse_args(["edit"])
    if args.command == "check":
        from kfeditor.commands import check_command
        return check_command(args)
    if args.command == "dump":
        from kfeditor.commands import dump_command
        return dump_command(args)
    if args.command == "render":
        from kfeditor.render.command import render_command
        return render_command(args)
    if args.command == "export":
        from kfeditor.export.command import export_command
        return export_command(args)
    from kfeditor.ui.app import run_editor
    return run_editor(args.scene)


def _terminate(signum, frame):
    # SIGTERM unwinds like an exception, so temporary output files are removed.
    raise SystemExit(128 + signum)


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    from kfeditor.core.allocator import keep_large_blocks
    keep_large_blocks()          # large numpy temporaries (dump, render, the editor) without page faults
    import signal
    import threading
    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGTERM, _terminate)
    try:
        return _run(argv)
    except (SceneError, UsageError) as exc:
        print(str(exc), file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return 130
    except SystemExit as exc:  # argparse
        return exc.code if isinstance(exc.code, int) else 2
    except BrokenPipeError:
        return 0
    except Exception as exc:  # an internal error: say so, keep it short, exit 1
        import traceback
        print(f"kfeditor: internal error: {type(exc).__name__}: {exc}", file=sys.stderr)
        if __import__("os").environ.get("KFEDITOR_DEBUG"):
            traceback.print_exc()
        else:
            print("kfeditor: set KFEDITOR_DEBUG=1 for the traceback", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
