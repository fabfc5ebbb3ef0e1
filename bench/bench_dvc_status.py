"""A warm ``dvc status`` with ruamel.yaml's C loader against its pure-Python one, in one run.

DVC parses ``params.yaml`` once per stage and ``dvc.lock`` once per command with ruamel.yaml;
the pin on ``ruamel.yaml.clib`` gives it the C loader. Each round runs ``dvc status`` in a
fresh interpreter twice, once as installed and once with the C extension hidden (the pure
loader, as without the pin), alternating the order; the medians of the CPU seconds (user + sys
of the child) and of the wall seconds are compared, so a busy machine moves both sides alike.
The two must print the same status. Run from the repository's root.
"""

from __future__ import annotations

import os
import resource
import statistics
import subprocess
import sys
import time

ROUNDS = 5
_STATUS = "from dvc.cli import main; sys.exit(main(['status']))"
LOADERS = {
    "c": "import sys; " + _STATUS,
    "pure": "import sys; sys.modules['_ruamel_yaml'] = None; " + _STATUS,
}


def _run(code: str) -> tuple[float, float, str]:
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    done = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, env=dict(os.environ)
    )
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu, done.stdout


def main() -> None:
    times: dict[str, list[tuple[float, float]]] = {name: [] for name in LOADERS}
    outputs = set()
    _run(LOADERS["c"])  # warm the file system cache and DVC's own state
    for round_ in range(ROUNDS):
        order = list(LOADERS) if round_ % 2 == 0 else list(reversed(LOADERS))
        for name in order:
            wall, cpu, out = _run(LOADERS[name])
            times[name].append((wall, cpu))
            outputs.add(out)
    if len(outputs) != 1:
        raise SystemExit(f"the two loaders printed different statuses: {sorted(outputs)}")
    median = {
        name: (statistics.median(w for w, _ in runs), statistics.median(c for _, c in runs))
        for name, runs in times.items()
    }
    for name, (wall, cpu) in median.items():
        print(f"dvc status, {name} loader: median wall {wall:.2f} s, CPU {cpu:.2f} s")
    ratio = median["c"][1] / median["pure"][1]
    print(f"C / pure loader: CPU {ratio:.2f}, wall {median['c'][0] / median['pure'][0]:.2f}")


if __name__ == "__main__":
    main()
