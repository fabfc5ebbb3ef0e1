"""Named, independent random streams derived from the one configured seed.

Every random choice takes ``rng(cfg.seed, "what", ...)``: the same config gives the same
stream, and adding a new consumer never shifts the numbers another consumer draws.
"""

from __future__ import annotations

import zlib

import numpy as np


def rng(seed: int, *keys: str | int) -> np.random.Generator:
    """A generator for the stream named by `keys` under the root `seed`.

    Examples
    --------
    >>> a = rng(7, "patches", 3).integers(1000)
    >>> a == rng(7, "patches", 3).integers(1000)
    True
    """
    words = [zlib.crc32(key.encode()) if isinstance(key, str) else int(key) for key in keys]
    return np.random.default_rng([int(seed), *words])


def int_seed(seed: int, *keys: str | int) -> int:
    """A 31-bit integer seed for libraries that take ``random_state=int`` (scikit-learn)."""
    return int(rng(seed, *keys).integers(2**31 - 1))
