"""tools/test.sh runs ruff before pytest and fails when ruff finds anything,
keeping its exit-code rules for the two pytest runs.  Run on a copy of the
script whose venv holds stand-ins for ruff and python (each prints what it
was asked and exits with a chosen status)."""
from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

pytestmark = pytest.mark.skipif(shutil.which("xvfb-run") is None or shutil.which("bash") is None,
                                reason="tools/test.sh needs bash and xvfb-run")

STUB = """#!/usr/bin/env bash
echo "{name} $*" >> "$STUB_LOG"
[ "{name}" = ruff ] && echo "F401 something unused (stand-in ruff)"
exit "${{{var}:-0}}"
"""


def _tree(tmp_path: Path) -> Path:
    root = tmp_path / "repo"
    (root / "tools").mkdir(parents=True)
    (root / "tests" / "ui").mkdir(parents=True)
    for name in ("test.sh", "_env.sh"):
        shutil.copy(ROOT / "tools" / name, root / "tools" / name)
    shutil.copy(ROOT / "pyproject.toml", root / "pyproject.toml")
    bindir = root / ".venv" / "bin"
    bindir.mkdir(parents=True)
    for name, var in (("ruff", "RUFF_RC"), ("python", "PYTEST_RC")):
        (bindir / name).write_text(STUB.format(name=name, var=var))
        (bindir / name).chmod(0o755)
    stamp = root / ".venv" / ".kfeditor-installed-test"    # installed already: no pip
    stamp.touch()
    os.utime(stamp, (2**31, 2**31))
    return root


def _run(root: Path, *args: str, ruff_rc: int = 0, pytest_rc: int = 0) -> tuple[int, str, list[str]]:
    log = root / "calls.log"
    log.write_text("")
    env = dict(os.environ, STUB_LOG=str(log), RUFF_RC=str(ruff_rc), PYTEST_RC=str(pytest_rc))
    p = subprocess.run(["bash", str(root / "tools" / "test.sh"), *args], cwd=root, env=env,
                       capture_output=True, text=True, timeout=120)
    return p.returncode, p.stdout + p.stderr, log.read_text().splitlines()


def test_ruff_runs_first_on_the_whole_tree(tmp_path: Path) -> None:
    root = _tree(tmp_path)
    rc, _, calls = _run(root, "tests/ui")
    assert rc == 0
    assert calls[0] == "ruff check kfeditor tests tools"
    assert [c.split()[:3] for c in calls[1:]] == [["python", "-m", "pytest"]]


def test_ruff_problems_fail_the_run_but_the_tests_still_run(tmp_path: Path) -> None:
    root = _tree(tmp_path)
    rc, out, calls = _run(root, ruff_rc=1)
    assert rc == 1
    assert "F401 something unused (stand-in ruff)" in out and "ruff check failed" in out
    assert sum(c.startswith("python -m pytest") for c in calls) == 2     # both pytest runs


def test_ruff_problems_with_exitfirst_stop_before_the_tests(tmp_path: Path) -> None:
    root = _tree(tmp_path)
    rc, _, calls = _run(root, "-x", ruff_rc=1)
    assert rc == 1
    assert calls == ["ruff check kfeditor tests tools"]


def test_test_failures_still_decide_the_exit_code(tmp_path: Path) -> None:
    root = _tree(tmp_path)
    assert _run(root, pytest_rc=1)[0] == 1
    assert _run(root, pytest_rc=1, ruff_rc=1)[0] == 1
    assert _run(root, pytest_rc=5)[0] == 1          # nothing collected in either run
    assert _run(root)[0] == 0


def test_ruff_is_in_the_test_extra() -> None:
    import tomllib
    extra = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["optional-dependencies"]["test"]
    assert any(r.split(">")[0].split("=")[0].strip() == "ruff" for r in extra)
