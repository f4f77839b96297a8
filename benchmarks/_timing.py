"""Timing helpers shared by the benchmarks.

Every comparison is timed in one run, with the candidates interleaved: round
``k`` calls each candidate once, in turn, so that a burst of load on a shared
machine slows all of them rather than one. The figure kept for a candidate is
its best (smallest) time over the rounds, the usual estimator for "how fast
can this code go" (noise only ever adds time).
"""

import gc
import os
import platform
import statistics
import sys
import time


def best_of(candidates, repeat):
    """Best-of-`repeat` wall times of several zero-argument callables, interleaved.

    Parameters
    ----------
    candidates : dict of str to callable
        Name to a function taking no argument; its return value is discarded.
    repeat : int
        Number of rounds, at least 1.

    Returns
    -------
    dict of str to float
        Name to the smallest time in seconds (time.perf_counter).
    """
    if not (isinstance(repeat, int) and repeat >= 1):
        raise ValueError(f"repeat must be an integer >= 1, got {repeat!r}")
    best = {name: float("inf") for name in candidates}
    gc_was_enabled = gc.isenabled()
    try:
        for _ in range(repeat):
            # As timeit does: no collection in the middle of a call (it would be charged to that call).
            gc.collect()
            gc.disable()
            for name, fn in candidates.items():
                t0 = time.perf_counter()
                fn()
                best[name] = min(best[name], time.perf_counter() - t0)
            gc.enable()
    finally:
        if gc_was_enabled:
            gc.enable()
        else:
            gc.disable()
    return best


def best_single_call(candidates, calls):
    """Best time of one call of each candidate over `calls` rounds, interleaved, garbage collector off.

    For calls of microseconds: the rounds are as short as the calls, so a burst of load on a
    shared machine spoils a few of them, not all, and every candidate has the same chance
    of a clean round whatever its length (rounds of many calls would favour the shorter one).
    """
    if not (isinstance(calls, int) and calls >= 1):
        raise ValueError(f"calls must be an integer >= 1, got {calls!r}")
    best = {name: float("inf") for name in candidates}
    clock = time.perf_counter
    gc_was_enabled = gc.isenabled()
    gc.disable()
    try:
        for _ in range(calls):
            for name, fn in candidates.items():
                t0 = clock()
                fn()
                t = clock() - t0
                if t < best[name]:
                    best[name] = t
    finally:
        if gc_was_enabled:
            gc.enable()
    return best


def repeated(fn, calls):
    """A callable that calls `fn` `calls` times: one round of a call too short to time alone."""

    def many():
        for _ in range(calls):
            fn()

    return many


def median(values):
    """Median of a non-empty sequence of floats."""
    return statistics.median(values)


def _cpu_model():
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as fh:
            for line in fh:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def _memory_gib():
    try:
        with open("/proc/meminfo", encoding="utf-8") as fh:
            for line in fh:
                if line.startswith("MemTotal:"):
                    return int(line.split()[1]) / 2**20
    except OSError:
        pass
    return None


def machine_info():
    """A dict describing the machine and the library versions the figures depend on."""
    import numpy

    info = {
        "cpu": _cpu_model(),
        "cores": os.cpu_count(),
        "memory_gib": _memory_gib(),
        "os": f"{platform.system()} {platform.release()}",
        "python": sys.version.split()[0],
        "numpy": numpy.__version__,
    }
    for module in ("scipy", "cv2"):
        try:
            info[module] = __import__(module).__version__
        except ImportError:
            info[module] = "not installed"
    try:
        info["load_average"] = os.getloadavg()
    except OSError:
        info["load_average"] = None
    # numpy's matrix products use OpenBLAS threads; their number changes the projection figures.
    info["blas_threads"] = os.environ.get("OPENBLAS_NUM_THREADS", "default")
    return info
