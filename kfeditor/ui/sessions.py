"""File sessions: New, Open, Save, Save As, the unsaved-changes question,
the recovery file and leaving the editor.

No imgui here: the session decides *what* happens and keeps the questions
it needs answered (``question``, ``error_text``, ``recovery_offer``) as
plain state; the pop-ups (``kfeditor.ui.popups``) show them and call back
with the answer.  Choosing a file is a callable handed in (the editor's
file dialog; a test passes one that answers at once), so every rule here
runs without a window.
"""
from __future__ import annotations

import os
import sys
from typing import Callable

from kfeditor.core.errors import SceneError
from kfeditor.core.scene.look import image_problems
from kfeditor.core.scene.model import Scene, load_scene
from kfeditor.ui.document import Document, RecentFiles, RecoveryOffer, RecoveryStore

NEW_SCENE = {"format": "kfeditor-scene", "version": 2}

Action = Callable[[], object]
ChooseFile = Callable[[str, Callable[[str], None], "str | None"], None]
"""``choose(mode, then, start)``: ask for a file (``mode`` "open" or
"save"), starting at ``start``, and call ``then(path)`` once chosen."""


class FileSession:
    """What happens to the document's files.

    ``choose_file`` asks for a file name; ``on_replace()`` runs after a
    different scene became the document (New, Open, Restore); ``note(text)``
    reports a finished operation (the status line)."""

    def __init__(self, doc: Document, recovery: RecoveryStore, recent: RecentFiles, *,
                 choose_file: ChooseFile, on_replace: Callable[[], None] = lambda: None,
                 note: Callable[[str], None] = lambda text: None,
                 on_error: Callable[[str], None] = lambda text: None, offer_recovery: bool = True):
        self.doc = doc
        self.recovery = recovery
        self.recent = recent
        self.choose_file = choose_file
        self.on_replace = on_replace
        self.note_fn = note
        self.error_fn = on_error
        self.messages: list[str] = []      # every note and error, in order (for tests)
        self.question: tuple[str, Action] | None = None   # (what, action) waiting for Save / Discard / Cancel
        self.error_text = ""               # why the last file operation failed (the error pop-up)
        # unsaved work of editors that are gone, newest first; the first is offered
        self.recovery_offers: list[RecoveryOffer] = []
        self.allow_exit = False            # the user chose to leave (saved or discarded)
        if offer_recovery:
            self.recovery_offers = self.recovery.offers()

    @property
    def recovery_offer(self) -> RecoveryOffer | None:
        """The recovery file offered now (Restore / Discard), or None."""
        return self.recovery_offers[0] if self.recovery_offers else None

    # -- the unsaved-changes question ---------------------------------------------
    def ask_unsaved(self, what: str, action: Action) -> None:
        """Run ``action`` now, or after the answer to "save the unsaved changes
        before you <what>?" (``answer``)."""
        if self.doc.dirty:
            self.question = (what, action)
        else:
            action()

    def answer(self, choice: str) -> None:
        """``"save"`` (then the action, once saved), ``"discard"`` (the action
        now, and this session's recovery copy goes) or ``"cancel"``."""
        pending, self.question = self.question, None
        if pending is None or choice == "cancel":
            return
        if choice == "save":
            self.save(then=pending[1])
        elif choice == "discard":
            self.recovery.clear()
            pending[1]()
        else:
            raise ValueError(f"unknown answer {choice!r}")

    # -- New / Open ------------------------------------------------------------------
    def new(self) -> None:
        self.ask_unsaved("start a new scene", self._new_now)

    def _new_now(self) -> None:
        self.replace(Scene.from_dict(dict(NEW_SCENE)), None)
        self.note("new scene")

    def open_dialog(self) -> None:
        start = os.path.dirname(self.doc.filename) if self.doc.filename else None
        self.ask_unsaved("open another scene", lambda: self.choose_file("open", self.open_file, start))

    def request_open(self, filename: str) -> None:
        """Open after asking about unsaved changes (drag and drop, Recent)."""
        self.ask_unsaved(f"open {os.path.basename(filename)}", lambda: self.open_file(filename))

    def open_file(self, filename: str) -> bool:
        """Load ``filename``; on a bad file say why and keep the current scene."""
        try:
            scene = load_scene(filename)
        except SceneError as exc:
            self.fail(str(exc))
            return False
        except Exception as exc:  # noqa: BLE001 - anything else unreadable
            self.fail(f"{filename}: {type(exc).__name__}: {exc}")
            return False
        self.replace(scene, os.path.abspath(filename))
        self.recent.add(filename)
        missing = image_problems(scene, filename)       # headers only: drawn as crossed boxes
        self.note(f"opened {filename}" + "".join(f"; {p.location}: {p.message} (drawn as a crossed box)"
                                                 for p in missing))
        return True

    def replace(self, scene: Scene, filename: str | None, dirty: bool = False) -> None:
        self.doc.replace(scene, filename, dirty=dirty)
        self.on_replace()

    # -- Save ----------------------------------------------------------------------
    def save(self, then: Action | None = None) -> None:
        if self.doc.filename:
            if self.save_to(self.doc.filename) and then:
                then()
        else:
            self.save_as(then)

    def save_as(self, then: Action | None = None) -> None:
        start = self.doc.filename or os.path.join(os.getcwd(), "scene.json")

        def chosen(path: str) -> None:
            if self.save_to(path) and then:
                then()
        self.choose_file("save", chosen, start)

    def save_to(self, filename: str) -> bool:
        try:
            self.doc.save(filename)
        except Exception as exc:  # noqa: BLE001 - disk full, permissions, a read-only file...
            reason = exc.strerror if isinstance(exc, OSError) and exc.strerror else exc
            self.fail(f"could not save {filename}: {reason}")
            return False
        self.recent.add(filename)
        self.recovery.clear()
        if self.doc.read_version < 2:
            self.doc.read_version = 2
            self.note(f"saved {filename} as scene version 2: kfeditor 0.1 and other version 1 readers "
                      f"cannot open it any more")
        else:
            self.note(f"saved {filename}")
        return True

    # -- reports -------------------------------------------------------------------
    def note(self, text: str) -> None:
        self.messages.append(text)
        self.note_fn(text)

    def fail(self, text: str) -> None:
        self.error_text = text
        self.messages.append("error: " + text)
        self.error_fn(text)

    # -- the recovery file ----------------------------------------------------------
    def restore_recovery(self) -> None:
        """Take the offered unsaved work of an editor that is gone (still
        unsaved): it becomes this editor's, in this editor's recovery file at
        once, and the old file goes.  The other offers are dropped (they
        stay on disk for the next editor)."""
        offer = self.recovery_offer
        if offer is None:
            return
        self.recovery_offers = []
        self.replace(offer.scene, offer.source, dirty=True)
        self.doc.relative_on_save = True      # its image paths were made absolute
        self.write_recovery()
        if self.recovery.exists():
            self.recovery.remove(offer.file)
        self.note(f"restored unsaved work of {offer.source or 'an untitled scene'} from {offer.file.name}")

    def discard_recovery(self) -> None:
        """Delete the offered recovery file; the next one (if any) is offered."""
        offer = self.recovery_offer
        if offer is not None:
            self.recovery.remove(offer.file)
            self.recovery_offers = self.recovery_offers[1:]

    def write_recovery(self) -> None:
        try:
            self.recovery.write(self.doc.scene, self.doc.filename, self.doc.image_base)
            self.doc.mark_recovery_written()
        except Exception as exc:  # noqa: BLE001
            print(f"kfeditor: could not write the recovery file: {exc}", file=sys.stderr)
            self.error_fn(f"could not write the recovery file: {exc}")

    def tick(self, now: float | None = None) -> None:
        """Once a frame: write the recovery copy when it is due; drop it when
        the document is back at its saved state (undo, save)."""
        doc = self.doc
        if doc.recovery_due(now):
            self.write_recovery()
        elif not doc.dirty and doc.recovery_written_for is not None:
            self.recovery.clear()
            doc.recovery_written_for = None

    # -- leaving -------------------------------------------------------------------
    def may_exit(self) -> bool:
        """The window's close button: leave at once, or hold back and ask."""
        return self.allow_exit or not self.doc.dirty

    def exit_now(self) -> None:
        """The user chose to leave without (more) saving: this session's
        recovery copy goes (those of editors that are gone, still waiting for
        their Restore / Discard answer, stay)."""
        self.allow_exit = True
        self.recovery.clear()

    def before_exit(self) -> None:
        """The window is closing, however it was asked to."""
        if self.doc.dirty and not self.allow_exit:
            self.write_recovery()        # a forced exit still leaves the work behind
        elif not self.doc.dirty:
            self.recovery.clear()        # e.g. undone back to the saved state, then closed
        self.recovery.close()            # this editor is gone: its file is offered to the next
