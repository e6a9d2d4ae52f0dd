"""`kfeditor --version` prints `kfeditor X.Y.Z` from the package metadata."""
import tomllib
from importlib import metadata
from pathlib import Path

from kfeditor.cli import main

ROOT = Path(__file__).resolve().parents[1]


def test_version_from_metadata(capsys):
    assert main(["--version"]) == 0
    out = capsys.readouterr().out
    assert out == f"kfeditor {metadata.version('kfeditor')}\n"
    # The metadata is the project's own version (pyproject.toml), X.Y.Z.
    declared = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["version"]
    assert out.split()[1] == declared and len(declared.split(".")) == 3
