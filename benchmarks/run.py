"""Run the benchmark suite: print one Markdown table and write benchmarks/results.md.

Usage (from the repository root)::

    .venv/bin/python -m benchmarks            # projection, lenses, rotations, imports, grading (several minutes)
    .venv/bin/python -m benchmarks --book     # and the book builds (several minutes more)
    .venv/bin/python -m benchmarks --profile  # and a profile of every camtheory call that misses its target

``python benchmarks/run.py`` works as well. See benchmarks/README.md.
"""

import argparse
import cProfile
import datetime
import io
import os
import pstats
import shlex
import sys
from pathlib import Path

if __package__ in (None, ""):
    # Run as a script (python benchmarks/run.py): make the package importable.
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from benchmarks import report  # noqa: E402
from benchmarks._timing import machine_info  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
RESULTS = REPO / "benchmarks" / "results.md"

PARTS = ("projection", "lenses", "rotations", "imports", "grading")


def parse_args(argv=None):
    p = argparse.ArgumentParser(prog="python -m benchmarks", description=__doc__.split("\n\n")[0])
    p.add_argument("--book", action="store_true", help="also time a clean book build and a one-line-change rebuild")
    p.add_argument("--book-source", choices=("head", "worktree"), default="head",
                   help="what the book build copies: the committed tree (default) or the working tree")
    p.add_argument("--book-chapter", default=None, help="chapter that gets the one-line change (path from the repo root)")
    p.add_argument("--only", action="append", choices=PARTS, help="run only these parts (repeatable)")
    p.add_argument("--points", type=int, default=1_000_000, help="points projected (default 1,000,000)")
    p.add_argument("--batch", type=int, action="append", default=None,
                   help="rotations per batch, repeatable; 1 means one rotation without a batch axis "
                        "(default 1, 10,000, 100,000 and 1,000,000)")
    p.add_argument("--model-points", type=int, action="append", default=None,
                   help="points for the every-model figures, repeatable (default 100,000 and 1,000,000; the targets apply from 1,000,000)")
    p.add_argument("--repeat", type=int, default=7, help="rounds of best-of timing (default 7)")
    p.add_argument("--import-runs", type=int, default=9, help="fresh processes per import figure (default 9)")
    p.add_argument("--profile", action="store_true", help="profile the camtheory calls that miss their target")
    p.add_argument("--camtheory", type=Path, default=None, metavar="DIR",
                   help="benchmark the camtheory package found in DIR (e.g. a patched copy) instead of the installed one")
    p.add_argument("--blas-threads", type=int, default=None, metavar="N",
                   help="set OPENBLAS_NUM_THREADS=N for this run (numpy's matrix products; recorded in the results)")
    p.add_argument("--output", type=Path, default=RESULTS, help=f"Markdown file written (default {RESULTS.relative_to(REPO)})")
    p.add_argument("--no-write", action="store_true", help="print the table only")
    args = p.parse_args(argv)
    args.batch = args.batch or [1, 10_000, 100_000, 1_000_000]
    args.model_points = args.model_points or [100_000, 1_000_000]
    for name in ("points", "batch", "model_points", "repeat", "import_runs"):
        values = getattr(args, name)
        for value in values if isinstance(values, list) else [values]:
            if value < 1:
                p.error(f"--{name.replace('_', '-')} must be at least 1, got {value}")
    if args.blas_threads is not None and args.blas_threads < 1:
        p.error(f"--blas-threads must be at least 1, got {args.blas_threads}")
    if args.camtheory is not None and not (args.camtheory / "camtheory" / "__init__.py").is_file():
        p.error(f"--camtheory must be a folder holding camtheory/__init__.py, got {args.camtheory}")
    return args


def use_camtheory_from(folder):
    """Import camtheory from `folder` here and in every child process; return the package's path.

    Raises
    ------
    RuntimeError
        If camtheory was imported already from elsewhere, or the import does not resolve to `folder`.
    """
    folder = Path(folder).resolve()
    loaded = sys.modules.get("camtheory")
    if loaded is not None and folder not in Path(loaded.__file__).resolve().parents:
        raise RuntimeError(f"camtheory is already imported from {loaded.__file__}")
    sys.path.insert(0, str(folder))
    os.environ["PYTHONPATH"] = os.pathsep.join([str(folder)] + [p for p in [os.environ.get("PYTHONPATH")] if p])
    import camtheory

    where = Path(camtheory.__file__).resolve()
    if folder not in where.parents:
        raise RuntimeError(f"--camtheory {folder}: camtheory was imported from {where} instead")
    return where.parent


def _say(message):
    print(message, file=sys.stderr, flush=True)


def collect(args):
    """Run the selected parts; return the table rows in order."""
    parts = args.only or PARTS
    rows = []
    if "projection" in parts:
        from benchmarks import projection

        _say(f"projection: {args.points:,} points, best of {args.repeat} ...")
        rows += projection.run(args.points, args.repeat)[0]
        for n in args.model_points:
            _say(f"projection: every model on {n:,} points, best of {args.repeat} ...")
            rows += projection.run_models(n, args.repeat)[0]
        _say(f"projection: per call on {projection.FEW_POINTS} points ...")
        rows += projection.run_per_call(args.repeat)[0]
    if "lenses" in parts:
        from benchmarks import lenses

        _say(f"lenses: undistort and distort {args.points:,} points, a 10-view calibration, best of {args.repeat} ...")
        rows += lenses.run(args.points, args.repeat)[0]
    if "rotations" in parts:
        from benchmarks import rotations

        for n in args.batch:
            _say(f"rotations: {'one rotation' if n == 1 else f'batch of {n:,}'}, best of {args.repeat} ...")
            rows += rotations.run(n, args.repeat)[0]
    if "imports" in parts:
        from benchmarks import imports

        _say(f"imports: median of {args.import_runs} fresh processes ...")
        rows += imports.run(args.import_runs)[0]
        rows += imports.run_cli(args.import_runs)[0]
    if args.book:
        from benchmarks import book

        _say(f"book: clean build and rebuild of a copy ({args.book_source}); a few minutes ...")
        chapter = args.book_chapter or book.DEFAULT_CHAPTER
        rows += book.run(args.book_source, chapter)[0]
    if "grading" in parts:
        from benchmarks import grading

        _say("grading: scripts/bench_grading.py ...")
        rows += grading.run()[0]
    return rows


def profile_text(rows, calls=3, top=12):
    """cProfile (or -X importtime) listings of the camtheory calls of the rows that miss their target."""
    out = io.StringIO()
    seen = set()
    for row in rows:
        # One listing per camtheory call, even when it misses several targets.
        if row.met is not False or (row.section, row.subject) in seen:
            continue
        seen.add((row.section, row.subject))
        fn = row.extra.get("fn")
        stmt = row.extra.get("import")
        out.write(f"\n### {row.section}: {row.subject} ({row.status()})\n\n```\n")
        if fn is not None:
            prof = cProfile.Profile()
            prof.enable()
            for _ in range(calls):
                fn()
            prof.disable()
            stats = pstats.Stats(prof, stream=out)
            stats.sort_stats("tottime").print_stats(top)
        elif stmt is not None:
            from benchmarks import imports

            out.write(f"python -X importtime -c {stmt!r}: largest self times\n")
            out.write(f"{'self [us]':>10} {'cumulative [us]':>16}  module\n")
            for self_us, cum_us, name in imports.importtime_top(stmt, top):
                out.write(f"{self_us:>10} {cum_us:>16}  {name}\n")
        out.write("```\n")
    return out.getvalue()


def results_markdown(rows, info, command, profile=""):
    """The content of results.md."""
    when = datetime.datetime.now().astimezone().strftime("%Y-%m-%d %H:%M %Z")
    lines = [
        "# Benchmark results",
        "",
        f"Measured {when} with `{command}`.",
        "",
        *report.machine_lines(info),
        "",
        "Ratios are reference time / camtheory time measured in the same run (best of the rounds for "
        "computations, median of fresh processes for imports). See benchmarks/README.md for what each "
        "figure compares.",
        "",
        report.markdown_table(rows),
    ]
    if profile:
        lines += ["## Profiles of the missed targets", profile]
    return "\n".join(lines)


def main(argv=None):
    args = parse_args(argv)
    os.environ.setdefault("MPLBACKEND", "Agg")
    os.environ.setdefault("PYVISTA_OFF_SCREEN", "true")
    if args.blas_threads is not None:
        if "numpy" in sys.modules:
            raise RuntimeError("--blas-threads must be set before numpy is imported (run python -m benchmarks)")
        os.environ["OPENBLAS_NUM_THREADS"] = str(args.blas_threads)
    source = use_camtheory_from(args.camtheory) if args.camtheory else None
    info = machine_info()
    if source is not None:
        info["camtheory_source"] = str(source)
    rows = collect(args)
    # The machine is shared: the load during the run says how much to trust the figures.
    info["load_average_end"] = os.getloadavg()
    prof = profile_text(rows) if args.profile else ""
    table = report.markdown_table(rows)
    print("\n".join(report.machine_lines(info)) + "\n")
    print(table)
    if prof:
        print(prof)
    if not args.no_write:
        shown = ["python", "-m", "benchmarks"] + list(sys.argv[1:] if argv is None else argv)
        args.output.write_text(results_markdown(rows, info, shlex.join(shown), prof), encoding="utf-8")
        _say(f"wrote {args.output}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
