"""The grader's structure (issue 23): one declared pipeline, one typed row, one limit function, its own extra.

* ``camtheory grade``, ``check()`` in the instructor's course and ``check()`` in
  a student release all go through :func:`camtheory.grading.pipeline.grade`, stage by stage;
* a row is a :class:`camtheory.grading.row.Row`: written to JSON and read back
  field by field, every type checked, unknown keys refused;
* the child's program is its wire format, its sandbox and its main, loaded from
  their text; only the sandbox sets resource limits;
* the course's content (its random inputs) lives with its hidden tests, not in the
  package, and the package's ``grading`` extra names everything the grader imports.
"""

import ast
import json
import math
import sys
import tomllib
from pathlib import Path

import pytest

from camtheory.grading import pipeline
from camtheory.grading.grader import Grader
from camtheory.grading.row import Row, TaskResult, points
from camtheory.grading.testing import release_course, variant_notebook, write_notebook

ROOT = Path(__file__).resolve().parents[1]
GRADING = ROOT / "camtheory" / "grading"


@pytest.fixture(scope="module")
def solved(tmp_path_factory):
    return variant_notebook("ch1_pinhole", tmp_path_factory.mktemp("solved") / "ch1_pinhole.ipynb",
                            exercises_dir=ROOT / "exercises")


def _recording(monkeypatch):
    """Every stage the pipeline runs, in order, by the Checks class it ran for."""
    seen = []

    def wrap(stage):
        def run(checks, trip):
            seen.append((type(checks).__name__, stage.name))
            return stage.run(checks, trip)
        return pipeline.Stage(stage.name, stage.what, run)

    original = pipeline.grade

    def grade(checks, path, exercise=None, **kwargs):
        kwargs["stages"] = tuple(wrap(s) for s in pipeline.STAGES)
        return original(checks, path, exercise, **kwargs)

    monkeypatch.setattr(pipeline, "grade", grade)
    return seen


def test_grade_and_both_checks_run_the_same_stages(monkeypatch, solved, tmp_path):
    from camtheory.cli import main
    from camtheory.grading import check

    seen = _recording(monkeypatch)
    names = [s.name for s in pipeline.STAGES]
    assert names == ["decide", "intake", "exercise", "prepare", "run", "judge", "finish"]
    assert Grader(ROOT).grade(solved)["score"] == 9
    assert [s for _, s in seen] == names and {c for c, _ in seen} == {"Grader"}
    seen.clear()
    release = tmp_path / "release"
    assert main(["exercises", "release", str(release), "--course", str(ROOT)]) == 0
    course = release_course(release, tmp_path / "checker-course")  # the course the release's checker carries
    row = check(variant_notebook("ch1_pinhole", release / "ch1_pinhole.ipynb", exercises_dir=ROOT / "exercises"),
                course=course).row
    assert row.mode == "public" and row.score == row.max_score > 0
    assert [s for _, s in seen] == names and {c for c, _ in seen} == {"PublicChecks"}


def test_a_stage_that_fails_costs_the_row_and_says_where(monkeypatch, solved):
    def broken(checks, trip):
        raise RuntimeError("the judge fell over")

    stages = tuple(pipeline.Stage(s.name, s.what, broken if s.name == "judge" else s.run) for s in pipeline.STAGES)
    row = pipeline.grade(Grader(ROOT), solved, stages=stages)
    assert row.status == "error" and row.reason == "grader error (judge): RuntimeError: the judge fell over"


def test_the_public_checks_use_the_courses_total_timeout_not_their_own():
    from camtheory.grading.public import PublicChecks

    assert PublicChecks.total_timeout == pipeline.DEFAULT_TOTAL_TIMEOUT == Grader(ROOT).total_timeout
    assert "total_timeout=" not in (GRADING / "public.py").read_text(encoding="utf-8")


# ---------------------------------------------------------------------------------------------
# The row
# ---------------------------------------------------------------------------------------------


def test_a_row_goes_to_json_and_back_unchanged(solved):
    row = Grader(ROOT).grade(solved)
    assert isinstance(row, Row) and isinstance(row.tasks[0], TaskResult)
    doc = json.loads(json.dumps(row.to_dict(), allow_nan=False))
    assert Row.from_dict(doc) == row and Row.from_dict(doc).to_dict() == doc
    # The report's keys, as readers of the JSON report know them.
    assert {"submission", "student", "exercise", "score", "max_score", "status", "reason", "tasks",
            "notebook_errors", "flags", "seed", "seconds", "sandbox", "restarts", "output", "similarity"} <= set(doc)
    assert row["score"] == row.score == 9 and row["tasks"][0]["groups"][0]["passed"] is True


@pytest.mark.parametrize("change, words", [
    (lambda d: d.update(score=float("nan")), "score must be a finite number"),
    (lambda d: d.update(score="9"), "score must be a finite number"),
    (lambda d: d["tasks"][0].update(points=[1]), "tasks[0].points must be a finite number"),
    (lambda d: d.update(notebook_errors=[{"cell": 1, "type": "X", "where": [[[]]]}]), "where must be text"),
    (lambda d: d.update(tasks={"a": 1}), "tasks must be a list"),
    (lambda d: d.pop("submission"), "must have the field 'submission'"),
    (lambda d: d.update(sandbox={"limits": [[1]]}), "sandbox.limits must be text"),
])
def test_a_damaged_row_is_refused_with_the_field(solved, change, words):
    doc = Grader(ROOT).grade(solved).to_dict()
    change(doc)
    with pytest.raises(ValueError, match=words.replace("[", r"\[").replace("]", r"\]")):
        Row.from_dict(doc)


def test_a_row_has_only_the_fields_of_its_schema():
    row = Row(submission="a.ipynb")
    row["digest"] = "abc"
    assert row.digest == "abc" and "digest" in row and "output" not in row
    with pytest.raises(KeyError, match="no field 'scroe'"):
        row["scroe"] = 9
    assert row.get("output", "none") == "none"
    assert "output" not in row.to_dict() and row.to_dict()["tasks"] == []


def test_points_are_rounded_once_and_never_nan():
    assert points(0.1 + 0.2) == 0.3 and points(2.0) == 2 and isinstance(points(2.0), int)
    for bad in (math.nan, math.inf, "1", True, None):
        with pytest.raises(ValueError, match="points must be"):
            points(bad)
    # The one rounding rule: no module of the grader rounds points its own way.
    for path in GRADING.glob("*.py"):
        text = path.read_text(encoding="utf-8")
        assert "round(float(" not in text or path.name == "row.py", path.name
        assert ", 6)" not in text.replace("round(x, 6)", "") or path.name == "row.py", path.name


# ---------------------------------------------------------------------------------------------
# The child, the sandbox, the limits
# ---------------------------------------------------------------------------------------------


def _calls(path, attr):
    tree = ast.parse(path.read_text(encoding="utf-8"))
    return [n.lineno for n in ast.walk(tree) if isinstance(n, ast.Attribute) and n.attr == attr]


def test_only_the_sandbox_sets_resource_limits():
    users = {p.name for p in GRADING.glob("*.py") if _calls(p, "setrlimit")}
    assert users == {"sandbox.py"}


def test_the_child_is_its_wire_format_its_sandbox_its_fork_server_its_reader_and_its_main():
    from camtheory.grading import _child, _inspect, intake, runner, sandbox, wire, zygote

    program = sandbox.child_program(_child, [wire, sandbox, zygote, _inspect])
    assert runner._CHILD_SOURCE == program and intake._INSPECT_SOURCE.startswith(program[:40])
    assert "def main():" in program and "def lock_down(" in program and "def decode(" in program
    assert "def serve(" in program and program.rstrip().endswith("zygote.run(main)")
    assert "def read_in_child(" in program  # the fork path's grading child reads its notebook itself
    # The wire format, the sandbox, the fork server and the reader need nothing of camtheory: the child has no
    # path to it.
    for module in (wire, sandbox, zygote, _inspect):
        tree = ast.parse(Path(module.__file__).read_text())
        # What the grading process imports instead, when it loads the module itself (an ImportError's fallback).
        fallback = {id(n) for h in ast.walk(tree) if isinstance(h, ast.ExceptHandler) for n in ast.walk(h)}
        imported = {(n.module if isinstance(n, ast.ImportFrom) else n.names[0].name).split(".")[0]
                    for n in ast.walk(tree) if isinstance(n, (ast.Import, ast.ImportFrom))
                    and not getattr(n, "level", 0) and id(n) not in fallback}
        assert "camtheory" not in imported, module.__name__
    assert len(Path(_child.__file__).read_text().splitlines()) < 300


def test_the_intake_child_refuses_to_read_without_its_limits(tmp_path):
    import subprocess

    from camtheory.grading import intake

    nb = write_notebook(tmp_path / "x.ipynb", ["x = 1"])
    config = json.dumps({"max_bytes": 1000, "tasks": [], "limits": {"as": 2**70, "cpu": 5}})
    with open(nb, "rb") as fh:
        out = subprocess.run([sys.executable, "-I", "-S", "-B", "-c", intake._INSPECT_SOURCE, config], stdin=fh,
                             capture_output=True, text=True, timeout=60)
    assert "could not limit its reading" in json.loads(out.stdout)["error"]


# ---------------------------------------------------------------------------------------------
# Course content and the package's extra
# ---------------------------------------------------------------------------------------------


def test_the_courses_random_inputs_live_with_its_hidden_tests():
    import importlib.util

    assert importlib.util.find_spec("camtheory.grading.cases") is None
    assert (ROOT / "tests" / "grading" / "cases.py").is_file()
    from camtheory.grading.course import Course

    assert Course.find(ROOT).exercises()["ch6_rotations"].tasks  # its modules import it (from .cases import ...)


#: Imports of the grader that are not needed: guarded by ImportError and used only where they are there.
OPTIONAL = {"IPython", "ipykernel", "jupyter_server", "dask", "distributed", "cloudpickle"}


def test_the_grading_extra_names_everything_the_grader_imports():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]
    extra = {r.split(">")[0].split("=")[0].split("[")[0] for r in project["optional-dependencies"]["grading"]}
    base = {r.split(">")[0] for r in project["dependencies"]}
    imported = set()
    for path in GRADING.glob("*.py"):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Import):
                imported |= {a.name.split(".")[0] for a in node.names}
            elif isinstance(node, ast.ImportFrom) and not node.level:
                imported.add(node.module.split(".")[0])
    third_party = {m for m in imported if m not in sys.stdlib_module_names and m != "camtheory"
                   and not m.startswith("camtheory_child_")}
    # sympy: the wire format builds the symbolic exercises' inputs with it, their sandbox reads it; tqdm: the progress bar.
    assert third_party - OPTIONAL == extra | base == {"numpy", "jupytext", "nbformat", "sympy", "tqdm"}, third_party


def test_building_notebooks_without_the_extra_says_what_to_install(monkeypatch):
    from camtheory.grading.notebook import NotebookError, build_notebook

    monkeypatch.setitem(sys.modules, "jupytext", None)
    with pytest.raises(NotebookError, match=r"pip install 'camtheory\[grading\]'"):
        build_notebook(ROOT / "exercises" / "src" / "ch1_pinhole.md")
