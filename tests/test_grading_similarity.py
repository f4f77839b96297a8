"""The similarity report survives padding and wrapping, and names whom it means (issue 23).

A planted class (``tests/planted_similarity.py``) is graded as an instructor
would, ``{student}/{exercise}.ipynb``: every copy of one student's solution,
whatever its evasion, pairs with the original; the honest independent
solutions and the untouched handouts pair with nobody; camtheory's own code
pasted is flagged; the terminal, the report and the CSV name the students, and
no student's feedback shows what the report says of them.
"""

import contextlib
import csv
import io
import json
from pathlib import Path

import pytest

from camtheory.cli import main
from planted_similarity import EVASIONS, HONEST, planted_class, score

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def graded(tmp_path_factory):
    folder = tmp_path_factory.mktemp("planted")
    klass = planted_class(folder / "submissions", ROOT)
    out = folder / "out"
    out.mkdir()
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):
        rc = main(["grade", str(folder / "submissions"), "--report", str(out / "grades.json"), "--csv",
                   str(out / "grades.csv"), "--feedback", str(out / "feedback"), "--jobs", "2",
                   "--pattern", "{student}/{exercise}.ipynb", "--course", str(ROOT)])
    doc = json.loads((out / "grades.json").read_text(encoding="utf-8"))
    return {"rc": rc, "klass": klass, "doc": doc, "out": out, "printed": printed.getvalue()}


def test_every_copy_pairs_with_the_original_and_no_honest_work_pairs(graded):
    assert graded["rc"] == 0
    found = score(graded["doc"]["similarity"], graded["klass"])
    assert found["copies_found"] == found["copies"] == len(EVASIONS), found["copies_missed"]
    assert found["honest_pairs"] == []
    assert found["camtheory_flagged"] and found["camtheory_false"] == [] and found["solution_false"] == []


@pytest.mark.parametrize("name", ["copy_in_exec", "copy_in_match", "copy_padded", "copy_decorated", "copy_in_if"])
def test_wrapping_and_padding_leave_the_code_identical(graded, name):
    pairs = {frozenset((Path(p["a"]).parent.name, Path(p["b"]).parent.name)): p for p in graded["doc"]["similarity"]["pairs"]}
    assert pairs[frozenset(("alice", name))]["similarity"] >= 0.95


def test_two_untouched_notebooks_are_not_similar(graded):
    rows = {r["student"]: r for r in graded["doc"]["submissions"]}
    assert rows["ulla"]["review"] == rows["vic"]["review"] == []


def test_the_report_names_the_students(graded):
    lines = [ln for ln in graded["printed"].splitlines() if ln.startswith("similar:")]
    assert lines and all("ch1_pinhole.ipynb and ch1_pinhole.ipynb" not in ln for ln in lines)
    assert any(ln.startswith("similar: alice (") and "copy_in_exec (" in ln for ln in lines), lines[:5]
    assert any(ln.startswith("similar: eve (") and "camtheory.pinhole" in ln for ln in lines)
    pair = graded["doc"]["similarity"]["pairs"][0]
    assert pair["student_a"] and pair["student_b"]


def test_the_csv_shows_the_flags_and_the_feedback_does_not(graded):
    table = list(csv.DictReader(io.StringIO((graded["out"] / "grades.csv").read_text(encoding="utf-8"))))
    by_student = {r["student"]: r for r in table}
    assert "similar to alice" in by_student["copy_in_match"]["similar"]
    assert "camtheory.pinhole" in by_student["eve"]["similar"]
    assert all(by_student[n]["similar"] == "" for n in HONEST)
    feedback = (graded["out"] / "feedback" / "copy_in_match" / "ch1_pinhole.md").read_text(encoding="utf-8")
    assert "alice" not in feedback and "similar" not in feedback
