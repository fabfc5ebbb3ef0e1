"""rsn.memo on its own: keys, the entry format, a corrupt entry, a round trip that keeps dtypes."""

from __future__ import annotations

import io
import logging
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from rsn import memo as memo_module
from rsn.memo import Memo, canonical, code_digest, key_of, read_entry, rsn_sources, write_entry

CALLS: list[dict] = []


def unit(*, scale: float, label: str) -> dict:
    """A unit: a frame and a dict of plain values, like the grasp studies' results."""
    CALLS.append({"scale": scale, "label": label})
    table = _table()
    frame = table.assign(scaled=table["x"] * scale, label=label)
    return {"frame": frame, "total": float(frame["scaled"].sum()), "rows": len(frame), "l": label}


def _table() -> pd.DataFrame:
    return pd.DataFrame(
        {
            "x": np.array([0.1, 1 / 3, np.nan, 1e-300], np.float64),
            "n": np.array([1, 2, 3, 2**40], np.int64),
            "small": np.array([1, 2, 3, 4], np.int32),
            "flag": [True, False, True, False],
            "name": ["a", "", "c;d", "é"],
            "kind": pd.Categorical(["u", "v", "u", "v"]),
        }
    )


def _csv(frame: pd.DataFrame) -> bytes:
    buffer = io.StringIO()
    frame.to_csv(buffer, index=False, float_format="%.6g")
    return buffer.getvalue().encode()


def test_a_round_trip_keeps_values_and_dtypes(tmp_path: Path) -> None:
    value = unit(scale=0.7, label="x")
    write_entry(tmp_path / "e.pkl", value)
    found, back, problem = read_entry(tmp_path / "e.pkl")
    assert found and problem is None
    assert back["frame"].dtypes.equals(value["frame"].dtypes)
    assert _csv(back["frame"]) == _csv(value["frame"])
    assert {k: v for k, v in back.items() if k != "frame"} == {
        k: v for k, v in value.items() if k != "frame"
    }
    assert type(back["total"]) is float and type(back["rows"]) is int


def test_the_second_call_reads_the_first_ones_result(tmp_path: Path) -> None:
    CALLS.clear()
    memo = Memo(tmp_path / "memo", unit)
    first = memo(scale=2.0, label="a")
    second = memo(scale=2.0, label="a")
    other = memo(scale=2.5, label="a")
    assert (first.hit, second.hit, other.hit) == (False, True, False)
    assert len(CALLS) == 2 and len(list((tmp_path / "memo").glob("*.pkl"))) == 2
    assert _csv(second.value["frame"]) == _csv(first.value["frame"])


@pytest.mark.parametrize(
    ("damage", "what"),
    [
        (lambda data: data[: len(data) // 2], "header says"),
        (lambda data: data[:20], "truncated header"),
        (lambda data: data[:-1] + bytes([data[-1] ^ 0xFF]), "checksum mismatch"),
        (lambda data: b"X" + data[1:], "not a memo entry"),
    ],
)
def test_a_corrupt_entry_is_named_deleted_and_recomputed(
    tmp_path: Path, caplog: pytest.LogCaptureFixture, damage, what: str
) -> None:
    memo = Memo(tmp_path / "memo", unit)
    inputs = {"scale": 3.0, "label": "b"}
    cold = memo(**inputs)
    path = memo.path(inputs)
    path.write_bytes(damage(path.read_bytes()))
    CALLS.clear()
    again = memo(**inputs)
    assert not again.hit and len(CALLS) == 1
    assert again.problem.startswith(f"{path}: ") and what in again.problem
    assert _csv(again.value["frame"]) == _csv(cold.value["frame"])
    assert read_entry(path)[0]  # rewritten whole
    with caplog.at_level(logging.INFO, logger="test"):
        counts = memo.report([cold, again], logging.getLogger("test"), "units")
    warnings = [r.getMessage() for r in caplog.records if r.levelno == logging.WARNING]
    assert len(warnings) == 1 and str(path) in warnings[0] and what in warnings[0]
    assert counts == {"memo_computed": 2, "memo_reused": 0}


def test_a_missing_entry_is_no_problem(tmp_path: Path) -> None:
    assert read_entry(tmp_path / "none.pkl") == (False, None, None)


@dataclass(frozen=True)
class Spec:
    name: str
    angle: float = 0.0


def test_keys_are_canonical_and_exact() -> None:
    base = {"b": [1, 2.5], "a": {"y": Spec("s"), "x": np.arange(3.0)}, "seed": 1}
    assert key_of(base) == key_of(dict(reversed(base.items())))
    assert key_of(base) != key_of({**base, "seed": 2})
    assert key_of({"v": 0.1}) != key_of({"v": 0.1 + 1e-17 * 2**4})
    assert key_of({"v": 1}) != key_of({"v": True})
    assert key_of({"a": np.arange(3.0)}) != key_of({"a": np.arange(3)})  # the dtype counts
    assert canonical(np.float64("nan")) == {"float": "nan"}
    with pytest.raises(TypeError, match="cannot key a object"):
        key_of({"x": object()})


def test_the_code_digest_follows_rsn_imports(monkeypatch: pytest.MonkeyPatch) -> None:
    sources = {p.name for p in rsn_sources(["rsn.grasp.studies.paired_scene"])}
    assert {"paired_scene.py", "protocols.py", "camera.py", "world.py", "seeding.py"} <= sources
    assert "grasp_simulate.py" not in sources and "tray_clearing.py" not in sources
    digest = code_digest("rsn.memo", packages=["numpy"])
    assert digest == code_digest("rsn.memo", packages=["numpy"])
    assert digest != code_digest("rsn.memo", packages=["numpy", "pandas"])
    real = Path.read_bytes

    def edited(path: Path) -> bytes:  # rsn.io, imported by rsn.memo, edited
        return real(path) + (b"# edit\n" if path.name == "io.py" else b"")

    monkeypatch.setattr(Path, "read_bytes", edited)
    assert code_digest("rsn.memo", packages=["numpy"]) != digest


def test_a_killed_writers_temporary_is_swept(tmp_path: Path) -> None:
    folder = tmp_path / "memo"
    folder.mkdir()
    # A temporary named after a process that is gone (pid 2**22 + 1 is above the default max).
    stale = folder / f".abc.pkl.tmp-{2**22 + 1}-x.pkl"
    stale.write_bytes(b"half")
    Memo(folder, unit)
    assert not stale.exists()


def test_the_memo_folder_is_absolute(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    assert Memo("relative/memo", unit).folder == tmp_path / "relative/memo"
    assert memo_module.MAGIC.startswith(b"rsn-memo")
