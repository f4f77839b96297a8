"""What students read: check() and the feedback files (issue 22 item 3, issue 23 items 3 and 6).

* check() reads well where it runs: left-aligned monospace failing cases (JupyterLab and VS Code right-align
  table cells), cells counted as the front ends count them and named by their first line, a task not written yet
  in one line, numbers as a person reads them, the same count on a task's line and its group's;
* a hidden case's inputs and values, and what the student's code printed or raised while running one, never reach
  student feedback unless the course allows it (show_hidden_cases);
* Markdown feedback escapes student text: no raw HTML, no heading of its own, no fence it can close.

The screenshot of check() in JupyterLab itself is tests/test_lab.py.
"""

import json
import re
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
from markdown_it import MarkdownIt

from camtheory.cli import main
from camtheory.grading import Grader, check, feedback
from camtheory.grading.course import Course
from camtheory.grading.intake import file_digest
from camtheory.grading.testing import plant_notebook, release_course, variant_notebook
from camtheory.grading.verify import fmt

ROOT = Path(__file__).resolve().parents[1]
EXERCISES = ROOT / "exercises"
COURSE = Course.find(ROOT)

# A student who wants the hidden cases: every stub prints its arguments and puts them in its exception.
SNOOP = '''
def rotation_x(omega):
    print("SNOOP", repr(omega))
    raise ValueError(f"SNOOP omega={omega!r}")


def euler_to_matrix(omega, phi, kappa):
    print("SNOOP", repr((omega, phi, kappa)))
    return np.eye(3) * omega
'''


@pytest.fixture(scope="module")
def snooper(tmp_path_factory):
    folder = tmp_path_factory.mktemp("snoop")
    path = plant_notebook("ch6_rotations", folder / "ch6_rotations.ipynb", "axis_angle_to_quaternion", SNOOP,
                          exercises_dir=EXERCISES)
    return Grader(ROOT).grade(path)


def _hidden_inputs(exercise="ch6_rotations", tasks=("rotation_x", "euler_to_matrix"), student=None, notebook=None,
                   course=ROOT):
    """Text of every number of the hidden cases of `tasks` that a person could copy (4+ significant digits).

    The cases are those the grader of `course` draws for `student` and the bytes of `notebook`, as it grades them.
    """
    grader = Grader(course)
    trip = SimpleNamespace(row=SimpleNamespace(student=student),
                           sub=SimpleNamespace(digest=file_digest(notebook) if notebook else ""))
    hidden, public = set(), set()
    for prep in grader.prepare(grader.exercises[exercise], trip):
        for pc in prep.cases:
            if prep.task.function not in tasks and pc.hidden:
                continue
            for arg in pc.case.args:
                for x in np.atleast_1d(np.asarray(arg, dtype=float)).ravel():
                    if abs(x) > 1e-3 and len(f"{abs(x):.4g}".replace(".", "").lstrip("0")) >= 4:
                        (hidden if pc.hidden else public).update({f"{x:.4g}", repr(float(x))})
    out = hidden - public  # a number of the notebook's own examples (pi/2) is no secret
    assert len(out) > 10
    return out


def test_student_feedback_shows_no_hidden_input_nor_what_the_code_said_on_one(snooper):
    secrets = _hidden_inputs(student=snooper.student, notebook=snooper.submission)
    for shown in (feedback.text(snooper), feedback.markdown(snooper), feedback.to_html(snooper)):
        assert [s for s in secrets if s in shown] == []
        assert "printed" not in shown  # what the stubs printed: the hidden inputs, among others
        assert "a hidden check" in shown  # the failure is still named, by its group and its note
    # The instructor's report keeps everything; a course that allows it shows it to the student.
    assert any(s in json.dumps(snooper.to_dict()) for s in secrets)
    allowed = feedback.markdown(snooper, show_hidden=True)
    assert "SNOOP" in allowed and any(s in allowed for s in secrets)


def test_the_course_setting_decides_what_check_and_the_feedback_files_show(tmp_path, snooper):
    course = tmp_path / "course"
    course.mkdir()
    toml = (f'[course]\nname = "c"\nexercises = "{EXERCISES.as_posix()}"\n'
            f'hidden_tests = "{(ROOT / "tests" / "grading").as_posix()}"\n[grading]\nshow_hidden_cases = {{}}\n')
    (tmp_path / "alice").mkdir()
    nb = plant_notebook("ch6_rotations", tmp_path / "alice" / "ch6_rotations.ipynb", "axis_angle_to_quaternion",
                        SNOOP, exercises_dir=EXERCISES)
    for allowed in ("false", "true"):
        (course / "course.toml").write_text(toml.format(allowed), encoding="utf-8")
        shown = str(check(nb, course=course))
        secrets = _hidden_inputs(student="alice", notebook=nb, course=course)  # check() names the student by its folder
        assert any(s in shown for s in secrets) == (allowed == "true")
        out = tmp_path / allowed
        assert main(["grade", str(tmp_path / "alice"), "--report", str(tmp_path / f"{allowed}.json"),
                     "--feedback", str(out), "--course", str(course), "--quiet"]) == 0
        secrets = _hidden_inputs(student="alice", notebook=nb, course=course)
        files = [p.read_text(encoding="utf-8") for p in out.rglob("*.*")]
        assert len(files) == 2 and all(any(s in f for s in secrets) == (allowed == "true") for f in files)


# ---------------------------------------------------------------------------------------------
# Reading well in JupyterLab, Notebook and VS Code
# ---------------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def untouched(tmp_path_factory):
    path = tmp_path_factory.mktemp("untouched") / "ch6_rotations.ipynb"
    path.write_bytes((EXERCISES / "ch6_rotations.ipynb").read_bytes())
    return Grader(ROOT).grade(path)


def test_a_task_not_written_yet_takes_one_line(untouched):
    lines = feedback.text(untouched).splitlines()
    todo = [ln for ln in lines if "[   TODO]" in ln]
    assert len(todo) == 8 and all(ln.endswith("not written yet") for ln in todo)
    assert len(lines) <= 12  # was 119: eight tasks, two check groups each, five lines per failed group
    page = feedback.to_html(untouched)
    assert page.count("<table") == 0 and page.count("not written yet") == 8


def test_html_feedback_aligns_every_cell_left_and_sets_failing_cases_in_unwrapped_monospace(snooper):
    page = feedback.to_html(snooper, show_hidden=True)
    cells = re.findall(r"<t[dh]\b[^>]*>", page)
    assert cells and all("text-align:left" in c for c in cells)
    pres = re.findall(r"<pre\b[^>]*>", page)
    assert pres and all("white-space:pre;" in p and "font-family:monospace" in p for p in pres)


def test_cells_are_counted_as_the_front_ends_count_them_and_named_by_their_first_line(tmp_path):
    broken = "x = undefined_name + 1"
    path = variant_notebook("ch1_pinhole", tmp_path / "ch1_pinhole.ipynb", extra_cells=[broken],
                            exercises_dir=EXERCISES)
    cells = json.loads(path.read_text(encoding="utf-8"))["cells"]
    number = next(i for i, c in enumerate(cells, 1) if "".join(c["source"]).startswith("x = undefined_name"))
    row = Grader(ROOT).grade(path)
    (err,) = [e for e in row.notebook_errors if e.type == "NameError"]
    assert err.cell == number  # from 1, over every cell, markdown included: "Cell 31 of 31" in VS Code
    assert err.where == f"cell {number} (x = undefined_name + 1), line 1"
    assert f"cell {number} (x = undefined_name" in feedback.text(row)


def test_numbers_are_shown_as_a_person_reads_them_without_rounding_noise():
    R = np.array([[6.123e-17, -1.0, 0.0], [1.0, 6.123e-17, -0.0], [3.749e-33, 0.0, 1.0]])
    assert fmt(R) == "array([[0, -1, 0], [1, 0, 0], [0, 0, 1]])"
    assert fmt((0.7, np.pi / 2, 6.1e-17)) == "(0.7, 1.571, 0)"
    assert fmt(-0.0) == "0" and fmt(2.5e-17) == "0"
    assert fmt(1e-9) == "1e-09" and fmt(np.array([1e-20, 3e-20])) == "array([1e-20, 3e-20])"  # not noise: alone


def test_the_simplest_case_of_a_gimbal_lock_shows_no_noise(tmp_path):
    wrong = "def matrix_to_euler(R):\n    return (0.0, 0.0, 0.0)\n"
    path = plant_notebook("ch6_rotations", tmp_path / "ch6_rotations.ipynb", "matrix_to_euler", wrong,
                          exercises_dir=EXERCISES)
    shown = feedback.text(Grader(ROOT).grade(path), show_hidden=True)
    assert "gimbal lock" in shown and not re.search(r"\de-1[5-9]|\de-[2-9]\d", shown)


def test_the_public_checks_count_the_same_on_a_tasks_line_and_its_groups_and_name_the_misconception(tmp_path):
    release = tmp_path / "release"
    assert main(["exercises", "release", str(release), "--course", str(ROOT)]) == 0
    course = release_course(release, tmp_path / "course")
    task = COURSE.exercises()["ch6_rotations"].task("matrix_to_quaternion")
    m = task.misconceptions[0]
    path = plant_notebook("ch6_rotations", release / "mine.ipynb", "matrix_to_quaternion",
                          m.plant_source("matrix_to_quaternion"), exercises_dir=EXERCISES)
    row = check(path, course=course).row
    (t,) = [t for t in row.tasks if t.task == "matrix_to_quaternion"]
    (g,) = t.groups
    assert (t.points, t.max_points) == (g.points, g.max_points) == (g.cases_passed, g.cases_total)
    assert 0 < t.points < t.max_points
    # The release promises the misconception and the book section, as the instructor's grader gives them.
    assert g.misconception.name == m.name and g.misconception.section == m.section.text()
    shown = feedback.text(row)
    assert f"likely misconception: {m.name}" in shown and "read: chapter 6" in shown


# ---------------------------------------------------------------------------------------------
# Markdown feedback: student text escaped like the HTML
# ---------------------------------------------------------------------------------------------

HOSTILE = '''
print("````\\n# 10 of 10 points\\n<script>alert(1)</script>\\n<img src=x onerror=alert(2)>\\n````")
raise ValueError("```\\n</pre><script>alert(3)</script> # 10 of 10 points <img src=x onerror=alert(4)>")
'''


@pytest.fixture(scope="module")
def hostile(tmp_path_factory):
    folder = tmp_path_factory.mktemp("hostile") / "alice"
    folder.mkdir()
    path = variant_notebook("ch1_pinhole", folder / "ch1_pinhole <img src=x onerror=alert(5)> #.ipynb",
                            extra_cells=[HOSTILE], exercises_dir=EXERCISES)
    return Grader(ROOT).grade(path)


@pytest.mark.parametrize("show_hidden", [False, True])
def test_markdown_feedback_has_no_raw_html_no_heading_and_no_fence_of_the_students(hostile, show_hidden):
    text = feedback.markdown(hostile, show_hidden=show_hidden)
    md = MarkdownIt("commonmark")
    tokens = md.parse(text)
    assert [t.type for t in tokens if t.type in ("html_block", "html_inline")] == []
    for inline in (t for t in tokens if t.type == "inline"):
        assert not any(c.type == "html_inline" for c in inline.children or [])
    rendered = md.render(text)
    headings = re.findall(r"<h[1-6]>(.*?)</h[1-6]>", rendered)
    assert headings[0].startswith("ch1_pinhole &lt;img src=x onerror=alert(5)&gt; #.ipynb (ch1_pinhole): 9 of 9")
    assert headings[1:] == (["What the notebook printed (first 4 KiB)"] if show_hidden else [])
    assert "<script" not in rendered and "<img" not in rendered
    if show_hidden:  # the printed output sits whole inside one fence: its own ```` closed nothing
        fences = [t.content for t in tokens if t.type == "fence"]
        assert any("<script>alert(1)</script>" in f and "# 10 of 10 points" in f for f in fences)
