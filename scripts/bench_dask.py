"""Measure grading on a Dask LocalCluster against local processes, on the same submissions and machine.

N submissions (default 500; the seven exercises in turn, two in three solutions and one in three untouched)
are graded with `camtheory grade --jobs 2` and with `camtheory grade --cluster local:2`, in alternation
(``--pairs`` times: local, cluster, local, cluster, ...), and every report is compared with the first. Prints
each run, the throughput of each path over all its runs, their ratio (target: the cluster at least 0.8 times
local; on a shared machine a single pair can move by 10 % either way, which alternation spreads over both
paths), the cluster's fixed start-up (cluster, scatter of the grader) measured on its own, and the extra cost
per submission of the distributed path.

    .venv/bin/python scripts/bench_dask.py            # 500 submissions, 2 pairs
    .venv/bin/python scripts/bench_dask.py -n 100 --pairs 1
"""

import argparse
import json
import os
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_grading import build_submissions, processor  # noqa: E402

from camtheory.cli import main as camtheory_main  # noqa: E402
from camtheory.grading.report import read_report, stable_view  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def grade(paths, report, *how):
    start = time.perf_counter()
    rc = camtheory_main(["grade", *map(str, paths), "--report", str(report), "--quiet", "--course", str(ROOT), *how])
    return rc, time.perf_counter() - start


def startup():
    """Seconds to start a LocalCluster(2) and scatter the prepared grader to both workers."""
    from camtheory.grading import executors
    from camtheory.grading.grader import Grader

    grader = Grader(ROOT)
    start = time.perf_counter()
    list(executors.dask(grader, [], cluster="local:2"))
    return time.perf_counter() - start


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("-n", type=int, default=500, help="number of submissions (default 500)")
    parser.add_argument("--pairs", type=int, default=2, help="local/cluster pairs, in alternation (default 2)")
    args = parser.parse_args(argv)
    if args.n < 1 or args.pairs < 1:
        raise SystemExit(f"bench_dask: -n and --pairs must be >= 1, got -n {args.n} --pairs {args.pairs}")
    load_before = os.getloadavg()
    local_runs, dask_runs, rcs, views = [], [], [], []
    with tempfile.TemporaryDirectory(prefix="camtheory-bench-dask-") as tmp:
        folder = Path(tmp)
        paths = build_submissions(folder, args.n)
        paths_of_a_pair = ((local_runs, "local", ("--jobs", "2")), (dask_runs, "dask", ("--cluster", "local:2")))
        for k in range(args.pairs):
            for runs, name, how in paths_of_a_pair:
                report = folder / f"{name}-{k}.json"
                rc, seconds = grade(paths, report, *how)
                rcs.append(rc)
                runs.append(seconds)
                views.append(stable_view(read_report(report)))
                print(f"pair {k + 1}, {' '.join(how)}: {seconds:.1f} s (load {os.getloadavg()[0]:.2f})", flush=True)
        fixed = startup()
    identical = all(v == views[0] for v in views)
    local_s, dask_s = sum(local_runs) / args.pairs, sum(dask_runs) / args.pairs  # mean seconds of one run
    ratio = local_s / dask_s  # throughput of the cluster relative to local processes
    extra = (dask_s - fixed - local_s) / args.n
    print(f"machine: {processor()}, {os.cpu_count()} cores; load average before {load_before[0]:.2f}, "
          f"after {os.getloadavg()[0]:.2f}")
    print(f"--jobs 2:          {args.n} submissions in {local_s:.1f} s on average over {args.pairs} run(s) "
          f"({args.n / local_s:.2f} per second)")
    print(f"--cluster local:2: {args.n} submissions in {dask_s:.1f} s on average over {args.pairs} run(s) "
          f"({args.n / dask_s:.2f} per second), of which about {fixed:.1f} s start-up (cluster and scatter)")
    print(f"cluster throughput / local throughput = {ratio:.2f} (target >= 0.8); extra cost per submission "
          f"beyond start-up {1000 * extra:.0f} ms; reports {'identical' if identical else 'DIFFERENT'}")
    print(json.dumps({"submissions": args.n, "pairs": args.pairs, "local_s": [round(x, 1) for x in local_runs],
                      "dask_s": [round(x, 1) for x in dask_runs], "ratio": round(ratio, 2),
                      "startup_s": round(fixed, 1), "extra_ms": round(1000 * extra), "identical": identical}))
    return 0 if not any(rcs) and identical else 1


if __name__ == "__main__":
    raise SystemExit(main())
