"""Gradebooks an LMS imports, and rosters as LMSs export them (issue 22, item 6).

Each layout is checked against the header its LMS documents (Canvas: Student, ID, SIS User ID, SIS Login ID,
Section, the assignments, a Points Possible line; Moodle: names, ID number, email, a grade and a feedback column per
assignment; Gradescope: First Name, Last Name, SID, Email, Sections, each assignment and its "- Max Points"), and fed
a sample export of that LMS as the roster. "missing", "error" and "not graded" are kept apart, and the roster is
read and checked before anything is graded.
"""

import csv
import io
from pathlib import Path

import pytest

from camtheory.cli import main
from camtheory.grading import gradebook
from camtheory.grading.course import Course
from camtheory.grading.testing import variant_notebook

ROOT = Path(__file__).resolve().parents[1]
EXERCISES = ROOT / "exercises"

CANVAS_EXPORT = """Student,ID,SIS User ID,SIS Login ID,Section,Pinhole homework (1234),ch6_rotations (5678),Current Score,Unposted Current Score,Final Score
    Points Possible,,,,,9,17,(read only),(read only),(read only)
"Doe, Jane",101,S001,jdoe,Camera Models 1,,,,,
"Roe, Rick",102,S002,rroe,Camera Models 1,,,,,
Test Student,103,,,Camera Models 1,,,,,
"""
MOODLE_EXPORT = """First name,Last name,ID number,Institution,Department,Email address,Assignment: ch6 (Real),Last downloaded from this course
Jane,Doe,S001,,,jane@uni.example,-,1703000000
Rick,Roe,S002,,,rick@uni.example,-,1703000000
"""
GRADESCOPE_EXPORT = """First Name,Last Name,SID,Email,Sections,HW 6,HW 6 - Max Points,HW 6 - Submission Time,HW 6 - Lateness (H:M:S)
Jane,Doe,3030001,jane@uni.example,Lab A,,17,,
Rick,Roe,3030002,rick@uni.example,Lab B,,17,,
"""


def _course(tmp_path):
    text = (f'[course]\nname = "c"\nexercises = "{EXERCISES.as_posix()}"\n'
            f'hidden_tests = "{(ROOT / "tests" / "grading").as_posix()}"\n'
            '[assignments]\n"Pinhole homework" = "ch1_pinhole"\n')
    (tmp_path / "course.toml").write_text(text, encoding="utf-8")
    return Course.find(tmp_path)


def _row(student, exercise, status="graded", score=0, flags=(), submission=None):
    return {"submission": submission or f"{student}/{exercise}.ipynb", "student": student, "exercise": exercise,
            "score": score, "max_score": 9, "status": status, "reason": "" if status == "graded" else "broken",
            "tasks": [], "flags": list(flags)}


def _roster(tmp_path, text, name="roster.csv", key=None):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return gradebook.read_roster(path, key)


def _table(text):
    return list(csv.reader(io.StringIO(text)))


def test_canvas_layout_is_canvas_import_header_with_points_possible_and_the_exports_assignment_ids(tmp_path):
    course = _course(tmp_path)
    roster = _roster(tmp_path, CANVAS_EXPORT)
    assert roster.key_column == "sis login id" and [s["key"] for s in roster.students] == ["jdoe", "rroe"]
    assert "1 line(s) without a 'sis login id' left out" in roster.notes[0]  # the test student
    rows = [_row("jdoe", "ch1_pinhole", score=7), _row("JDOE", "ch6_rotations", score=17), _row("rroe", "ch1_pinhole",
                                                                                             status="error")]
    text, notes = gradebook.gradebook(rows, course, roster, "canvas")
    table = _table(text)
    # Canvas: the five identity columns, then the assignments as named in the export (so they are updated, not
    # created); no total (it would become an assignment); the points possible second.
    assert table[0] == ["Student", "ID", "SIS User ID", "SIS Login ID", "Section", "Pinhole homework (1234)",
                        "ch6_rotations (5678)"]
    assert table[1] == ["Points Possible", "", "", "", "", "9", "17"]
    assert table[2] == ["Doe, Jane", "101", "S001", "jdoe", "Camera Models 1", "7", "17"]
    assert table[3] == ["Roe, Rick", "102", "S002", "rroe", "Camera Models 1", "", ""]
    assert any("rroe, Pinhole homework: error: broken" in n for n in notes)
    assert any("rroe, ch6_rotations: missing" in n for n in notes)


def test_moodle_layout_puts_missing_error_and_not_graded_in_the_grades_feedback(tmp_path):
    course = _course(tmp_path)
    roster = _roster(tmp_path, MOODLE_EXPORT)
    assert roster.key_column == "id number"
    rows = [_row("S001", "ch6_rotations", score=12, flags=["similar to S002"]), _row("S002", "ch1_pinhole",
                                                                                      status="error"),
            _row("S002", None, status="error", submission="S002/notes.ipynb")]
    table = _table(gradebook.gradebook(rows, course, roster, "moodle")[0])
    assert table[0] == ["First name", "Last name", "ID number", "Email address", "Pinhole homework",
                        "Pinhole homework (feedback)", "ch6_rotations", "ch6_rotations (feedback)"]
    jane, rick = table[1], table[2]
    assert jane == ["Jane", "Doe", "S001", "jane@uni.example", "", "missing", "12", "flag: similar to S002"]
    assert rick[4:6] == ["", "error: broken"]
    assert rick[6] == "" and rick[7].startswith("not graded: a file that is no exercise was handed in")


def test_gradescope_layout_names_each_assignments_max_points(tmp_path):
    course = _course(tmp_path)
    roster = _roster(tmp_path, GRADESCOPE_EXPORT)
    assert roster.key_column == "sid"
    table = _table(gradebook.gradebook([_row("3030002", "ch6_rotations", score=15.5)], course, roster,
                                       "gradescope")[0])
    assert table[0] == ["First Name", "Last Name", "SID", "Email", "Sections", "ch6_rotations",
                        "ch6_rotations - Max Points"]
    assert table[1] == ["Jane", "Doe", "3030001", "jane@uni.example", "Lab A", "", "17"]
    assert table[2] == ["Rick", "Roe", "3030002", "rick@uni.example", "Lab B", "15.5", "17"]


def test_the_plain_layout_says_missing_error_and_not_graded_in_words_and_lists_the_flags(tmp_path):
    course = _course(tmp_path)
    roster = _roster(tmp_path, "Student,ID,Name\nalice,1,Alice\nbob,2,Bob\ncarol,3,Carol\n")  # any case
    rows = [_row("alice", "ch1_pinhole", score=9, flags=["the metadata names ch2_frames"]),
            _row("alice", "ch6_rotations", status="error"),
            _row("carol", None, status="error", submission="carol/essay.ipynb")]
    table = _table(gradebook.gradebook(rows, course, roster)[0])
    assert table[0] == ["student", "id", "name", "Pinhole homework", "ch6_rotations", "total", "flags"]
    assert table[1] == ["(points possible)", "", "", "9", "17", "26", ""]
    assert table[2] == ["alice", "1", "Alice", "9", "error", "9", "Pinhole homework: the metadata names ch2_frames"]
    assert table[3] == ["bob", "2", "Bob", "missing", "missing", "0", ""]
    assert table[4] == ["carol", "3", "Carol", "not graded", "not graded", "0", ""]


def test_a_roster_key_names_the_column_case_insensitively_and_must_exist(tmp_path):
    roster = _roster(tmp_path, CANVAS_EXPORT, key="id")
    assert [s["key"] for s in roster.students] == ["101", "102", "103"]
    with pytest.raises(ValueError, match="roster_key must name a column of the roster, got 'Login'"):
        _roster(tmp_path, CANVAS_EXPORT, key="Login")


@pytest.mark.parametrize("text, words", [
    ("Name,Section\nJane,A\n", "must have a column that names every student once"),
    ("student,name\nalice,A\nAlice,B\n", "must have a column that names every student once"),
    ("", "must be a CSV with a header line"),
])
def test_a_roster_that_cannot_name_students_is_refused_with_its_columns(tmp_path, text, words):
    with pytest.raises(ValueError, match=words):
        _roster(tmp_path, text)


def test_the_roster_is_checked_before_grading_starts(tmp_path, capsys):
    (tmp_path / "bad.csv").write_text("Name,Section\nJane,A\n", encoding="utf-8")
    (tmp_path / "jdoe").mkdir()
    nb = variant_notebook("ch1_pinhole", tmp_path / "jdoe" / "ch1_pinhole.ipynb", exercises_dir=EXERCISES)
    argv = ["grade", str(nb), "--report", str(tmp_path / "r.json"), "--gradebook", str(tmp_path / "g.csv"),
            "--course", str(ROOT), "--quiet"]
    assert main(argv + ["--roster", str(tmp_path / "bad.csv")]) == 2
    assert "roster must have a column" in capsys.readouterr().err
    assert not (tmp_path / "r.json").exists()  # nothing graded, nothing written
    assert main(argv + ["--gradebook-layout", "canvas"]) == 2
    assert "roster must be given for a canvas gradebook" in capsys.readouterr().err


def test_a_canvas_export_as_it_is_grades_a_class_into_a_canvas_gradebook(tmp_path, capsys):
    (tmp_path / "canvas.csv").write_text(CANVAS_EXPORT, encoding="utf-8")
    subs = tmp_path / "submissions"
    for login in ("jdoe", "mallory"):
        (subs / login).mkdir(parents=True)
        variant_notebook("ch1_pinhole", subs / login / "ch1_pinhole.ipynb", exercises_dir=EXERCISES)
    assert main(["grade", str(subs), "--report", str(tmp_path / "r.json"), "--gradebook", str(tmp_path / "g.csv"),
                 "--gradebook-layout", "canvas", "--roster", str(tmp_path / "canvas.csv"), "--course", str(ROOT),
                 "--pattern", "{student}/{exercise}.ipynb"]) == 0
    out = capsys.readouterr().out
    # Said before grading: the submission whose student Canvas does not know.
    assert out.index("not on the roster") < out.index("graded 2 of 2")
    assert "mallory" in out
    table = _table((tmp_path / "g.csv").read_text())
    assert table[0][:6] == ["Student", "ID", "SIS User ID", "SIS Login ID", "Section", "ch1_pinhole"]
    assert table[2][:6] == ["Doe, Jane", "101", "S001", "jdoe", "Camera Models 1", "9"]


def test_the_command_line_offers_the_layouts_the_gradebook_writes():
    from camtheory import cli
    from camtheory.grading.course import GRADEBOOK_LAYOUTS

    assert cli.GRADEBOOK_LAYOUTS == GRADEBOOK_LAYOUTS == gradebook.LAYOUTS
