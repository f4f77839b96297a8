"""Import time in a fresh interpreter: ``import camtheory`` against ``import numpy`` alone.

Each measurement starts a new Python process (the interpreter of this run)
that times its own ``import`` statements with time.perf_counter, so the
interpreter's start-up, which is the same for every module, is left out.
Every child first imports numpy, then the module: camtheory imports numpy
first anyway, so the second time stamp is the module's whole import time and
the first is numpy's alone *in the same process*. Pairing the two makes the
ratio robust to load (a slow process is slow for both). The processes for
the different modules are interleaved and every figure is a median over the
runs.

Byte code: an installed package imports from cached ``.pyc`` files, and so
must the benchmark, or camtheory would pay for compiling its sources on every
import while numpy (installed with its caches) would not. The children run
with ``PYTHONDONTWRITEBYTECODE`` removed and ``PYTHONPYCACHEPREFIX`` set to a
private folder under the temporary directory, so the caches are written
there, never into the source tree; one warm-up run per module fills them.
"""

import os
import subprocess
import sys
import tempfile
from pathlib import Path

from benchmarks import report
from benchmarks._timing import median

REPO = Path(__file__).resolve().parents[1]

#: Module name to the import statement that is timed.
STATEMENTS = {
    "camtheory": "import camtheory",
    "camtheory.symbolic": "import camtheory.symbolic",
    "camtheory.figures": "import camtheory.figures",
}

# Prints numpy's import time and the total after the module's import, in one line.
_CHILD = (
    "import time; t0 = time.perf_counter(); import numpy; t1 = time.perf_counter(); {stmt}; "
    "t2 = time.perf_counter(); print(repr(t1 - t0), repr(t2 - t0))"
)


#: Private byte-code cache of the children (see the module docstring).
PYCACHE = Path(tempfile.gettempdir()) / "camtheory-bench-pycache"


def child_env():
    """Environment of the child processes: off-screen drawing, byte code cached in :data:`PYCACHE`."""
    env = dict(os.environ)
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    env.update({"MPLBACKEND": "Agg", "PYVISTA_OFF_SCREEN": "true", "PYTHONPYCACHEPREFIX": str(PYCACHE)})
    return env


def time_import(statement, python=sys.executable):
    """(numpy seconds, total seconds) of ``import numpy; <statement>`` in a fresh interpreter (one run)."""
    out = subprocess.run(
        [python, "-c", _CHILD.format(stmt=statement)],
        capture_output=True,
        text=True,
        cwd=REPO,
        env=child_env(),
        check=False,
    )
    if out.returncode != 0:
        raise RuntimeError(f"{statement!r} failed in a fresh interpreter:\n{out.stderr.strip()}")
    numpy_s, total_s = (float(x) for x in out.stdout.strip().splitlines()[-1].split())
    return numpy_s, total_s


def measure(modules, runs):
    """Median import seconds of each module, and of numpy in the same processes.

    Parameters
    ----------
    modules : sequence of str
        Keys of :data:`STATEMENTS`.
    runs : int
        Fresh processes per module, at least 1 (after one warm-up process each).

    Returns
    -------
    dict of str to (float, float)
        Module to (median total seconds, median numpy seconds in the same processes).
    """
    if not (isinstance(runs, int) and runs >= 1):
        raise ValueError(f"runs must be an integer >= 1, got {runs!r}")
    unknown = [m for m in modules if m not in STATEMENTS]
    if unknown:
        raise ValueError(f"modules must be among {', '.join(STATEMENTS)}; got {', '.join(unknown)}")
    for m in modules:
        time_import(STATEMENTS[m])
    samples = {m: [] for m in modules}
    for _ in range(runs):
        for m in modules:
            samples[m].append(time_import(STATEMENTS[m]))
    return {m: (median([t for _, t in v]), median([n for n, _ in v])) for m, v in samples.items()}


def rows_from_times(times):
    """Table rows from :func:`measure`'s result."""
    rows = []
    for m in STATEMENTS:
        if m in times:
            total_s, numpy_s = times[m]
            target = report.VS_NUMPY_IMPORT if m == "camtheory" else None
            rows.append(
                report.Row("fresh-process import (median)", f"import {m}", total_s,
                           "import numpy (same processes)", numpy_s, target,
                           extra={"import": STATEMENTS[m]})  # for --profile
            )
    return rows


def run(runs=9, modules=tuple(STATEMENTS)):
    """Measure and return (rows, raw) with raw = {module: median seconds}."""
    times = measure(modules, runs)
    return rows_from_times(times), times


def importtime_top(statement="import camtheory", count=12, python=sys.executable):
    """The modules with the largest self time under ``python -X importtime`` (for --profile).

    Returns
    -------
    list of (int, int, str)
        (self microseconds, cumulative microseconds, module) for the `count`
        largest self times.
    """
    out = subprocess.run(
        [python, "-X", "importtime", "-c", statement],
        capture_output=True, text=True, cwd=REPO, env=child_env(), check=True,
    )
    entries = []
    for line in out.stderr.splitlines():
        if not line.startswith("import time:") or "self [us]" in line:
            continue
        self_us, cum_us, name = (part.strip() for part in line[len("import time:"):].split("|"))
        entries.append((int(self_us), int(cum_us), name.strip()))
    return sorted(entries, reverse=True)[:count]


#: The command-line target: ``camtheory --help`` at most 1.2 times a bare ``import camtheory``.
VS_IMPORT_CAMTHEORY = report.Target(1 / 1.2, "<= 1.2x import camtheory")


def cli_command(python=sys.executable):
    """``camtheory --help`` as installed next to `python` (the console script), else through ``-m``."""
    script = Path(python).parent / "camtheory"
    if script.is_file():
        return [str(script), "--help"]
    return [python, "-c", "import sys; from camtheory.cli import main; sys.argv[0] = 'camtheory'; main(['--help'])"]


def _wall(cmd):
    import time

    t0 = time.perf_counter()
    out = subprocess.run(cmd, capture_output=True, text=True, cwd=REPO, env=child_env(), check=False)
    t = time.perf_counter() - t0
    if out.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed:\n{out.stderr.strip()}")
    return t


def run_cli(runs=9, python=sys.executable):
    """Whole-process medians of ``camtheory --help`` and ``python -c "import camtheory"``, interleaved.

    Both are whole processes (interpreter start-up included), as a user waits for them.
    Returns (rows, raw).
    """
    if not (isinstance(runs, int) and runs >= 1):
        raise ValueError(f"runs must be an integer >= 1, got {runs!r}")
    cmds = {"camtheory --help": cli_command(python), 'python -c "import camtheory"': [python, "-c", "import camtheory"]}
    for cmd in cmds.values():
        _wall(cmd)  # warm-up: byte code and file caches
    samples = {k: [] for k in cmds}
    for _ in range(runs):
        for k, cmd in cmds.items():
            samples[k].append(_wall(cmd))
    times = {k: median(v) for k, v in samples.items()}
    row = report.Row("fresh process, whole (median)", "camtheory --help", times["camtheory --help"],
                     'python -c "import camtheory"', times['python -c "import camtheory"'], VS_IMPORT_CAMTHEORY)
    return [row], times
