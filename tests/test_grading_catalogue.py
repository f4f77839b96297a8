"""The catalogue of misconceptions proves itself, task by task.

For every misconception of every task, the instructor solution with that
mutant planted right after the task's function (where a student's mistake
sits) is graded:

* the task loses points, and a failing group names exactly that misconception;
* no group of the task names another one (no two mutants are confused);
* the first (most common) misconception of each task also breaks one of the
  task's visible example cells, and differs from the reference on one of its
  public checks: the examples expose the common mistake.

The instructor solutions name no misconception at all, every section a
misconception points to exists in the book, and every task whose mistakes
can be told apart has at least two.
"""

import ast
import re
from pathlib import Path

import pytest

from camtheory.grading.course import Course
from camtheory.grading.exercises import sources
from camtheory.grading.grader import Grader
from camtheory.grading.spec import expected_for
from camtheory.grading.testing import plant_notebook, variant_notebook
from camtheory.grading.verify import judge_case

ROOT = Path(__file__).resolve().parents[1]
COURSE = Course.find(ROOT)
EXERCISES = COURSE.exercises()
NAMES = [s.stem for s in sources(COURSE.exercises_dir)]
#: Tasks with no plausible mistake that a mutant can tell apart from others (with the reason).
NO_PLAUSIBLE_SECOND = {}

PLANTS = [(ex, task.function, k) for ex in NAMES for task in EXERCISES[ex].tasks
          for k in range(len(task.misconceptions))]


def _id(p):
    ex, fn, k = p
    return f"{ex}-{fn}-{EXERCISES[ex].task(fn).misconceptions[k].name.replace(' ', '_')}"


@pytest.fixture(scope="module")
def grader():
    return Grader(COURSE, timeout=10)


def _dependents(exercise):
    """{task: tasks whose solution calls it} from the instructor source's code."""
    from camtheory.grading.notebook import build_notebook

    nb = build_notebook(COURSE.exercises_dir / "src" / f"{exercise}.md", "solution")
    tasks = {t.function for t in EXERCISES[exercise].tasks}
    calls = {}
    for cell in nb.cells:
        if cell.cell_type != "code":
            continue
        for node in ast.parse(cell.source).body:
            if isinstance(node, ast.FunctionDef) and node.name in tasks:
                used = {n.id for n in ast.walk(node) if isinstance(n, ast.Name)}
                calls[node.name] = used & tasks - {node.name}
    out = {t: set() for t in tasks}
    changed = True
    while changed:
        changed = False
        for caller, callees in calls.items():
            for callee in list(callees) + [d for c in callees for d in out.get(c, ())]:
                if caller not in out.setdefault(callee, set()):
                    out[callee].add(caller)
                    changed = True
    return out


@pytest.fixture(scope="module")
def planted_rows(grader, tmp_path_factory):
    """plant -> row, graded one exercise at a time on first use (so `-k ch4` grades only ch4's plants)."""
    folder = tmp_path_factory.mktemp("planted")
    cache = {}

    def row(plant):
        ex = plant[0]
        if ex not in cache:
            plants = [p for p in PLANTS if p[0] == ex]
            paths = []
            for _, fn, k in plants:
                m = EXERCISES[ex].task(fn).misconceptions[k]
                paths.append(plant_notebook(ex, folder / f"{ex}-{fn}-{k}.ipynb", fn, m.plant_source(fn),
                                            exercises_dir=COURSE.exercises_dir))
            cache[ex] = dict(zip(plants, grader.grade_many(paths, jobs=2)))
        return cache[ex][plant]

    return row


@pytest.fixture(scope="module")
def solution_rows(grader, tmp_path_factory):
    folder = tmp_path_factory.mktemp("solutions")
    paths = [variant_notebook(n, folder / f"{n}.ipynb", exercises_dir=COURSE.exercises_dir) for n in NAMES]
    return dict(zip(NAMES, grader.grade_many(paths, jobs=2)))


@pytest.mark.parametrize("plant", PLANTS, ids=_id)
def test_a_planted_misconception_is_named(planted_rows, plant):
    ex, fn, k = plant
    task = EXERCISES[ex].task(fn)
    m = task.misconceptions[k]
    row = planted_rows(plant)
    assert row["status"] == "graded", row["reason"]
    t = next(t for t in row["tasks"] if t["task"] == fn)
    assert t["points"] < t["max_points"], f"{m.name}: the mutant scores full marks"
    named = [g["misconception"]["name"] for g in t["groups"] if g.get("misconception")]
    assert m.name in named, f"{m.name}: the feedback names {named or 'nothing'}\n{t}"
    assert set(named) == {m.name}, f"{m.name} is confused with {set(named) - {m.name}}"
    others = [o for o in row["tasks"] if o["task"] != fn and o["task"] not in _dependents(ex)[fn]]
    assert all(o["status"] == "passed" for o in others), [o["task"] for o in others if o["status"] != "passed"]
    if k == 0:
        # The most common mistake breaks the task's own example cell (an AssertionError there).
        assert any(e["type"] == "AssertionError" for e in row["notebook_errors"]), \
            f"{m.name}: no example cell of {fn} fails with this mistake: {row['notebook_errors']}"


def test_instructor_solutions_name_no_misconception(solution_rows):
    for name, row in solution_rows.items():
        assert row["score"] == row["max_score"], (name, row["reason"])
        assert not any(g.get("misconception") for t in row["tasks"] for g in t["groups"]), name


@pytest.mark.parametrize("name", NAMES)
def test_the_public_checks_expose_the_most_common_mistake(name):
    for task in EXERCISES[name].tasks:
        assert task.examples is not None, f"{task.function} has no public examples"
        examples = list(task.examples())
        assert examples, task.function
        if not task.misconceptions:
            continue
        mutant = task.misconceptions[0].mutant(task.reference)
        exposed = False
        for case in examples:
            exp = expected_for(task.reference, case)
            got = expected_for(mutant, case, reference=False)
            outcome = ("error", {"value_error": True, "type": "ValueError"}) if got.error else ("ok", got.value)
            status, _ = judge_case(task, case, exp, outcome, [True] if got.warned else [])
            exposed = exposed or status is not None
        assert exposed, f"{task.function}: no example separates the reference from {task.misconceptions[0].name!r}"


def _book_labels():
    labels = {}
    for page in (ROOT / "book").glob("*.md"):
        labels[page.stem] = set(re.findall(r"^\(([A-Za-z0-9_-]+)\)=$", page.read_text(encoding="utf-8"), re.M))
    return labels


def test_every_misconception_points_to_a_section_of_the_book():
    labels = _book_labels()
    for ex in EXERCISES.values():
        for task in ex.tasks:
            for m in task.misconceptions:
                assert m.section.label in labels.get(m.section.page, ()), (task.function, m.name, m.section)
                assert m.explain.strip().endswith((".", "!")) and len(m.explain.split()) >= 6, m.name


def test_the_catalogue_is_large_enough():
    total = sum(len(t.misconceptions) for ex in EXERCISES.values() for t in ex.tasks)
    assert total >= 60, total
    for ex in EXERCISES.values():
        for task in ex.tasks:
            if task.function not in NO_PLAUSIBLE_SECOND:
                assert len(task.misconceptions) >= 2, f"{ex.name}.{task.function} has {len(task.misconceptions)}"
