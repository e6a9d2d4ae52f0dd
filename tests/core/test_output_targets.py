"""Output targets a careful tool respects (issue 7 items 5 and 6): one
writer (kfeditor.core.output.files) for every command, devices and FIFOs written
in place, never onto the input, a trailing '/' means a folder, short
temporary names, temporaries of dead writers cleaned up (never a live
one's), ffmpeg dies with its parent, concurrent writes end whole."""
from __future__ import annotations

import json
import os
import re
import stat
import subprocess
import sys
import textwrap
import threading
import time
from pathlib import Path as FsPath

import pytest

from kfeditor.cli import main
from kfeditor.core.errors import UsageError
from kfeditor.core.output import (
    MAX_PIXELS,
    MAX_SIDE,
    NEW_FILE_MODE,
    is_temp_name,
    open_output,
    output_folder,
    parse_size,
    sweep_stale_temps,
    temp_name,
    tempfiles,
)
from kfeditor.core.output import files as output
from kfeditor.core.scene.model import Scene

REPO = FsPath(__file__).resolve().parents[2]
DEMO = REPO / "assets" / "scenes" / "demo.json"
LINUX = sys.platform.startswith("linux")


@pytest.fixture
def scene_file(tmp_path):
    f = tmp_path / "walk.json"
    Scene.default().save(f)
    return f


def listing(d):
    return sorted(os.listdir(d))


def child_env():
    env = dict(os.environ)
    env["PYTHONPATH"] = str(REPO) + os.pathsep + env.get("PYTHONPATH", "")
    return env


# -- one --size parser ---------------------------------------------------------

def test_one_size_parser_and_its_limit():
    assert parse_size("800x600") == (800, 600) and parse_size(" 3X2 ") == (3, 2)
    assert parse_size(None, (7, 9)) == (7, 9)
    assert parse_size(f"{MAX_SIDE}x{MAX_PIXELS // MAX_SIDE}") == (MAX_SIDE, MAX_PIXELS // MAX_SIDE)
    assert parse_size("0001x0002") == (1, 2)
    for bad, needle in [("0x5", "at least 1"), (f"{MAX_SIDE + 1}x1", "too large"),
                        ("4097x4097", "too large"), ("8x", "expected WxH"), ("-3x5", "expected WxH"),
                        ("１x2", "expected WxH"), ("1" * 5000 + "x1", "too large")]:
        with pytest.raises(UsageError, match=needle) as info:
            parse_size(bad)
        assert len(str(info.value)) < 200          # never echoes 5,000 digits back
    from kfeditor.export.command import parse_size as export_size
    from kfeditor.render import command as render_command
    assert render_command.parse_size is parse_size
    assert export_size("16x9") == (16, 9) and export_size(None) == (800, 600)
    with pytest.raises(UsageError, match="too large"):
        export_size("16384x16384")       # export used to allow 16384 per side: one limit now


@pytest.mark.parametrize("command", ["render", "export"])
def test_huge_size_is_a_clean_exit_2(command, scene_file, tmp_path, capsys):
    out = tmp_path / ("o.png" if command == "render" else "o.json")
    assert main([command, str(scene_file), "-o", str(out), "--size", "9" * 5000 + "x600"]) == 2
    err = capsys.readouterr().err
    assert "--size" in err and "too large" in err and "Traceback" not in err and len(err) < 300
    assert listing(tmp_path) == ["walk.json"]


# -- devices, FIFOs, standard output: written in place -------------------------

@pytest.mark.skipif(not os.path.exists("/dev/null"), reason="needs /dev/null")
def test_dev_null_stays_a_device(scene_file, capsys):
    target = output.resolve("/dev/null")
    assert target.in_place and target.exists       # checked first: never rename over it
    assert main(["dump", str(scene_file), "-o", "/dev/null"]) == 0
    assert main(["export", str(scene_file), "-o", "/dev/null", "--format", "svg"]) == 0
    Scene.default().save("/dev/null")
    assert stat.S_ISCHR(os.stat("/dev/null").st_mode)
    assert not [n for n in os.listdir("/dev") if is_temp_name(n)]


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="needs FIFOs")
@pytest.mark.parametrize("argv", [["dump", "{scene}", "-o", "{fifo}"],
                                  ["export", "{scene}", "-o", "{fifo}", "--format", "lottie"]])
def test_fifo_is_streamed_not_replaced(scene_file, tmp_path, capsys, argv):
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    got = []
    reader = threading.Thread(target=lambda: got.append(fifo.read_bytes()))
    reader.start()
    rc = main([a.format(scene=scene_file, fifo=fifo) for a in argv])
    reader.join(30)
    assert rc == 0 and stat.S_ISFIFO(os.stat(fifo).st_mode)
    doc = json.loads(got[0])
    assert doc.get("format") == "kfeditor-trace" or "layers" in doc
    assert listing(tmp_path) == ["pipe", "walk.json"]


@pytest.mark.parametrize("target", ["/dev/stdout", "-"])
def test_dump_to_stdout_into_head_is_no_error(scene_file, target):
    """`kfeditor dump x.json -o /dev/stdout | head`: the reader goes away
    early (a broken pipe), kfeditor exits 0 without a traceback."""
    p = subprocess.Popen([sys.executable, "-m", "kfeditor", "dump", str(scene_file), "--frames", "200000",
                          "-o", target], stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=child_env())
    head = p.stdout.read(100)
    p.stdout.close()
    err = p.stderr.read().decode()
    assert p.wait(60) == 0, err
    assert b'"format": "kfeditor-trace"' in head and err == ""


def test_dev_stdout_gets_the_trace(scene_file):
    r = subprocess.run([sys.executable, "-m", "kfeditor", "dump", str(scene_file), "--frames", "3",
                        "-o", "/dev/stdout"], capture_output=True, env=child_env(), timeout=60)
    assert r.returncode == 0 and len(json.loads(r.stdout)["objects"][0]["frames"]) == 3


# -- never onto the input -------------------------------------------------------

def _aliases(scene_file):
    d = scene_file.parent
    (d / "link.json").symlink_to(scene_file)
    os.link(scene_file, d / "hard.json")
    return [scene_file, d / "link.json", d / "hard.json", d / "." / scene_file.name]


@pytest.mark.parametrize("command", ["dump", "export", "export --report"])
def test_refuses_to_write_onto_the_input_scene(scene_file, capsys, command):
    before = scene_file.read_bytes()
    for alias in _aliases(scene_file):
        if command == "dump":
            argv = ["dump", str(scene_file), "-o", str(alias)]
        elif command == "export":
            argv = ["export", str(scene_file), "-o", str(alias), "--format", "lottie"]
        else:
            argv = ["export", str(scene_file), "-o", str(scene_file.parent / "o.svg"), "--report", str(alias)]
        assert main(argv) == 2, alias
        err = capsys.readouterr().err
        assert ("is the input scene" in err or "same file as the output or the scene" in err) and \
            "Traceback" not in err
        assert scene_file.read_bytes() == before
    assert not [n for n in listing(scene_file.parent) if n.startswith(".")]


def test_render_refuses_its_input_before_any_gl(tmp_path, capsys):
    scene = tmp_path / "scene.png"            # a scene file may have any name
    Scene.default().save(scene)
    before = scene.read_bytes()
    assert main(["render", str(scene), "-o", str(scene)]) == 2
    assert "is the input scene" in capsys.readouterr().err
    assert scene.read_bytes() == before


# -- a trailing slash names a folder ---------------------------------------------

@pytest.mark.parametrize("argv", [["dump", "{scene}", "-o", "{d}/newdir/"],
                                  ["export", "{scene}", "-o", "{d}/newdir.svg/"],
                                  ["export", "{scene}", "-o", "{d}/o.svg", "--report", "{d}/r/"]])
def test_trailing_slash_is_a_folder_not_a_file(scene_file, tmp_path, capsys, argv):
    assert main([a.format(scene=scene_file, d=tmp_path) for a in argv]) == 2
    err = capsys.readouterr().err
    assert "ends in '/'" in err and "Traceback" not in err
    assert listing(tmp_path) == ["walk.json"]


def test_scene_save_with_trailing_slash(tmp_path):
    for name in (tmp_path / "new", tmp_path):
        with pytest.raises(IsADirectoryError):
            Scene.default().save(f"{name}/")
    assert listing(tmp_path) == []
    Scene.default().save(os.fsencode(tmp_path / "bytes.json"))       # bytes names work
    assert listing(tmp_path) == ["bytes.json"]


# -- short temporary names -------------------------------------------------------

def test_a_250_character_name_is_written(scene_file, tmp_path, capsys):
    try:
        limit = os.pathconf(tmp_path, "PC_NAME_MAX")
    except (OSError, ValueError, AttributeError):
        limit = 255
    if limit < 250:
        pytest.skip(f"file names here are limited to {limit}")
    name = "t" * 245 + ".json"
    assert main(["dump", str(scene_file), "-o", str(tmp_path / name)]) == 0
    Scene.default().save(tmp_path / ("s" * 245 + ".json"))
    assert len(temp_name()) <= 42 and len(temp_name("d")) <= 42
    assert listing(tmp_path) == sorted(["s" * 245 + ".json", name, "walk.json"])


def test_new_files_get_the_usual_mode(tmp_path):
    plain = tmp_path / "plain"
    plain.write_text("x")
    with open_output(tmp_path / "ours", "w") as f:
        f.write("x")
    assert stat.S_IMODE(os.stat(tmp_path / "ours").st_mode) == stat.S_IMODE(plain.stat().st_mode) \
        == NEW_FILE_MODE
    os.chmod(tmp_path / "ours", 0o604)
    output.write_output(tmp_path / "ours", "y")
    assert stat.S_IMODE(os.stat(tmp_path / "ours").st_mode) == 0o604


# -- temporaries of dead writers are removed, a live writer's never -------------

WRITER = textwrap.dedent("""
    import sys, time
    from kfeditor.core.output import open_output, output_folder
    target, kind = sys.argv[1], sys.argv[2]
    if kind == "file":
        with open_output(target) as f:
            f.write(b"x" * 100000)
            f.flush()
            print("ready", flush=True)
            time.sleep(120)
    else:
        with output_folder(target) as tmp:
            open(tmp + "/frame_00000.png", "wb").write(b"png")
            print("ready", flush=True)
            time.sleep(120)
""")


def _start_writer(target, kind):
    p = subprocess.Popen([sys.executable, "-c", WRITER, str(target), kind], stdout=subprocess.PIPE,
                         env=child_env())
    assert p.stdout.readline().strip() == b"ready"
    return p


def _temps(d):
    return [n for n in listing(d) if is_temp_name(n)]


@pytest.mark.skipif(not LINUX, reason="uses SIGKILL and /proc")
def test_kill_9_leaves_nothing_a_later_write_does_not_remove(tmp_path):
    dead_file = _start_writer(tmp_path / "big.json", "file")
    dead_dir = _start_writer(tmp_path / "frames", "folder")
    live = _start_writer(tmp_path / "other.json", "file")
    try:
        for p in (dead_file, dead_dir):
            p.kill()
            p.wait(10)
        temps = _temps(tmp_path)
        assert len(temps) == 3 and any(n.endswith(".d") for n in temps)
        live_temp = [n for n in temps if f"-{live.pid}-" in n]
        assert len(live_temp) == 1
        output.write_output(tmp_path / "next.json", "{}")     # any later write in the folder
        assert _temps(tmp_path) == live_temp                  # the live writer's stays
        assert "big.json" not in listing(tmp_path) and "frames" not in listing(tmp_path)
    finally:
        live.kill()
        live.wait(10)
    sweep_stale_temps(str(tmp_path))
    assert _temps(tmp_path) == []


@pytest.mark.skipif(not LINUX, reason="uses /proc start times")
def test_a_reused_pid_is_not_taken_for_the_writer(tmp_path):
    pid = os.getppid()                             # alive, and not the writer of these names
    start = tempfiles._start_time(pid)
    assert start is not None
    reused = tmp_path / f".kf-{pid}-{start}0-0123abcd.tmp"    # another start time: pid reused
    alive = tmp_path / f".kf-{pid}-{start}-4567abcd.tmp"      # that very process
    gone = tmp_path / ".kf-999999999-1-89abcdef.tmp"          # no such process
    other = tmp_path / ".x.json.abc.tmp"                      # not ours: never touched
    for f in (reused, alive, gone, other):
        f.write_text("partial")
    assert sorted(sweep_stale_temps(str(tmp_path))) == sorted([reused.name, gone.name])
    assert listing(tmp_path) == sorted([alive.name, other.name])


@pytest.mark.skipif(not LINUX, reason="flock semantics")
def test_a_locked_temp_is_kept_even_if_its_pid_looks_dead(tmp_path):
    """Another pid namespace or host: the pid means nothing here, the lock does."""
    f = tmp_path / ".kf-999999999-1-89abcdef.tmp"
    f.write_text("partial")
    import fcntl
    with open(f) as held:
        fcntl.flock(held.fileno(), fcntl.LOCK_EX)
        assert sweep_stale_temps(str(tmp_path)) == []
    assert sweep_stale_temps(str(tmp_path)) == [f.name]


@pytest.mark.skipif(not LINUX, reason="PR_SET_PDEATHSIG is Linux")
def test_ffmpeg_dies_with_its_parent(tmp_path):
    pytest.importorskip("imageio_ffmpeg")
    script = textwrap.dedent("""
        import sys, time
        from kfeditor.render.command import ffmpeg_command, start_ffmpeg
        proc, err = start_ffmpeg(ffmpeg_command((64, 48), 25, sys.argv[1]))
        proc.stdin.write(bytes(64 * 48 * 3))
        proc.stdin.flush()
        print(proc.pid, flush=True)
        time.sleep(120)
    """)
    p = subprocess.Popen([sys.executable, "-c", script, str(tmp_path / "x.mp4")], stdout=subprocess.PIPE,
                         env=child_env())
    ff = int(p.stdout.readline())
    assert _running(ff)
    p.kill()
    p.wait(10)
    deadline = time.monotonic() + 10
    while _running(ff) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert not _running(ff), "ffmpeg kept running after its parent was killed"


def _running(pid):
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[1].split()[0] not in ("Z", "X")
    except OSError:
        return False


# -- concurrent writes: the last one wins, whole -------------------------------

CONCURRENT = textwrap.dedent("""
    import sys, time
    from kfeditor.core.output import open_output
    target, byte = sys.argv[1], sys.argv[2].encode()
    with open_output(target) as f:
        for _ in range(50):
            f.write(byte * 20000)
            f.flush()
            time.sleep(0.002)
""")


def test_two_writers_of_one_file_end_with_one_whole_file(tmp_path):
    target = tmp_path / "anim.gif"
    ps = [subprocess.Popen([sys.executable, "-c", CONCURRENT, str(target), b], env=child_env())
          for b in ("a", "b")]
    assert [p.wait(60) for p in ps] == [0, 0]
    data = target.read_bytes()
    assert data in (b"a" * 1_000_000, b"b" * 1_000_000)
    assert listing(tmp_path) == ["anim.gif"]


FRAME = re.compile(r"frame_[0-9]+\.png")


def _fill(tmp, names, tag):
    for n in names:
        with open(os.path.join(tmp, n), "w") as f:
            f.write(tag)


@pytest.mark.parametrize("finish_first", ["long", "short"])
def test_two_renders_into_one_new_folder(tmp_path, finish_first):
    """Both start while the folder does not exist (the race that failed with
    'Directory not empty'); whichever finishes last owns the folder, whole:
    none of the other's frames are left."""
    target = tmp_path / "frames"
    runs = {"long": [f"frame_{k:05d}.png" for k in range(6)], "short": [f"frame_{k:05d}.png" for k in range(3)]}
    a, b = output_folder(target, owned=FRAME), output_folder(target, owned=FRAME)
    tmps = {"long": a.__enter__(), "short": b.__enter__()}
    _fill(tmps["long"], runs["long"], "long")
    _fill(tmps["short"], runs["short"], "short")
    order = [finish_first, "short" if finish_first == "long" else "long"]
    ctx = {"long": a, "short": b}
    for who in order:
        ctx[who].__exit__(None, None, None)
    last = order[-1]
    assert listing(target) == runs[last]
    assert {(target / n).read_text() for n in runs[last]} == {last}
    assert listing(tmp_path) == ["frames"]                  # no temporary folders left
    assert stat.S_IMODE(target.stat().st_mode) == 0o777 & ~output.UMASK


def test_existing_folder_keeps_other_files_and_failure_changes_nothing(tmp_path):
    target = tmp_path / "frames"
    target.mkdir()
    (target / "notes.txt").write_text("mine")
    _fill(target, ["frame_00000.png", "frame_00009.png"], "old")
    with output_folder(target, owned=FRAME) as tmp:
        _fill(tmp, ["frame_00000.png"], "new")
    assert listing(target) == ["frame_00000.png", "notes.txt"]
    with pytest.raises(RuntimeError):
        with output_folder(target, owned=FRAME) as tmp:
            _fill(tmp, ["frame_00000.png"], "broken")
            raise RuntimeError("boom")
    assert (target / "frame_00000.png").read_text() == "new"
    assert listing(target) == ["frame_00000.png", "notes.txt"]
