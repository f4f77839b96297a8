"""Runs of `camtheory grade` that follow a first one: --task and --resume, course.toml settings, progress (issue 22).

--task and --resume keep a row only when the fingerprint it recorded (the submission's bytes, the naming, every
task's prepared cases and points, the seed, the limits, the grader) still matches: a late hand-in, a changed notebook
and changed hidden tests are each graded in full, never given the regraded task's points alone. The settings of a
course live in its course.toml ([grading]), with flags overriding, so that the follow-up commands write the same
files as the first. Progress: a line per finished submission when the output is not a terminal, a tqdm bar when it is.
"""

import csv
import io
import json
import shutil
from pathlib import Path

import pytest

from camtheory.cli import main
from camtheory.grading.course import Course, CourseError
from camtheory.grading.progress import Progress
from camtheory.grading.report import read_report
from camtheory.grading.testing import plant_notebook, variant_notebook

ROOT = Path(__file__).resolve().parents[1]
EXERCISES = ROOT / "exercises"
FULL6 = Course.find(ROOT).exercises()["ch6_rotations"].max_score  # 17
WRONG_EULER = "def matrix_to_euler(R):\n    return (0.0, 0.0, 0.0)\n"


@pytest.fixture(scope="module")
def first_run(tmp_path_factory):
    """alice and bob hand in ch6 (solutions), carol ch1 (a solution); graded once into grades.json.

    Graded from the class's folder with relative paths, as an instructor does: a copy of the folder is the same
    class, whose report names the same submissions.
    """
    folder = tmp_path_factory.mktemp("runs")
    subs = folder / "submissions"
    for student, exercise in (("alice", "ch6_rotations"), ("bob", "ch6_rotations"), ("carol", "ch1_pinhole")):
        (subs / student).mkdir(parents=True)
        variant_notebook(exercise, subs / student / f"{exercise}.ipynb", exercises_dir=EXERCISES)
    with pytest.MonkeyPatch.context() as mp:
        mp.chdir(folder)
        assert main(["grade", "submissions", "--report", "grades.json", "--jobs", "2", "--course", str(ROOT),
                     "--quiet"]) == 0
    return folder


@pytest.fixture
def copy(first_run, tmp_path, monkeypatch):
    """A copy of the first run's folder, the working directory of the test: (submissions, report), relative."""
    shutil.copytree(first_run, tmp_path / "class")
    monkeypatch.chdir(tmp_path / "class")
    return Path("submissions"), Path("grades.json")


def _rows(report):
    """The report's rows by student, each without its review (the similarity of the current run's class)."""
    rows = {Path(r["submission"]).parent.name: r for r in read_report(report)["submissions"]}
    for row in rows.values():
        row.pop("review", None)
    return rows


def _reviews(report):
    """The report's reviews by student (what the similarity of this run's class says of each)."""
    return {Path(r["submission"]).parent.name: r.get("review", []) for r in read_report(report)["submissions"]}


def _graded(row):
    """A row without its review (the similarity report's, made anew by every run)."""
    return {k: v for k, v in row.items() if k != "review"}


def _hidden_tests_with_more_points(tmp_path):
    """The course's hidden tests with one group of rotation_x worth 5.75 points instead of 0.75."""
    hidden = tmp_path / "hidden"
    shutil.copytree(ROOT / "tests" / "grading", hidden, ignore=shutil.ignore_patterns("__pycache__"))
    path = hidden / "tasks_ch6_rotations.py"
    text = path.read_text(encoding="utf-8")
    old = 'Group("random angles", 0.75,'
    assert text.count(old) == 1
    path.write_text(text.replace(old, 'Group("random angles", 5.75,'), encoding="utf-8")
    return hidden


def _grade(subs, report, *extra):
    return main(["grade", str(subs), "--report", str(report), "--jobs", "2", "--course", str(ROOT), "--quiet",
                 *extra])


def test_task_regrades_its_exercises_only_and_grades_a_late_hand_in_in_full(copy):
    subs, report = copy
    before = _rows(report)
    (subs / "dave").mkdir()
    variant_notebook("ch6_rotations", subs / "dave" / "ch6_rotations.ipynb", exercises_dir=EXERCISES)
    assert _grade(subs, report, "--task", "euler_to_matrix") == 0
    after = _rows(report)
    # The late hand-in has no row to keep: graded in full, 17 of 17 (it was 2 of 2).
    assert (after["dave"]["score"], after["dave"]["max_score"]) == (FULL6, FULL6)
    assert "regraded_tasks" not in after["dave"] and len(after["dave"]["tasks"]) == 8
    for student in ("alice", "bob"):
        assert after[student]["regraded_tasks"] == ["euler_to_matrix"]
        assert (after[student]["score"], after[student]["max_score"]) == (FULL6, FULL6)
    # ch1 has no such task: its notebook is not run again, its row is the old one.
    assert after["carol"] == before["carol"]


def test_task_grades_a_changed_notebook_in_full(copy):
    subs, report = copy
    plant_notebook("ch6_rotations", subs / "bob" / "ch6_rotations.ipynb", "matrix_to_euler", WRONG_EULER,
                   exercises_dir=EXERCISES)
    assert _grade(subs, report, "--task", "euler_to_matrix") == 0
    bob = _rows(report)["bob"]
    assert bob["max_score"] == FULL6 and "regraded_tasks" not in bob
    euler = next(t for t in bob["tasks"] if t["task"] == "matrix_to_euler")
    assert euler["points"] < euler["max_points"] and bob["score"] == FULL6 - euler["max_points"] + euler["points"]


def test_task_after_the_hidden_tests_changed_grades_in_full(copy, tmp_path):
    subs, report = copy
    hidden = _hidden_tests_with_more_points(tmp_path)
    assert _grade(subs, report, "--task", "euler_to_matrix", "--tests", str(hidden)) == 0
    for student in ("alice", "bob"):
        row = _rows(report)[student]
        assert (row["score"], row["max_score"]) == (FULL6 + 5, FULL6 + 5)  # 22 of 22, not the old 17 of 17


def test_resume_grades_the_late_the_changed_and_everything_the_new_hidden_tests_decide(copy, tmp_path, capsys):
    subs, report = copy
    before = _rows(report)
    (subs / "dave").mkdir()
    variant_notebook("ch6_rotations", subs / "dave" / "ch6_rotations.ipynb", exercises_dir=EXERCISES)
    plant_notebook("ch6_rotations", subs / "bob" / "ch6_rotations.ipynb", "matrix_to_euler", WRONG_EULER,
                   exercises_dir=EXERCISES)
    main(["grade", str(subs), "--report", str(report), "--resume", "--course", str(ROOT), "--jobs", "2"])
    out = capsys.readouterr().out
    assert "resuming: 2 submission(s) kept" in out  # alice and carol
    after = _rows(report)
    # Kept as graded; only the review is the run's own (issue 23): alice's code is now dave's too.
    assert _graded(after["alice"]) == _graded(before["alice"]) and after["carol"] == before["carol"]
    assert any("similar to dave" in note for note in _reviews(report)["alice"])
    assert after["dave"]["score"] == FULL6 and after["bob"]["score"] < FULL6
    hidden = _hidden_tests_with_more_points(tmp_path)
    main(["grade", str(subs), "--report", str(report), "--resume", "--tests", str(hidden), "--course", str(ROOT),
          "--jobs", "2"])
    out = capsys.readouterr().out
    assert "resuming: 1 submission(s) kept" in out  # carol: ch1's tests did not change
    after = _rows(report)
    assert (after["alice"]["score"], after["alice"]["max_score"]) == (FULL6 + 5, FULL6 + 5)
    assert after["dave"]["max_score"] == FULL6 + 5 and after["carol"] == before["carol"]


def test_every_row_records_the_fingerprint_of_what_decided_it(first_run):
    doc = read_report(first_run / "grades.json")
    for row in doc["submissions"]:
        fp = row["fingerprint"]
        assert len(fp["base"]) == 64 and sorted(fp["tasks"]) == sorted(t["task"] for t in row["tasks"])
    run = doc["fingerprint"]
    assert run["seed"] == Course.find(ROOT).seed and {"engine", "timeout", "total_timeout", "pattern"} <= set(run)


# ---------------------------------------------------------------------------------------------
# course.toml: one place for the grading settings, flags overriding
# ---------------------------------------------------------------------------------------------


GRADING = """[course]
name = "trial"
exercises = "{root}/exercises"
hidden_tests = "{root}/tests/grading"

[grading]
submissions = "submissions"
pattern = "{{student}}/{{exercise}}.ipynb"
roster = "roster.csv"
report = "out/grades.json"
csv = "out/grades.csv"
gradebook = "out/gradebook.csv"
feedback = "out/feedback"
jobs = 2
"""


def test_the_course_names_every_output_so_each_follow_up_command_writes_the_same_files(tmp_path, monkeypatch):
    course = tmp_path / "course"
    (course / "submissions" / "alice").mkdir(parents=True)
    (course / "course.toml").write_text(GRADING.format(root=ROOT.as_posix()), encoding="utf-8")
    (course / "roster.csv").write_text("student,id,name\nalice,s1,Alice\n", encoding="utf-8")
    nb = course / "submissions" / "alice" / "ch6_rotations.ipynb"
    plant_notebook("ch6_rotations", nb, "euler_to_matrix", "def euler_to_matrix(omega, phi, kappa):\n"
                   "    return np.eye(3)\n", exercises_dir=EXERCISES)
    monkeypatch.chdir(course)
    assert main(["grade", "--quiet"]) == 0
    out = course / "out"
    assert {p.name for p in out.iterdir()} == {"grades.json", "grades.csv", "gradebook.csv", "feedback"}
    first_csv = (out / "grades.csv").read_text()
    # The student fixes one task; `--task` with no other option refreshes every output the course names.
    variant_notebook("ch6_rotations", nb, exercises_dir=EXERCISES)
    assert main(["grade", "--task", "euler_to_matrix", "--quiet"]) == 0
    table = list(csv.DictReader(io.StringIO((out / "grades.csv").read_text())))
    assert (out / "grades.csv").read_text() != first_csv and float(table[0]["score"]) == FULL6
    book = list(csv.reader(io.StringIO((out / "gradebook.csv").read_text())))
    assert book[2][:4] == ["alice", "s1", "Alice", str(int(FULL6))]
    assert "17 of 17" in (out / "feedback" / "alice" / "ch6_rotations.md").read_text()
    # A flag overrides its key.
    assert main(["grade", "--report", str(tmp_path / "elsewhere.json"), "--quiet"]) == 0
    assert (tmp_path / "elsewhere.json").is_file()


@pytest.mark.parametrize("bad, words", [
    ("repot = 'x.json'", "keys must be among"),
    ("jobs = 0", "jobs must be a positive whole number"),
    ("gradebook_layout = 'blackboard'", "gradebook_layout must be one of plain, canvas, moodle, gradescope"),
    ("show_hidden_cases = 'yes'", "show_hidden_cases must be true or false"),
    ("submissions = 3", "submissions must be a path or a list of paths"),
])
def test_a_wrong_grading_setting_is_refused_by_name(tmp_path, bad, words):
    (tmp_path / "course.toml").write_text(f"[course]\nname = 'c'\n[grading]\n{bad}\n", encoding="utf-8")
    with pytest.raises(CourseError, match=words):
        Course.find(tmp_path)


def test_without_a_report_named_anywhere_the_run_says_where_to_name_one(tmp_path, capsys):
    assert main(["grade", str(tmp_path), "--course", str(ROOT)]) == 2
    assert "pass --report grades.json, or set [grading] report in course.toml" in capsys.readouterr().err


# ---------------------------------------------------------------------------------------------
# Progress
# ---------------------------------------------------------------------------------------------


def test_a_line_per_finished_submission_with_the_count_and_the_time_when_not_on_a_terminal(copy, tmp_path, capsys):
    subs, _ = copy
    assert main(["grade", str(subs), "--report", str(tmp_path / "r.json"), "--jobs", "2", "--course",
                 str(ROOT)]) == 0
    lines = [ln for ln in capsys.readouterr().out.splitlines() if ln.startswith("[")]
    assert len(lines) == 3
    for k, line in enumerate(lines, 1):
        assert line.startswith(f"[{k}/3 0:") and ("17/17" in line or "9/9" in line)


class _Terminal(io.StringIO):
    def isatty(self):
        return True


def test_a_progress_bar_on_a_terminal_and_the_lines_at_the_end():
    err, out = _Terminal(), io.StringIO()
    progress = Progress(3, out=out, err=err)
    for _ in range(3):
        progress.finished({"score": 1, "max_score": 1, "status": "graded", "submission": "a.ipynb", "reason": ""})
    progress.close()
    assert progress.lines_at_the_end and out.getvalue() == ""
    assert "grading" in err.getvalue() and "3/3" in err.getvalue()
    quiet = Progress(3, quiet=True, out=out, err=err)
    quiet.finished({"score": 1, "max_score": 1, "status": "graded", "submission": "a.ipynb", "reason": ""})
    assert not quiet.lines_at_the_end and out.getvalue() == ""


def test_tqdm_is_pinned_for_the_progress_bar():
    pins = (ROOT / "requirements.txt").read_text()
    assert any(line.startswith("tqdm==") for line in pins.splitlines())
    assert "tqdm" in json.dumps((ROOT / "pyproject.toml").read_text())


def test_a_task_fingerprint_changes_with_any_bit_of_an_expected_answer():
    """numpy's repr rounds to 8 digits and elides large arrays: a fingerprint built on it kept stale rows."""
    import dataclasses

    import numpy as np

    from camtheory.grading.fingerprint import _stable, task_fingerprint
    from camtheory.grading.grader import Grader

    grader = Grader(Course.find(ROOT))
    prepared = grader.prepare(grader.exercises["ch6_rotations"])
    p = next(p for p in prepared if any(isinstance(pc.expected.value, np.ndarray) for pc in p.cases))
    k, pc = next((k, pc) for k, pc in enumerate(p.cases) if isinstance(pc.expected.value, np.ndarray))
    nudged = pc.expected.value.copy()
    nudged.flat[0] = np.nextafter(nudged.flat[0], np.inf)
    cases = list(p.cases)
    cases[k] = dataclasses.replace(pc, expected=dataclasses.replace(pc.expected, value=nudged))
    assert task_fingerprint(dataclasses.replace(p, cases=tuple(cases))) != task_fingerprint(p)
    assert task_fingerprint(p) == task_fingerprint(grader.prepare(grader.exercises["ch6_rotations"])[prepared.index(p)])
    big = np.linspace(0.0, 1.0, 5000)
    middle = big.copy()
    middle[2500] += 1e-12  # where numpy's repr shows "..."
    assert _stable(big) != _stable(middle) and _stable(big) == _stable(big.copy())
    assert _stable("x" * 100_000) != _stable("x" * 100_001)  # no shortening of long strings either
    assert _stable([0.0] * 20_000) != _stable([0.0] * 20_001)
