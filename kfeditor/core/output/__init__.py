"""Output: every file kfeditor writes (``files``), what an output name stands
for (``targets``), temporary names (``tempfiles``) and ``--size``.  Imports
only the root of ``kfeditor.core``.

``kfeditor.core.output`` was one module re-exporting the output API: those
names stay importable from here."""
from kfeditor.core.output.files import (
    NEW_FILE_MODE,
    NEW_FOLDER_MODE,
    UMASK,
    open_output,
    output_folder,
    output_name,
    output_path,
    write_output,
    writer_error,
)
from kfeditor.core.output.size import MAX_PIXELS, MAX_SIDE, SIZE_LIMIT_TEXT, parse_size
from kfeditor.core.output.targets import (
    Target,
    check_output,
    is_read_only,
    names_a_descriptor,
    names_a_folder,
    resolve,
    same_file,
)
from kfeditor.core.output.tempfiles import (
    is_temp_name,
    new_temp_file,
    new_temp_folder,
    sweep_stale_temps,
    temp_name,
)

__all__ = [
    "MAX_PIXELS",
    "MAX_SIDE",
    "NEW_FILE_MODE",
    "NEW_FOLDER_MODE",
    "SIZE_LIMIT_TEXT",
    "Target",
    "UMASK",
    "check_output",
    "is_read_only",
    "is_temp_name",
    "names_a_descriptor",
    "names_a_folder",
    "new_temp_file",
    "new_temp_folder",
    "open_output",
    "output_folder",
    "output_name",
    "output_path",
    "parse_size",
    "resolve",
    "same_file",
    "sweep_stale_temps",
    "temp_name",
    "write_output",
    "writer_error",
]
