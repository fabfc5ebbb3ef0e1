"""Download, safe extraction and verification, on the real mirror and on crafted archives."""

from __future__ import annotations

import json
import stat
import time
import zipfile
from pathlib import Path

import pytest
import yaml

from rsn.dataset import download
from rsn.dataset.archive import MIRROR_ENV, DatasetError, fetch, resolve_sources, safe_extract
from rsn.dataset.manifest import verify, write_manifest
from rsn.io import sha256_of

REPO = Path(__file__).resolve().parents[1]
MANIFEST = REPO / "manifest/surgical-instrument-dataset.sha256"


def _zip(path: Path, members: dict[str, bytes], *, top: str = "Dataset-abc/") -> Path:
    with zipfile.ZipFile(path, "w") as zf:
        for name, data in members.items():
            zf.writestr(top + name if top else name, data)
    return path


def test_the_real_mirror_unpacks_to_exactly_the_manifest(raw_root: Path) -> None:
    assert verify(raw_root, MANIFEST) == 5425
    assert (raw_root / "LICENSE").is_file()


def test_unreachable_sources_fail_fast_with_every_reason(tmp_path: Path) -> None:
    start = time.monotonic()
    with pytest.raises(DatasetError) as error:
        fetch(
            ["http://127.0.0.1:9/none.zip", str(tmp_path / "missing.zip")],
            tmp_path / "o",
            timeout_s=2,
        )
    assert time.monotonic() - start < 5
    assert "127.0.0.1:9" in str(error.value) and "missing.zip" in str(error.value)


def test_next_source_is_used_when_the_first_fails(tmp_path: Path) -> None:
    archive = _zip(tmp_path / "a.zip", {"f.txt": b"x"})
    used = fetch(["http://127.0.0.1:9/none.zip", str(archive)], tmp_path / "o.zip", timeout_s=2)
    assert used == str(archive) and (tmp_path / "o.zip").read_bytes() == archive.read_bytes()


def test_the_mirror_comes_last_and_the_environment_variable_replaces_it() -> None:
    sources = ["https://example.org/a.zip", "/local/b.zip"]
    assert resolve_sources(sources, "../shared/x.zip", {MIRROR_ENV: "/m.zip"}) == [
        *sources,
        "/m.zip",
    ]
    assert resolve_sources(sources, "../shared/x.zip", {}) == [*sources, "../shared/x.zip"]
    # No mirror configured: exactly the sources, whatever the environment says.
    assert resolve_sources(sources, None, {MIRROR_ENV: "/m.zip"}) == sources


@pytest.mark.parametrize(
    "member, reason",
    [("../evil.txt", "escapes"), ("/etc/evil", "absolute"), ("a\\..\\b", "escapes")],
)
def test_unsafe_members_are_refused_before_writing(
    tmp_path: Path, member: str, reason: str
) -> None:
    archive = _zip(tmp_path / "bad.zip", {"ok.txt": b"1", member: b"2"}, top="")
    out = tmp_path / "out"
    out.mkdir()
    with pytest.raises(DatasetError, match=reason) as error:
        safe_extract(archive, out)
    assert "bad.zip" in str(error.value)
    assert list(out.iterdir()) == []


def test_symbolic_links_are_refused(tmp_path: Path) -> None:
    archive = tmp_path / "link.zip"
    with zipfile.ZipFile(archive, "w") as zf:
        link = zipfile.ZipInfo("top/link")
        link.external_attr = (stat.S_IFLNK | 0o777) << 16
        zf.writestr(link, "/etc/passwd")
    with pytest.raises(DatasetError, match="symbolic link"):
        safe_extract(archive, tmp_path)


def test_truncated_and_corrupt_archives_are_errors(tmp_path: Path, mirror_zip: Path) -> None:
    truncated = tmp_path / "truncated.zip"
    truncated.write_bytes(mirror_zip.read_bytes()[: 1 << 20])
    with pytest.raises(DatasetError, match="truncated.zip: corrupt or truncated"):
        safe_extract(truncated, tmp_path)
    corrupt = _zip(tmp_path / "corrupt.zip", {"f.txt": b"A" * 1000})
    data = bytearray(corrupt.read_bytes())
    start = data.index(b"A" * 100)
    data[start : start + 10] = b"B" * 10
    corrupt.write_bytes(bytes(data))
    with pytest.raises(DatasetError, match="corrupt.zip"):
        safe_extract(corrupt, tmp_path / "o")


def test_verification_names_missing_extra_and_changed_files(tmp_path: Path) -> None:
    root = tmp_path / "root"
    (root / "d").mkdir(parents=True)
    for name in ("a", "b", "d/c"):
        (root / name).write_text(name)
    manifest = tmp_path / "m.sha256"
    assert write_manifest(root, manifest) == 3
    assert verify(root, manifest) == 3
    (root / "a").write_text("tampered")
    (root / "b").unlink()
    (root / "new").write_text("")
    with pytest.raises(DatasetError) as error:
        verify(root, manifest)
    message = str(error.value)
    assert "1 missing: b" in message and "1 unexpected: new" in message
    assert "1 checksum mismatch: a" in message


def _cfg(stage_config, tmp_path: Path, sources: list[str], manifest: Path):
    return stage_config(
        "download",
        f"dataset.sources=[{','.join(sources)}]",
        f"paths.manifest={manifest}",
        "paths.dataset_mirror=null",
        "dataset.timeout_s=2",
    )


def _tiny_dataset(tmp_path: Path) -> tuple[Path, Path]:
    archive = _zip(tmp_path / "ds.zip", {"LICENSE": b"GPL", "x/y.txt": b"y"})
    expected = tmp_path / "expected"
    expected.mkdir()
    safe_extract(archive, expected)
    manifest = tmp_path / "m.sha256"
    write_manifest(expected, manifest)
    return archive, manifest


def test_stage_run_leaves_verified_data_or_nothing(tmp_path: Path, stage_config) -> None:
    archive, manifest = _tiny_dataset(tmp_path)
    sources = ["http://127.0.0.1:9/none.zip", str(archive)]
    result = download.run(_cfg(stage_config, tmp_path, sources, manifest))
    assert result["metrics"]["files"] == 2 and result["source"] == str(archive)
    assert (tmp_path / "data/raw/x/y.txt").read_text() == "y"
    token = json.loads((tmp_path / "data/raw.verified.json").read_text())
    assert token == {"manifest_sha256": sha256_of(manifest), "files": 2}

    wrong = _zip(tmp_path / "wrong.zip", {"LICENSE": b"MIT", "x/y.txt": b"y"})
    with pytest.raises(DatasetError, match="checksum mismatch: LICENSE"):
        download.run(_cfg(stage_config, tmp_path, [str(wrong)], manifest))
    assert sorted(p.name for p in (tmp_path / "data").iterdir()) == ["raw", "raw.verified.json"]
    assert (tmp_path / "data/raw/LICENSE").read_text() == "GPL"


@pytest.mark.parametrize("where", ["stream-start", "stream-middle"])
def test_a_bit_flipped_archive_is_one_error_naming_the_member(tmp_path: Path, where) -> None:
    """Early in the deflate stream zlib fails (zlib.error); later the CRC check does."""
    archive = tmp_path / "flipped.zip"
    with zipfile.ZipFile(archive, "w", compression=zipfile.ZIP_DEFLATED) as zf:
        zf.writestr("top/data.bin", bytes(range(256)) * 400)
    info = zipfile.ZipFile(archive).infolist()[0]
    start = info.header_offset + 30 + len(info.filename) + len(info.extra)
    data = bytearray(archive.read_bytes())
    data[start + (3 if where == "stream-start" else info.compress_size // 2)] ^= 0x10
    archive.write_bytes(bytes(data))
    out = tmp_path / "out"
    out.mkdir()
    with pytest.raises(DatasetError, match=r"mirror.zip: corrupt member 'top/data.bin'"):
        safe_extract(archive, out, name="mirror.zip")


def test_the_dataset_survives_a_failed_forced_download() -> None:
    """``dvc repro -f download`` deletes a stage's outs before its command unless they persist."""
    stage = yaml.safe_load((REPO / "dvc.yaml").read_text())["stages"]["download"]
    assert stage["outs"] == [
        {"${paths.raw}": {"persist": True}},
        {"${paths.raw_verified}": {"persist": True}},
    ]


def test_the_dataset_readers_depend_on_the_verified_token_not_the_folder() -> None:
    stages = yaml.safe_load((REPO / "dvc.yaml").read_text())["stages"]
    readers = sorted(
        name for name, stage in stages.items() if "${paths.raw_verified}" in stage.get("deps", [])
    )
    assert readers == ["augment_recognition", "augment_segmentation", "grasp_depth_model"]
    assert not [name for name, stage in stages.items() if "${paths.raw}" in stage.get("deps", [])]
