"""Who handed in what, and the smaller edges where instructors and students meet the grader (issues 22 and 23.6).

* The student is the folder below the submissions folder (or the pattern's {student}): a file named after another
  student inside your folder is yours (mallory/bob_ch1.ipynb is Mallory's), and a folder named (bob) cannot take
  Bob's feedback file or move it aside.
* LMS download names (Ch6 Rotations (1).ipynb) are recognised; a file that is no exercise gets a row whose
  student-facing words are not the instructor's advice.
* `camtheory check` finds the course from the working directory, as its --help says; `... | head` ends quietly;
  the grader's outputs are ignored by git; a mistake in one Euler factor is named as one.
"""

import csv
import io
import subprocess
import sys
from pathlib import Path

import pytest

from camtheory.cli import main
from camtheory.grading import Grader, feedback
from camtheory.grading.course import Course, identify
from camtheory.grading.report import read_report
from camtheory.grading.testing import plant_notebook, variant_notebook

ROOT = Path(__file__).resolve().parents[1]
EXERCISES = ROOT / "exercises"
COURSE = Course.find(ROOT)
CAMTHEORY = Path(sys.executable).parent / "camtheory"


@pytest.fixture(scope="module")
def impostors(tmp_path_factory):
    """bob hands in a solution; mallory hands in a stub named after bob; a folder "(bob)" holds another stub."""
    folder = tmp_path_factory.mktemp("impostors")
    subs = folder / "submissions"
    for student in ("bob", "mallory", "(bob)"):
        (subs / student).mkdir(parents=True)
    variant_notebook("ch1_pinhole", subs / "bob" / "ch1_pinhole.ipynb", exercises_dir=EXERCISES)
    for where in (subs / "mallory" / "bob_ch1.ipynb", subs / "(bob)" / "ch1_pinhole.ipynb"):
        where.write_bytes((EXERCISES / "ch1_pinhole.ipynb").read_bytes())
    out = folder / "out"
    out.mkdir()
    assert main(["grade", str(subs), "--report", str(out / "grades.json"), "--gradebook", str(out / "gradebook.csv"),
                 "--feedback", str(out / "feedback"), "--course", str(ROOT), "--quiet"]) == 0
    return out


def test_a_file_named_after_another_student_is_the_folders_student(impostors):
    rows = {Path(r["submission"]).parent.name: r for r in read_report(impostors / "grades.json")["submissions"]}
    assert rows["mallory"]["student"] == "mallory" and rows["bob"]["student"] == "bob"
    assert rows["(bob)"]["student"] == "(bob)"
    book = {r[0]: r for r in csv.reader(io.StringIO((impostors / "gradebook.csv").read_text()))}
    assert book["bob"][3:5] == ["9", "9"]  # Bob's own work, not Mallory's stub


def test_a_folder_named_like_a_student_cannot_take_or_move_that_students_feedback(impostors):
    bob = impostors / "feedback" / "bob" / "ch1_pinhole.md"
    assert bob.read_text(encoding="utf-8").startswith("# ch1\\_pinhole.ipynb (ch1\\_pinhole): 9 of 9 points")
    assert sorted(p.name for p in (impostors / "feedback" / "bob").iterdir()) == ["ch1_pinhole.html",
                                                                                  "ch1_pinhole.md"]
    others = [p.parent.name for p in (impostors / "feedback").rglob("*.md") if p != bob]
    assert len(others) == 2 and all(name == "mallory" or name.startswith("bob~") for name in others)


@pytest.mark.parametrize("name, root, expected", [
    ("sub/mallory/bob_ch1.ipynb", "sub", ("mallory", "ch1_pinhole")),
    ("sub/alice/Ch6 Rotations (1).ipynb", "sub", ("alice", "ch6_rotations")),
    ("sub/Alice Smith - Ch2 Frames.ipynb", "sub", ("Alice_Smith", "ch2_frames")),
    ("sub/alice_ch4.ipynb", "sub", ("alice", "ch4_approximations")),
    ("sub/bob/week 3/ch3.ipynb", "sub", ("bob", "ch3_projection_matrix")),
])
def test_naming_without_a_pattern(name, root, expected):
    assert identify(name, COURSE, root=root) == expected


def test_files_given_one_by_one_name_students_by_their_folders_too(impostors, tmp_path):
    subs = impostors.parent / "submissions"
    files = sorted(str(p) for p in subs.rglob("*.ipynb"))  # as a shell expands submissions/*/*.ipynb
    assert main(["grade", *files, "--report", str(tmp_path / "r.json"), "--course", str(ROOT), "--quiet"]) == 0
    students = {Path(r["submission"]).parent.name: r["student"] for r in read_report(tmp_path / "r.json")
                ["submissions"]}
    assert students == {"bob": "bob", "mallory": "mallory", "(bob)": "(bob)"}


def test_a_file_that_is_no_exercise_tells_the_student_what_happened_not_the_instructors_flag(tmp_path):
    (tmp_path / "alice").mkdir()
    (tmp_path / "alice" / "notes.ipynb").write_bytes((EXERCISES / "ch1_pinhole.ipynb").read_bytes())
    assert main(["grade", str(tmp_path / "alice"), "--report", str(tmp_path / "r.json"), "--feedback",
                 str(tmp_path / "fb"), "--course", str(ROOT), "--quiet"]) == 0
    (row,) = read_report(tmp_path / "r.json")["submissions"]
    assert "pass --exercise" in row["reason"]  # the instructor's report says what to do
    for shown in [p.read_text(encoding="utf-8") for p in (tmp_path / "fb").rglob("*.*")] + [feedback.text(row)]:
        assert "--exercise" not in shown and "could not tell which exercise this notebook is" in shown


def test_camtheory_check_finds_the_course_from_the_working_directory(tmp_path, monkeypatch, capsys):
    # The notebook lies in another course's folder (a release's): the working directory's course grades it.
    other = tmp_path / "downloads"
    other.mkdir()
    (other / "course.toml").write_text('[course]\nname = "other"\nrole = "student"\n', encoding="utf-8")
    nb = variant_notebook("ch1_pinhole", other / "ch1_pinhole.ipynb", exercises_dir=EXERCISES)
    monkeypatch.chdir(ROOT)
    assert main(["check", str(nb)]) == 0
    assert "ch1_pinhole.ipynb (ch1_pinhole): 9 of 9 points" in capsys.readouterr().out


def test_check_piped_into_head_ends_without_a_traceback():
    proc = subprocess.Popen([str(CAMTHEORY), "check", str(EXERCISES / "ch6_rotations.ipynb")], cwd=ROOT,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    proc.stdout.readline()
    proc.stdout.close()  # `| head -1`
    err = proc.stderr.read().decode()
    proc.wait(timeout=120)
    assert "Traceback" not in err and "BrokenPipeError" not in err, err


def test_the_graders_outputs_and_a_class_are_ignored_by_git():
    paths = ["grades.json", "grading/grades.csv", "feedback/alice/ch1_pinhole.md", "gradebook.csv",
             "grades.json.journal", "roster.csv", "submissions/alice/ch1_pinhole.ipynb", "student-release/README.md"]
    proc = subprocess.run(["git", "check-ignore", *paths], cwd=ROOT, capture_output=True, text=True)
    assert proc.stdout.split() == paths


def test_one_wrong_euler_factor_is_named_as_one(tmp_path):
    # Ry written as the active rotation, Rx and Rz right: the feedback must not say all three are wrong.
    one = ("def euler_to_matrix(omega, phi, kappa):\n"
           "    c, s = np.cos(phi), np.sin(phi)\n"
           "    Ry = np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])\n"
           "    ck, sk = np.cos(kappa), np.sin(kappa)\n"
           "    Rz = np.array([[ck, sk, 0.0], [-sk, ck, 0.0], [0.0, 0.0, 1.0]])\n"
           "    return rotation_x(omega) @ Ry @ Rz\n")
    path = plant_notebook("ch6_rotations", tmp_path / "ch6_rotations.ipynb", "euler_to_matrix", one,
                          exercises_dir=EXERCISES)
    (t,) = [t for t in Grader(ROOT).grade(path)["tasks"] if t["task"] == "euler_to_matrix"]
    named = {g["misconception"]["name"] for g in t["groups"] if g.get("misconception")}
    assert named == {"Ry(phi) turns points"}
    assert "each has the sign of its sines" not in t["feedback"] and "Rx and Rz are right" in t["feedback"]
