"""Editing: edits of a scene with its pins held, of a selection, and undo /
redo.  The last room: it may import every other room of ``kfeditor.core``."""
