"""CI proof for the exercise grader, in both directions.

* Every instructor solution scores full marks, and every one of its visible
  example cells runs without error.
* Every committed, untouched student notebook scores zero, and the reason is
  that each stub raises NotImplementedError (not that the grader broke).
* The hidden tests catch wrong solutions: a solution with one function
  replaced by a plausible mistake loses exactly that task.
* A task that leans on the camtheory reference is flagged.
"""

import ast
import json
from pathlib import Path

import pytest

from camtheory.grading import Grader
from camtheory.grading.exercises import sources, student_path
from camtheory.grading.spec import load_exercises
from camtheory.grading.testing import variant_notebook

ROOT = Path(__file__).resolve().parents[1]
EXERCISES = ROOT / "exercises"
NAMES = [s.stem for s in sources(EXERCISES)]
SEED = 20240607


def load_exercises():  # noqa: F811  (the course's hidden tests)
    from camtheory.grading.spec import load_exercises as load

    return load(ROOT / "tests" / "grading")


@pytest.fixture(scope="module")
def grader():
    return Grader(ROOT, timeout=10, seed=SEED)


@pytest.fixture(scope="module")
def solution_rows(grader, tmp_path_factory):
    folder = tmp_path_factory.mktemp("solutions")
    paths = [variant_notebook(name, folder / f"{name}.ipynb", exercises_dir=EXERCISES) for name in NAMES]
    return dict(zip(NAMES, grader.grade_many(paths, jobs=2)))


@pytest.fixture(scope="module")
def student_rows(grader):
    paths = [student_path(src) for src in sources(EXERCISES)]
    return dict(zip(NAMES, grader.grade_many(paths, jobs=2)))


# ---------------------------------------------------------------------------------------------
# Inventory
# ---------------------------------------------------------------------------------------------


def test_nine_exercises_with_at_least_thirty_graded_tasks():
    exercises = load_exercises()
    assert sorted(exercises) == sorted(NAMES)
    assert [n.split("_")[0] for n in NAMES] == [f"ch{i}" for i in range(1, 10)]
    assert sum(len(ex.tasks) for ex in exercises.values()) >= 30
    for ex in exercises.values():
        assert ex.tasks, ex.name
        assert all(t.points > 0 for t in ex.tasks)


def _stubbed_functions(nb_path):
    """Top-level functions of a notebook whose body raises NotImplementedError."""
    nb = json.loads(nb_path.read_text(encoding="utf-8"))
    out = set()
    for cell in nb["cells"]:
        if cell["cell_type"] != "code":
            continue
        for node in ast.parse("".join(cell["source"])).body:
            if isinstance(node, ast.FunctionDef):
                for sub in ast.walk(node):
                    if (isinstance(sub, ast.Raise) and isinstance(sub.exc, ast.Call)
                            and getattr(sub.exc.func, "id", "") == "NotImplementedError"):
                        out.add(node.name)
    return out


@pytest.mark.parametrize("name", NAMES)
def test_the_stubs_are_exactly_the_graded_tasks(name):
    graded = {t.function for t in load_exercises()[name].tasks}
    assert _stubbed_functions(EXERCISES / f"{name}.ipynb") == graded


@pytest.mark.parametrize("name", NAMES)
def test_each_notebook_tells_the_student_how_to_check(name):
    nb = json.loads((EXERCISES / f"{name}.ipynb").read_text(encoding="utf-8"))
    assert nb["metadata"]["camtheory"]["exercise"] == name
    last = [c for c in nb["cells"] if c["cell_type"] == "code"][-1]
    assert "skip-grading" in last["metadata"].get("tags", [])
    # check() grades the notebook it runs in, whatever the file is called: no file name in the cell.
    assert "".join(last["source"]).strip().endswith("check()")
    text = "".join("".join(c["source"]) for c in nb["cells"] if c["cell_type"] == "markdown")
    assert f"camtheory check {name}.ipynb" in text


# ---------------------------------------------------------------------------------------------
# Both directions
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("name", NAMES)
def test_reference_solution_scores_full_marks(solution_rows, name):
    row = solution_rows[name]
    assert row["status"] == "graded", row["reason"]
    failed = {t["task"]: t["feedback"] for t in row["tasks"] if t["status"] != "passed"}
    assert failed == {}
    assert row["score"] == row["max_score"] == load_exercises()[name].max_score > 0
    # The visible examples run too: a broken example would show here.
    assert row["notebook_errors"] == []
    assert row["restarts"] == 0


@pytest.mark.parametrize("name", NAMES)
def test_untouched_student_notebook_scores_zero_because_of_its_stubs(student_rows, name):
    row = student_rows[name]
    assert row["status"] == "graded", row["reason"]
    assert row["score"] == 0 and row["max_score"] > 0
    assert len(row["tasks"]) == len(load_exercises()[name].tasks)
    for task in row["tasks"]:
        assert task["status"] == "not_implemented", (task["task"], task["feedback"])
        assert "raises NotImplementedError" in task["feedback"]
        assert not task["flagged"]
    # At notebook level only the example cells that call a stub fail, and for the same reason.
    assert {e["type"] for e in row["notebook_errors"]} == {"NotImplementedError"}
    assert row["restarts"] == 0


# ---------------------------------------------------------------------------------------------
# The hidden tests catch plausible mistakes
# ---------------------------------------------------------------------------------------------

#: (exercise, task, wrong definition, words expected in the feedback)
MISTAKES = [
    ("ch1_pinhole", "image_distance_excess",
     "def image_distance_excess(f, zo):\n    zi = thin_lens_image_distance(f, zo)\n    return (zi - f) / f\n",
     "far objects"),
    ("ch1_pinhole", "thin_lens_image_distance",
     "def thin_lens_image_distance(f, zo):\n    zo = np.asarray(zo, dtype=float)\n    return f * zo / (zo - f)\n",
     "ValueError"),
    ("ch2_frames", "collinearity",
     "_right = collinearity\n"
     "def collinearity(*args):\n    with warnings.catch_warnings():\n        warnings.simplefilter('ignore')\n"
     "        return _right(*args)\n",
     "should also warn"),
    ("ch2_frames", "object_to_camera",
     "def object_to_camera(X, R, T):\n    return np.asarray(X, float).reshape(-1, 3) @ np.asarray(R).T + T\n",
     "reflection"),
    ("ch3_projection_matrix", "decompose_projection_matrix",
     "_right = decompose_projection_matrix\n"
     "def decompose_projection_matrix(P):\n    W, R, T = _right(P)\n    return W, R, T * np.sign(np.linalg.det(P[:, :3]))\n",
     "s = -1"),
    ("ch4_approximations", "paraperspective_matrix",
     "def paraperspective_matrix(W, R, T, Xbar):\n"
     "    zbar = R[2] @ Xbar + T[2]\n    return weak_perspective_matrix(W, R, T, zbar) / zbar\n",
     "expected"),
    ("ch5_affine", "fit_affine_camera",
     "def fit_affine_camera(X, p):\n    X, p = np.asarray(X, float), np.asarray(p, float)\n"
     "    A = np.hstack([X, np.ones((len(X), 1))])\n    sol, *_ = np.linalg.lstsq(A, p, rcond=None)\n"
     "    return sol[:3].T, sol[3]\n",
     "expected: a ValueError"),
    ("ch5_affine", "perspective_jacobian",
     "_right = perspective_jacobian\ndef perspective_jacobian():\n    return _right().T\n",
     "shape"),
    ("ch6_rotations", "matrix_to_axis_angle",
     "def matrix_to_axis_angle(R):\n    R = np.asarray(R, float)\n"
     "    theta = np.arccos(np.clip((np.trace(R) - 1) / 2, -1, 1))\n"
     "    w = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])\n"
     "    n = np.linalg.norm(w)\n    return (w / n if n else np.array([1.0, 0, 0])), float(theta)\n",
     "theta = pi"),
    ("ch6_rotations", "matrix_to_euler",
     "def matrix_to_euler(R):\n    R = np.asarray(R, float)\n    phi = np.arcsin(np.clip(-R[0, 2], -1, 1))\n"
     "    return float(np.arctan2(R[1, 2], R[2, 2])), float(phi), float(np.arctan2(R[0, 1], R[0, 0]))\n",
     "gimbal lock"),
    ("ch7_invariants", "cross_ratio",
     "def cross_ratio(A, B, C, D):\n    d = lambda P, Q: np.linalg.norm(np.subtract(P, Q))\n"
     "    return float(d(A, C) / d(B, C) / (d(A, D) / d(B, D)))\n",
     "expected"),
    ("ch7_invariants", "chasles_proof",  # right value, but not simplified: t is still there
     "def chasles_proof(P, A, B, C, D, t):\n"
     "    det = lambda u, w: u[0] * w[1] - u[1] * w[0]\n"
     "    va, vb, vc, vd = (X - P for X in (A, B, C, D))\n"
     "    return det(va, vc) * det(vb, vd) / (det(vb, vc) * det(va, vd))\n",
     "still contains t"),
]


#: Tasks whose reference solution calls the function a mistake replaces: they may fail along with it.
DEPENDENTS = {
    ("ch1_pinhole", "thin_lens_image_distance"): {"image_distance_excess"},
    ("ch3_projection_matrix", "decompose_projection_matrix"): {"camera_center"},
}


@pytest.fixture(scope="module")
def mistake_rows(grader, tmp_path_factory):
    folder = tmp_path_factory.mktemp("mistakes")
    paths = [variant_notebook(ex, folder / f"{ex}-{task}.ipynb", extra_cells=[code], exercises_dir=EXERCISES)
             for ex, task, code, _ in MISTAKES]
    return grader.grade_many(paths, jobs=2)


@pytest.mark.parametrize("index", range(len(MISTAKES)), ids=[f"{m[0]}-{m[1]}" for m in MISTAKES])
def test_hidden_tests_catch_a_plausible_mistake(mistake_rows, index):
    exercise, task, _, words = MISTAKES[index]
    row = mistake_rows[index]
    by_task = {t["task"]: t for t in row["tasks"]}
    assert by_task[task]["status"] in ("failed", "partial"), by_task[task]
    assert by_task[task]["points"] < by_task[task]["max_points"]
    assert words in by_task[task]["feedback"], by_task[task]["feedback"]
    # The feedback says what was called, what was expected and what came back.
    assert f"failing case: {task}(" in by_task[task]["feedback"]
    assert "expected: " in by_task[task]["feedback"] and "got: " in by_task[task]["feedback"]
    others = [t for t in row["tasks"] if t["task"] != task and t["task"] not in DEPENDENTS.get((exercise, task), ())]
    assert all(t["status"] == "passed" for t in others), [t for t in others if t["status"] != "passed"]


# ---------------------------------------------------------------------------------------------
# Calling the reference is flagged
# ---------------------------------------------------------------------------------------------

REFERENCE_USERS = [
    # module alias used in the body
    "import camtheory.rotations as rot\n"
    "def quaternion_to_matrix(q):\n    return rot.quaternion_to_matrix(q)\n",
    # the reference function bound directly to the task's name
    "from camtheory import rotations\nrotation_x = rotations.rotation_x\n",
    # a dynamic import inside a helper that the task calls
    "def _helper(R):\n    import importlib\n"
    "    return importlib.import_module('camtheory.rotations').matrix_to_quaternion(R)\n"
    "def matrix_to_quaternion(R):\n    return _helper(R)\n",
]


def test_a_task_that_calls_the_reference_is_flagged_and_scores_nothing(grader, tmp_path):
    path = variant_notebook("ch6_rotations", tmp_path / "ch6.ipynb", extra_cells=REFERENCE_USERS,
                            exercises_dir=EXERCISES)
    row = grader.grade(path)
    by_task = {t["task"]: t for t in row["tasks"]}
    for name in ("quaternion_to_matrix", "rotation_x", "matrix_to_quaternion"):
        assert by_task[name]["status"] == "flagged" and by_task[name]["flagged"]
        assert by_task[name]["points"] == 0
        assert "camtheory" in by_task[name]["feedback"]
    assert "cell" in by_task["matrix_to_quaternion"]["feedback"] and "_helper" in by_task["matrix_to_quaternion"]["feedback"]
    # A task calling a flagged function of the student's is flagged too (euler_to_matrix uses rotation_x).
    assert by_task["euler_to_matrix"]["status"] == "flagged"
    assert "which euler_to_matrix uses through rotation_x" in by_task["euler_to_matrix"]["feedback"]
    # Tasks that do not touch the reference are graded as usual.
    assert by_task["axis_angle_to_matrix"]["status"] == "passed"
    # Inside the sandbox the reference cannot be imported at all.
    assert any("cannot be imported in a graded submission" in e["message"] for e in row["notebook_errors"])


def test_the_check_cell_grades_the_notebook_it_runs_in_whatever_its_name(tmp_path, monkeypatch):
    nbclient = pytest.importorskip("nbclient")
    import nbformat

    monkeypatch.setenv("CAMTHEORY_COURSE", str(ROOT))  # the notebook was saved outside the course folder
    # The solution under a name a browser download gives, as a student who finished would save it.
    path = variant_notebook("ch4_approximations", tmp_path / "ch4_approximations (1).ipynb",
                            exercises_dir=EXERCISES)
    nb = nbformat.read(path, as_version=4)
    nbclient.NotebookClient(nb, timeout=180, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}
                            ).execute()
    (out,) = nb.cells[-1].outputs
    shown = out["data"]
    assert "ch4_approximations (1).ipynb (ch4_approximations): 9 of 9 points" in shown["text/plain"]
    assert shown["text/plain"].count("[   PASS]") == len(load_exercises()["ch4_approximations"].tasks)
    # In Jupyter it is a table per task, with a caption a screen reader announces.
    assert shown["text/html"].count("<table") == len(load_exercises()["ch4_approximations"].tasks)
    assert "<caption" in shown["text/html"]
