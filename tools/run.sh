#!/usr/bin/env bash
# Runs the editor (the built-in default scene, or the scene file given), doing all set-up first.
# Extra arguments go to kfeditor (e.g. tools/run.sh walk.json, tools/run.sh dump walk.json).
source "$(dirname "${BASH_SOURCE[0]}")/_env.sh"
ensure_venv run
ensure_gl_libs
case "${1:-}" in
    # These need no window: render draws through EGL when there is no display.
    check|dump|render|export|-h|--help|--version) exec "$VENV/bin/kfeditor" "$@" ;;
esac
if [ -z "${DISPLAY:-}" ] && [ -z "${WAYLAND_DISPLAY:-}" ]; then
    # The editor needs a window: give it a virtual screen.
    echo "no display found: running the editor on a virtual screen (xvfb-run); set DISPLAY to see it" >&2
    exec xvfb-run -a -s "-screen 0 1600x1000x24 -noreset" "$VENV/bin/kfeditor" "$@"
fi
exec "$VENV/bin/kfeditor" "$@"
