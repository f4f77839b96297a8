"""Measure grading throughput against the cost of starting Python: the fork server, the process path, `import numpy`.

The class: N submissions cycling through the exercises (nine today); two in three
are the instructor solutions (every task runs to the end), one in three the
untouched student notebook. Each round runs, in turn and each as a fresh
process as an instructor runs it:

* ``numpy``: N fresh ``python -c "import numpy"`` processes, J at a time;
* ``fork``: ``camtheory grade --jobs J`` (children forked from the fork servers);
* ``process``: the same with ``--process-per-submission`` (a fresh process per child).

A grading's time is the whole command: interpreter start, imports, the
course, starting the fork servers, every submission, the similarity report
and writing the report. The round's ratio is its fork grading's time over
its numpy run's time (issue 27 asks for at most 1.0 with N >= 60 and J = 2).
Every report must be the same as every other, apart from times. The
1-minute load average is printed before every run: on a shared machine,
read the ratio with the load next to it.

The similarity references are kept in a cache (see
``camtheory.grading.similarity.references``); this script gives the runs a
fresh cache folder of their own and grades once before the rounds (reported
as the cold run), so that every round reads the same warm cache.

Byte code, as benchmarks/imports.py has it: an installed camtheory imports
from cached ``.pyc`` files, as numpy does in every ``import numpy`` run. Where
the environment sets ``PYTHONDONTWRITEBYTECODE`` (this project's development
machine does), a grading run imported from the source tree would compile
camtheory and the hidden tests on every start (a quarter of a CPU second)
while numpy would not; so every run here has that variable removed and
``PYTHONPYCACHEPREFIX`` set to a folder of the benchmark's own (never into the
source tree), which the cold run fills.

    .venv/bin/python scripts/bench_grading.py                  # 60 submissions, 2 jobs, 2 rounds
    .venv/bin/python scripts/bench_grading.py -n 140 --rounds 3
    .venv/bin/python scripts/bench_grading.py --progress > log  # with a line per finished submission
"""

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from camtheory.grading.exercises import sources
from camtheory.grading.report import read_report, stable_view
from camtheory.grading.testing import variant_notebook

ROOT = Path(__file__).resolve().parents[1]


def processor():
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def build_submissions(folder, n):
    names = [s.stem for s in sources(ROOT / "exercises")]
    paths = []
    for i in range(n):
        name = names[i % len(names)]
        variant = "student" if i % 3 == 2 else "solution"
        paths.append(variant_notebook(name, folder / f"{i:03d}-{name}-{variant}.ipynb", variant=variant,
                                      exercises_dir=ROOT / "exercises"))
    return paths


def load():
    return os.getloadavg()[0]


def numpy_starts(n, jobs, env):
    """Seconds for `n` fresh ``python -c "import numpy"`` processes, `jobs` at a time."""
    def one(_):
        subprocess.run([sys.executable, "-c", "import numpy"], check=True, env=env)

    start = time.perf_counter()
    with ThreadPoolExecutor(max_workers=jobs) as pool:
        list(pool.map(one, range(n)))
    return time.perf_counter() - start


def grade(folder, report, jobs, env, process_path=False, progress=False):
    """(exit status, seconds) of one whole ``camtheory grade`` process over `folder`."""
    argv = [sys.executable, "-m", "camtheory.cli", "grade", str(folder), "--report", str(report), "--jobs", str(jobs),
            "--course", str(ROOT), *([] if progress else ["--quiet"]),
            *(["--process-per-submission"] if process_path else [])]
    start = time.perf_counter()
    rc = subprocess.run(argv, env=env, stdout=None if progress else subprocess.DEVNULL).returncode
    return rc, time.perf_counter() - start


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("-n", type=int, default=60, help="number of submissions (default 60)")
    parser.add_argument("-j", "--jobs", type=int, default=2, help="parallel jobs (default 2)")
    parser.add_argument("--rounds", type=int, default=2, help="rounds of numpy, fork, process (default 2)")
    parser.add_argument("--progress", action="store_true",
                        help="grade without --quiet: a line per finished submission")
    args = parser.parse_args(argv)
    print(f"machine: {processor()}, {os.cpu_count()} cores; {args.n} submissions, --jobs {args.jobs}")
    runs, reports, ok = [], [], True
    with tempfile.TemporaryDirectory(prefix="camtheory-bench-") as tmp:
        tmp = Path(tmp)
        folder = tmp / "class"
        folder.mkdir()
        build_submissions(folder, args.n)
        env = dict(os.environ, XDG_CACHE_HOME=str(tmp / "cache"), PYTHONPYCACHEPREFIX=str(tmp / "pycache"))
        env.pop("PYTHONDONTWRITEBYTECODE", None)  # see the docstring: byte code as an installation has it
        before = load()
        rc, cold = grade(folder, tmp / "cold.json", args.jobs, env, progress=args.progress)
        ok &= rc == 0
        reports.append(tmp / "cold.json")
        print(f"  cold  fork     {cold:7.2f} s  ({args.n / cold:5.2f} per second; the first run computes the "
              f"similarity references)  load {before:.2f}")
        for k in range(args.rounds):
            row = {"round": k + 1}
            for what in ("numpy", "fork", "process"):
                row[f"load_{what}"] = before = load()
                if what == "numpy":
                    seconds = numpy_starts(args.n, args.jobs, env)
                else:
                    report = tmp / f"{what}-{k}.json"
                    rc, seconds = grade(folder, report, args.jobs, env, what == "process", args.progress)
                    ok &= rc == 0
                    reports.append(report)
                row[what] = seconds
                rate = f"({args.n / seconds:5.2f} per second)" if what != "numpy" else " " * 18
                print(f"  round {k + 1}  {what:8s} {seconds:7.2f} s  {rate}  load {before:.2f}")
            row["ratio"] = row["fork"] / row["numpy"]
            row["process_ratio"] = row["process"] / row["numpy"]
            print(f"  round {k + 1}  ratio fork/numpy {row['ratio']:.2f}, process/numpy {row['process_ratio']:.2f}")
            runs.append(row)
        views = [stable_view(read_report(r)) for r in reports]
        graded = sum(1 for r in read_report(reports[0])["submissions"] if r["status"] == "graded")
    identical = all(v == views[0] for v in views)
    ok &= identical and graded == args.n
    ratios = [r["ratio"] for r in runs]
    print(f"graded {graded} of {args.n}; the {len(views)} reports (fork and process paths) are "
          f"{'identical' if identical else 'DIFFERENT'} apart from times")
    print(f"fork/numpy ratio: best {min(ratios):.2f}, median {statistics.median(ratios):.2f}; "
          f"fork {statistics.median(args.n / r['fork'] for r in runs):.2f} submissions per second, "
          f"process {statistics.median(args.n / r['process'] for r in runs):.2f} (medians)")
    print(json.dumps({"submissions": args.n, "jobs": args.jobs, "rounds": len(runs), "cold_s": round(cold, 2),
                      "ratio_best": round(min(ratios), 2), "ratio_median": round(statistics.median(ratios), 2),
                      "fork_per_second": round(statistics.median(args.n / r["fork"] for r in runs), 2),
                      "process_per_second": round(statistics.median(args.n / r["process"] for r in runs), 2),
                      "identical": identical}))
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
