"""``camtheory grade``: a whole class, from the submission folders to every report.

Each finished row is appended to a journal beside the report
(``grades.json.journal``), so an interrupted run loses nothing: ``--resume``
keeps the rows of unchanged submissions (same bytes, same course settings)
from the report and the journal, and grades the rest. The reports themselves
are written whole at the end, or not at all; the journal is then removed.
"""

import copy
import json
import os
import sys
from pathlib import Path

from camtheory.grading import report, similarity
from camtheory.grading.course import Course
from camtheory.grading.row import Row, points
from camtheory.grading.sanitize import clean_text


def collect(paths):
    """The submissions named on the command line: files as given, folders searched for ``*.ipynb``.

    Folders are walked without following symbolic links; a link found there
    is still listed, so it gets its own row saying why it is not graded.
    """
    out = []
    for p in paths:
        p = Path(p)
        if p.is_dir() and not p.is_symlink():
            found = []
            for folder, dirs, files in os.walk(p, followlinks=False):
                dirs[:] = sorted(d for d in dirs if not d.startswith("."))
                found += [Path(folder) / f for f in files if f.endswith(".ipynb")]
            out += sorted(found)
        else:
            out.append(p)
    seen, unique = set(), []
    for p in out:
        if str(p) not in seen:
            seen.add(str(p))
            unique.append(p)
    return unique


def journal_path(report_path):
    return Path(f"{report_path}.journal")


def _digest(path):
    try:
        return report.file_digest(path)
    except ValueError:
        return None


class GradeRun:
    """One ``camtheory grade`` invocation (the parsed command line in `args`)."""

    def __init__(self, args):
        self.args = args

    def _say(self, text):
        if not self.args.quiet:
            print(clean_text(text))

    def _previous(self, settings):
        """{(submission, digest): row} that --resume or --task may keep, from the report and its journal."""
        rows = []
        path = self.args.report
        if path.exists():
            doc = report.read_report(path)
            if {k: doc.get(k) for k in ("course", "seed")} == {k: settings[k] for k in ("course", "seed")}:
                rows += doc["submissions"]
            elif self.args.task:
                raise ValueError(f"report {path} was graded with seed {doc.get('seed')}, not {settings['seed']}: "
                                 f"--task can only update a report of the same course and seed")
        journal = journal_path(path)
        if self.args.resume and journal.exists():
            for line in journal.read_text(encoding="utf-8").splitlines():
                try:
                    rec = json.loads(line)
                except ValueError:
                    continue  # a line cut short by the interruption
                if isinstance(rec, dict) and rec.get("settings") == settings and "row" in rec:
                    rows.append(rec["row"])
        kept = {}
        for r in rows:
            try:
                row = Row.from_dict(r)
            except ValueError:
                continue  # a damaged or forged row is graded again, never trusted
            kept[(row.submission, row.digest)] = row
        return kept

    def run(self):
        args = self.args
        from camtheory.grading.grader import Grader

        for target in [args.report, args.csv, args.gradebook]:
            if target is None:
                continue
            parent = target.parent if str(target.parent) else Path(".")
            if not parent.is_dir():
                print(f"camtheory grade: the report directory {parent} does not exist", file=sys.stderr)
                return 2
        course = Course.find(args.course)
        if args.pattern:
            course.pattern = args.pattern
        grader = Grader(course, hidden_dir=args.tests, timeout=args.timeout, total_timeout=args.total_timeout,
                        seed=args.seed, tasks=args.task)
        settings = grader.settings()
        paths = collect(args.submissions)
        digests = [_digest(p) for p in paths]
        previous = self._previous(settings) if (args.resume or args.task) else {}

        rows = [None] * len(paths)
        todo = []
        for i, (p, d) in enumerate(zip(paths, digests)):
            key = (clean_text(str(p)), d)
            old = previous.get(key)
            if args.resume and not args.task and old is not None and d is not None:
                rows[i] = old
            else:
                todo.append(i)
        if len(todo) < len(paths):
            self._say(f"resuming: {len(paths) - len(todo)} submission(s) kept from the previous run")

        journal = journal_path(args.report)
        with open(journal, "a", encoding="utf-8") as jf:
            def finished(k, row):
                i = todo[k]
                row["digest"] = digests[i]
                rows[i] = row
                jf.write(json.dumps({"settings": settings, "row": row.to_dict()}, allow_nan=False) + "\n")
                jf.flush()

            grader.grade_many([paths[i] for i in todo], jobs=args.jobs, exercise=args.exercise, on_row=finished,
                              executor=self._executor())

        if args.task:
            rows = [self._merge(row, previous.get((row["submission"], row.get("digest")))) for row in rows]
        refs = similarity.references(course) if course.role == "instructor" else None
        sim = similarity.report(rows, refs)
        similarity.review(rows, sim)
        report.write_json(args.report, rows, settings, sim)
        if args.csv:
            report.write_csv(args.csv, rows)
        notes = []
        if args.gradebook:
            roster_path = args.roster or course.roster
            roster = report.read_roster(roster_path) if roster_path else None
            notes = report.write_gradebook(args.gradebook, rows, course, roster)
        if args.feedback:
            report.write_feedback(rows, args.feedback)
        journal.unlink(missing_ok=True)

        for row in rows:
            status = f"{row['score']:g}/{row['max_score']:g}" if row["status"] == "graded" else "ERROR"
            self._say(f"{status:>8}  {row['submission']}  {row['reason'][:100]}")
        for line in similarity.describe(sim) + notes:
            self._say(line)
        graded = sum(1 for r in rows if r["status"] == "graded")
        print(f"graded {graded} of {len(rows)} submission(s); report written to {clean_text(args.report)}")
        return 0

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

    def _merge(self, row, old):
        """The old row with the regraded tasks replaced (``--task``); the new row if there is no old one."""
        if old is None or old.get("status") != "graded" or row["status"] != "graded":
            return row
        new = {t.task: t for t in row.tasks}
        merged = copy.copy(old)
        merged.tasks = [new.get(t.task, t) for t in old.tasks]
        merged.score = points(sum(t.points for t in merged.tasks))
        merged.regraded_tasks = sorted(new)
        return merged
