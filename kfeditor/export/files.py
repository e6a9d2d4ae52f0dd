"""Writing output files completely or not at all."""
from __future__ import annotations

import os
import tempfile

from kfeditor.core.files import require_writable_dir
from kfeditor.core.errors import UsageError


def check_writable(filename: str) -> str:
    """Refuse early (``UsageError``) an output path that cannot be written:
    a directory, a missing parent directory, a read-only directory.
    Returns the absolute path."""
    path = os.path.abspath(filename)
    if os.path.isdir(path):
        raise UsageError(f"{filename}: is a directory, not an output file")
    parent = os.path.dirname(path)
    if not os.path.isdir(parent):
        why = "is not a directory" if os.path.exists(parent) else "does not exist"
        raise UsageError(f"{filename}: cannot write: {parent} {why}")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise UsageError(f"{filename}: cannot write: directory {parent} is not writable")
    require_writable_dir(filename, parent)
    if os.path.exists(path) and not os.access(path, os.W_OK):
        raise UsageError(f"{filename}: cannot write: file is read-only")
    return path


def write_atomic(filename: str, data: str | bytes) -> int:
    """Write ``data`` to ``filename`` through a temporary file in the same
    directory (flushed and fsynced) renamed over the target with
    ``os.replace``: readers see the old file or the whole new one, never a
    truncated one.  On failure the temporary file is removed and
    ``UsageError`` names the file.  Returns the number of bytes written."""
    path = check_writable(filename)
    if isinstance(data, str):
        data = data.encode("utf-8")
    parent, base = os.path.split(path)
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{base}.", suffix=".tmp", dir=parent)
    except OSError as exc:
        raise UsageError(f"{filename}: cannot write: {exc.strerror or exc}") from None
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        if os.path.exists(path):  # keep the permissions of a file we replace
            try:
                os.chmod(tmp, os.stat(path).st_mode & 0o7777)
            except OSError:
                pass
        else:
            umask = os.umask(0)
            os.umask(umask)
            os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, path)
    except BaseException as exc:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        if isinstance(exc, OSError):
            raise UsageError(f"{filename}: cannot write: {exc.strerror or exc}") from None
        raise
    return len(data)
