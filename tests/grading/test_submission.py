"""Grade one submission, one pytest test per task (see conftest.py for how to pass the notebook).

Without a submission every test here is skipped, so the regular test suite
is unaffected.
"""

import os
from pathlib import Path

import pytest

from camtheory.grading import Grader
from camtheory.grading.course import Course

HIDDEN_DIR = Path(__file__).resolve().parent
SUBMISSION_ENV = "CAMTHEORY_SUBMISSION"


def submission_path(config):
    """The notebook to grade, from --submission or $CAMTHEORY_SUBMISSION, or None."""
    # default=None: the option is unknown when this directory's conftest was not loaded at start-up.
    return config.getoption("submission", default=None) or os.environ.get(SUBMISSION_ENV) or None


def _grader():
    return Grader(Course.find(start=HIDDEN_DIR), hidden_dir=HIDDEN_DIR)


def _task_params(path):
    """(task, points) of the submission's exercise, or one param that reports why there are none."""
    from camtheory.grading.intake import IntakeError, read_submission

    grader = _grader()
    _, exercise, _ = grader.decide_exercise(path)
    if exercise is None:  # a student grading their own notebook: its metadata may name the exercise
        try:
            exercise = read_submission(path).claimed_exercise
        except IntakeError:
            exercise = None
    if exercise not in grader.exercises:
        # One test that fails with the grader's reason (the row's status is then "error").
        return [pytest.param(None, id="not-gradable")]
    return [pytest.param(t.function, id=f"{t.function}[{t.points:g}pt]") for t in grader.exercises[exercise].tasks]


def pytest_generate_tests(metafunc):
    if "task" not in metafunc.fixturenames:
        return
    path = submission_path(metafunc.config)
    if path is None:
        skip = pytest.mark.skip(reason="no submission: pass --submission NOTEBOOK or set CAMTHEORY_SUBMISSION")
        metafunc.parametrize("task", [pytest.param(None, id="no-submission", marks=skip)])
    else:
        metafunc.parametrize("task", _task_params(path))


@pytest.fixture(scope="module")
def graded(request):
    timeout = request.config.getoption("grading_timeout", default=10.0)
    grader = _grader()
    grader.timeout = float(timeout)
    row = grader.grade(submission_path(request.config), trust_metadata=True)
    score = f"{row['score']}/{row['max_score']}" if row["status"] == "graded" else "not graded"
    print(f"\n{row['submission']}: {score}")
    return row


def test_task(graded, task):
    assert graded["status"] == "graded", graded["reason"]
    result = next(t for t in graded["tasks"] if t["task"] == task)
    assert result["status"] == "passed", f"{result['task']} ({result['status']}): {result['feedback']}"
