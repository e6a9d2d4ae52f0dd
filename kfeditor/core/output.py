"""Every file kfeditor writes goes through here (scene save, ``dump -o``,
``render``, ``export``, the editor's recovery and recent-files lists).

* **Atomic.**  A regular output is written to a short temporary name in the
  target's own folder (``.kf-<pid>-<start>-<random>.tmp``), flushed,
  fsynced and renamed over the target; the folder is fsynced after the
  rename.  Readers see the old file or the whole new one.  On any failure
  the temporary file is removed and the target is left as it was.
* **Permissions** are those of the file being replaced, or what a plain new
  file gets (``0o666`` less the umask, read once at import).
* **In place** for targets that are not regular files: ``-`` and
  ``/dev/stdout`` (the process's standard output), ``/dev/fd/N``, device
  nodes (``/dev/null``) and FIFOs are opened and written directly,
  streaming.  Renaming over them would replace the device or FIFO.
* **Symlinks** are written through (the link stays, its target changes).
  A hard-linked target gets a new inode: its other names keep the old text.
* **Concurrent writes** to one target: the last rename wins and the file is
  always one writer's whole output.  Folders (PNG sequences) are filled in a
  temporary folder; the last writer to finish wins, whole (see
  :func:`output_folder`).
* **Crashes.**  The temporary name carries the writer's pid and process
  start time, and the writer holds an ``flock`` on it.  Any later write in
  the same folder removes temporaries whose writer is gone (no such pid, or
  a pid reused by a younger process, and no lock held) and never one of a
  live writer.

:func:`check_output` is the one up-front writability check: commands call it
before any work, so a bad ``-o`` is a one-line exit 2, and it refuses to
write onto an input file (``dump t.json -o t.json``), through symlinks and
hard links too.  :func:`parse_size` is the one ``--size WxH`` parser.
"""
from __future__ import annotations

import contextlib
import errno
import io
import os
import re
import secrets
import shutil
import stat
import sys
from dataclasses import dataclass
from typing import IO, Iterable, Iterator, Pattern

from kfeditor.core.errors import UsageError

try:  # POSIX; elsewhere liveness falls back to the pid alone
    import fcntl
except ImportError:  # pragma: no cover
    fcntl = None  # type: ignore[assignment]

# ---------------------------------------------------------------------------
# --size

MAX_SIDE = 8192
"""Largest width or height ``--size`` accepts."""
MAX_PIXELS = 16_777_216
"""Largest ``width * height`` ``--size`` accepts (16 Mpx: 4096x4096, 8192x2048)."""
SIZE_LIMIT_TEXT = f"1 to {MAX_SIDE} px per side and at most {MAX_PIXELS:,} pixels in all"


def _shown(text: str, limit: int = 24) -> str:
    return repr(text if len(text) <= limit else text[:limit] + "...")


def parse_size(text: str | None, default: tuple[int, int] = (800, 600)) -> tuple[int, int]:
    """``"WxH"`` -> ``(W, H)`` for ``render --size`` and ``export --size``:
    each side in [1, ``MAX_SIDE``], at most ``MAX_PIXELS`` in all.  ``None``
    gives ``default``.  Anything else raises ``UsageError`` with a one-line
    message (a 5,000-digit number included: it is never converted)."""
    if text is None:
        return default
    text = str(text)
    m = re.fullmatch(r"\s*([0-9]+)\s*[xX]\s*([0-9]+)\s*", text)
    if not m:
        raise UsageError(f"--size {_shown(text)}: expected WxH such as 800x600")
    digits = [g.lstrip("0") or "0" for g in m.groups()]
    if any(len(d) > 6 for d in digits):
        raise UsageError(f"--size {_shown(text)}: too large (at most {MAX_SIDE} per side and "
                         f"{MAX_PIXELS:,} pixels in all)")
    w, h = int(digits[0]), int(digits[1])
    if w < 1 or h < 1:
        raise UsageError(f"--size {w}x{h}: width and height must be at least 1")
    if w > MAX_SIDE or h > MAX_SIDE or w * h > MAX_PIXELS:
        raise UsageError(f"--size {w}x{h}: too large (at most {MAX_SIDE} per side and "
                         f"{MAX_PIXELS:,} pixels in all)")
    return w, h


# ---------------------------------------------------------------------------
# process identity, temporary names


def _read_umask() -> int:
    try:  # Linux: no window in which the process umask is 0
        with open("/proc/self/status", encoding="ascii") as f:
            for line in f:
                if line.startswith("Umask:"):
                    return int(line.split()[1], 8)
    except (OSError, ValueError, IndexError):
        pass
    m = os.umask(0o022)
    os.umask(m)
    return m


UMASK = _read_umask()
"""The process umask, read once at import."""
NEW_FILE_MODE = 0o666 & ~UMASK
NEW_FOLDER_MODE = 0o777 & ~UMASK

_TEMP_RE = re.compile(r"\.kf-([0-9]{1,10})-([0-9a-z]{1,14})-[0-9a-f]{8}\.(tmp|d)")


def _start_time(pid: int) -> str | None:
    """The start time of process ``pid`` (clock ticks since boot, base 36)
    from ``/proc/<pid>/stat``; ``None`` where it cannot be read."""
    try:
        with open(f"/proc/{pid}/stat", "rb") as f:
            fields = f.read().rsplit(b")", 1)[1].split()
        return _base36(int(fields[19]))          # field 22, counted after "pid (comm)"
    except (OSError, IndexError, ValueError):
        return None


def _base36(n: int) -> str:
    digits = "0123456789abcdefghijklmnopqrstuvwxyz"
    out = ""
    while True:
        n, r = divmod(n, 36)
        out = digits[r] + out
        if n == 0:
            return out


_own: dict[int, str] = {}


def _own_tag() -> str:
    pid = os.getpid()            # recomputed after a fork
    if pid not in _own:
        _own.clear()
        _own[pid] = f"{pid}-{_start_time(pid) or '0'}"
    return _own[pid]


def temp_name(kind: str = "tmp") -> str:
    """A fresh temporary name ``.kf-<pid>-<start>-<8 hex>.<kind>`` (at most
    42 characters, whatever the target's name)."""
    return f".kf-{_own_tag()}-{secrets.token_hex(4)}.{kind}"


def is_temp_name(name: str) -> bool:
    """Whether ``name`` is one of kfeditor's temporary names."""
    return _TEMP_RE.fullmatch(name) is not None


def _lock(fd: int) -> bool:
    """Take an exclusive flock on ``fd`` without waiting; ``False`` if another
    open file holds it."""
    if fcntl is None:  # pragma: no cover
        return True
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        return True
    except BlockingIOError:
        return False
    except OSError:  # a file system without locks: the pid check decides alone
        return True


def _writer_alive(pid: int, start: str) -> bool:
    if pid == os.getpid():
        return start == _own_tag().split("-", 1)[1]
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except OSError:   # EPERM: it exists, someone else's
        pass
    if start == "0":
        return True
    now = _start_time(pid)
    return now is None or now == start    # a different start time: the pid was reused


def sweep_stale_temps(directory: str) -> list[str]:
    """Remove the temporary files and folders in ``directory`` whose writer
    is gone: its pid does not exist or now belongs to a process started at
    another time, and nobody holds the writer's lock.  Returns the names
    removed.  A live writer's temporary is never touched."""
    removed: list[str] = []
    try:
        entries = list(os.scandir(directory))
    except OSError:
        return removed
    for entry in entries:
        m = _TEMP_RE.fullmatch(entry.name)
        if not m or _writer_alive(int(m.group(1)), m.group(2)):
            continue
        path = os.path.join(directory, entry.name)
        try:
            fd = os.open(path, os.O_RDONLY | getattr(os, "O_NOFOLLOW", 0) | getattr(os, "O_CLOEXEC", 0))
        except OSError:
            continue
        try:
            if not _lock(fd):
                continue   # held: a writer we cannot see (another pid namespace, another host)
            st = os.fstat(fd)
            if stat.S_ISDIR(st.st_mode):
                shutil.rmtree(path, ignore_errors=True)
            else:
                with contextlib.suppress(FileNotFoundError):
                    os.unlink(path)
            removed.append(entry.name)
        finally:
            os.close(fd)
    return removed


def _fsync_dir(directory: str) -> None:
    with contextlib.suppress(OSError):
        dfd = os.open(directory, os.O_RDONLY)
        try:
            os.fsync(dfd)
        finally:
            os.close(dfd)


def _new_temp_file(directory: str) -> tuple[int, str]:
    """Create (O_EXCL, mode 0600) and lock a temporary file in ``directory``."""
    flags = os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_CLOEXEC", 0)
    for _ in range(100):
        path = os.path.join(directory, temp_name("tmp"))
        try:
            fd = os.open(path, flags, 0o600)
        except FileExistsError:
            continue
        _lock(fd)
        return fd, path
    raise FileExistsError(errno.EEXIST, "no free temporary name", directory)  # pragma: no cover


def _new_temp_folder(directory: str) -> tuple[int, str]:
    for _ in range(100):
        path = os.path.join(directory, temp_name("d"))
        try:
            os.mkdir(path, 0o700)
        except FileExistsError:
            continue
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_CLOEXEC", 0))
        _lock(fd)
        return fd, path
    raise FileExistsError(errno.EEXIST, "no free temporary name", directory)  # pragma: no cover


# ---------------------------------------------------------------------------
# targets

_STD_FDS = {"-": 1, "/dev/stdout": 1, "/dev/stderr": 2, "/dev/stdin": 0}
_FD_RE = re.compile(r"/(?:dev/fd|proc/self/fd)/([0-9]{1,6})")


def _fd_of(name: str) -> int | None:
    """The file descriptor a name stands for: ``-`` and ``/dev/stdout`` are 1,
    ``/dev/fd/N`` is N."""
    if name in _STD_FDS:
        return _STD_FDS[name]
    m = _FD_RE.fullmatch(name)
    return int(m.group(1)) if m else None


def names_a_folder(name: str) -> bool:
    """A trailing ``/`` (or ``/.``) names a folder, never a file."""
    seps = tuple(s for s in (os.sep, os.altsep) if s)
    return name.endswith(seps) or name.endswith(tuple(s + "." for s in seps)) or name in (".", "..")


@dataclass(frozen=True)
class Target:
    """Where an output goes.  ``path`` is the real path (symlinks resolved)
    for a file or folder, ``fd`` the descriptor for ``-`` / ``/dev/stdout``;
    ``in_place`` is true for targets written directly (descriptors, devices,
    FIFOs), ``exists`` whether the file or folder is there already."""

    name: str
    path: str | None
    fd: int | None = None
    in_place: bool = False
    exists: bool = False
    folder: bool = False


def _stat(name: str) -> os.stat_result | None:
    try:
        return os.stat(name)
    except FileNotFoundError:
        return None


def resolve(name: str | bytes | os.PathLike, folder: bool = False) -> Target:
    """The :class:`Target` for ``name`` (str, bytes or path-like).  Raises
    ``OSError`` (``IsADirectoryError`` for a folder or a name ending in ``/``
    given as a file, ``NotADirectoryError`` for a file given as a folder)
    naming ``name``; :func:`check_output` gives the same verdicts as
    one-line ``UsageError`` messages."""
    name = os.fsdecode(name)
    if not name:
        raise FileNotFoundError(errno.ENOENT, "empty file name", name)
    fd = None if folder else _fd_of(name)
    if fd is not None:
        st = os.fstat(fd)
        if stat.S_ISREG(st.st_mode) or not stat.S_ISDIR(st.st_mode):
            return Target(name, None, fd=fd, in_place=True, exists=True)
        raise IsADirectoryError(errno.EISDIR, "is a directory", name)
    if not folder and names_a_folder(name):
        raise IsADirectoryError(errno.EISDIR, "a name ending in '/' is a folder, not a file", name)
    st = _stat(name)
    real = os.path.realpath(name)
    if st is None:
        return Target(name, real, folder=folder)
    if stat.S_ISDIR(st.st_mode):
        if folder:
            return Target(name, real, exists=True, folder=True)
        raise IsADirectoryError(errno.EISDIR, "is a directory, not a file", name)
    if folder:
        raise NotADirectoryError(errno.ENOTDIR, "exists and is not a directory", name)
    if stat.S_ISREG(st.st_mode):
        return Target(name, real, exists=True)
    if stat.S_ISSOCK(st.st_mode):
        raise OSError(errno.ENXIO, "is a socket, not a file", name)
    return Target(name, real, in_place=True, exists=True)


def same_file(a: str, b: str) -> bool:
    """Whether ``a`` and ``b`` are one file (symlinks, hard links and
    ``/dev/stdout`` followed); two missing names compare by real path."""
    def ident(name):
        fd = _fd_of(name)
        try:
            st = os.fstat(fd) if fd is not None else os.stat(name)
            return (st.st_dev, st.st_ino)
        except OSError:
            return None
    ia, ib = ident(a), ident(b)
    if ia is not None and ib is not None:
        return ia == ib
    if ia is None and ib is None:
        return os.path.realpath(a) == os.path.realpath(b)
    return False


def _probe(name: str, directory: str) -> None:
    """Ask the file system itself whether a file can be created in
    ``directory`` (``os.access`` says yes to root in /proc or on a
    read-only mount)."""
    try:
        fd, tmp = _new_temp_file(directory)
        os.close(fd)
        os.unlink(tmp)
    except OSError as exc:
        raise UsageError(f"{name}: cannot write there: {exc.strerror or exc}") from None


def check_output(name: str | bytes | os.PathLike, inputs: Iterable = (), folder: bool = False,
                 what: str = "") -> Target:
    """Check before any work that ``name`` can be written, and return its
    :class:`Target`.  Refused with a one-line ``UsageError``: an empty name,
    a folder (or a name ending in ``/``) given as a file, a file given as a
    folder, a missing or non-folder parent, an unwritable folder or
    read-only file, and a target that is one of ``inputs`` (the same file
    through any symlink or hard link).  ``what`` prefixes messages (e.g.
    ``"--report "``)."""
    shown = f"{what}{os.fsdecode(name)}" if name is not None else what
    if name is None or os.fsdecode(name) == "":
        raise UsageError(f"{what or '-o/--output'}: must not be empty (give a file name)")
    name = os.fsdecode(name)
    try:
        target = resolve(name, folder=folder)
    except IsADirectoryError:
        if names_a_folder(name) and not os.path.isdir(name):
            raise UsageError(f"{shown}: ends in '/', which names a folder; give a file name") from None
        raise UsageError(f"{shown}: is a directory, not an output file") from None
    except NotADirectoryError as exc:
        if exc.filename == name and not names_a_folder(name) and os.path.exists(name):
            raise UsageError(f"{shown}: exists and is not a directory") from None
        raise UsageError(f"{shown}: cannot write: {_parent_problem(name)}") from None
    except OSError as exc:
        raise UsageError(f"{shown}: cannot write: {exc.strerror or exc}") from None
    for inp in inputs:
        if inp is not None and not target.folder and same_file(name, os.fsdecode(inp)):
            raise UsageError(f"{shown}: is the input scene {os.fsdecode(inp)}; "
                             "writing there would destroy it, choose another output file")
    if target.fd is not None:
        return target
    if target.in_place:
        if not os.access(target.path, os.W_OK):
            raise UsageError(f"{shown}: cannot write: permission denied")
        return target
    directory = target.path if (target.folder and target.exists) else os.path.dirname(target.path)
    if not os.path.isdir(directory):
        raise UsageError(f"{shown}: cannot write: {_parent_problem(name)}")
    if not os.access(directory, os.W_OK | os.X_OK):
        raise UsageError(f"{shown}: cannot write: directory {directory} is not writable")
    _probe(shown, directory)
    if target.exists and not target.folder and not os.access(target.path, os.W_OK):
        raise UsageError(f"{shown}: cannot write: the file is read-only")
    return target


def _parent_problem(name: str) -> str:
    parent = os.path.dirname(os.path.abspath(name.rstrip("/" + os.sep) or name))
    probe = parent
    while probe and not os.path.exists(probe):
        up = os.path.dirname(probe)
        if up == probe:
            break
        probe = up
    if os.path.exists(probe) and not os.path.isdir(probe):
        return f"{probe} is not a directory"
    return f"directory {parent} does not exist"


# ---------------------------------------------------------------------------
# writing


def _as_target(where, folder: bool = False) -> Target:
    return where if isinstance(where, Target) else resolve(where, folder=folder)


class _Unclosed(io.RawIOBase):
    """``sys.stdout`` (or its buffer) lent to a writer: flushed, never closed."""

    def __init__(self, stream):
        super().__init__()
        self._s = stream

    def writable(self) -> bool:
        return True

    def write(self, data):
        return self._s.write(data)

    def flush(self) -> None:
        self._s.flush()

    def close(self) -> None:
        with contextlib.suppress(Exception):
            self._s.flush()


def _silence_stdout() -> None:
    """After a broken pipe on stdout: point fd 1 at /dev/null so the
    interpreter's final flush does not complain."""
    with contextlib.suppress(Exception):
        if sys.stdout.fileno() == 1:
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, 1)
            os.close(devnull)


@contextlib.contextmanager
def _in_place(target: Target, binary: bool, encoding: str) -> Iterator[IO]:
    if target.fd == 1:   # through sys.stdout, so a replaced sys.stdout (tests, IDEs) gets it
        stream = sys.stdout.buffer if binary and hasattr(sys.stdout, "buffer") else sys.stdout
        f = _Unclosed(stream)
        try:
            yield f
            f.flush()
        except BrokenPipeError:
            _silence_stdout()
            raise
        return
    if target.fd is not None:
        raw = os.fdopen(os.dup(target.fd), "wb")
    else:
        raw = open(target.path, "wb")
    f = raw if binary else io.TextIOWrapper(raw, encoding=encoding, newline="\n")
    try:
        yield f
        f.flush()
        with contextlib.suppress(OSError):   # devices and pipes cannot fsync
            os.fsync(raw.fileno())
    except BaseException:
        with contextlib.suppress(Exception):  # a closed pipe: the flush in close fails again
            f.close()
        raise
    f.close()


@contextlib.contextmanager
def open_output(where: Target | str | bytes | os.PathLike, mode: str = "wb", encoding: str = "utf-8") -> Iterator[IO]:
    """Open an output for writing (``mode`` ``"wb"`` or ``"w"``).  ``where``
    is a name or a :class:`Target` from :func:`check_output`.  A regular
    file replaces the target only when the ``with`` block succeeds (see the
    module docstring); other targets are written in place.  Errors are
    ``OSError`` naming the user's file, never the temporary one."""
    if mode not in ("w", "wb"):
        raise ValueError(f"mode must be 'w' or 'wb', not {mode!r}")
    target = _as_target(where)
    binary = mode == "wb"
    if target.in_place:
        with _in_place(target, binary, encoding) as f:
            yield f
        return
    path = target.path
    directory = os.path.dirname(path) or "."
    sweep_stale_temps(directory)
    try:
        fd, tmp = _new_temp_file(directory)
    except OSError as exc:
        raise type(exc)(exc.errno, exc.strerror, target.name) from None
    raw = os.fdopen(fd, "wb", buffering=1 << 20)
    f = raw if binary else io.TextIOWrapper(raw, encoding=encoding, newline="\n")
    try:
        yield f
        f.flush()
        os.fsync(raw.fileno())
        try:
            mode_bits = stat.S_IMODE(os.stat(path).st_mode)
        except OSError:
            mode_bits = NEW_FILE_MODE
        os.fchmod(raw.fileno(), mode_bits)
        os.replace(tmp, path)        # still open, so the lock is held until it is in place
    except BaseException as exc:
        with contextlib.suppress(Exception):
            f.close()
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        if isinstance(exc, OSError) and exc.filename == tmp:
            raise type(exc)(exc.errno, exc.strerror, target.name) from None
        raise
    f.close()
    _fsync_dir(directory)


def write_output(where: Target | str | bytes | os.PathLike, data: str | bytes) -> int:
    """Write ``data`` (``str`` is UTF-8) to an output as :func:`open_output`
    does; returns the number of bytes."""
    if isinstance(data, str):
        data = data.encode("utf-8")
    with open_output(where, "wb") as f:
        f.write(data)
    return len(data)


@contextlib.contextmanager
def output_path(where: Target | str | bytes | os.PathLike) -> Iterator[str]:
    """For a program that writes by file name (ffmpeg): yields a temporary
    path in the target's folder, locked by this process, and renames it over
    the target when the block succeeds (fsynced, with the permissions
    :func:`open_output` gives).  Regular targets only."""
    target = _as_target(where)
    if target.in_place:
        raise OSError(errno.ESPIPE, "needs a regular file, not a device, pipe or standard output",
                      target.name)
    path = target.path
    directory = os.path.dirname(path) or "."
    sweep_stale_temps(directory)
    try:
        fd, tmp = _new_temp_file(directory)     # the fd holds the lock
    except OSError as exc:
        raise type(exc)(exc.errno, exc.strerror, target.name) from None
    try:
        yield tmp
        with open(tmp, "rb+") as f:
            os.fsync(f.fileno())
        try:
            mode_bits = stat.S_IMODE(os.stat(path).st_mode)
        except OSError:
            mode_bits = NEW_FILE_MODE
        os.chmod(tmp, mode_bits)
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise
    finally:
        os.close(fd)
    _fsync_dir(directory)


@contextlib.contextmanager
def output_folder(where: Target | str | bytes | os.PathLike, owned: Pattern[str] | None = None) -> Iterator[str]:
    """Fill a folder of outputs: yields a temporary folder to write into.

    When the block succeeds: a target that does not exist becomes that
    folder (one rename, mode as ``mkdir`` gives).  An existing folder gets
    every file moved in (replacing same-named ones); then files whose names
    match ``owned`` but were not written this time are removed (frames left
    from a longer earlier run); other files in it are kept.  The commit
    holds an flock on the parent folder, so two writers into the same new
    folder finish one after the other: the last one wins and the folder
    holds its whole output (``Directory not empty`` never happens).  On
    failure the temporary folder is removed and the target is untouched."""
    target = _as_target(where, folder=True)
    path = target.path
    existed = os.path.isdir(path)
    home = path if existed else (os.path.dirname(path) or ".")
    sweep_stale_temps(home)
    try:
        fd, tmp = _new_temp_folder(home)
    except OSError as exc:
        raise type(exc)(exc.errno, exc.strerror, target.name) from None
    try:
        yield tmp
        names = sorted(os.listdir(tmp))
        parent = os.path.dirname(path) or "."
        pfd = os.open(parent, os.O_RDONLY | getattr(os, "O_CLOEXEC", 0))
        try:
            if fcntl is not None:
                with contextlib.suppress(OSError):
                    fcntl.flock(pfd, fcntl.LOCK_EX)      # serialise commits into this folder
            if not os.path.isdir(path):
                os.chmod(tmp, NEW_FOLDER_MODE)
                try:
                    os.rename(tmp, path)
                except OSError as exc:
                    if exc.errno not in (errno.EEXIST, errno.ENOTEMPTY):
                        raise
                else:
                    _fsync_dir(parent)
                    return
            for name in names:
                os.replace(os.path.join(tmp, name), os.path.join(path, name))
            if owned is not None:
                keep = set(names)
                for old in os.listdir(path):
                    if old not in keep and owned.fullmatch(old):
                        with contextlib.suppress(FileNotFoundError):
                            os.unlink(os.path.join(path, old))
            _fsync_dir(path)
        finally:
            os.close(pfd)   # releases the commit lock
    finally:
        os.close(fd)
        if os.path.isdir(tmp):
            shutil.rmtree(tmp, ignore_errors=True)


def writer_error(name: str, exc: OSError) -> UsageError:
    """The one-line message for a failed write of ``name``."""
    return UsageError(f"{name}: cannot write: {exc.strerror or exc}")
