"""rsn: reproduction of Zhou & Wachs, "Finding a Needle in a Haystack".

Importing rsn pins the CPU-specific code paths of numpy and OpenBLAS at x86-64-v3 (AVX2),
unless the environment already chooses (``NPY_DISABLE_CPU_FEATURES``, ``OPENBLAS_CORETYPE``):
both choose their loops per CPU when first loaded, and the AVX-512 ones round some results
(``arctan2``, norms, the reductions behind a fit) in the last bit otherwise than the AVX2
ones, which a fit or a random forest can turn into a different fold score. So the same config
gives the same metrics, to the last digit, on x86-64 machines with and without AVX-512. It
takes effect only where rsn is imported before numpy (every stage script, the tests' conftest,
and the worker processes, which inherit the environment); elsewhere each library detects.
"""

import os

os.environ.setdefault("NPY_DISABLE_CPU_FEATURES", "X86_V4 AVX512_ICL AVX512_SPR")
os.environ.setdefault("OPENBLAS_CORETYPE", "Haswell")
