"""Reports: the JSON report, the CSV of submissions, the LMS gradebook, feedback files.

Every file is written whole or not at all: to a temporary file in the same
directory, flushed to disk, then renamed over the target with
:func:`os.replace`. Every string in a row was cleaned when the row was
made (:mod:`camtheory.grading.sanitize`); CSV cells are also neutralised
against formula injection, and a row that cannot be written is replaced by
an error line rather than losing the rows of everyone else.
"""

import csv
import hashlib
import io
import json
import os
import re
import tempfile
import time
from pathlib import Path

from camtheory.grading import feedback
from camtheory.grading.row import Record, points
from camtheory.grading.sanitize import clean_text, csv_cell

REPORT_VERSION = 2


def atomic_write_text(path, text):
    """Write `text` to `path` whole or not at all (temporary file + ``os.replace``)."""
    path = Path(path)
    directory = path.parent if str(path.parent) else Path(".")
    if not directory.is_dir():
        raise ValueError(f"report path must be in an existing directory, got {path}")
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=directory)
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise


# ---------------------------------------------------------------------------------------------
# JSON
# ---------------------------------------------------------------------------------------------


def summary(rows):
    graded = [r for r in rows if r["status"] == "graded"]
    return {
        "submissions": len(rows),
        "graded": len(graded),
        "errors": len(rows) - len(graded),
        "full_marks": sum(1 for r in graded if r["max_score"] and r["score"] == r["max_score"]),
        "flagged": sum(1 for r in rows if r.get("flags") or any(t.get("flagged") for t in r.get("tasks", []))),
    }


def report_document(rows, settings=None, similarity=None):
    """The JSON report: run settings (course, seed), a summary, similar pairs, one row per submission."""
    doc = {"version": REPORT_VERSION, "generated": time.strftime("%Y-%m-%dT%H:%M:%S%z")}
    doc.update(settings or {})
    doc["summary"] = summary(rows)
    if similarity is not None:
        doc["similarity"] = similarity
    doc["submissions"] = rows
    return doc


def plain(value):
    """`value` with every row (a :class:`~camtheory.grading.row.Record`) as its JSON object."""
    return json.loads(json.dumps(value, default=_record, allow_nan=False))


def _record(value):
    if isinstance(value, Record):
        return value.to_dict()
    raise TypeError(f"{type(value).__name__} is not part of a report")


def writable(row):
    """`row` as the JSON object the report holds, or an error row saying why it could not be written."""
    from camtheory.grading.row import Row

    try:
        doc = row.to_dict() if isinstance(row, Record) else row
        json.dumps(doc, allow_nan=False)
        return doc
    except (TypeError, ValueError, RecursionError) as exc:
        name = row.get("submission") if hasattr(row, "get") else None
        return Row(submission=clean_text(name if isinstance(name, str) else "?"),
                   reason=f"this row could not be written ({type(exc).__name__})").to_dict()


def write_json(path, rows, settings=None, similarity=None):
    """Write the JSON report, strict JSON (RFC 8259: no NaN or infinity anywhere); a bad row costs only itself."""
    doc = report_document([writable(r) for r in rows], settings, similarity)
    atomic_write_text(path, json.dumps(doc, indent=1, default=_record, allow_nan=False) + "\n")


def read_report(path):
    """A report written by :func:`write_json` (for ``--resume`` and ``--task``)."""
    try:
        doc = json.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        raise ValueError(f"report must be a JSON report written by camtheory grade, got {path} ({exc})") from None
    if not isinstance(doc, dict) or not isinstance(doc.get("submissions"), list):
        raise ValueError(f"report must be a JSON report written by camtheory grade, got {path} (no submissions)")
    return doc


def stable_view(doc):
    """The report without what legitimately differs between two runs (times), for comparing gradings."""
    doc = plain(doc)
    doc.pop("generated", None)
    for row in doc.get("submissions", []):
        row.pop("seconds", None)
    return doc


def file_digest(path):
    """SHA-256 of a regular file's bytes (the identity of a submission for --resume)."""
    from camtheory.grading.intake import open_regular

    fd, _ = open_regular(path)
    h = hashlib.sha256()
    with os.fdopen(fd, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


# ---------------------------------------------------------------------------------------------
# CSV of submissions
# ---------------------------------------------------------------------------------------------


def _task_columns(rows):
    columns = []
    for row in sorted(rows, key=lambda r: str(r.get("exercise") or "")):
        for t in row["tasks"]:
            col = f"{row['exercise']}/{t['task']}"
            if col not in columns:
                columns.append(col)
    return columns


def csv_text(rows):
    """One line per submission; one column per task (``exercise/task``, points), grouped by exercise.

    ``flags`` are the rules a submission breaks (also in its feedback), ``similar`` what the similarity
    report says of it: whom its code is close to (for the instructor only).
    """
    columns = _task_columns(rows)
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(["submission", "student", "exercise", "score", "max_score", "status", "flags", "reason",
                     "similar", *columns])
    for row in rows:
        try:
            scores = {f"{row['exercise']}/{t['task']}": t["points"] for t in row["tasks"]}
            flags = list(row.get("flags", [])) + [f"{t['task']}: {'; '.join(t['flags'])}"
                                                  for t in row["tasks"] if t.get("flags")]
            cells = [row["submission"], row.get("student"), row.get("exercise"), row["score"], row["max_score"],
                     row["status"], " | ".join(flags), row["reason"], " | ".join(row.get("review") or []),
                     *[scores.get(c, "") for c in columns]]
            line = io.StringIO()
            csv.writer(line, lineterminator="\n").writerow([csv_cell(c) for c in cells])
            buf.write(line.getvalue())
        except Exception as exc:  # one broken row must not cost the others theirs
            writer.writerow([csv_cell(str(row.get("submission", "?"))), "", "", "", "", "error", "",
                             csv_cell(f"this row could not be written ({type(exc).__name__})")])
    return buf.getvalue()


def write_csv(path, rows):
    atomic_write_text(path, csv_text(rows))


# ---------------------------------------------------------------------------------------------
# Gradebook: one row per student, one column per assignment (LMS import)
# ---------------------------------------------------------------------------------------------


def read_roster(path):
    """``[{"student", "id", "name"}]`` from a roster CSV with a ``student`` column (``id``, ``name`` optional)."""
    try:
        with open(path, newline="", encoding="utf-8-sig") as fh:
            reader = csv.DictReader(fh)
            if not reader.fieldnames or "student" not in reader.fieldnames:
                raise ValueError(f"roster must be a CSV with a 'student' column, got columns {reader.fieldnames}")
            out = []
            for rec in reader:
                key = (rec.get("student") or "").strip()
                if key:
                    out.append({"student": key, "id": (rec.get("id") or key).strip(),
                                "name": (rec.get("name") or "").strip()})
            return out
    except OSError as exc:
        raise ValueError(f"roster must be a readable CSV file, got {path} ({exc.strerror})") from None


def gradebook(rows, course, roster=None):
    """(CSV text, notes) of the gradebook: ``id``, ``name``, one column per assignment, ``total``.

    Students come from the roster when there is one (in its order; students
    without a submission get empty cells), else from the submissions. When a
    student handed in one exercise twice, the higher score counts and a note
    says so; submissions whose student is not on the roster are left out and
    listed in the notes.
    """
    exercises = sorted({r["exercise"] for r in rows if r.get("exercise")})
    columns = [course.assignment_of(e) for e in exercises]
    best, notes = {}, []
    for row in rows:
        if row["status"] != "graded" or not row.get("student"):
            continue
        key = (row["student"], row["exercise"])
        if key in best:
            notes.append(f"{row['student']} handed in {row['exercise']} more than once: the higher score counts")
            if row["score"] <= best[key]["score"]:
                continue
        best[key] = row
    if roster is not None:
        students = roster
        known = {s["student"] for s in roster}
        for student in sorted({k[0] for k in best} - known):
            notes.append(f"{student} is not on the roster: left out of the gradebook")
    else:
        students = [{"student": s, "id": s, "name": ""} for s in sorted({k[0] for k in best})]
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(["id", "name", *columns, "total"])
    for s in students:
        scores = [best.get((s["student"], e), {}).get("score") for e in exercises]
        total = sum(x for x in scores if x is not None)
        writer.writerow([csv_cell(s["id"]), csv_cell(s["name"]), *[("" if x is None else x) for x in scores],
                         points(total)])
    return buf.getvalue(), notes


def write_gradebook(path, rows, course, roster=None):
    text, notes = gradebook(rows, course, roster)
    atomic_write_text(path, text)
    return notes


# ---------------------------------------------------------------------------------------------
# Feedback files
# ---------------------------------------------------------------------------------------------

_SAFE = re.compile(r"[^A-Za-z0-9_.-]+")


def _component(text, fallback):
    name = _SAFE.sub("_", clean_text(text or "")).strip("._")[:80]
    return name or fallback


def feedback_paths(row, folder):
    """(markdown, html) paths of one row's feedback files under `folder`: ``<student>/<exercise>.md``."""
    stem = Path(str(row["submission"])).stem
    digest = hashlib.sha1(str(row["submission"]).encode("utf-8", "replace")).hexdigest()[:10]
    student = _component(row.get("student"), f"submission-{digest}")
    name = _component(row.get("exercise") or stem, f"notebook-{digest}")
    base = Path(folder) / student / name
    return base.with_suffix(".md"), base.with_suffix(".html")


def write_feedback(rows, folder):
    """Write a Markdown and an HTML feedback file per submission; return the paths written."""
    folder = Path(folder)
    written, used = [], set()
    for row in rows:
        md, page = feedback_paths(row, folder)
        if md in used:  # two submissions of one student and exercise: keep both files
            suffix = hashlib.sha1(str(row["submission"]).encode("utf-8", "replace")).hexdigest()[:8]
            md, page = md.with_name(f"{md.stem}-{suffix}.md"), page.with_name(f"{page.stem}-{suffix}.html")
        used.add(md)
        md.parent.mkdir(parents=True, exist_ok=True)
        try:
            texts = feedback.markdown(row), feedback.html_page(row)
        except Exception as exc:  # one row's feedback must not cost the others theirs
            note = f"The feedback of this submission could not be written ({type(exc).__name__}).\n"
            texts = note, f"<!DOCTYPE html>\n<html lang=\"en\"><body><p>{note}</p></body></html>\n"
        atomic_write_text(md, texts[0])
        atomic_write_text(page, texts[1])
        written += [md, page]
    return written
