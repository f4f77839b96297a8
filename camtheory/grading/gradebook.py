"""Gradebooks: the class's scores per student and assignment, in the layouts LMSs import, and the roster.

One table is made from the report rows (:func:`table`): a line per student (from
the roster when there is one), a cell per assignment, each cell one of

``graded``
    the score (a student who handed in an exercise twice gets the higher one, and
    a note says so);
``missing``
    nothing was handed in for this assignment;
``error``
    a submission of this assignment could not be graded (an unreadable notebook,
    the grader's own failure): the reason is in the report;
``not graded``
    nothing was graded for this assignment, but the student handed in a file that
    could not be attributed to any exercise (a wrong file): it may be this one.

and then written in a layout (:data:`LAYOUTS`):

``plain``
    ``student, id, name``, one column per assignment, ``total``, ``flags`` (the
    rows' flags, and what they list for the instructor's review: similar
    submissions, code close to a solution); a second line gives the points
    possible; the cells say ``missing``, ``error`` and ``not graded`` in words.
    For reading, and for spreadsheets.
``canvas``
    Canvas's gradebook import: ``Student, ID, SIS User ID, SIS Login ID,
    Section``, then one column per assignment (named ``Name (id)`` as in the
    roster when it is a Canvas export, so that the import updates that
    assignment), and the ``Points Possible`` line second. Canvas reads every
    other column as a new assignment, so there is no total and no flags column;
    cells that are not a score are left empty (Canvas keeps them ungraded) and
    listed in the notes.
``moodle``
    Moodle's grade import (CSV, users identified by ID number or email address):
    ``First name, Last name, ID number, Email address``, then per assignment its
    grade column and a ``(feedback)`` column, which Moodle imports as the grade's
    feedback: it says missing, error or not graded, and the flags the student's
    own feedback shows (never the instructor's review). Moodle has no
    points-possible line (it would be read as a user).
``gradescope``
    Gradescope's gradebook layout: ``First Name, Last Name, SID, Email,
    Sections``, then per assignment its score and ``<assignment> - Max Points``.

The roster (:func:`read_roster`) is any of these LMSs' exports, or a CSV with
``student``, ``id`` and ``name``: headers are matched case-insensitively, and
the column that names students as the submissions do (the ``{student}`` of the
naming pattern) is the course's ``roster_key``, or else the first of
:data:`KEY_COLUMNS` that the roster fills for every student, without duplicates.
"""

import csv
import io
import re
from dataclasses import dataclass, field

from camtheory.grading.course import GRADEBOOK_LAYOUTS
from camtheory.grading.row import points
from camtheory.grading.sanitize import csv_cell

LAYOUTS = GRADEBOOK_LAYOUTS
#: What a cell that holds no score says, by state.
STATES = ("graded", "missing", "error", "not graded")
#: Columns that may name students as the submissions do, in the order they are tried (normalised headers).
KEY_COLUMNS = ("student", "sis login id", "login id", "username", "sid", "id number", "email address", "email",
               "sis user id", "id")
#: Normalised headers of each field, as the LMSs write them.
FIELDS = {
    "name": ("name", "full name", "names", "student name"),
    "first": ("first name", "firstname", "given name"),
    "last": ("last name", "lastname", "surname", "family name"),
    "id": ("id",),
    "sis_user_id": ("sis user id",),
    "sis_login_id": ("sis login id", "login id"),
    "section": ("section", "sections"),
    "email": ("email address", "email"),
    "id_number": ("id number", "idnumber"),
    "sid": ("sid", "student id"),
    "username": ("username",),
}
#: Headers that only a Canvas export has: there, "Student" is the student's name.
CANVAS_MARKERS = ("sis user id", "sis login id")
_CANVAS_ASSIGNMENT = re.compile(r"^(?P<name>.*\S)\s+\((?P<id>\d+)\)$")


def _norm(header):
    return " ".join(str(header or "").replace("_", " ").split()).casefold()


@dataclass
class Roster:
    """The students of a class, read from an LMS export or a plain roster.

    ``students`` holds one dict per student with ``key`` (how submissions name
    the student) and the fields of :data:`FIELDS` that the file has;
    ``key_column`` is the header that gave the keys; ``assignment_headers``
    maps an assignment's name to its column in a Canvas export (``Name (id)``).
    """

    students: list
    key_column: str
    assignment_headers: dict = field(default_factory=dict)
    notes: list = field(default_factory=list)

    def find(self, student):
        """The roster entry of the submission's `student` (compared case-insensitively), or None."""
        if student is None:
            return None
        return self._index().get(str(student).casefold())

    def _index(self):
        return {s["key"].casefold(): s for s in self.students}


def read_roster(path, key=None):
    """The :class:`Roster` of a CSV file (an LMS export or ``student, id, name``), checked before any grading.

    Parameters
    ----------
    path : str or Path
    key : str, optional
        The header of the column that names students as the submissions do
        (case-insensitive); default: the first of :data:`KEY_COLUMNS` that every
        student has, each once.

    Raises
    ------
    ValueError
        If the file cannot be read, has no usable key column, or names a
        student twice, with the columns it has.
    """
    try:
        with open(path, newline="", encoding="utf-8-sig") as fh:
            text = fh.read()
    except (OSError, UnicodeDecodeError) as exc:
        raise ValueError(f"roster must be a readable UTF-8 CSV file, got {path} ({exc})") from None
    reader = csv.reader(io.StringIO(text))
    header = next(reader, None)
    if not header:
        raise ValueError(f"roster must be a CSV with a header line, got {path} (empty)")
    names = [_norm(h) for h in header]
    canvas = any(m in names for m in CANVAS_MARKERS)
    lines = []
    for values in reader:
        if not any(v.strip() for v in values):
            continue
        rec = {names[i]: values[i].strip() for i in range(min(len(names), len(values)))}
        first = values[0].strip().casefold() if values else ""
        if first in ("points possible", "(points possible)"):  # the second line of a Canvas or plain export
            continue
        lines.append(rec)
    columns = [n for n in KEY_COLUMNS if n in names and not (canvas and n == "student")]
    if key is not None:
        want = _norm(key)
        if want not in names:
            raise ValueError(f"roster_key must name a column of the roster, got {key!r} "
                             f"(columns: {', '.join(header)})")
        columns = [want]
    key_column, notes = None, []
    for column in columns:
        keys = [rec.get(column, "") for rec in lines]
        filled = [k for k in keys if k]
        folded = [k.casefold() for k in filled]
        if not filled:
            continue
        duplicates = sorted({k for k in filled if folded.count(k.casefold()) > 1})
        if duplicates and key is None:
            continue
        if duplicates:
            raise ValueError(f"roster must name each student once in its column {key!r}, got "
                             f"{', '.join(duplicates[:5])} more than once")
        key_column = column
        blank = len(keys) - len(filled)
        if blank:
            notes.append(f"roster: {blank} line(s) without a {column!r} left out (a test student?)")
        break
    if key_column is None:
        raise ValueError(f"roster must have a column that names every student once, one of "
                         f"{', '.join(c for c in KEY_COLUMNS if c != 'student' or not canvas)} "
                         f"(or roster_key in course.toml), got columns {', '.join(header)}")
    students = []
    for rec in lines:
        if not rec.get(key_column):
            continue
        entry = {"key": rec[key_column]}
        for fieldname, headers in FIELDS.items():
            for h in headers:
                if rec.get(h):
                    entry[fieldname] = rec[h]
                    break
        if canvas and rec.get("student"):
            entry["name"] = rec["student"]  # Canvas: "Last, First"
        elif "name" not in entry and not canvas and key_column != "student" and rec.get("student"):
            entry["name"] = rec["student"]
        if "name" not in entry and (entry.get("first") or entry.get("last")):
            entry["name"] = " ".join(x for x in (entry.get("first"), entry.get("last")) if x)
        students.append(entry)
    assignments = {}
    for h in header:
        m = _CANVAS_ASSIGNMENT.match(h.strip())
        if canvas and m:
            assignments[m.group("name")] = h.strip()
    return Roster(students=students, key_column=key_column, assignment_headers=assignments, notes=notes)


def check_students(roster, students):
    """Notes on the submissions' `students` that the roster does not have (said before grading starts)."""
    unknown = sorted({s for s in students if s is not None and roster.find(s) is None})
    if not unknown:
        return []
    shown = ", ".join(unknown[:10]) + (f" and {len(unknown) - 10} more" if len(unknown) > 10 else "")
    return [f"{len(unknown)} student(s) of the submissions are not on the roster (matched by its column "
            f"{roster.key_column!r}): {shown}; they are left out of the gradebook"]


# ---------------------------------------------------------------------------------------------
# The table
# ---------------------------------------------------------------------------------------------


@dataclass
class Cell:
    """One student's result for one assignment."""

    state: str
    score: float = None
    reason: str = ""
    flags: tuple = ()
    review: tuple = ()


@dataclass
class Table:
    """Students (roster entries), assignments (exercise names, in order), and ``cells[(key, exercise)]``."""

    students: list
    exercises: list
    cells: dict
    notes: list


def _flags(row):
    """What a row flags for the student (its own and its tasks' flags), and for the instructor only (review)."""
    shown = list(row.get("flags") or [])
    shown += [f"{t['task']}: {'; '.join(t['flags'])}" for t in row.get("tasks") or [] if t.get("flags")]
    return tuple(shown), tuple(row.get("review") or [])


def table(rows, course, roster=None):
    """The :class:`Table` of the report `rows`: every student, every assignment handed in, a :class:`Cell` each."""
    exercises = sorted({r["exercise"] for r in rows if r.get("exercise")})
    notes = list(roster.notes) if roster is not None else []
    best, errors, unattributed = {}, {}, {}
    for row in rows:
        student = row.get("student")
        if roster is not None and student is not None:
            entry = roster.find(student)
            student = entry["key"] if entry else student
        if not student:
            continue
        key = (student, row.get("exercise"))
        if row.get("exercise") is None:
            unattributed.setdefault(student, []).append(row)
        elif row["status"] != "graded":
            errors.setdefault(key, row)
        elif key in best:
            notes.append(f"{student} handed in {row['exercise']} more than once: the higher score counts")
            if row["score"] > best[key]["score"]:
                best[key] = row
        else:
            best[key] = row
    seen = sorted({k[0] for k in best} | {k[0] for k in errors} | set(unattributed))
    if roster is not None:
        students = roster.students
        known = {s["key"] for s in students}
        for student in [s for s in seen if s not in known]:
            notes.append(f"{student} is not on the roster: left out of the gradebook")
    else:
        students = [{"key": s, "id": s} for s in seen]
    cells = {}
    for s in students:
        for ex in exercises:
            key = (s["key"], ex)
            if key in best:
                row = best[key]
                shown, review = _flags(row)
                cells[key] = Cell("graded", row["score"], flags=shown, review=review)
            elif key in errors:
                row = errors[key]
                shown, review = _flags(row)
                cells[key] = Cell("error", reason=row.get("reason", ""), flags=shown, review=review)
            elif s["key"] in unattributed:
                files = ", ".join(str(r["submission"]) for r in unattributed[s["key"]])
                cells[key] = Cell("not graded", reason=f"a file that is no exercise was handed in ({files})")
            else:
                cells[key] = Cell("missing")
    return Table(students=students, exercises=exercises, cells=cells, notes=notes)


def _split_name(entry):
    first, last = entry.get("first", ""), entry.get("last", "")
    if first or last:
        return first, last
    name = entry.get("name", "")
    if "," in name:  # "Last, First"
        last, _, first = name.partition(",")
        return first.strip(), last.strip()
    first, _, last = name.rpartition(" ")
    return (first, last) if first else (name, "")


def _possible(course, exercise):
    try:
        return points(course.exercises()[exercise].max_score)
    except Exception:  # a course without hidden tests (a report read elsewhere): nothing to say
        return ""


def _lms_notes(tab, course, layout):
    """Every cell an LMS layout leaves empty, said in words (the file itself can hold only numbers there)."""
    out = []
    for s in tab.students:
        for ex in tab.exercises:
            cell = tab.cells[(s["key"], ex)]
            if cell.state != "graded":
                why = f": {cell.reason[:120]}" if cell.reason else ""
                out.append(f"{layout} gradebook: {s['key']}, {course.assignment_of(ex)}: {cell.state}{why} "
                           f"(left empty)")
    return out


def render(tab, course, layout="plain", assignment_headers=None):
    """(CSV text, notes) of the table in `layout` (one of :data:`LAYOUTS`).

    `assignment_headers` maps an assignment to the header a Canvas export gave it
    (:attr:`Roster.assignment_headers`).
    """
    if layout not in LAYOUTS:
        raise ValueError(f"gradebook layout must be one of {', '.join(LAYOUTS)}, got {layout!r}")
    columns = [course.assignment_of(ex) for ex in tab.exercises]
    possible = [_possible(course, ex) for ex in tab.exercises]
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    notes = list(tab.notes)

    def put(cells):
        writer.writerow([csv_cell(c) for c in cells])

    if layout == "plain":
        put(["student", "id", "name", *columns, "total", "flags"])
        put(["(points possible)", "", "", *possible, points(sum(p for p in possible if p != "")), ""])
        for s in tab.students:
            cells = [tab.cells[(s["key"], ex)] for ex in tab.exercises]
            shown = [points(c.score) if c.state == "graded" else c.state for c in cells]
            total = points(sum(c.score for c in cells if c.state == "graded"))
            flags = " | ".join(f"{course.assignment_of(ex)}: {f}" for ex, c in zip(tab.exercises, cells)
                               for f in c.flags + c.review)
            put([s["key"], s.get("id", ""), s.get("name", ""), *shown, total, flags])
        return buf.getvalue(), notes

    notes += _lms_notes(tab, course, layout)
    if layout == "canvas":
        headers = [(assignment_headers or {}).get(c, c) for c in columns]
        put(["Student", "ID", "SIS User ID", "SIS Login ID", "Section", *headers])
        put(["Points Possible", "", "", "", "", *possible])
        for s in tab.students:
            scores = [_score(tab.cells[(s["key"], ex)]) for ex in tab.exercises]
            put([s.get("name", s["key"]), s.get("id", ""), s.get("sis_user_id", ""),
                 s.get("sis_login_id", ""), s.get("section", ""), *scores])
    elif layout == "moodle":
        put(["First name", "Last name", "ID number", "Email address",
             *[h for c in columns for h in (c, f"{c} (feedback)")]])
        for s in tab.students:
            first, last = _split_name(s)
            cells = []
            for ex in tab.exercises:
                cell = tab.cells[(s["key"], ex)]
                words = [] if cell.state == "graded" else [cell.state + (f": {cell.reason}" if cell.reason else "")]
                cells += [_score(cell), "; ".join(words + [f"flag: {f}" for f in cell.flags])]
            put([first, last, s.get("id_number", s.get("id", "")), s.get("email", ""), *cells])
    else:  # gradescope
        put(["First Name", "Last Name", "SID", "Email", "Sections",
             *[h for c in columns for h in (c, f"{c} - Max Points")]])
        for s in tab.students:
            first, last = _split_name(s)
            cells = []
            for ex, p in zip(tab.exercises, possible):
                cells += [_score(tab.cells[(s["key"], ex)]), p]
            put([first, last, s.get("sid", s.get("id", "")), s.get("email", ""), s.get("section", ""), *cells])
    return buf.getvalue(), notes


def _score(cell):
    return points(cell.score) if cell.state == "graded" else ""


def gradebook(rows, course, roster=None, layout="plain"):
    """(CSV text, notes) of the gradebook of the report `rows` in `layout`."""
    headers = roster.assignment_headers if roster is not None else None
    return render(table(rows, course, roster), course, layout, headers)
