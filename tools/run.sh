#!/usr/bin/env bash
# Runs the editor (the built-in default scene, or the scene file given), doing all set-up first.
# Extra arguments go to kfeditor (e.g. tools/run.sh walk.json, tools/run.sh dump walk.json).
source "$(dirname "${BASH_SOURCE[0]}")/_env.sh"
ensure_venv run
ensure_gl_libs
if [ -z "${DISPLAY:-}" ] && [ -z "${WAYLAND_DISPLAY:-}" ]; then
    # The editor and `render` need a GL context: give them a virtual screen.
    echo "no display found: running on a virtual screen (xvfb-run); set DISPLAY to see the editor" >&2
    exec xvfb-run -a -s "-screen 0 1600x1000x24 -noreset" "$VENV/bin/kfeditor" "$@"
fi
exec "$VENV/bin/kfeditor" "$@"
