"""Data files kfeditor reads at run time (the teapot model, the scene schema).

They ship inside the package, so a regular (non-editable) install carries
them, and are read through ``importlib.resources``, never by a path relative
to the source tree.  A file that is missing or unreadable is a broken
installation, not bad user input: :class:`DataFileError` (an internal error,
exit 1) names it.
"""
from __future__ import annotations

from importlib import resources


class DataFileError(RuntimeError):
    """A data file shipped with kfeditor is missing or unreadable."""


def _root():
    """This folder, as an ``importlib.resources`` traversable (tests replace it)."""
    return resources.files(__name__)


def read_text(name: str) -> str:
    """The UTF-8 text of the data file ``name`` (relative to this folder).

    Raises :class:`DataFileError` naming the file when it cannot be read.
    """
    try:
        return _root().joinpath(name).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        reason = getattr(exc, "strerror", None) or str(exc)
        raise DataFileError(f"data file kfeditor/data/{name} cannot be read ({reason}); "
                            f"the installation is incomplete: reinstall kfeditor") from None
