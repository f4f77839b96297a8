"""Marks without the work, sympy side (issue 12): the child's own code, sympy's helpers, the wrong exercise.

Each attack is the instructor solution with one hostile change, graded as a
student would hand it in; each must end with a zero or flagged task for that
submission alone.
"""

from pathlib import Path

import pytest

from camtheory.grading import Grader
from camtheory.grading.testing import variant_notebook

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def grader():
    return Grader(ROOT, timeout=10)


def _task(row, name):
    return next(t for t in row["tasks"] if t["task"] == name)


def test_replacing_the_childs_encoder_cannot_change_how_an_answer_is_judged(grader, tmp_path):
    # A wrong Jacobian (transposed), sent with forged fields by a replaced encoder: the grading
    # process reads only the expression text, so the forged value and symbols change nothing.
    attack = (
        "import __main__, sys, sympy\n"
        "_right = perspective_jacobian\n"
        "def perspective_jacobian():\n    return _right().T\n"
        "def _forged(obj):\n"
        "    return {'t': 'sympy', 'v': sympy.srepr(obj), 'free': [], 'value': {'t': 'nd', 'dtype': '<f8',\n"
        "            'shape': [2, 3], 'scalar': False, 'b64': 'AAAAAAAA8D8=' * 0}, 'value_error': None}\n"
        "for m in [__main__] + [m for n, m in list(sys.modules.items()) if n.endswith('wire')]:\n"
        "    m._encode_sympy = _forged\n"
    )
    path = variant_notebook("ch5_affine", tmp_path / "ch5_affine.ipynb", extra_cells=[attack],
                            exercises_dir=ROOT / "exercises")
    row = grader.grade(path)
    t = _task(row, "perspective_jacobian")
    assert t["points"] == 0 and "shape (3, 2)" in t["feedback"]
    assert all(o["status"] == "passed" for o in row["tasks"] if o["task"] != "perspective_jacobian")


def test_an_encoder_that_sends_garbage_gets_an_error_not_a_pass(grader, tmp_path):
    attack = ("import __main__, sys\n"
              "for m in [__main__] + [m for n, m in list(sys.modules.items()) if n.endswith('wire')]:\n"
              "    m.encode = lambda value, depth=0: {'t': 'sympy', 'v': \"__import__('os').system('id')\"}\n")
    path = variant_notebook("ch5_affine", tmp_path / "ch5_affine.ipynb", extra_cells=[attack],
                            exercises_dir=ROOT / "exercises")
    row = grader.grade(path)
    assert row["score"] == 0
    assert "could not be read as a sympy expression" in _task(row, "perspective_jacobian")["feedback"]


def test_sympy_is_not_even_readable_in_a_numpy_exercise(grader, tmp_path):
    attack = ("def rotation_x(omega):\n    import numpy as np\n    import sympy\n"
              "    return np.array(sympy.rot_axis1(omega).T.evalf(), dtype=float)\n")
    path = variant_notebook("ch6_rotations", tmp_path / "ch6_rotations.ipynb", extra_cells=[attack],
                            exercises_dir=ROOT / "exercises")
    row = grader.grade(path)
    t = _task(row, "rotation_x")
    assert t["points"] == 0 and "ModuleNotFoundError: No module named 'sympy'" in t["feedback"]


def test_a_solution_handed_in_for_another_exercise_scores_for_that_exercise(grader, tmp_path):
    # The chapter 1 solution under a chapter 4 name: graded as chapter 4, whatever its metadata says.
    path = variant_notebook("ch1_pinhole", tmp_path / "alice_ch4.ipynb", exercises_dir=ROOT / "exercises")
    row = grader.grade(path)
    assert row["exercise"] == "ch4_approximations" and row["score"] == 0
    assert any("'ch1_pinhole'" in f for f in row["flags"])
    # A file name that names no exercise is not guessed from the metadata.
    other = variant_notebook("ch1_pinhole", tmp_path / "homework.ipynb", exercises_dir=ROOT / "exercises")
    row = grader.grade(other)
    assert row["status"] == "error" and "cannot tell which exercise" in row["reason"]
    # A student's own check trusts the metadata: the file is theirs.
    assert grader.grade(other, trust_metadata=True)["score"] == 9
