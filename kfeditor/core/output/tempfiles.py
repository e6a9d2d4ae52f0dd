"""kfeditor's temporary names, the liveness of their writers, and the
clean-up of those left by a crash.

A temporary file or folder is named ``.kf-<pid>-<start>-<8 hex>.tmp`` (or
``.d``): the writer's pid and process start time, at most 42 characters
whatever the target's name.  The writer holds an ``flock`` on it while it
writes.  :func:`sweep_stale_temps` removes temporaries whose writer is gone
(no such pid, or a pid reused by a younger process, and no lock held) and
never one of a live writer; :mod:`kfeditor.core.output.files` runs it before every
write into a folder.
"""
from __future__ import annotations

import contextlib
import errno
import os
import re
import secrets
import shutil
import stat

try:  # POSIX; elsewhere liveness falls back to the pid alone
    import fcntl
except ImportError:  # pragma: no cover
    fcntl = None  # type: ignore[assignment]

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


def process_tag() -> str:
    """``<pid>-<start>`` of this process (start: clock ticks since boot, base
    36; ``0`` where unknown), as in the temporary names."""
    return _own_tag()


def tag_alive(tag: str) -> bool:
    """Whether the process a :func:`process_tag` names still runs (its pid
    exists and was started at that time); a malformed tag is not alive."""
    pid, _, start = tag.partition("-")
    if not (pid.isdigit() and start):
        return False
    return _writer_alive(int(pid), start)


def try_lock(fd: int) -> bool:
    """An exclusive ``flock`` on ``fd`` without waiting: ``False`` where
    another open file (of this process too) holds it; ``True`` where locks
    are not supported."""
    return _lock(fd)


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


def new_temp_file(directory: str) -> tuple[int, str]:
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


def new_temp_folder(directory: str) -> tuple[int, str]:
    """Create (mode 0700) and lock a temporary folder in ``directory``; the
    returned descriptor holds the lock."""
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

