#!/usr/bin/env bash
# The whole test suite, with all set-up: venv, packages, Xvfb + Mesa, then pytest under xvfb-run.
# Extra arguments go to pytest (e.g. tools/test.sh tests/core -x).
source "$(dirname "${BASH_SOURCE[0]}")/_env.sh"
ensure_venv test
ensure_gl_libs
cd "$ROOT"
export LIBGL_ALWAYS_SOFTWARE=1 GALLIUM_DRIVER=llvmpipe MESA_GL_VERSION_OVERRIDE=4.5
mkdir -p "$ROOT/test-artifacts"
set +e
xvfb-run -a -s "-screen 0 1600x1000x24 -nolisten tcp -noreset" "$VENV/bin/python" -m pytest "$@"
rc=$?
set -e
if [ "$rc" = 5 ]; then echo "ERROR: pytest collected no tests" >&2; exit 1; fi
exit "$rc"
