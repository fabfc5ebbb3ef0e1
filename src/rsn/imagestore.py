"""A folder of many images of differing sizes, read back as zero-copy memory maps.

Layout of a store folder::

    index.csv      one row per sample: its metadata, plus ``height`` and ``width``
    fields.json    {"field name": channels}, e.g. {"color": 3, "depth": 1}
    FIELD.npy      every sample's FIELD, flattened and concatenated (uint8)

Sample ``i``'s field starts at the sum of the sizes of the samples before it, so no offsets
are stored. Loading a store maps the files (``np.load(mmap_mode="r")``): opening the 480-sample
segmentation set costs milliseconds and reading one sample touches only its pages.
"""

from __future__ import annotations

import contextlib
import json
from collections.abc import Iterable, Mapping
from pathlib import Path

import numpy as np
import pandas as pd

from rsn.io import atomic_path


class ImageStore:
    """Read-only view of a store folder written by :func:`write_store`.

    Parameters
    ----------
    path : path-like
        The store folder.

    Attributes
    ----------
    index : pandas.DataFrame
        One row per sample (``height``, ``width`` and the writer's metadata columns).
    fields : dict of str to int
        Channels per field.
    """

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        self.index = _read(self.path / "index.csv", pd.read_csv)
        self.fields = _read(
            self.path / "fields.json", lambda f: json.loads(f.read_text(encoding="utf-8"))
        )
        for column in ("height", "width"):
            if column not in self.index:
                raise ValueError(f"{self.path / 'index.csv'}: no {column!r} column")
        # A NumPy table, not ``index.loc``: a pandas lookup per image cost ~1 ms.
        self._shapes = self.index[["height", "width"]].to_numpy(dtype=np.int64)
        pixels = self._shapes[:, 0] * self._shapes[:, 1]
        self._starts = np.concatenate([[0], np.cumsum(pixels)[:-1]])
        self._arrays = {
            name: _read(self.path / f"{name}.npy", lambda f: np.load(f, mmap_mode="r"))
            for name in self.fields
        }
        for name, channels in self.fields.items():
            if self._arrays[name].size != pixels.sum() * channels:
                raise ValueError(
                    f"{self.path / name}.npy: holds {self._arrays[name].size} values, "
                    f"index.csv implies {pixels.sum() * channels}"
                )

    def __len__(self) -> int:
        return len(self.index)

    def get(self, i: int, field: str) -> np.ndarray:
        """Sample `i`'s `field`: ``(H, W)`` or ``(H, W, C)`` uint8, a read-only view."""
        if field not in self.fields:
            raise ValueError(f"{self.path}: no field {field!r}; it has {sorted(self.fields)}")
        height, width = (int(v) for v in self._shapes[i])
        channels = self.fields[field]
        start = self._starts[i] * channels
        flat = self._arrays[field][start : start + height * width * channels]
        return flat.reshape((height, width, channels) if channels > 1 else (height, width))

    def sample(self, i: int) -> dict[str, np.ndarray]:
        """Every field of sample `i`."""
        return {name: self.get(i, name) for name in self.fields}


def _read(path: Path, reader):
    """`reader(path)`, with any failure a ``ValueError`` that names `path` and the store."""
    if not path.is_file():
        raise ValueError(f"{path.parent}: not an image store ({path.name} missing)")
    try:
        return reader(path)
    except (OSError, ValueError, EOFError, pd.errors.ParserError) as error:
        raise ValueError(f"{path}: unreadable ({error}); rerun the stage that writes it") from None


def write_store(
    path: str | Path,
    samples: Iterable[tuple[Mapping[str, object], Mapping[str, np.ndarray]]],
) -> ImageStore:
    """Write `samples` as a store folder at `path`, atomically, and return it opened.

    Parameters
    ----------
    path : path-like
        Destination folder (replaced whole if it exists).
    samples : iterable of (metadata, fields)
        ``metadata`` is one index row (a mapping of scalars); ``fields`` maps a field name to a
        ``(H, W)`` or ``(H, W, C)`` uint8 array. All fields of one sample share ``(H, W)``; every
        sample has the same fields with the same channels.
    """
    rows: list[dict[str, object]] = []
    channels: dict[str, int] | None = None
    with atomic_path(path, directory=True) as tmp:
        with contextlib.ExitStack() as files:
            handles = {}
            for metadata, fields in samples:
                shape = {name: _channels(name, array) for name, array in fields.items()}
                if channels is None:
                    channels = shape
                    handles = {
                        name: files.enter_context(open(tmp / f"{name}.raw", "wb"))
                        for name in channels
                    }
                elif shape != channels:
                    raise ValueError(f"sample {metadata}: fields {shape}, expected {channels}")
                sizes = {array.shape[:2] for array in fields.values()}
                if len(sizes) != 1:
                    raise ValueError(f"sample {metadata}: fields differ in size {sizes}")
                (height, width) = sizes.pop()
                for name, array in fields.items():
                    handles[name].write(np.ascontiguousarray(array, dtype=np.uint8).tobytes())
                rows.append({**metadata, "height": height, "width": width})
        if channels is None:
            raise ValueError(f"{path}: no samples to write")
        for name in channels:
            raw = np.fromfile(tmp / f"{name}.raw", dtype=np.uint8)
            np.save(tmp / f"{name}.npy", raw)
            (tmp / f"{name}.raw").unlink()
        pd.DataFrame(rows).to_csv(tmp / "index.csv", index=False)
        (tmp / "fields.json").write_text(json.dumps(channels, indent=2), encoding="utf-8")
    return ImageStore(path)


def _channels(name: str, array: np.ndarray) -> int:
    if array.dtype != np.uint8 or array.ndim not in (2, 3):
        raise ValueError(
            f"field {name!r}: expected (H, W[, C]) uint8, got {array.shape} {array.dtype}"
        )
    return 1 if array.ndim == 2 else array.shape[2]
