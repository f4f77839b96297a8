"""Hidden cases that cannot be replayed (issue 23): random cases drawn per student and per notebook.

The attack: a first hand-in whose stub prints every input it is called with;
the inputs come back in the report (and the feedback); a table of the right
answers, computed at home, is handed in next, by the same student or by a
classmate. With the cases drawn from the course seed alone, the table scored
full marks with no implementation. Now the same notebook of the same student
gets the same cases (grades are still a replay), and any other notebook or
student other cases, so the table fits nothing but the hand-in it came from.
"""

import json
from pathlib import Path

import numpy as np
import pytest

from camtheory import pinhole
from camtheory.grading import grader as grader_module
from camtheory.grading.course import Course
from camtheory.grading.grader import Grader
from camtheory.grading.notebook import build_notebook
from camtheory.grading.testing import write_notebook

ROOT = Path(__file__).resolve().parents[1]
EXERCISE = "ch1_pinhole"
TASK = "thin_lens_image_distance"
RANDOM_GROUP = "objects beyond the focal length"

SPY = f"""
import json
def {TASK}(f, zo):
    print("CALL", json.dumps([float(f), np.asarray(zo, dtype=float).tolist()]))
    raise NotImplementedError("{TASK}: write your solution here")
"""

TABLE = """
import json
ANSWERS = json.loads({table!r})
def {task}(f, zo):
    answer = ANSWERS.get(json.dumps([float(f), np.asarray(zo, dtype=float).tolist()]))
    if answer is None:
        raise KeyError("this input is not in the table")
    if answer == "ValueError":
        raise ValueError("as the table says")
    return np.asarray(answer) if isinstance(answer, list) else answer
"""


def _cells(replace):
    nb = build_notebook(ROOT / "exercises" / "src" / f"{EXERCISE}.md", "solution")
    cells = [c.source for c in nb.cells if c.cell_type == "code" and "skip-grading" not in c.metadata.get("tags", [])]
    return [replace if f"def {TASK}(" in c else c for c in cells]


@pytest.fixture(scope="module")
def course():
    course = Course.find(ROOT)
    course.pattern = "{student}/{exercise}.ipynb"
    return course


def _hand_in(folder, student, cells):
    (folder / student).mkdir(parents=True, exist_ok=True)
    return write_notebook(folder / student / f"{EXERCISE}.ipynb", cells, exercise=EXERCISE)


def _group(row, name=RANDOM_GROUP):
    task = next(t for t in row.tasks if t.task == TASK)
    return next(g for g in task.groups if g.name == name)


def _table(row):
    """The answers to every input the spy printed, computed at home with the reference."""
    table = {}
    for line in row.output.stdout_head.splitlines():
        if line.startswith("CALL "):
            f, zo = json.loads(line[5:])
            try:
                answer = pinhole.thin_lens_image_distance(f, np.asarray(zo) if isinstance(zo, list) else zo)
                table[line[5:]] = np.asarray(answer).tolist()
            except ValueError:
                table[line[5:]] = "ValueError"
    return table


@pytest.fixture(scope="module")
def attack(course, tmp_path_factory):
    folder = tmp_path_factory.mktemp("replay")
    grader = Grader(course)
    spy = grader.grade(_hand_in(folder / "first", "mallory", _cells(SPY)))
    table = _table(spy)
    cells = _cells(TABLE.format(table=json.dumps(table), task=TASK))
    return {"grader": grader, "spy": spy, "table": table, "cells": cells, "folder": folder}


def test_the_spy_reads_its_own_inputs(attack):
    assert len(attack["table"]) >= 8, attack["spy"].output.stdout_head


def test_a_table_of_answers_fits_only_the_hand_in_it_came_from(attack, monkeypatch):
    folder, grader, cells = attack["folder"], attack["grader"], attack["cells"]
    again = grader.grade(_hand_in(folder / "second", "mallory", cells))
    classmate = grader.grade(_hand_in(folder / "third", "trudy", cells))
    for row in (again, classmate):
        group = _group(row)
        assert not group.passed and "not in the table" in group.failure.got, group
    # The table is complete for the cases the spy was given: handed in against those, it would score.
    spy_key = grader_module.submission_key("mallory", _digest(folder / "first"))
    monkeypatch.setattr(grader_module, "submission_key", lambda student, digest: spy_key)
    assert _group(grader.grade(_hand_in(folder / "fourth", "mallory", cells))).passed


def _digest(folder):
    import hashlib

    return hashlib.sha256((folder / "mallory" / f"{EXERCISE}.ipynb").read_bytes()).hexdigest()


def test_the_same_notebook_of_the_same_student_gets_the_same_cases(course, tmp_path):
    cells = _cells("def thin_lens_image_distance(f, zo):\n    return f * zo / (zo + f)\n")  # a sign slip
    path = _hand_in(tmp_path / "a", "alice", cells)
    first, second = Grader(course).grade(path), Grader(course).grade(path)
    assert _group(first).failure == _group(second).failure and not _group(first).passed
    assert [t.to_dict() for t in first.tasks] == [t.to_dict() for t in second.tasks]
    # The same bytes handed in by a classmate, or a changed notebook: other random cases, the same verdict.
    bob = Grader(course).grade(_hand_in(tmp_path / "b", "bob", cells))
    changed = Grader(course).grade(_hand_in(tmp_path / "c", "alice", cells + ["# one more cell"]))
    for other in (bob, changed):
        assert _group(other).failure.call != _group(first).failure.call
        assert _group(other).misconception == _group(first).misconception is not None
        assert other.score == first.score


def test_the_row_marks_which_cases_are_hidden(course, tmp_path):
    wrong = _cells("def thin_lens_image_distance(f, zo):\n    return -1.0\n")
    row = Grader(course).grade(_hand_in(tmp_path / "a", "alice", wrong))
    task = next(t for t in row.tasks if t.task == TASK)
    details = [d for g in task.groups for d in (g.failure, g.simplest) if d is not None and d.call]
    assert details and all(d.hidden is True for d in details)  # none of these is an example of the notebook
    assert all(d["hidden"] is True for g in row.to_dict()["tasks"][2]["groups"] for d in [g["failure"]] if d)
    # A case of the hidden tests that is also one of the notebook's examples is public.
    grader = Grader(course)
    ex = grader.exercises["ch6_rotations"]
    for plan in grader.plans(ex):
        examples = {grader_module._call_key(grader_module._wire_call(c)) for c in plan.task.examples()}
        shared = [pc for g in plan.groups for pc in g.ladder + (g.fixed or ())]
        assert all(pc.hidden == (grader_module._call_key(pc.wire_call) not in examples) for pc in shared)
    assert sum(not pc.hidden for plan in grader.plans(ex) for g in plan.groups for pc in g.ladder) >= 5
