"""What an output name stands for, and the one up-front writability check.

:func:`resolve` turns a name into a :class:`Target`: a regular file or
folder (by its real path, symlinks followed), or a target written in place
(``-`` and ``/dev/stdout``, ``/dev/fd/N``, device nodes, FIFOs).
:func:`check_output` is the one up-front writability check: commands call
it before any work, so a bad ``-o`` is a one-line exit 2, and it refuses to
write onto an input file (``dump t.json -o t.json``), through symlinks and
hard links too (:func:`same_file`).  The writing itself is
:mod:`kfeditor.core.output.files`.
"""
from __future__ import annotations

import errno
import os
import re
import stat
from dataclasses import dataclass
from typing import Iterable

from kfeditor.core.errors import UsageError
from kfeditor.core.output.tempfiles import new_temp_file

_STD_FDS = {"-": 1, "/dev/stdout": 1, "/dev/stderr": 2, "/dev/stdin": 0}
_FD_RE = re.compile(r"/(?:dev/fd|proc/self/fd)/([0-9]{1,6})")


def _fd_of(name: str) -> int | None:
    """The file descriptor a name stands for: ``-`` and ``/dev/stdout`` are 1,
    ``/dev/fd/N`` is N."""
    if name in _STD_FDS:
        return _STD_FDS[name]
    m = _FD_RE.fullmatch(name)
    return int(m.group(1)) if m else None


def names_a_descriptor(name: str) -> bool:
    """``-``, ``/dev/stdout``, ``/dev/stderr``, ``/dev/stdin`` and
    ``/dev/fd/N``: a file descriptor, written in place whatever it is open on."""
    return _fd_of(name) is not None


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


def _shown_name(name) -> str:
    from kfeditor.core.jsonread import display_name  # one form for odd bytes: \xff
    return display_name(name)


def _is_input(output: str, scene: str) -> bool:
    """Whether writing ``output`` would write onto the input file ``scene``.
    The scene is a file name, always (``-`` is a file named ``-``, as
    ``check -`` reads it): one that does not exist is no input to destroy,
    and its read then says "no such file"."""
    try:
        st = os.stat(scene)
    except OSError:
        return False
    fd = _fd_of(output)
    try:
        out = os.fstat(fd) if fd is not None else os.stat(output)
    except OSError:
        return False
    return (out.st_dev, out.st_ino) == (st.st_dev, st.st_ino)


def _probe(name: str, directory: str) -> None:
    """Ask the file system itself whether a file can be created in
    ``directory`` (``os.access`` says yes to root in /proc or on a
    read-only mount)."""
    try:
        fd, tmp = new_temp_file(directory)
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
    shown = f"{what}{_shown_name(name)}" if name is not None else what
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
        bare = name.rstrip("/" + os.sep)
        if names_a_folder(name) and bare and os.path.exists(bare) and not os.path.isdir(bare):
            raise UsageError(f"{shown}: {_shown_name(bare)} is a file, not a folder "
                             "(a name ending in '/' names a folder)") from None
        raise UsageError(f"{shown}: cannot write: {_parent_problem(name)}") from None
    except OSError as exc:
        raise UsageError(f"{shown}: cannot write: {exc.strerror or exc}") from None
    for inp in inputs:
        if inp is not None and not target.folder and _is_input(name, os.fsdecode(inp)):
            raise UsageError(f"{shown}: is the input scene {_shown_name(inp)}; "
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
    if target.exists and not target.folder and is_read_only(target.path):
        raise UsageError(f"{shown}: cannot write: the file is read-only")
    return target


def is_read_only(path: str) -> bool:
    """Whether the existing file ``path`` is read-only: no write bit at all
    (``chmod a-w``, mode 444), which also holds for root, who may write
    anything, or not writable by this user.  Such a file is never replaced."""
    try:
        st = os.stat(path)
    except OSError:
        return False
    return (st.st_mode & 0o222) == 0 or not os.access(path, os.W_OK)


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

