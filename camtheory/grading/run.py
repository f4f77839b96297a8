"""``camtheory grade``: a whole class, from the submission folders to every report.

The settings of a run come from ``course.toml`` (its ``[grading]`` table:
submissions, naming pattern, roster, outputs, limits) and each command-line
flag overrides its key, so that every command of a course is short and the
follow-up commands (``--task``, ``--resume``, ``--cluster``) write the same
files as the first.

Every row records the fingerprint of what decided it
(:mod:`camtheory.grading.fingerprint`). Each finished row is appended to a
journal beside the report (``grades.json.journal``), so an interrupted run
loses nothing: ``--resume`` keeps the rows, from the report and the journal,
whose fingerprint still matches (same bytes, same naming, same hidden tests,
seed and limits), and grades the rest. ``--task NAME`` regrades that task in
the submissions of the exercises that have it, keeping their other tasks only
where their fingerprints match; every submission without such a row (a late
hand-in, a changed notebook, changed hidden tests) is graded in full, so its
maximum is always its exercise's. The reports are written whole at the end, or
not at all; the journal is then removed.
"""

import copy
import json
import os
from pathlib import Path

from camtheory.grading import fingerprint, gradebook, report, similarity
from camtheory.grading.course import Course
from camtheory.grading.progress import Progress, row_line
from camtheory.grading.row import Decided, Row, points
from camtheory.grading.sanitize import clean_text


def collect(paths):
    """The submissions named on the command line: files as given, folders searched for ``*.ipynb``.

    Folders are walked without following symbolic links; a link found there
    is still listed, so it gets its own row saying why it is not graded.
    """
    return [p for p, _ in collect_with_roots(paths)]


def collect_with_roots(paths):
    """``[(submission, its submissions folder)]``: what :func:`collect` finds, with where it was found.

    A file found in a folder given on the command line has that folder; files
    given one by one share the folder that holds them all (their common parent),
    so that ``submissions/*/*.ipynb`` names students by their folders as
    ``submissions/`` does (see :func:`camtheory.grading.course.identify`).
    """
    found, direct = [], []
    for p in paths:
        p = Path(p)
        if p.is_dir() and not p.is_symlink():
            inside = []
            for folder, dirs, files in os.walk(p, followlinks=False):
                dirs[:] = sorted(d for d in dirs if not d.startswith("."))
                inside += [Path(folder) / f for f in files if f.endswith(".ipynb")]
            found += [(f, p) for f in sorted(inside)]
        else:
            found.append((p, None))
            direct.append(p)
    if direct:
        try:
            # Absolute, not resolved: a symbolic link's target says nothing of where it was handed in.
            common = Path(os.path.commonpath([os.path.dirname(os.path.abspath(q)) for q in direct]))
        except ValueError:  # no common folder (another drive): each file by itself
            common = None
        found = [(p, common if root is None else root) for p, root in found]
    seen, unique = set(), []
    for p, root in found:
        if str(p) not in seen:
            seen.add(str(p))
            unique.append((p, root))
    return unique


def journal_path(report_path):
    return Path(f"{report_path}.journal")


def _digest(path):
    from camtheory.grading.intake import file_digest  # the identity of a submission for --resume

    try:
        return file_digest(path)
    except ValueError:
        return None


class GradeRun:
    """One ``camtheory grade`` invocation (the parsed command line in `args`)."""

    def __init__(self, args):
        self.args = args

    def _say(self, text):
        if not self.args.quiet:
            print(clean_text(text))

    # -----------------------------------------------------------------------------------------
    # Settings: course.toml's [grading], each flag overriding its key
    # -----------------------------------------------------------------------------------------

    def options(self, course):
        """The run's settings: ``{name: value}``, each from its flag if given, else from the course."""
        a = self.args

        def pick(flag, key):
            value = getattr(a, flag, None)
            return value if value is not None else getattr(course, key)

        opts = {
            "submissions": list(a.submissions) if a.submissions else list(course.submissions),
            "report": pick("report", "report"),
            "csv": pick("csv", "csv"),
            "gradebook": pick("gradebook", "gradebook"),
            "gradebook_layout": pick("gradebook_layout", "gradebook_layout"),
            "feedback": pick("feedback", "feedback"),
            "roster": pick("roster", "roster"),
            "roster_key": pick("roster_key", "roster_key"),
            "jobs": pick("jobs", "jobs"),
            "total_timeout": pick("total_timeout", "total_timeout"),
        }
        if not opts["submissions"]:
            raise ValueError("submissions must be named: give the files or folders to grade, or set "
                             "[grading] submissions in course.toml")
        if opts["report"] is None:
            raise ValueError("report must be named: pass --report grades.json, or set [grading] report in "
                             "course.toml")
        # A folder named by the course is the course's to create; a flag's folder must exist (a typo stops here).
        for name in ("report", "csv", "gradebook"):
            target = opts[name]
            if target is None:
                continue
            parent = Path(target).parent if str(Path(target).parent) else Path(".")
            if getattr(a, name, None) is None:
                parent.mkdir(parents=True, exist_ok=True)
            elif not parent.is_dir():
                raise ValueError(f"{name} must be in an existing directory, got {target} ({parent} does not exist)")
        return opts

    def _previous(self, report_path):
        """{(submission, digest): row} that --resume or --task may keep, from the report and (--resume) its journal."""
        rows = []
        if report_path.exists():
            rows += report.read_report(report_path)["submissions"]
        journal = journal_path(report_path)
        if self.args.resume and journal.exists():
            for line in journal.read_text(encoding="utf-8").splitlines():
                try:
                    rec = json.loads(line)
                except ValueError:
                    continue  # a line cut short by the interruption
                if isinstance(rec, dict) and "row" in rec:
                    rows.append(rec["row"])
        kept = {}
        for r in rows:
            try:
                row = Row.from_dict(r)
            except ValueError:
                continue  # a damaged or forged row is graded again, never trusted
            kept[(row.submission, row.digest)] = row
        return kept

    # -----------------------------------------------------------------------------------------

    def run(self):
        args = self.args
        from camtheory.grading.grader import Grader, start_fork_servers
        from camtheory.grading.spec import declared_grants

        course = Course.find(args.course)
        if args.pattern:
            course.pattern = args.pattern
        opts = self.options(course)
        report_path = Path(opts["report"])
        # The roster is read, and the submissions checked against it, before anything is graded.
        roster = gradebook.read_roster(opts["roster"], opts["roster_key"]) if opts["roster"] else None
        if roster is None and opts["gradebook"] and opts["gradebook_layout"] != "plain":
            raise ValueError(f"roster must be given for a {opts['gradebook_layout']} gradebook (the LMS needs its "
                             f"students' ids): pass --roster, or set [grading] roster in course.toml")
        executor = self._executor()
        fork_server = False if getattr(args, "process_per_submission", False) else None
        if executor is None:  # they import while the hidden tests load here
            start_fork_servers(sorted(declared_grants(args.tests or course.hidden_dir)), fork_server=fork_server)
        grader = Grader(course, hidden_dir=args.tests, timeout=args.timeout, total_timeout=opts["total_timeout"],
                        seed=args.seed, fork_server=fork_server)
        only = Grader(course, hidden_dir=args.tests, timeout=args.timeout, total_timeout=opts["total_timeout"],
                      seed=args.seed, tasks=args.task, fork_server=fork_server) if args.task else None
        found = collect_with_roots(opts["submissions"])
        paths, roots = [p for p, _ in found], [r for _, r in found]
        items = grader.items(paths, args.exercise, roots)
        digests = [_digest(p) for p in paths]
        fingerprints = fingerprint.Fingerprinter(grader)
        prints = [None] * len(paths)

        def fingerprint_of(i):
            # Computed when first needed: before grading for --resume and --task, else as each row comes back,
            # while the children run (an exercise's task digests are computed once, by its first row).
            if prints[i] is None:
                prints[i] = fingerprints.row(items[i], digests[i])
            return prints[i]

        if roster is not None:
            for note in gradebook.check_students(roster, [item["student"] for item in items]):
                self._say(note)
        previous = self._previous(report_path) if (args.resume or args.task) else {}

        rows = [None] * len(paths)
        full, partial, old_rows = [], [], {}
        for i, (p, d) in enumerate(zip(paths, digests)):
            old = previous.get((clean_text(str(p)), d)) if d is not None else None
            if only is None:
                if args.resume and old is not None and fingerprint.matches(old.get("fingerprint"), fingerprint_of(i)):
                    rows[i] = old
                else:
                    full.append(i)
                continue
            fp = fingerprint_of(i)
            regraded = [t for t in fp["tasks"] if t in only.only_tasks]
            kept = [t for t in fp["tasks"] if t not in only.only_tasks]
            if old is not None and old.get("status") == "graded" and \
                    fingerprint.matches(old.get("fingerprint"), fp, tasks=kept):
                if regraded:
                    partial.append(i)
                    old_rows[i] = old
                else:
                    rows[i] = old  # its exercise has no such task: nothing to run
            else:
                full.append(i)
        self._report_plan(len(paths), full, partial, rows)

        progress = Progress(len(full) + len(partial), quiet=args.quiet)
        journal = journal_path(report_path)
        try:
            with open(journal, "a", encoding="utf-8") as jf:
                def finished(todo, merge):
                    def on_row(k, row):
                        i = todo[k]
                        row.digest = digests[i]
                        if merge:
                            row = _merge(row, old_rows[i])
                        row.fingerprint = Decided(**fingerprint_of(i))
                        rows[i] = row
                        jf.write(json.dumps({"row": row.to_dict()}, allow_nan=False) + "\n")
                        jf.flush()
                        progress.finished(row)
                    return on_row

                for todo, who, merge in ((full, grader, False), (partial, only, True)):
                    if todo:
                        who.grade_many([paths[i] for i in todo], jobs=opts["jobs"], exercise=args.exercise,
                                       on_row=finished(todo, merge), executor=executor,
                                       roots=[roots[i] for i in todo])
        finally:
            progress.close()

        refs = similarity.references(course) if course.role == "instructor" else None
        sim = similarity.report(rows, refs)
        similarity.review(rows, sim)
        settings = (only or grader).settings()
        settings["fingerprint"] = fingerprint.run_fingerprint(grader, opts["roster"])
        report.write_json(report_path, rows, settings, sim)
        if opts["csv"]:
            report.write_csv(opts["csv"], rows)
        notes = []
        if opts["gradebook"]:
            text, notes = gradebook.gradebook(rows, course, roster, opts["gradebook_layout"])
            report.atomic_write_text(opts["gradebook"], text)
        if opts["feedback"]:
            report.write_feedback(rows, opts["feedback"], course.show_hidden_cases)
        journal.unlink(missing_ok=True)

        if progress.lines_at_the_end:
            for row in rows:
                self._say(row_line(row))
        for line in similarity.describe(sim) + notes:
            self._say(line)
        graded = sum(1 for r in rows if r["status"] == "graded")
        print(f"graded {graded} of {len(rows)} submission(s); report written to {clean_text(report_path)}")
        return 0

    def _report_plan(self, total, full, partial, rows):
        kept = sum(1 for r in rows if r is not None)
        if self.args.task:
            names = ", ".join(self.args.task)
            self._say(f"--task {names}: regrading it in {len(partial)} submission(s); {kept} kept (their exercise "
                      f"has no such task); {len(full)} graded in full (no matching row in the report: a late "
                      f"hand-in, a changed notebook, changed hidden tests or settings)")
        elif kept:
            self._say(f"resuming: {kept} submission(s) kept from the previous run, {len(full)} to grade "
                      f"(new, changed, or graded with other hidden tests or settings)")

    def _executor(self):
        """None (local threads), or the Dask executor the command line asks for."""
        scheduler, cluster = getattr(self.args, "scheduler", None), getattr(self.args, "cluster", None)
        if scheduler is None and cluster is None:
            return None
        if scheduler is not None and cluster is not None:
            raise ValueError("give either --scheduler or --cluster, not both")
        from camtheory.grading import executors

        if cluster is not None:
            executors.parse_cluster(cluster)  # refuse a bad value before anything is graded
        return lambda grader, items: executors.dask(grader, items, scheduler=scheduler, cluster=cluster)


def _merge(row, old):
    """The old row with the regraded tasks of `row` in place of its own (``--task``).

    Only called for an old row of the same submission whose fingerprint matches
    on every task kept, so every task of the exercise is in the result and the
    maximum is the exercise's. A regrade that could not run returns its own
    (error) row.
    """
    if row.status != "graded":
        return row
    from camtheory.grading.pipeline import summary

    new = {t.task: t for t in row.tasks}
    merged = copy.copy(old)
    merged.tasks = [new.get(t.task, t) for t in old.tasks]
    merged.score = points(sum(t.points for t in merged.tasks))
    merged.max_score = points(sum(t.max_points for t in merged.tasks))
    merged.regraded_tasks = sorted(new)
    merged.reason = summary(merged.tasks, {e.cell: e for e in merged.notebook_errors}, None)
    merged.seconds = row.seconds
    return merged
