"""Command-line front door (docs/cli.md).  The GUI is one subcommand.

Exit codes: 0 success, 2 bad input (scene file, option), 1 internal error,
3 ``render --expect`` found a difference, 130 / 143 interrupted.
Bad input never prints a traceback; it prints one line per problem naming
the file and the JSON location.
"""
from __future__ import annotations

import argparse
import sys

from kfeditor.core.errors import SceneError, UsageError

SUBCOMMANDS = ("check", "dump", "render", "export", "edit")


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # argparse exits 2 already; keep its message short
        self.print_usage(sys.stderr)
        self.exit(2, f"{self.prog}: error: {message}\n")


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
    p = _Parser(prog="kfeditor", description="2D keyframe animation editor")
    p.add_argument("--version", action="version", version=f"kfeditor {version()}")
    sub = p.add_subparsers(dest="command", parser_class=_Parser)

    c = sub.add_parser("check", help="validate a scene file")
    c.add_argument("scene")

    d = sub.add_parser("dump", help="write the motion trace as JSON")
    d.add_argument("scene")
    d.add_argument("--frames", type=int, default=None, help="override animation.frames (>= 2)")
    d.add_argument("--object", action="append", default=None, metavar="NAME", dest="objects",
                   help="dump only this object (repeatable; names compared after NFC); default: every object")
    d.add_argument("-o", "--output", default=None,
                   help="output file (default stdout; - or /dev/stdout also mean stdout; never the input scene)")

    r = sub.add_parser("render", help="headless render to .png/.gif/.mp4 or a PNG directory")
    r.add_argument("scene")
    r.add_argument("-o", "--output", required=True)
    g = r.add_mutually_exclusive_group()
    g.add_argument("--time", type=float, default=None)
    g.add_argument("--frame", type=int, default=None)
    r.add_argument("--size", default="800x600",
                   help="WxH in px (default 800x600), 1 to 8192 per side, at most 16 Mpx in all")
    r.add_argument("--quiet", action="store_true", help="no progress bar")
    _add_render_look_options(r)
    r.add_argument("--object", action="append", default=None, metavar="NAME", dest="objects",
                   help="draw only this object, even when hidden (repeatable; names compared after NFC); "
                        "default: every visible object")

    e = sub.add_parser("export", help="export the path as SVG or the animation as Lottie")
    e.add_argument("scene")
    e.add_argument("-o", "--output", required=True)
    e.add_argument("--format", choices=("svg", "lottie"), default=None)
    e.add_argument("--orient", action="store_true", help="Lottie: orient the object along the path")
    e.add_argument("--report", default=None,
                   help="write the deviation report (JSON) here (Lottie: motion vs trace; SVG: Beziers vs path)")
    e.add_argument("--size", default=None,
                   help="Lottie: composition WxH in px (default 800x600), 1 to 8192 per side, at most 16 Mpx")
    e.add_argument("--motion", choices=("frames", "bezier"), default="frames",
                   help="Lottie: one keyframe per frame (exact in any player, the default) or "
                        "spatial Bezier keys at segment joins (compact; players approximate arc length)")
    e.add_argument("--object", action="append", default=None, metavar="NAME", dest="objects",
                   help="export only this object, even when hidden (repeatable; names compared after NFC); "
                        "default: every visible object")

    ed = sub.add_parser("edit", help="open the editor (same as giving just SCENE)")
    ed.add_argument("scene", nargs="?")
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
        from kfeditor.core.commands import check_command
        return check_command(args)
    if args.command == "dump":
        from kfeditor.core.commands import dump_command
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
