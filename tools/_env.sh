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
    # glfw needs libGL/X11 at run time; the GUI and render tests need a virtual screen.
    local need=()
    command -v xvfb-run >/dev/null 2>&1 || need+=(xvfb xauth)
    [ -e /usr/lib/x86_64-linux-gnu/dri/swrast_dri.so ] || [ -d /usr/lib/"$(uname -m)"-linux-gnu/dri ] || need+=(libgl1-mesa-dri)
    ldconfig -p 2>/dev/null | grep -q 'libGL.so.1' || need+=(libgl1)
    ldconfig -p 2>/dev/null | grep -q 'libEGL.so.1' || need+=(libegl1)
    if [ "${#need[@]}" -gt 0 ]; then
        echo "installing system packages: ${need[*]}" >&2
        as_root apt-get update -qq
        DEBIAN_FRONTEND=noninteractive as_root apt-get install -y -qq "${need[@]}" libgl1-mesa-dri >/dev/null
    fi
}
