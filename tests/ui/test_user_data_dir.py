"""Where the recovery file and recent files live: KFEDITOR_DATA_DIR, else the
platform's user data folder (platformdirs), which honours XDG_DATA_HOME."""
from kfeditor.ui.document import user_data_dir


def test_explicit_folder_wins(monkeypatch, tmp_path):
    monkeypatch.setenv("KFEDITOR_DATA_DIR", str(tmp_path / "d"))
    assert user_data_dir() == tmp_path / "d"


def test_xdg_data_home_is_honoured(monkeypatch, tmp_path):
    monkeypatch.delenv("KFEDITOR_DATA_DIR", raising=False)
    monkeypatch.setenv("XDG_DATA_HOME", str(tmp_path))
    assert user_data_dir() == tmp_path / "kfeditor"
