# Shared set-up for tools/run.sh and tools/test.sh (sourced, not run).
# Creates .venv with Python 3.11+ and installs kfeditor (editable) with what it needs.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
VENV="$ROOT/.venv"
PY="${PYTHON:-python3}"

as_root() { if [ "$(id -u)" = 0 ]; then "$@"; else sudo "$@"; fi; }

ensure_venv() {
    local extra="$1"
    if [ ! -x "$VENV/bin/python" ]; then
        if ! "$PY" -m venv "$VENV" 2>/dev/null; then
            as_root apt-get update -qq && as_root apt-get install -y -qq python3-venv
            "$PY" -m venv "$VENV"
        fi
    fi
    # Re-install only when pyproject.toml changed since the last install.
    local stamp="$VENV/.kfeditor-installed-$extra"
    if [ ! -f "$stamp" ] || [ "$ROOT/pyproject.toml" -nt "$stamp" ]; then
        "$VENV/bin/python" -m pip install -q --upgrade pip
        if [ "$extra" = run ]; then
            "$VENV/bin/python" -m pip install -q -e "$ROOT"          # the editor alone needs no test tools
        else
            "$VENV/bin/python" -m pip install -q -e "$ROOT[$extra]"
        fi
        touch "$stamp"
    fi
}

ensure_gl_libs() {
    # render/export draw through EGL with no X server (libEGL + Mesa's EGL
    # vendor library + its software rasterizer); glfw needs libGL/X11 for the
    # editor on a display; the GUI tests and the editor without a display
    # need a virtual screen (Xvfb; xrdb makes one report a 2x content scale);
    # with "test", the tests' real X key events need xdotool
    # (tests/ui/test_quick_keys_xdotool.py).
    local need=() arch
    arch="$(uname -m)-linux-gnu"
    command -v xvfb-run >/dev/null 2>&1 || need+=(xvfb xauth)
    command -v xrdb >/dev/null 2>&1 || need+=(x11-xserver-utils)   # a 2x screen for tests/ui/test_hidpi_ui.py
    [ "${1:-}" = test ] && { command -v xdotool >/dev/null 2>&1 || need+=(xdotool); }
    [ -e /usr/lib/"$arch"/dri/swrast_dri.so ] || need+=(libgl1-mesa-dri)
    ldconfig -p 2>/dev/null | grep -q 'libGL.so.1' || need+=(libgl1)
    ldconfig -p 2>/dev/null | grep -q 'libEGL.so.1' || need+=(libegl1)
    ldconfig -p 2>/dev/null | grep -q 'libEGL_mesa.so.0' || need+=(libegl-mesa0)
    if [ "${#need[@]}" -gt 0 ]; then
        echo "installing system packages: ${need[*]}" >&2
        as_root apt-get update -qq
        DEBIAN_FRONTEND=noninteractive as_root apt-get install -y -qq "${need[@]}" >/dev/null
    fi
}
