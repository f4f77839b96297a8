"""The ``camtheory`` command.

::

    camtheory grade [SUBMISSION.ipynb|FOLDER ...] [--report grades.json] [--csv grades.csv]
                    [--gradebook book.csv] [--gradebook-layout plain|canvas|moodle|gradescope]
                    [--feedback DIR] [--roster roster.csv] [--roster-key COLUMN]
                    [--pattern '{student}/{exercise}.ipynb'] [--exercise NAME] [--jobs N]
                    [--task NAME ...] [--resume] [--process-per-submission] [--course DIR]
    camtheory check NOTEBOOK.ipynb
    camtheory exercises build | check | release DIR [--book-url URL]

Every option of ``grade`` but ``--task``, ``--resume`` and the cluster's can
be set in the course's ``course.toml`` (``[grading]``); a flag overrides its key.

``grade`` writes each report whole or not at all and exits 0 once every
submission has its row (students' failures are in the report, not in the
exit status). ``check`` prints readable feedback and exits 0 only when
everything passes. ``exercises check`` exits 1 when a committed student
notebook differs from its instructor source. Nothing heavy is imported
before a command runs, so ``camtheory --help`` answers at once.
"""

import argparse
import os
import sys
from pathlib import Path

#: The gradebook layouts (camtheory.grading.course.GRADEBOOK_LAYOUTS; repeated so that --help imports nothing).
GRADEBOOK_LAYOUTS = ("plain", "canvas", "moodle", "gradescope")


def _positive_float(text):
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number of seconds, got {text!r}") from None
    if not value > 0:
        raise argparse.ArgumentTypeError(f"expected a positive number of seconds, got {text!r}")
    return value


def _positive_int(text):
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {text!r}")
    return value


def _parser():
    parser = argparse.ArgumentParser(prog="camtheory", description="Camera projection models: exercises and grading.")
    sub = parser.add_subparsers(dest="command", required=True)

    def common(p):
        p.add_argument("--course", type=Path, default=None,
                       help="course folder holding course.toml (default: found from the working directory)")
        p.add_argument("--timeout", type=_positive_float, default=None,
                       help="seconds each task and each top-level cell may run (default: the course's, 10)")

    g = sub.add_parser("grade", help="grade submissions and write the reports",
                       description="Grade submissions and write the reports. Every option but --task, --resume "
                                   "and the cluster ones may also be set in course.toml's [grading] table; a flag "
                                   "overrides its key.")
    g.add_argument("submissions", nargs="*", type=Path,
                   help="submitted .ipynb files, or folders of them (default: the course's [grading] submissions)")
    g.add_argument("--report", type=Path, default=None, help="JSON report to write (default: the course's)")
    g.add_argument("--csv", type=Path, default=None, help="also write a CSV, one line per submission")
    g.add_argument("--gradebook", type=Path, default=None,
                   help="also write a gradebook CSV for an LMS: one row per student, one column per assignment")
    g.add_argument("--gradebook-layout", default=None, choices=GRADEBOOK_LAYOUTS,
                   help="the gradebook's layout: plain (default), canvas, moodle or gradescope")
    g.add_argument("--feedback", type=Path, default=None,
                   help="folder for one feedback file per submission (Markdown and HTML)")
    g.add_argument("--roster", type=Path, default=None,
                   help="roster CSV: an export of Canvas, Moodle or Gradescope, or columns student, id, name")
    g.add_argument("--roster-key", default=None, metavar="COLUMN",
                   help="the roster column that names students as the submissions do (default: found)")
    g.add_argument("--pattern", default=None,
                   help="how submissions are named, e.g. '{student}/{exercise}.ipynb' (default: the course's)")
    g.add_argument("--exercise", default=None, help="grade every submission as this exercise")
    g.add_argument("--task", action="append", default=None, metavar="NAME",
                   help="grade only this task (repeatable); the other tasks of an existing report are kept")
    g.add_argument("--resume", action="store_true",
                   help="keep the rows of an existing or interrupted report for unchanged submissions")
    g.add_argument("--jobs", type=_positive_int, default=None,
                   help="submissions graded in parallel (default: the course's, else 1)")
    g.add_argument("--scheduler", default=None, metavar="ADDRESS",
                   help="grade on this Dask scheduler (tcp://host:8786) instead of local processes")
    g.add_argument("--cluster", default=None, metavar="local:N",
                   help="start a local Dask cluster of N workers for this run (a trial of --scheduler)")
    g.add_argument("--total-timeout", type=_positive_float, default=None,
                   help="wall-clock seconds for one submission (default: the course's, else 180)")
    g.add_argument("--tests", type=Path, default=None, help="hidden tests to use instead of the course's")
    g.add_argument("--seed", type=int, default=None, help="seed of the random cases (default: the course's)")
    g.add_argument("--quiet", action="store_true",
                   help="no progress: neither the bar (on a terminal) nor one line per finished submission")
    g.add_argument("--process-per-submission", action="store_true",
                   help="start every sandboxed child as a fresh process instead of forking it from a warm fork "
                        "server (slower, the same reports; for debugging a child, or CAMTHEORY_FORK_SERVER=0)")
    common(g)

    c = sub.add_parser("check", help="check one notebook and print feedback for its author")
    c.add_argument("notebook", type=Path)
    common(c)

    e = sub.add_parser("exercises", help="build, check or release the student notebooks")
    e.add_argument("action", choices=["build", "check", "release"])
    e.add_argument("target", nargs="?", type=Path, default=None, help="release: the folder to write")
    e.add_argument("--course", type=Path, default=None, help="course folder (default: found from here)")
    e.add_argument("--book-url", default=None, metavar="URL",
                   help="release: where the book is served, for the hints' links (default: the course's book_url)")
    return parser


def _cmd_grade(args):
    from camtheory.grading.run import GradeRun

    return GradeRun(args).run()


def _cmd_check(args):
    from camtheory.grading import check
    from camtheory.grading.course import Course

    feedback = check(args.notebook, course=Course.find(args.course), timeout=args.timeout)
    print(feedback)
    row = feedback.row
    return 0 if row["status"] == "graded" and row["score"] == row["max_score"] else 1


def _cmd_exercises(args):
    from camtheory.grading import exercises
    from camtheory.grading.course import Course

    course = Course.find(args.course)
    if args.action == "release":
        from camtheory.grading.release import release

        if args.target is None:
            print("camtheory exercises release: name the folder to write, e.g. `release student-release`",
                  file=sys.stderr)
            return 2
        made = release(course, args.target, book_url=args.book_url)
        for warning in made.warnings:
            print(f"camtheory exercises release: warning: {warning}", file=sys.stderr)
        print(f"wrote {len(made.files)} files of the student release to {args.target}")
        return 0
    if args.action == "build":
        written = exercises.build(course.exercises_dir, course.book_url)
        for path in written:
            print(f"wrote {path}")
        print(f"{len(written)} notebook(s) updated")
        return 0
    stale = exercises.stale(course.exercises_dir, course.book_url)
    for path in stale:
        print(f"out of date: {path} (run `camtheory exercises build`)")
    return 1 if stale else 0


def _run(args):
    if args.command == "grade":
        return _cmd_grade(args)
    if args.command == "check":
        return _cmd_check(args)
    return _cmd_exercises(args)


def main(argv=None):
    """Entry point of the ``camtheory`` command; returns the exit status."""
    args = _parser().parse_args(argv)
    try:
        return _run(args)
    except ValueError as exc:
        from camtheory.grading.sanitize import clean_text

        print(f"camtheory {args.command}: {clean_text(exc)}", file=sys.stderr)
        return 2
    except ModuleNotFoundError as exc:
        if not (exc.name or "").startswith("camtheory."):
            raise
        # The student checker ships only what `check` needs (camtheory.grading.checker).
        print(f"camtheory {args.command}: not part of this installation (the student checker runs "
              f"`camtheory check` only; {exc.name} is the instructor's)", file=sys.stderr)
        return 2
    except BrokenPipeError:
        # The reader went away (`camtheory check ... | head`): stop quietly, as other commands do; the output
        # still buffered would raise again when Python flushes it at exit, so it goes to /dev/null.
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 1


def command(argv=None):
    """The ``camtheory`` command: :func:`main`, then its exit without the interpreter's teardown.

    When main returns, the command's work is done (its reports written and
    closed). The exit handlers run (the fork servers stop, the temporary
    folders go) and the output is flushed; what is skipped is the interpreter
    taking its modules apart one by one, which after grading a class (numpy,
    sympy and the hidden tests loaded) costs a fifth of a second of nothing.
    """
    import atexit

    code = main(argv)
    atexit._run_exitfuncs()
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):
            pass
    os._exit(code if isinstance(code, int) else 1)


if __name__ == "__main__":
    command()
