"""The same config gives the same digits on x86-64 CPUs with and without AVX-512: rsn pins
numpy's SIMD dispatch and OpenBLAS's kernels (tests/grasp/test_rig_floats.py checks the bits)."""

import json
import os
import platform
import subprocess
import sys
from pathlib import Path

import pytest

_PROBE = """
import json, rsn, numpy, threadpoolctl
from numpy._core._multiarray_umath import __cpu_features__ as f
info = threadpoolctl.threadpool_info()
blas = [i.get("architecture") for i in info if i["internal_api"] == "openblas"]
print(json.dumps([f.get("X86_V4", False), f.get("AVX512_ICL", False), blas]))
"""


@pytest.mark.skipif(platform.machine() != "x86_64", reason="the pinned paths are x86-64 ones")
def test_importing_rsn_first_pins_numpy_and_openblas_below_avx512():
    env = {
        k: v
        for k, v in os.environ.items()
        if k not in ("NPY_DISABLE_CPU_FEATURES", "OPENBLAS_CORETYPE")
    }
    run = subprocess.run(
        [sys.executable, "-c", _PROBE], env=env, capture_output=True, text=True, check=True
    )
    v4, icl, blas = json.loads(run.stdout)
    assert (v4, icl) == (False, False) and blas and set(blas) == {"Haswell"}


def test_every_stage_script_imports_rsn_before_numpy():
    for script in sorted(Path("stages").glob("*.py")):
        imports = [
            line
            for line in script.read_text(encoding="utf-8").splitlines()
            if line.startswith(("import ", "from ")) and "__future__" not in line
        ]
        assert imports and imports[0].startswith(("from rsn", "import rsn")), script
