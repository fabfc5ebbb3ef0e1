from pathlib import Path

import pytest

from rsn.io import atomic_path, write_json


def test_atomic_file_appears_only_on_success(tmp_path: Path) -> None:
    target = tmp_path / "out" / "a.json"
    write_json(target, {"b": 1, "a": [1, 2]})
    assert target.read_text().startswith('{\n  "a"')
    with pytest.raises(RuntimeError), atomic_path(target) as tmp:
        tmp.write_text("half")
        raise RuntimeError("interrupted")
    assert '"b": 1' in target.read_text()
    assert sorted(p.name for p in target.parent.iterdir()) == ["a.json"]


def test_atomic_directory_replaces_whole_or_not_at_all(tmp_path: Path) -> None:
    target = tmp_path / "set"
    with atomic_path(target, directory=True) as tmp:
        (tmp / "x").write_text("1")
    with pytest.raises(KeyboardInterrupt), atomic_path(target, directory=True) as tmp:
        (tmp / "y").write_text("2")
        raise KeyboardInterrupt
    assert [p.name for p in target.iterdir()] == ["x"]
    assert [p.name for p in tmp_path.iterdir()] == ["set"]
