"""The open document: a scene, where it lives on disk, its undo history,
whether it has unsaved changes, and the recovery file.

No imgui here, so the rules (what counts as dirty, when the recovery file
is due) are testable without a window.
"""
from __future__ import annotations

import contextlib
import json
import os
import re
import secrets
import time
from dataclasses import dataclass
from pathlib import Path as FsPath

import platformdirs

from kfeditor.core.editing.history import History
from kfeditor.core.output import open_output, tempfiles
from kfeditor.core.scene.look import images_absolute, images_for_save, scene_folder
from kfeditor.core.scene.model import Scene, SceneObject, SceneState

RECOVERY_DELAY_S = 3.0
"""Seconds of unsaved changes after which the recovery file is written."""
MAX_RECENT = 10


def fingerprint(scene: Scene) -> tuple:
    """Changes whenever anything editable changes (cheap: no array work):
    the scene's revision covers its curves and every declared field."""
    return (id(scene), scene.revision)


def user_data_dir() -> FsPath:
    """``$KFEDITOR_DATA_DIR``, else the platform's user data folder for
    kfeditor (platformdirs: ``$XDG_DATA_HOME/kfeditor`` or
    ``~/.local/share/kfeditor`` on Linux, ``~/Library/Application
    Support/kfeditor`` on macOS, ``%LOCALAPPDATA%\\kfeditor`` on Windows)."""
    explicit = os.environ.get("KFEDITOR_DATA_DIR")
    if explicit:
        return FsPath(explicit)
    return FsPath(platformdirs.user_data_dir("kfeditor", appauthor=False))


def _atomic_write_json(path: FsPath, data) -> None:
    """Write ``data`` as JSON through ``kfeditor.core.output.files`` (atomic,
    fsynced, the usual permissions; a crashed writer's temporary file is
    removed by the next write)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    with open_output(path, "w") as f:
        json.dump(data, f, indent=1)


@dataclass(frozen=True)
class RecoveryOffer:
    """Unsaved work an editor that is gone left behind: the scene, the file
    it was opened from or saved to (None: untitled), when it was written
    (``time.time()``) and the recovery file holding it."""

    scene: Scene
    source: str | None
    written_at: float
    file: FsPath


_RECOVERY_RE = re.compile(r"recovery-([0-9]{1,10}-[0-9a-z]{1,14})-[0-9a-f]{8}\.json")
LEGACY_RECOVERY = "recovery.json"      # the one shared file of kfeditor before 1.2


class RecoveryStore:
    """One editor's recovery file in the user data folder:
    ``recovery-<pid>-<start>-<8 hex>.json``, the last unsaved scene and the
    file it came from.

    Each editor writes only its own file, and holds an ``flock`` on its
    ``.lock`` companion from its first write until it closes (an editor
    killed with ``kill -9`` loses it with the process).  :meth:`offers`
    lists the files of editors that are gone: nobody holds their lock, and
    the pid and start time in the name (the liveness check of
    :mod:`kfeditor.core.output.tempfiles`) name no running process, or name this
    one (a store of this process that was closed).  A live editor's work is
    never offered, nor deleted by another editor."""

    def __init__(self, folder: FsPath | None = None):
        self.folder = FsPath(folder) if folder else user_data_dir()
        self.tag = f"{tempfiles.process_tag()}-{secrets.token_hex(4)}"
        self.file = self.folder / f"recovery-{self.tag}.json"
        self._lock = None                  # the open .lock file while this editor runs

    @staticmethod
    def lock_of(file: FsPath) -> FsPath:
        return file.with_suffix(".lock")

    def _hold(self) -> None:
        if self._lock is None:
            self.folder.mkdir(parents=True, exist_ok=True)
            self._lock = open(self.lock_of(self.file), "a")   # noqa: SIM115 - held until close()
            tempfiles.try_lock(self._lock.fileno())

    def close(self) -> None:
        """Let go of the lock (the editor is leaving): the file, if any, is
        then offered to the next editor."""
        if self._lock is not None:
            self._lock.close()
            self._lock = None
            if not self.file.exists():
                with contextlib.suppress(FileNotFoundError):
                    self.lock_of(self.file).unlink()

    def write(self, scene: Scene, source: str | None, image_base: str | None = None) -> None:
        """The scene (its image paths made absolute against ``image_base``,
        so the copy stays right wherever it is restored) and its source file,
        in this editor's own recovery file (held while it runs)."""
        self._hold()
        scene = images_absolute(scene, image_base)
        _atomic_write_json(self.file, {"format": "kfeditor-recovery", "version": 1, "source": source,
                                       "written_at": time.time(), "pid_start": self.tag.rsplit("-", 1)[0],
                                       "scene": scene.to_dict()})

    def read(self) -> tuple[Scene, str | None, float] | None:
        """The newest offer as ``(scene, source, written_at)``, or None."""
        offers = self.offers()
        return (offers[0].scene, offers[0].source, offers[0].written_at) if offers else None

    def offers(self) -> list[RecoveryOffer]:
        """The usable recovery files of editors that are gone, newest first
        (the old shared ``recovery.json`` too)."""
        out = []
        try:
            names = sorted(os.listdir(self.folder))
        except OSError:
            return out
        for name in names:
            m = _RECOVERY_RE.fullmatch(name)
            path = self.folder / name
            if path == self.file or not (m or name == LEGACY_RECOVERY):
                continue
            if m and not self._gone(path, m.group(1)):
                continue
            offer = _read_offer(path)
            if offer is not None:
                out.append(offer)
        out.sort(key=lambda o: -o.written_at)
        return out

    def _gone(self, path: FsPath, tag: str) -> bool:
        """Nobody holds the file's lock, and its process is gone (or is this
        one, whose lock then tells)."""
        try:
            fd = os.open(self.lock_of(path), os.O_RDONLY | getattr(os, "O_CLOEXEC", 0))
        except FileNotFoundError:
            held = False
        except OSError:
            return False
        else:
            try:
                held = not tempfiles.try_lock(fd)
            finally:
                os.close(fd)          # lets go of a lock just taken
        return not held and (tag == tempfiles.process_tag() or not tempfiles.tag_alive(tag))

    def remove(self, file: FsPath) -> None:
        """Delete an offered recovery file (Restore or Discard) and its lock."""
        for f in (file, self.lock_of(file)):
            with contextlib.suppress(FileNotFoundError):
                f.unlink()

    def exists(self) -> bool:
        return self.file.exists()

    def clear(self) -> None:
        """Delete this editor's own recovery file (its work is saved or
        discarded), and its lock: the next write takes a new one."""
        with contextlib.suppress(FileNotFoundError):
            self.file.unlink()
        self.close()


def _read_offer(path: FsPath) -> RecoveryOffer | None:
    try:
        with open(path, encoding="utf-8") as f:
            data = json.load(f)
        scene = Scene.from_dict(data["scene"], source=str(path))
        source = data.get("source")
        return RecoveryOffer(scene, str(source) if source is not None else None,
                             float(data.get("written_at", 0.0)), path)
    except (OSError, ValueError, KeyError, TypeError, AttributeError):
        return None


class RecentFiles:
    """Most recently opened / saved scene files, newest first."""

    def __init__(self, folder: FsPath | None = None):
        self.file = (FsPath(folder) if folder else user_data_dir()) / "recent.json"
        try:
            with open(self.file, encoding="utf-8") as f:
                self.items = [str(x) for x in json.load(f)][:MAX_RECENT]
        except (OSError, ValueError, TypeError):
            self.items = []

    def add(self, filename: str) -> None:
        filename = os.path.abspath(filename)
        self.items = [filename] + [x for x in self.items if x != filename]
        del self.items[MAX_RECENT:]
        try:
            _atomic_write_json(self.file, self.items)
        except OSError:
            pass  # a read-only home must not break saving the scene itself


def file_objects(scene: Scene) -> dict:
    """``{NFC name: ObjectState}`` of every object of ``scene`` (as its file holds them)."""
    return {o.key: o.snapshot() for o in scene.objects}


class Document:
    """The scene being edited plus its file name and undo history.

    Every change to the scene goes through ``EditorApp.edit``, which applies
    it and calls :meth:`commit` to record the undo step (at the end of a
    gesture for a drag).  ``dirty`` compares the history position with the one
    that was last saved, so undoing back to the saved state is clean.
    """

    def __init__(self, scene: Scene, filename: str | None = None):
        self.scene = scene
        self._placeholder: SceneObject | None = None
        self._active_obj: SceneObject | None = None   # the object being edited (``active``)
        self._active_index = 0                        # where it was: who takes over when it goes
        self.read_version = scene.read_version    # 1: the first save says older kfeditors cannot read it
        self.filename = filename
        self.image_base = scene_folder(filename)     # the folder relative image paths are relative to
        self.relative_on_save = False                # absolute image paths (recovery) made relative on save
        self.history: History[SceneState] = History(scene.snapshot(), "open")
        self.saved_id: int | None = self.history.current_id
        # the scene as its file holds it (opened or last saved; None: no file): what Reset returns to
        self.saved_state: SceneState | None = self.history.current if filename else None
        self._committed = fingerprint(scene)
        self.last_change_time: float | None = None   # monotonic time of the latest unsaved change
        self.recovery_written_for: int | None = None  # history id the recovery file holds
        self.generation = 0                           # bumps when a different scene object is loaded
        # each object as the file last saved (or opened) holds it, by name: what Reset goes back to
        self.saved_objects = file_objects(scene) if filename else {}

    # -- the object being edited -------------------------------------------------
    @property
    def active(self) -> SceneObject:
        """The object the editor works on (``set_active``; the first one at
        the start) or, in a scene of none, an empty object named "object"
        that is not part of the scene until an edit changes it (:meth:`adopt`).

        The active object is kept by instance, so it stays active when the
        list is reordered and across undo / redo (a restore keeps object
        instances); when it leaves the scene (deleted, or an undo removes
        it) the object now at its last index, or the last one, takes over."""
        obj = self._active_obj
        if obj is not None and obj.timeline is self.scene and obj is not self._placeholder:
            return obj
        objs = self.scene.objects
        if objs:
            k = min(max(self._active_index, 0), len(objs) - 1)
            self._active_obj, self._active_index = objs[k], k
            return objs[k]
        ph = self._placeholder
        if ph is None or ph.timeline is not self.scene:
            ph = self._placeholder = SceneObject("object")
            ph.timeline = self.scene            # reads the scene's frames, fps and loop
        return ph

    @property
    def active_index(self) -> int | None:
        """Index of the active object in the scene (None: the placeholder of an empty scene)."""
        obj = self.active
        return None if obj is self._placeholder else self.scene.index_of(obj)

    def set_active(self, index: int) -> SceneObject:
        """Make object ``index`` (clamped to the list) the active one."""
        objs = self.scene.objects
        if objs:
            k = min(max(int(index), 0), len(objs) - 1)
            self._active_obj, self._active_index = objs[k], k
        return self.active

    def remember_active(self) -> None:
        """Note where the active object is now (before an edit of the list:
        if it goes, the object that comes to its place takes over)."""
        k = self.active_index
        if k is not None:
            self._active_index = k

    def cycle_active(self, step: int = 1) -> SceneObject:
        """Tab / Shift+Tab: the next (``step`` 1) or previous (-1) object, round the list."""
        n = len(self.scene.objects)
        k = self.active_index
        if n and k is not None:
            self.set_active((k + step) % n)
        return self.active

    def adopt(self, obj: SceneObject) -> None:
        """After an edit: the placeholder becomes the scene's first object."""
        if obj is self._placeholder and not self.scene.objects:
            self._placeholder = None
            self.scene.add_object(obj)
            self._active_obj, self._active_index = obj, 0

    # -- state ---------------------------------------------------------------
    @property
    def uncommitted(self) -> bool:
        return fingerprint(self.scene) != self._committed

    @property
    def dirty(self) -> bool:
        return self.uncommitted or self.history.current_id != self.saved_id

    @property
    def display_name(self) -> str:
        return os.path.basename(self.filename) if self.filename else "untitled"

    # -- history -------------------------------------------------------------
    def commit(self, label: str = "edit") -> bool:
        """Record the scene as one undo step if it changed since the last one."""
        if not self.uncommitted:
            return False
        self.history.commit(self.scene.snapshot(), label)
        self._committed = fingerprint(self.scene)
        self._touch()
        return True

    def undo(self) -> bool:
        self.commit("edit")          # a half-finished gesture becomes a step, then goes away
        state = self.history.undo()
        if state is None:
            return False
        self._restore(state)
        return True

    def redo(self) -> bool:
        if self.uncommitted:         # new edits since the last step: there is nothing to redo
            self.commit("edit")
            return False
        state = self.history.redo()
        if state is None:
            return False
        self._restore(state)
        return True

    def _restore(self, state: SceneState) -> None:
        self.scene.restore(state)
        self._committed = fingerprint(self.scene)
        self._touch()

    def _touch(self) -> None:
        self.last_change_time = time.monotonic() if self.dirty else None

    # -- files ---------------------------------------------------------------
    def replace(self, scene: Scene, filename: str | None, dirty: bool = False) -> None:
        """Start over on another scene (New, Open, recovery)."""
        self.scene = scene
        self._placeholder = None
        self._active_obj, self._active_index = None, 0
        self.read_version = scene.read_version
        self.filename = filename
        self.image_base = scene_folder(filename)
        self.relative_on_save = False
        self.history.reset(scene.snapshot(), "open")
        self.saved_id = None if dirty else self.history.current_id
        self.saved_state = scene.snapshot() if filename and not dirty else None
        self._committed = fingerprint(scene)
        self.last_change_time = time.monotonic() if dirty else None
        self.recovery_written_for = None
        self.generation += 1
        self.saved_objects = file_objects(scene) if filename and not dirty else {}

    def save(self, filename: str | None = None) -> str:
        filename = filename or self.filename
        if not filename:
            raise ValueError("no file name")
        if self.active.path.defer_rows:
            # Saved in the middle of a group drag: complete the arc table now,
            # or releasing the mouse would (a new revision: dirty again).
            self.active.path.settle()
        self.commit("edit")
        # Relative image paths stay relative to the folder the scene was read
        # from in memory (undo keeps working); the file gets them rebased.
        images_for_save(self.scene, self.image_base, filename, self.relative_on_save).save(filename)
        self.saved_objects = file_objects(self.scene)
        self.filename = filename
        self.saved_id = self.history.current_id
        self.saved_state = self.history.current
        self.last_change_time = None
        return filename

    def recovery_due(self, now: float | None = None) -> bool:
        """Unsaved, committed changes that have rested ``RECOVERY_DELAY_S``
        seconds and are not in the recovery file yet."""
        if not self.dirty or self.last_change_time is None:
            return False
        if self.recovery_written_for == self.history.current_id:
            return False
        now = time.monotonic() if now is None else now
        return now - self.last_change_time >= RECOVERY_DELAY_S

    def mark_recovery_written(self) -> None:
        self.recovery_written_for = self.history.current_id
