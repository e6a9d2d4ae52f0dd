"""Every ImGui label (window, menu, button, popup) that code or tests refer
to, in one place.  Tests drive the app with the test engine through these
names, so renaming a button here renames it everywhere.

``##`` suffixes keep an ImGui ID stable when the visible text is shared by
two windows (both toolbars have a "Clear" button).
"""

APP_TITLE = "kfeditor"

# -- dockable windows ------------------------------------------------------
KEYFRAMES_WINDOW = "Keyframes"
SPEED_WINDOW = "Speed Curve"
DOCK_MAIN = "MainDockSpace"
DOCK_RIGHT = "SpeedSpace"

# -- canvases (invisible buttons that take the mouse) ----------------------
KEYFRAMES_CANVAS = "##keyframes_canvas"
SPEED_CANVAS = "##speed_canvas"

# -- menus -----------------------------------------------------------------
MENU_FILE = "File"
MENU_NEW = "New"
MENU_OPEN = "Open..."
MENU_SAVE = "Save"
MENU_SAVE_AS = "Save As..."
MENU_RECENT = "Recent"
MENU_QUIT = "Quit"
MENU_EDIT = "Edit"
MENU_UNDO = "Undo"
MENU_REDO = "Redo"
MENU_CLEAR_PATH = "Clear Keyframes"
MENU_RESET_PATH = "Reset Keyframes"
MENU_CLEAR_SPEED = "Clear Speed Curve"
MENU_RESET_SPEED = "Reset Speed Curve"
MENU_VIEW = "View"
MENU_FIT_ALL = "Fit Both Views"
MENU_FIT_PATH = "Fit Keyframes"
MENU_FIT_SPEED = "Fit Speed Curve"
MENU_RESTORE_LAYOUT = "Restore Default Layout"
MENU_MESSAGES = "Messages"
MENU_LOOK = "Object Look..."
WINDOW_MESSAGES = "Messages"
BTN_COPY_LOG = "Copy"
BTN_CLEAR_LOG = "Clear##log"

# -- toolbars (the window suffix keeps IDs unique per window) --------------
MODE_START = "Start"
MODE_END = "End"
MODE_NEAREST = "Nearest"
INSERT_MODES = (MODE_START, MODE_END, MODE_NEAREST)
#: the insert modes as the Speed Curve toolbar names them (its ends are fixed)
SPEED_MODE_NAMES = {MODE_START: "After (0, 0)", MODE_END: "Before (1, 1)", MODE_NEAREST: "By time"}
BTN_CLEAR = "Clear"
BTN_RESET = "Reset"
BTN_FIT = "Fit"
ALPHA_COMBO = "##alpha"
BTN_PLAY = "Play"
BTN_PAUSE = "Pause"
BTN_PLAY_PAUSE = "##play_pause"
BTN_STOP = "Stop"
LOOP_COMBO = "##loop"
FRAMES_INPUT = "##frames"

# -- popups and dialogs ----------------------------------------------------
POPUP_UNSAVED = "Unsaved changes"
BTN_SAVE = "Save"
BTN_DISCARD = "Discard"
BTN_CANCEL = "Cancel"
POPUP_ERROR = "Could not open the file"
POPUP_EXCEPTION = "Something went wrong"
POPUP_RECOVERY = "Recover unsaved work?"
BTN_RESTORE = "Restore"
BTN_OK = "OK"

FILE_DIALOG_OPEN = "Open Scene"
FILE_DIALOG_SAVE = "Save Scene As"
FD_PATH_INPUT = "##fd_dir"
FD_NAME_INPUT = "File name"
FD_UP = "Up"
FD_OK_OPEN = "Open"
FD_OK_SAVE = "Save##fd"
FD_CANCEL = "Cancel##fd"
FD_SHOW_ALL = "All files"
FD_LIST = "##fd_list"
MAIN_MENU_BAR = "##MainMenuBar"

# -- File > Export animation... (kfeditor.ui.export_dialog) -------------------
MENU_EXPORT = "Export animation..."
EXPORT_DIALOG = "Export animation"
EXPORT_FORMAT = "Format##export_format"
EXPORT_PATH = "Output##export_path"
EXPORT_WIDTH = "Width##export_w"
EXPORT_HEIGHT = "Height##export_h"
EXPORT_SHOW_GRID = "Grid##export_show_grid"
EXPORT_SHOW_PATH = "Path##export_show_path"
EXPORT_SHOW_KEYFRAMES = "Keyframes##export_show_keyframes"
EXPORT_SHOW_OBJECTS = "Objects##export_show_objects"
EXPORT_BACKGROUND = "##export_bg{index}"   # the radio buttons: Paper, Colour, Transparent
EXPORT_COLOR = "##export_color"
BTN_EXPORT = "Export##export"
BTN_EXPORT_CANCEL = "Cancel##export"
BTN_EXPORT_CLOSE = "Close##export"  # hello_imgui draws its menu bar with BeginMainMenuBar

# -- context menus (right-click on a canvas) and pins -----------------------
CTX_MENU = "##context_menu"      # the popup's id inside each window
CTX_REMOVE = "Remove###ctx_remove"
CTX_PIN_TO = "###ctx_pin_to"     # "Pin to keyframe k" (speed point)
CTX_PIN_NOW = "###ctx_pin_now"   # "Pin at current time" (keyframe)
CTX_UNPIN = "Unpin###ctx_unpin"
CTX_INSERT = "###ctx_insert"     # "Insert here (mode)"
CTX_FIT = "Fit view###ctx_fit"
CTX_PRESETS = "Presets###ctx_presets"

# -- Speed Curve toolbar: time units, fps, presets, velocity strip ----------
TIME_UNITS_COMBO = "##time_units"
FPS_INPUT = "##fps"
PRESET_COMBO = "##preset"
VELOCITY_TOGGLE = "Velocity##velocity"
VELOCITY_STRIP = "##velocity_strip"

# -- Keyframes toolbar: timing marks (kfeditor.ui.timing_overlay) ----------
CHK_FRAME_DOTS = "Dots##path_dots"
CHK_ARRIVALS = "Times##path_times"
CHK_GHOSTS = "Ghosts##path_ghosts"
GHOST_STEP_INPUT = "##ghost_step"

# -- tools: Select (V) and Add (G), per window ---------------------
TOOL_NAMES = {"select": "Select", "add": "Add"}
TOOL_BUTTON = {"select": "Select (V)##tool_select_{kind}", "add": "Add (G)##tool_add_{kind}"}
TOOL_TIPS = {
    "path": {"select": "Select tool (V): click a keyframe to select it, click empty canvas to deselect, drag a box"
                       " to select (Shift: add), double-click to insert into the nearest segment",
             "add": "Add tool (G): click to insert a keyframe in the mode beside (Shift / Ctrl / Alt+click:"
                    " at the start / at the end / into the nearest segment)"},
    "speed": {"select": "Select tool (V): click a point to select it, click empty canvas to deselect, drag a box"
                        " to select (Shift: add), double-click to insert into the segment at that time",
              "add": "Add tool (G): click to insert a point in the mode beside (Shift / Ctrl / Alt+click:"
                     " after (0, 0) / before (1, 1) / by time)"},
}

# -- editing: numeric fields, snap toggle -------------------------
NUM_FIELD = "##num_{kind}_{name}"   # numeric_entry.field_id(kind, name)
SNAP_TOGGLE = "Snap##snap_{kind}"

#: Clear and Reset, each one clear thing: (tooltip, what the status line says)
WHOLE_EDITS = {
    "path": {"clear": ("Remove every keyframe: an empty path (its pins go too)", "cleared: no keyframes"),
             "reset": ("Back to the start-up path (the demo's keyframes)", "reset to the start-up path")},
    "speed": {"clear": ("Linear timing: remove every point between (0, 0) and (1, 1) (their pins go too)",
                        "cleared: linear timing"),
              "reset": ("Back to the start-up curve (the demo's ease in and out)", "reset to the start-up curve")},
}
SPEED_MODE_TIPS = {
    MODE_START: "Click inserts a point right after the fixed (0, 0) (shortcut: Shift+click)",
    MODE_END: "Click inserts a point right before the fixed (1, 1) (shortcut: Ctrl+click)",
    MODE_NEAREST: "Click inserts into the segment whose time span holds the click's time (shortcut: Alt+click)",
}
MODE_TIPS = {
    MODE_START: "Click inserts a keyframe before the first one (shortcut: Shift+click)",
    MODE_END: "Click inserts a keyframe after the last one (shortcut: Ctrl+click)",
    MODE_NEAREST: "Click inserts into the nearest segment (shortcut: Alt+click)",
}


# -- the Look window (kfeditor.ui.look_window) ----------------------------------------
WINDOW_LOOK = "Look"
LOOK_KIND = "kind##look"
LOOK_SCREEN_SIZE = "screen size##look"
LOOK_SIZE = "size (scene units)##look"
LOOK_COLOR = "colour##look"
LOOK_DEFAULT_COLOR = "Default##look"
LOOK_CHOOSE_IMAGE = "Choose image...##look"
LOOK_ANCHOR = "anchor##look"
LOOK_ALONG = "turn along the path##look"
LOOK_UPRIGHT = "keep upright##look"
LOOK_OFFSET = "offset##look"
BOTH_WINDOWS = "Keyframes + Speed Curve"          # the source of a message both windows show

# -- many objects --------------------------------------------------------------
OBJ_COMBO = "##object_combo"
OBJ_ADD = "+ Empty##objects"
OBJ_ADD_PATH = "+ Object##objects"
OBJ_DUPLICATE = "Duplicate##objects"
OBJ_DELETE = "Delete##objects"
OBJ_RENAME = "Rename##objects"
OBJ_LOOK = "Look...##objects"
OBJ_UP = "Up##objects"
OBJ_DOWN = "Down##objects"
OBJ_COPY = "Copy##objects"
OBJ_PASTE = "Paste##objects"
OBJ_RENAME_FIELD = "##rename_object"

# The toolbar's insert modes as the edits name them, and as a window says them.
MODE_KEYS = {MODE_START: "start", MODE_END: "end", MODE_NEAREST: "nearest"}
_MODE_LABELS = {v: k for k, v in MODE_KEYS.items()}


def mode_name(kind: str, mode: str) -> str:
    """An insert mode as the window's toolbar names it: the path's start /
    end / nearest, the speed curve's after (0, 0) / before (1, 1) / by time."""
    if kind == "speed" and mode in _MODE_LABELS:
        return SPEED_MODE_NAMES[_MODE_LABELS[mode]].lower()
    return mode
