"""Every file kfeditor writes goes through here (scene save, ``dump -o``,
``render``, ``export``, the editor's recovery and recent-files lists).

* **Atomic.**  A regular output is written to a short temporary name in the
  target's own folder (``.kf-<pid>-<start>-<random>.tmp``), flushed,
  fsynced and renamed over the target; the folder is fsynced after the
  rename.  Readers see the old file or the whole new one.  On any failure
  the temporary file is removed and the target is left as it was.
* **Permissions** are those of the file being replaced, or what a plain new
  file gets (``0o666`` less the umask, read once at import).  A read-only
  existing file (no write bit, mode 444; also for root) is refused, never
  replaced.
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

This module does the writing (:func:`open_output`, :func:`write_output`,
:func:`output_path`, :func:`output_folder`) and the permissions.  The jobs
around it live in their own modules, and their names are re-exported here
so that one import gives the whole output API:
:mod:`kfeditor.core.output.targets` (what a name stands for, :func:`check_output`,
the one up-front writability check that refuses to write onto an input
file), :mod:`kfeditor.core.output.tempfiles` (temporary names, writer liveness,
clean-up of stale temporaries) and :mod:`kfeditor.core.output.size`
(:func:`parse_size`, the one ``--size WxH`` parser).
"""
from __future__ import annotations

import contextlib
import errno
import io
import os
import shutil
import stat
import sys
from typing import IO, Iterator, Pattern

from kfeditor.core.errors import UsageError
from kfeditor.core.output.targets import Target, is_read_only, resolve
from kfeditor.core.output.tempfiles import new_temp_file, new_temp_folder, sweep_stale_temps

try:  # POSIX: commits into one folder are serialised by an flock on its parent
    import fcntl
except ImportError:  # pragma: no cover
    fcntl = None  # type: ignore[assignment]

# ---------------------------------------------------------------------------
# permissions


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


def _fsync_dir(directory: str) -> None:
    with contextlib.suppress(OSError):
        dfd = os.open(directory, os.O_RDONLY)
        try:
            os.fsync(dfd)
        finally:
            os.close(dfd)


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


def _refuse_read_only(target: Target) -> None:
    """A read-only existing file (mode 444, also for root) is never
    replaced: ``PermissionError`` naming it (docs/cli.md, "Output files")."""
    if target.path is not None and is_read_only(target.path):
        raise PermissionError(errno.EACCES, "the file is read-only", target.name)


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
    _refuse_read_only(target)
    directory = os.path.dirname(path) or "."
    sweep_stale_temps(directory)
    try:
        fd, tmp = new_temp_file(directory)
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
    _refuse_read_only(target)
    directory = os.path.dirname(path) or "."
    sweep_stale_temps(directory)
    try:
        fd, tmp = new_temp_file(directory)     # the fd holds the lock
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
        fd, tmp = new_temp_folder(home)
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
            _check_names_free(path, names, target.name)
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


def output_name(name: str | bytes | os.PathLike | None) -> str:
    """``name`` as messages show it: ``standard output`` for ``None``
    (the default), ``-`` and ``/dev/stdout``; other names as
    :func:`kfeditor.core.jsonread.display_name` shows file names."""
    if name is None or name in ("-", "/dev/stdout", b"-", b"/dev/stdout"):
        return "standard output"
    from kfeditor.core.jsonread import display_name
    return display_name(name)


def _check_names_free(folder: str, names: list[str], shown: str) -> None:
    """Before the first file moves into an existing folder: every name must
    be free or a file that may be replaced (a folder in the way would fail
    half-way, with some frames already replaced)."""
    for name in names:
        dst = os.path.join(folder, name)
        if os.path.isdir(dst) and not os.path.islink(dst):
            raise IsADirectoryError(errno.EISDIR, f"{name} there is a folder, not a file", shown)


def writer_error(name: str | None, exc: OSError) -> UsageError:
    """The one-line message for a failed write of ``name`` (``None``, ``-``
    and ``/dev/stdout`` are standard output)."""
    if output_name(name) == "standard output":
        _silence_stdout()             # the interpreter's last flush would fail again
    return UsageError(f"{output_name(name)}: cannot write: {exc.strerror or exc}")
