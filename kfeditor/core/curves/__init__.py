"""Curves: Catmull-Rom and Bezier segments, the motion path, its arc length
and the point an edit is given.  Imports only the root of ``kfeditor.core``."""
