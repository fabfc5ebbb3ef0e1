"""Where the configuration lives, and its composition into ``params.yaml`` as ``dvc exp run -S``
does it."""

from __future__ import annotations

import sys
from pathlib import Path

from rsn.io import atomic_path

CONF_DIR = Path(__file__).resolve().parents[3] / "conf"
PARAMS = CONF_DIR.parent / "params.yaml"


def compose_params(output: Path = PARAMS, overrides: list[str] | None = None) -> Path:
    """Compose ``conf/config.yaml`` with `overrides` into `output` (DVC's own composer).

    Using :func:`dvc.utils.hydra.compose_and_dump` guarantees that ``make params`` and
    ``dvc exp run -S ...`` write byte-identical files for the same overrides.
    """
    from dvc.utils.hydra import compose_and_dump

    with atomic_path(output) as tmp:
        compose_and_dump(tmp, str(CONF_DIR), None, "config", str(CONF_DIR.parent), overrides or [])
    return output


if __name__ == "__main__":
    print(compose_params(overrides=sys.argv[1:]))
