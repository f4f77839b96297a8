"""Reports: the JSON report, the CSV of submissions, feedback files (the gradebook: :mod:`camtheory.grading.gradebook`).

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
# Feedback files
# ---------------------------------------------------------------------------------------------

_SAFE = re.compile(r"[^A-Za-z0-9_.-]+")


def _component(text, fallback):
    """A file-name component for `text`: `text` itself when it is already a safe name, else a marked one.

    A name that had to be changed (unsafe characters, dots or underscores at an
    end, too long) gets ``~`` and a digest of the original: ``~`` is in no safe
    name, so a student called ``(bob)`` can never get ``bob``'s own file.
    """
    raw = clean_text(text) if text else ""
    name = _SAFE.sub("_", raw).strip("._")[:80]
    if name and name == raw:
        return name
    digest = hashlib.sha256(str(text).encode("utf-8", "surrogatepass")).hexdigest()[:10]
    return f"{name or fallback}~{digest}"


def feedback_paths(row, folder):
    """(markdown, html) paths of one row's feedback files under `folder`: ``<student>/<exercise>.md``."""
    stem = Path(str(row["submission"])).stem
    student = _component(row.get("student"), "submission")
    name = _component(row.get("exercise") or stem, "notebook")
    base = Path(folder) / student / name
    return base.with_suffix(".md"), base.with_suffix(".html")


def write_feedback(rows, folder, show_hidden=False):
    """Write a Markdown and an HTML feedback file per submission; return the paths written.

    `show_hidden` is the course's ``show_hidden_cases``. A student who handed
    in one exercise twice gets a second file marked with ``~`` and a digest of
    the submission (never another student's name).
    """
    folder = Path(folder)
    written, used = [], set()
    for row in rows:
        md, page = feedback_paths(row, folder)
        if md in used:  # two submissions of one student and exercise: keep both files
            suffix = hashlib.sha256(str(row["submission"]).encode("utf-8", "surrogatepass")).hexdigest()[:10]
            md, page = md.with_name(f"{md.stem}~{suffix}.md"), page.with_name(f"{page.stem}~{suffix}.html")
        used.add(md)
        md.parent.mkdir(parents=True, exist_ok=True)
        try:
            texts = feedback.markdown(row, show_hidden), feedback.html_page(row, show_hidden)
        except Exception as exc:  # one row's feedback must not cost the others theirs
            note = f"The feedback of this submission could not be written ({type(exc).__name__}).\n"
            texts = note, f"<!DOCTYPE html>\n<html lang=\"en\"><body><p>{note}</p></body></html>\n"
        atomic_write_text(md, texts[0])
        atomic_write_text(page, texts[1])
        written += [md, page]
    return written
