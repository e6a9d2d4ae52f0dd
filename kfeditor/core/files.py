"""Checks on output places shared by every command that writes files."""
from __future__ import annotations

import os
import tempfile

from kfeditor.core.errors import UsageError


def require_writable_dir(name: str, directory: str) -> None:
    """Raise ``UsageError`` naming ``name`` unless a file can really be
    created in ``directory``.  A probe file is created and removed: the
    file system is asked itself, because ``os.access`` says yes to root
    even in /proc or on a read-only mount."""
    try:
        fd, probe = tempfile.mkstemp(prefix=".kfeditor-probe.", dir=directory)
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise UsageError(f"{name}: cannot write there: {exc.strerror or exc}") from None
