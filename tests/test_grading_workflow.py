"""The exercise loop as students and instructors use it (issue 11).

* the same notebook always gets the same grade (the course seed), and a regrade is a replay;
* partial credit by check groups; printed output is kept; a stubbed helper is named;
* one grading run writes the JSON report, the CSV, an LMS gradebook and one feedback file per
  submission; ``--task`` regrades one task and keeps the rest; ``--resume`` keeps what is done;
* the student release: tests/test_student_release.py.
"""

import csv
import io
import json
import shutil
from pathlib import Path

import pytest

from camtheory.cli import main
from camtheory.grading import Grader
from camtheory.grading.course import Course
from camtheory.grading.exercises import sources, student_path
from camtheory.grading.report import read_report, stable_view
from camtheory.grading.testing import plant_notebook, variant_notebook

ROOT = Path(__file__).resolve().parents[1]
EXERCISES = ROOT / "exercises"
COURSE = Course.find(ROOT)
TASKS4 = COURSE.exercises()["ch4_approximations"]


def _task(row, name):
    return next(t for t in row["tasks"] if t["task"] == name)


@pytest.fixture(scope="module")
def klass(tmp_path_factory):
    """A small class in the layout {student}/{exercise}.ipynb, with a roster."""
    folder = tmp_path_factory.mktemp("class")
    subs = folder / "submissions"
    weak = TASKS4.task("weak_perspective_matrix")
    no_check = next(m for m in weak.misconceptions if m.name == "no check of zbar")
    para = TASKS4.task("paraperspective_matrix").misconceptions[0]
    made = {
        ("alice", "ch4_approximations"): lambda p: variant_notebook("ch4_approximations", p, exercises_dir=EXERCISES),
        ("alice", "ch1_pinhole"): lambda p: variant_notebook("ch1_pinhole", p, exercises_dir=EXERCISES),
        ("bob", "ch4_approximations"): lambda p: plant_notebook("ch4_approximations", p, "weak_perspective_matrix",
                                                                no_check.plant_source("weak_perspective_matrix"),
                                                                exercises_dir=EXERCISES),
        ("carol", "ch4_approximations"): lambda p: plant_notebook("ch4_approximations", p, "paraperspective_matrix",
                                                                  para.plant_source("paraperspective_matrix"),
                                                                  exercises_dir=EXERCISES),
    }
    for (student, exercise), make in made.items():
        (subs / student).mkdir(parents=True, exist_ok=True)
        make(subs / student / f"{exercise}.ipynb")
    roster = folder / "roster.csv"
    roster.write_text("student,id,name\nalice,s1,Alice\nbob,s2,Bob\ncarol,s3,Carol\ndave,s4,Dave\n", encoding="utf-8")
    return folder, subs, roster


def _grade(folder, subs, roster, name, *extra):
    out = folder / name
    out.mkdir(exist_ok=True)
    argv = ["grade", str(subs), "--report", str(out / "grades.json"), "--csv", str(out / "grades.csv"),
            "--gradebook", str(out / "gradebook.csv"), "--feedback", str(out / "feedback"), "--roster", str(roster),
            "--pattern", "{student}/{exercise}.ipynb", "--jobs", "2", "--course", str(ROOT), "--quiet", *extra]
    assert main(argv) == 0
    return out


@pytest.fixture(scope="module")
def graded(klass):
    folder, subs, roster = klass
    first = _grade(folder, subs, roster, "first")
    second = _grade(folder, subs, roster, "second", "--seed", str(COURSE.seed))
    return folder, first, second


def test_two_gradings_of_the_same_class_give_identical_reports(graded):
    _, first, second = graded
    a, b = read_report(first / "grades.json"), read_report(second / "grades.json")
    assert a["seed"] == COURSE.seed and a["course"] == "camtheory"
    assert stable_view(a) == stable_view(b)
    assert (first / "grades.csv").read_text() == (second / "grades.csv").read_text()
    assert (first / "gradebook.csv").read_text() == (second / "gradebook.csv").read_text()


def test_partial_credit_and_the_misconception_are_in_the_report(graded):
    _, first, _ = graded
    rows = {(r["student"], r["exercise"]): r for r in read_report(first / "grades.json")["submissions"]}
    bob = _task(rows[("bob", "ch4_approximations")], "weak_perspective_matrix")
    assert bob["status"] == "partial" and bob["points"] == 1.5 and bob["max_points"] == 2
    bad = next(g for g in bob["groups"] if not g["passed"])
    assert bad["name"] == "zbar <= 0 raises ValueError" and bad["misconception"]["name"] == "no check of zbar"
    carol = _task(rows[("carol", "ch4_approximations")], "paraperspective_matrix")
    assert carol["points"] == 1.5  # on-axis and behind-the-camera groups still pass
    # Printed output is kept (its first 4 KiB).
    alice = rows[("alice", "ch4_approximations")]
    assert alice["output"]["stdout_bytes"] > 0 and "[[" in alice["output"]["stdout_head"]


def test_the_gradebook_has_one_row_per_student_and_one_column_per_assignment(graded):
    _, first, _ = graded
    table = list(csv.reader(io.StringIO((first / "gradebook.csv").read_text())))
    assert table[0] == ["student", "id", "name", "ch1_pinhole", "ch4_approximations", "total", "flags"]
    assert table[1] == ["(points possible)", "", "", "9", "9", "18", ""]
    got = {r[1]: r[3:-1] for r in table[2:]}
    assert got["s1"] == ["9", "9", "18"] and got["s2"] == ["missing", "8.5", "8.5"]
    assert got["s4"] == ["missing", "missing", "0"]


def test_each_submission_gets_a_feedback_file_with_what_check_shows(graded):
    _, first, _ = graded
    md = (first / "feedback" / "carol" / "ch4_approximations.md").read_text(encoding="utf-8")
    page = (first / "feedback" / "carol" / "ch4_approximations.html").read_text(encoding="utf-8")
    for words in ("weak perspective where para-perspective is asked", "off-axis", "a hidden check"):
        assert words in md and words in page
    # The course does not let feedback show the hidden cases: no failing case, no simplest input.
    assert "simplest failing case" not in md and "expected:" not in md
    assert page.startswith("<!DOCTYPE html>") and "<caption" in page


def test_one_task_is_regraded_and_the_others_are_kept(graded, klass):
    folder, subs, roster = klass
    out = folder / "regrade"
    out.mkdir()
    shutil.copy(graded[1] / "grades.json", out / "grades.json")
    before = read_report(out / "grades.json")
    assert main(["grade", str(subs), "--report", str(out / "grades.json"), "--pattern", "{student}/{exercise}.ipynb",
                 "--task", "centroid_depth", "--course", str(ROOT), "--quiet"]) == 0
    after = read_report(out / "grades.json")
    assert after["tasks"] == ["centroid_depth"]
    for old, new in zip(before["submissions"], after["submissions"]):
        assert new["score"] == old["score"] and [t["task"] for t in new["tasks"]] == [t["task"] for t in old["tasks"]]
        if new["exercise"] == "ch4_approximations":
            assert new["regraded_tasks"] == ["centroid_depth"]


def test_an_interrupted_run_resumes_without_regrading_what_is_done(graded, klass):
    folder, subs, roster = klass
    out = folder / "resumed"
    out.mkdir()
    # An interrupted run left its journal: two rows done, the report not yet written.
    done = read_report(graded[1] / "grades.json")
    with open(out / "grades.json.journal", "w", encoding="utf-8") as fh:
        for row in done["submissions"][:2]:
            fh.write(json.dumps({"settings": {k: done[k] for k in ("course", "seed", "timeout", "total_timeout",
                                                                    "tasks")}, "row": row}) + "\n")
        fh.write('{"settings": {"cut sho')  # the line the interruption cut
    assert main(["grade", str(subs), "--report", str(out / "grades.json"), "--pattern", "{student}/{exercise}.ipynb",
                 "--resume", "--course", str(ROOT), "--quiet"]) == 0
    resumed = read_report(out / "grades.json")
    assert resumed["submissions"][:2] == done["submissions"][:2]  # kept as they were, times included
    assert stable_view(resumed)["submissions"] == stable_view(done)["submissions"]
    assert not (out / "grades.json.journal").exists()


def test_a_stubbed_helper_is_named_not_the_function_that_calls_it(tmp_path):
    stub = "def rotation_x(omega):\n    raise NotImplementedError('rotation_x: write your solution here')\n"
    path = plant_notebook("ch6_rotations", tmp_path / "ch6_rotations.ipynb", "rotation_x", stub,
                          exercises_dir=EXERCISES)
    row = Grader(ROOT).grade(path)
    t = _task(row, "euler_to_matrix")
    assert t["status"] == "not_implemented"
    assert "euler_to_matrix calls rotation_x, which is not implemented yet" in t["feedback"]
    assert "rotation_x is not implemented yet" in _task(row, "rotation_x")["feedback"]


def test_the_committed_notebooks_are_the_released_ones():
    for src in sources(EXERCISES):
        assert student_path(src).exists()


def test_a_notebook_that_draws_random_numbers_gets_the_same_grade_twice(tmp_path):
    # An answer that depends on random draws and on set order: wrong, but wrong the same way every time.
    noisy = ("import random\n"
             "def centroid_depth(R, T, X):\n"
             "    jitter = random.random() + np.random.rand() + len({'a', 'b', 'c'}.__repr__()) * 0\n"
             "    order = list({str(i) for i in range(20)})\n"
             "    return float(np.asarray(T)[2]) + (jitter if order[0] < '5' else -jitter)\n")
    path = variant_notebook("ch4_approximations", tmp_path / "ch4_approximations.ipynb", extra_cells=[noisy],
                            exercises_dir=EXERCISES)
    first, second = Grader(ROOT).grade(path), Grader(ROOT).grade(path)
    a, b = _task(first, "centroid_depth"), _task(second, "centroid_depth")
    assert a["points"] < a["max_points"]
    assert a["groups"] == b["groups"]
