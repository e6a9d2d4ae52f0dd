#!/usr/bin/env bash
# The whole test suite, with all set-up: venv, packages, Mesa (EGL) + Xvfb, then
#   0. ruff check kfeditor tests tools (settings in pyproject.toml), always on the whole tree;
#   pytest twice:
#   1. everything but the GUI tests with no display at all (render and export draw through EGL);
#   2. the GUI tests (tests/ui, plus the few render tests that open an editor window) under xvfb-run.
# Extra arguments go to pytest (e.g. tools/test.sh tests/core -x); test paths among them are
# split between the two runs, options go to both.  Exits non-zero when ruff finds a problem
# (the tests still run, unless -x or the like asks to stop at the first failure) or any test
# fails, 1 when no test was collected at all.
source "$(dirname "${BASH_SOURCE[0]}")/_env.sh"
ensure_venv test
ensure_gl_libs test
cd "$ROOT"
export LIBGL_ALWAYS_SOFTWARE=1 GALLIUM_DRIVER=llvmpipe MESA_GL_VERSION_OVERRIDE=4.5
mkdir -p "$ROOT/test-artifacts"

# Tests that need a window (a display); tests/render/test_context.py runs in both
# runs: with a display it compares the glfw context's pixels with EGL's.
GUI_TESTS=(tests/ui tests/render/test_context_after_editor.py tests/render/test_context.py)
# pytest options whose value is the next argument (so a path given to --ignore
# or --deselect is not taken for a test path).
VALUE_OPTS=" -k -m -p -c -o --deselect --ignore --ignore-glob --rootdir --basetemp --confcutdir --junitxml --maxfail -W "

opts=() plain=() gui=() paths=0 take_value=0
for a in "$@"; do
    if [ "$take_value" = 1 ]; then opts+=("$a"); take_value=0; continue; fi
    case "$VALUE_OPTS" in *" $a "*) opts+=("$a"); take_value=1; continue ;; esac
    p="${a%%::*}"
    if [[ "$a" != -* ]] && [ -e "$p" ]; then
        paths=1
        rel="$(realpath --relative-to="$ROOT" "$p")"
        case "$rel/" in
            tests/ui/*) gui+=("$a") ;;
            *)
                plain+=("$a")
                # GUI tests named by this path (or in this folder) go to the second run too.
                for g in "${GUI_TESTS[@]}"; do
                    if [ "$g" = "$rel" ]; then gui+=("$a")
                    elif [ "$rel" = . ] || [[ "$g/" == "$rel/"* ]]; then gui+=("$g"); fi
                done
                ;;
        esac
    else
        opts+=("$a")
    fi
done
if [ "$paths" = 0 ]; then plain=(tests); gui=("${GUI_TESTS[@]}"); fi

exitfirst=0
for a in "${opts[@]}"; do case "$a" in -x|--exitfirst|--maxfail*|--sw|--stepwise) exitfirst=1 ;; esac; done

set +e
echo "== ruff check kfeditor tests tools" >&2
"$VENV/bin/ruff" check kfeditor tests tools
lint=$?
if [ "$lint" != 0 ]; then
    echo "ERROR: ruff check failed (exit $lint): fix the problems above, or see [tool.ruff] in pyproject.toml" >&2
    [ "$exitfirst" = 1 ] && exit "$lint"
fi
rcs=()
if [ "${#plain[@]}" -gt 0 ]; then
    echo "== tests without a display (EGL): ${plain[*]}" >&2
    env -u DISPLAY -u WAYLAND_DISPLAY "$VENV/bin/python" -m pytest "${opts[@]}" --ignore=tests/ui "${plain[@]}"
    rcs+=($?)
fi
last=0
[ "${#rcs[@]}" -gt 0 ] && last="${rcs[${#rcs[@]}-1]}"
if [ "${#gui[@]}" -gt 0 ] && ! { [ "$exitfirst" = 1 ] && [ "$last" != 0 ] && [ "$last" != 5 ]; }; then
    echo "== GUI tests under xvfb-run: ${gui[*]}" >&2
    xvfb-run -a -s "-screen 0 1600x1000x24 -nolisten tcp -noreset" "$VENV/bin/python" -m pytest "${opts[@]}" "${gui[@]}"
    rcs+=($?)
fi
set -e

rc=0 collected=0
for r in "${rcs[@]}"; do
    [ "$r" = 5 ] && continue
    collected=1
    [ "$rc" = 0 ] && rc="$r"
done
if [ "$collected" = 0 ]; then echo "ERROR: pytest collected no tests" >&2; exit 1; fi
if [ "$lint" != 0 ]; then
    echo "ERROR: ruff check failed (see its output before the tests)" >&2
    [ "$rc" = 0 ] && rc="$lint"
fi
exit "$rc"
