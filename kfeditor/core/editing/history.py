"""Undo / redo as a list of whole-state snapshots.

Pure Python: the history never looks inside a state.  The editor hands it an
immutable snapshot (``kfeditor.core.scene.model.SceneState``) after every
completed gesture, and gets one back on undo / redo to restore.

Snapshot-based rather than command-based because every core edit is already
"validate, then replace the arrays": a snapshot costs one copy of the point
arrays (160 KB for 10,000 keyframes) and can never drift out of sync with the
edits the way inverse commands can.  The history is unbounded in count.

Each entry carries an ``id`` that is unique for the life of the history, so
"is the document unchanged since it was saved?" is ``history.current_id ==
saved_id``; undoing back to the saved state makes the document clean again.
"""
from __future__ import annotations

from dataclasses import dataclass
from itertools import count
from typing import Any, Generic, TypeVar

T = TypeVar("T")


@dataclass(frozen=True)
class Entry(Generic[T]):
    state: T
    label: str
    id: int


class History(Generic[T]):
    """States ``entries[0..position]`` are the past and present; entries
    after ``position`` are the redo tail, dropped by the next ``commit``."""

    def __init__(self, state: T, label: str = "open"):
        self._ids = count()
        self._entries: list[Entry[T]] = []
        self._position = -1
        self.reset(state, label)

    # -- queries -------------------------------------------------------------
    @property
    def current(self) -> T:
        return self._entries[self._position].state

    @property
    def current_id(self) -> int:
        return self._entries[self._position].id

    @property
    def can_undo(self) -> bool:
        return self._position > 0

    @property
    def can_redo(self) -> bool:
        return self._position < len(self._entries) - 1

    @property
    def undo_label(self) -> str:
        """Label of the step that ``undo`` would revert ("" when none)."""
        return self._entries[self._position].label if self.can_undo else ""

    @property
    def redo_label(self) -> str:
        return self._entries[self._position + 1].label if self.can_redo else ""

    @property
    def position(self) -> int:
        return self._position

    def __len__(self) -> int:
        return len(self._entries)

    def labels(self) -> list[str]:
        return [e.label for e in self._entries]

    # -- changes -------------------------------------------------------------
    def reset(self, state: T, label: str = "open") -> None:
        """Forget everything: ``state`` becomes the only entry (New / Open)."""
        self._entries = [Entry(state, label, next(self._ids))]
        self._position = 0

    def commit(self, state: T, label: str = "edit") -> int:
        """Record ``state`` as the result of one completed gesture; drops the
        redo tail.  Returns the new entry's id."""
        del self._entries[self._position + 1:]
        self._entries.append(Entry(state, label, next(self._ids)))
        self._position += 1
        return self._entries[-1].id

    def undo(self) -> Any:
        """Step back; returns the state to restore, or ``None`` at the start."""
        if not self.can_undo:
            return None
        self._position -= 1
        return self.current

    def redo(self) -> Any:
        """Step forward; returns the state to restore, or ``None`` at the end."""
        if not self.can_redo:
            return None
        self._position += 1
        return self.current
