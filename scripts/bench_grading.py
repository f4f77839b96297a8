"""Measure grading throughput and reproducibility: N submissions graded twice with `camtheory grade --jobs J`.

The submissions cycle through the seven exercises; two in three are the
instructor solutions (every task runs to the end) and one in three the
untouched student notebook. Each submission runs in its own sandboxed
process, exactly as in production; the figure includes intake, the run, the
diagnosis of failures, the similarity report and writing the report. The
class is graded twice, with the course's own seed: the two reports must be
identical apart from times.

    .venv/bin/python scripts/bench_grading.py            # 100 submissions, 2 jobs
    .venv/bin/python scripts/bench_grading.py -n 20 -j 1
    .venv/bin/python scripts/bench_grading.py --progress > log   # with a line per finished submission
"""

import argparse
import json
import os
import platform
import tempfile
import time
from pathlib import Path

from camtheory.cli import main as camtheory_main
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


def grade(paths, report, jobs, progress=False):
    start = time.perf_counter()
    rc = camtheory_main(["grade", *map(str, paths), "--report", str(report), "--jobs", str(jobs),
                         *([] if progress else ["--quiet"]), "--course", str(ROOT)])
    return rc, time.perf_counter() - start


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("-n", type=int, default=100, help="number of submissions (default 100)")
    parser.add_argument("-j", "--jobs", type=int, default=2, help="parallel jobs (default 2)")
    parser.add_argument("--progress", action="store_true",
                        help="grade without --quiet: a line per finished submission (a bar on a terminal)")
    args = parser.parse_args(argv)
    load_before = os.getloadavg()
    with tempfile.TemporaryDirectory(prefix="camtheory-bench-") as tmp:
        folder = Path(tmp)
        paths = build_submissions(folder, args.n)
        rc1, first = grade(paths, folder / "first.json", args.jobs, args.progress)
        rc2, second = grade(paths, folder / "second.json", args.jobs, args.progress)
        a, b = read_report(folder / "first.json"), read_report(folder / "second.json")
    identical = stable_view(a) == stable_view(b)
    rows = a["submissions"]
    per_exercise = {}
    for row in rows:
        per_exercise.setdefault(row["exercise"], []).append(row["seconds"])
    print(f"machine: {processor()}, {os.cpu_count()} cores; load average before {load_before[0]:.2f}, "
          f"after {os.getloadavg()[0]:.2f}")
    for name, secs in sorted(per_exercise.items()):
        print(f"  {name:24s} {len(secs):3d} submissions, {sum(secs) / len(secs):.2f} s each on average")
    graded = sum(1 for r in rows if r["status"] == "graded")
    print(f"graded {graded} of {len(rows)} submissions with --jobs {args.jobs} in {first:.1f} s, "
          f"then again in {second:.1f} s; the two reports are {'identical' if identical else 'DIFFERENT'} "
          f"apart from times")
    print(json.dumps({"submissions": len(rows), "jobs": args.jobs, "first_s": round(first, 1),
                      "second_s": round(second, 1), "per_second": round(args.n / first, 1),
                      "identical": identical}))
    return 0 if rc1 == rc2 == 0 and graded == len(rows) and identical else 1


if __name__ == "__main__":
    raise SystemExit(main())
