"""Issue 17, items 4-15: outputs all-or-nothing and messages that say the
right thing, one line each (standard output full, refused numbers, argparse
errors, ``-``, ``plainfile/``, odd bytes in names, ASCII digits)."""
from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from pathlib import Path

import pytest

from kfeditor.cli import build_parser, main
from kfeditor.core.scene.model import Scene

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture
def scene_file(tmp_path):
    doc = Scene.default().to_dict()
    doc["animation"]["frames"] = 4
    f = tmp_path / "scene.json"
    f.write_text(json.dumps(doc))
    return f


def kfeditor(*args, stdout=None, cwd=None):
    """``kfeditor ARGS`` in a child process: (exit code, stdout, stderr)."""
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    env.pop("KFEDITOR_DEBUG", None)
    r = subprocess.run([sys.executable, "-m", "kfeditor", *map(os.fsdecode, args)], stdout=stdout or subprocess.PIPE,
                       stderr=subprocess.PIPE, env=env, cwd=cwd)
    return r.returncode, (r.stdout or b"").decode("utf-8", "replace"), r.stderr.decode("utf-8", "replace")


# -- item 5: export and its report, both or neither -------------------------------------


@pytest.mark.skipif(not os.path.exists("/dev/full"), reason="needs /dev/full")
@pytest.mark.parametrize("name,extra", [("out.svg", []), ("out.json", [])])
def test_export_whose_report_fails_writes_neither(scene_file, tmp_path, capsys, name, extra):
    out = tmp_path / name
    assert main(["export", str(scene_file), "-o", str(out), "--report", "/dev/full", *extra]) == 2
    assert "/dev/full: cannot write: No space left on device" in capsys.readouterr().err
    assert not out.exists()
    assert sorted(os.listdir(tmp_path)) == ["scene.json"]


@pytest.mark.skipif(not os.path.exists("/dev/full"), reason="needs /dev/full")
def test_export_whose_report_fails_keeps_the_old_output(scene_file, tmp_path):
    out = tmp_path / "out.svg"
    out.write_text("old")
    assert main(["export", str(scene_file), "-o", str(out), "--report", "/dev/full"]) == 2
    assert out.read_text() == "old"


def test_export_and_report_both_written(scene_file, tmp_path):
    out, rep = tmp_path / "out.json", tmp_path / "rep.json"
    assert main(["export", str(scene_file), "-o", str(out), "--report", str(rep)]) == 0
    assert json.loads(rep.read_text())["bytes"] == out.stat().st_size


# -- item 7: standard output full ---------------------------------------------------------


@pytest.mark.skipif(not os.path.exists("/dev/full"), reason="needs /dev/full")
@pytest.mark.parametrize("command", [["check"], ["dump"], ["export", "-o", "-", "--format", "svg"]])
def test_full_standard_output_is_named(scene_file, command):
    with open("/dev/full", "wb") as full:
        rc, _, err = kfeditor(command[0], scene_file, *command[1:], stdout=full)
    assert rc == 2
    assert err == "standard output: cannot write: No space left on device\n"


@pytest.mark.skipif(not os.path.exists("/dev/full"), reason="needs /dev/full")
def test_full_standard_output_after_a_bad_scene(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text("{}")
    with open("/dev/full", "wb") as full:
        rc, _, err = kfeditor("check", bad, stdout=full)
    assert rc == 2
    assert err.splitlines() == [f'{bad}: missing "format": not a kfeditor scene file '
                                '(expected "format": "kfeditor-scene")',
                                "standard output: cannot write: No space left on device"]


# -- item 8: one line per refused number -----------------------------------------------------


@pytest.mark.parametrize("literal,words", [("1e400", "1e400 is out of the range of a 64-bit float"),
                                           ("9" * 301, "an integer of 301 characters is too large")])
def test_refused_frames_get_one_line(tmp_path, capsys, literal, words):
    doc = Scene.default().to_dict()
    doc["animation"]["frames"] = "X"
    f = tmp_path / "s.json"
    f.write_text(json.dumps(doc).replace('"X"', literal))
    assert main(["check", str(f)]) == 2
    out = capsys.readouterr().out.splitlines()
    assert out == [f"{f}: animation.frames: {words}" + ("" if "301" in words else " (numbers must be finite)")]


# -- item 9: argparse errors in one line; every option has a help string -------------------


@pytest.mark.parametrize("argv,line", [
    (["render", "s.json", "-o", "a.png", "--time", "0x1"], "kfeditor render: --time: expected a number, not '0x1'"),
    (["render", "s.json", "-o", "a.png", "--frame", "1.5"], "kfeditor render: --frame: expected an integer, "
                                                              "not '1.5'"),
    (["render", "s.json"], "kfeditor render: missing -o/--output (see kfeditor render --help)"),
    (["render", "s.json", "-o", "a.png", "--time", "0", "--frame", "1"],
     "kfeditor render: --frame: not allowed with --time"),
    (["export", "s.json", "-o", "a.svg", "--format", "pdf"],
     "kfeditor export: --format: invalid choice: 'pdf' (choose from 'svg', 'lottie')"),
    (["dump", "s.json", "--frames", "1" * 40], "kfeditor dump: --frames: 111111111111111111111111... is too large "
                                                 "(at most 12 digits)"),
    (["dump", "s.json", "--nope"], "kfeditor: unrecognized arguments: --nope"),
    (["check"], "kfeditor check: missing scene (see kfeditor check --help)"),
])
def test_argparse_errors_are_one_line(capsys, argv, line):
    assert main(argv) == 2
    cap = capsys.readouterr()
    assert cap.err == line + "\n" and cap.out == ""


def test_every_option_and_argument_has_help():
    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "command")
    assert sub.choices
    for name, p in sub.choices.items():
        assert p.description, name
        for action in p._actions:
            assert action.help, f"{name} {action.option_strings or action.dest}"
    for choice in sub._choices_actions:
        assert choice.help, choice.dest


# -- item 10: "-" is a file name in dump as in check -------------------------------------


def test_dash_is_a_missing_file_in_dump_and_check(tmp_path):
    for command in ("check", "dump"):
        rc, _, err = kfeditor(command, "-", cwd=tmp_path)
        assert rc == 2 and err == "-: no such file\n", command


def test_dash_file_is_still_protected(tmp_path, scene_file):
    (tmp_path / "-").write_text(scene_file.read_text())
    rc, _, err = kfeditor("dump", "-", "-o", "./-", cwd=tmp_path)
    assert rc == 2 and "is the input scene -" in err
    rc, out, _ = kfeditor("dump", "-", cwd=tmp_path)
    assert rc == 0 and json.loads(out)["format"] == "kfeditor-trace"


# -- items 11, 12: what a name is, and how odd bytes are shown --------------------------------


def test_file_with_a_trailing_slash_is_called_a_file(tmp_path, scene_file, capsys):
    plain = tmp_path / "plainfile"
    plain.write_text("x")
    assert main(["render", str(scene_file), "-o", f"{plain}/"]) == 2
    assert capsys.readouterr().err == (f"{plain}/: {plain} is a file, not a folder "
                                       "(a name ending in '/' names a folder)\n")


def test_non_utf8_output_names_show_as_backslash_x(tmp_path, scene_file):
    bad = os.fsencode(tmp_path) + b"/missing/\xff.png"
    rc, _, err = kfeditor("render", scene_file, "-o", bad)
    assert rc == 2 and "\\xff.png: cannot write" in err and "udcff" not in err
    bad_scene = os.fsencode(tmp_path) + b"/\xfe.json"
    rc, _, err = kfeditor("dump", bad_scene, "-o", bad_scene)
    assert rc == 2 and "\\xfe.json" in err and "udc" not in err


# -- item 13: numbers as written -----------------------------------------------------------


def test_huge_pin_index_in_short_form(tmp_path, capsys):
    doc = Scene.default().to_dict()
    doc["objects"][0]["speed"]["pins"] = [{"keyframe": "X", "point": 2}]
    f = tmp_path / "s.json"
    f.write_text(json.dumps(doc).replace('"X"', "1e300"))
    assert main(["check", str(f)]) == 2
    out = capsys.readouterr().out
    assert "objects[0].speed.pins[0].keyframe: 1e+300: there is no such keyframe" in out
    assert "0" * 50 not in out


@pytest.mark.parametrize("written", ["1e400", "1.50", "-0.25"])
def test_refused_time_is_shown_as_written(scene_file, tmp_path, capsys, written):
    assert main(["render", str(scene_file), "-o", str(tmp_path / "a.png"), f"--time={written}"]) == 2
    assert capsys.readouterr().err == f"--time must be a number in [0, 1], not {written}\n"
    assert not (tmp_path / "a.png").exists()


# -- item 15: ASCII digits only ----------------------------------------------------------------


@pytest.mark.parametrize("argv,line", [
    (["dump", "s.json", "--frames", "٣"], "kfeditor dump: --frames: expected an integer in ASCII digits (0-9), "
                                          "not '٣'"),
    (["dump", "s.json", "--frames", "１２０"], "kfeditor dump: --frames: expected an integer in ASCII digits "
                                            "(0-9), not '１２０'"),
    (["render", "s.json", "-o", "a.png", "--time", "０.５"],
     "kfeditor render: --time: expected a number in ASCII digits (0-9), not '０.５'"),
    (["dump", "s.json", "--frames", "1_000"], "kfeditor dump: --frames: expected an integer, not '1_000'"),
    (["render", "s.json", "-o", "a.png", "--time", "1e"], "kfeditor render: --time: expected a number, not '1e'"),
])
def test_only_ascii_digits_in_options(capsys, argv, line):
    assert main(argv) == 2
    assert capsys.readouterr().err == line + "\n"


def test_only_ascii_digits_in_size(scene_file, tmp_path, capsys):
    assert main(["render", str(scene_file), "-o", str(tmp_path / "a.png"), "--size", "８００x６００"]) == 2
    assert capsys.readouterr().err == ("--size '８００x６００': expected WxH in ASCII digits (0-9), "
                                       "such as 800x600\n")
    assert main(["export", str(scene_file), "-o", str(tmp_path / "a.json"), "--size", "８００x600"]) == 2
    assert "ASCII digits" in capsys.readouterr().err


def test_ascii_numbers_still_work(scene_file, tmp_path):
    out = tmp_path / "t.json"
    assert main(["dump", str(scene_file), "--frames", "+3", "-o", str(out)]) == 0
    assert len(json.loads(out.read_text())["objects"][0]["frames"]) == 3


# -- item 14: the Lottie report's figures agree, at every scale ------------------------------


def _scaled_scene(tmp_path, factor):
    doc = Scene.default().to_dict()
    obj = doc["objects"][0]
    obj["path"]["points"] = [[x * factor, y * factor] for x, y in obj["path"]["points"]]
    f = tmp_path / "tiny.json"
    f.write_text(json.dumps(doc))
    return f


@pytest.mark.parametrize("factor", [1.0, 1e4, 1e-160, 1e-310, 1e-320])
@pytest.mark.parametrize("motion", ["frames", "bezier"])
def test_lottie_report_figures_agree(tmp_path, factor, motion):
    """The deviation in scene units and the relative one are the px one
    scaled back: never 0.0 beside a deviation in px (a subnormal path)."""
    f = _scaled_scene(tmp_path, factor)
    rep_file = tmp_path / "rep.json"
    assert main(["export", str(f), "-o", str(tmp_path / "a.json"), "--report", str(rep_file),
                 "--motion", motion, "--orient"]) == 0
    rep = json.loads(rep_file.read_text())
    scale, exp2 = rep["fit"]["scale"], rep["fit"].get("scale_exp2", 0)
    assert rep["max_deviation"] == pytest.approx(math.ldexp(rep["max_deviation_px"] / scale, -exp2),
                                                 rel=1e-6, abs=1e-322)
    length_px = scale * math.ldexp(rep["path_length"], exp2)
    assert rep["max_deviation_relative"] == pytest.approx(rep["max_deviation_px"] / length_px, rel=1e-9)
    assert (rep["max_deviation_px"] == 0) == (rep["max_deviation_relative"] == 0)
