"""Unit tests of the grader's parts: wire format, comparisons, notebooks, flags, reports, CLI."""

import csv
import html
import io
import json
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from camtheory.cli import main
from camtheory.grading import _inspect, feedback, gradebook, report, wire
from camtheory.grading.course import Course, CourseError, identify
from camtheory.grading.intake import IntakeError, open_regular, read_submission
from camtheory.grading.notebook import NotebookError, transform_code
from camtheory.grading.report import atomic_write_text, csv_text
from camtheory.grading.row import Row
from camtheory.grading.sanitize import clean_text, csv_cell
from camtheory.grading.spec import Case, Expected, Group, Misconception, Section, Task, compare_values, expected_for
from camtheory.grading.symtext import SympyAnswer, SymbolicTextError, parse
from camtheory.grading.testing import write_notebook
from camtheory.grading.verify import Prepared, PreparedCase, fmt, judge, judge_scored, needs_ladder

ROOT = Path(__file__).resolve().parents[1]


# ---------------------------------------------------------------------------------------------
# Wire format
# ---------------------------------------------------------------------------------------------


def roundtrip(obj):
    # Through JSON text, exactly as on the pipe.
    return wire.decode(json.loads(json.dumps(wire.encode(obj))))


@pytest.mark.parametrize("arr", [
    np.arange(6, dtype=np.int32).reshape(2, 3),
    np.linspace(-1, 1, 7),
    np.array([[1 + 2j, 3 - 1j]]),
    np.array([True, False, True]),
    np.zeros((0, 3)),
    np.array([np.nan, np.inf, -np.inf]),
])
def test_arrays_roundtrip_with_shape_and_value(arr):
    out = roundtrip(arr)
    assert isinstance(out, np.ndarray) and out.shape == arr.shape
    np.testing.assert_array_equal(out, arr)


def test_scalars_containers_and_none_roundtrip():
    value = (1.5, 2, True, None, "text", [np.float32(0.25), {"k": np.array([1.0])}], np.int64(-3))
    out = roundtrip(value)
    assert out[:5] == (1.5, 2, True, None, "text")
    assert isinstance(out[0], float) and isinstance(out[1], int) and out[2] is True
    assert out[5][0] == 0.25 and out[5][1]["k"].tolist() == [1.0]
    assert out[6] == -3


def test_unknown_objects_travel_as_their_repr_only():
    class Strange:
        def __repr__(self):
            raise RuntimeError("no repr for you")

    out = roundtrip([Strange(), object])
    assert isinstance(out[0], wire.Opaque) and out[0].type_name == "Strange"
    assert "unrepresentable" in out[0].text
    assert isinstance(out[1], wire.Opaque)


def test_large_outputs_are_capped():
    out = roundtrip(np.zeros(wire.MAX_ELEMENTS + 1))
    assert isinstance(out, wire.TooLarge) and out.shape == (wire.MAX_ELEMENTS + 1,)


@pytest.mark.parametrize("msg", [
    {"t": "nd", "dtype": "|O", "shape": [1], "b64": ""},  # object dtype: could carry pickles
    {"t": "nd", "dtype": "<f8", "shape": [2], "b64": "AAAAAAAA8D8="},  # 1 value for shape (2,)
    {"t": "nd", "dtype": "<f8", "shape": [-1], "b64": ""},
    {"t": "nd", "dtype": "<f8", "shape": [1], "b64": "not base64!"},
    {"t": "eval", "v": "__import__('os').system('true')"},
    {"t": "tuple", "v": "no list"},
    {"t": "dict", "v": [[1, {"t": "none"}]]},
    ["no tag"],
])
def test_decode_rejects_malformed_messages(msg):
    with pytest.raises(wire.WireError):
        wire.decode(msg)


def test_decode_never_evaluates_sympy_text():
    out = wire.decode({"t": "sympy", "v": "__import__('os')._exit(1)"})
    assert isinstance(out, wire.SympyText) and out.text.startswith("__import__")
    with pytest.raises(wire.WireError):
        wire.decode({"t": "sympy_in", "v": "Symbol('x')"})  # only the child builds sympy inputs


def test_an_answer_of_the_very_objects_of_the_previous_one_reuses_its_encoding():
    sympy = pytest.importorskip("sympy")
    x, y = sympy.symbols("x y")
    encode = wire.Encoder()
    first = encode(sympy.Matrix([[x * y, x + 1]]))
    again = encode(sympy.Matrix([[x * y, x + 1]]))  # a new matrix of the same (cached) entries
    assert again is first and first == wire.encode(sympy.Matrix([[x * y, x + 1]]))
    other = encode(sympy.Matrix([[x * y, x + 2]]))
    assert other is not first and wire.decode(other).text == sympy.srepr(sympy.Matrix([[x * y, x + 2]]))
    assert wire.decode(encode(sympy.ImmutableMatrix([[x * y, x + 2]]))).text.startswith("ImmutableDenseMatrix")
    arr = np.arange(3.0)
    assert encode(arr) is not encode(arr)  # only sympy answers are remembered
    assert encode(x + y) is encode(x + y)


def test_a_matrix_changed_in_place_is_encoded_afresh():
    sympy = pytest.importorskip("sympy")
    x, y = sympy.symbols("x y")
    encode, M = wire.Encoder(), sympy.Matrix([[x * y, x + 1]])
    encode(M)
    # The key is the entries' ids: the encoder keeps those entries alive, so that an entry made after one of them
    # is dropped from the matrix cannot take its id and pass for it.
    entries = encode._last[1]
    assert len(entries) == 2 and entries[0] is M[0, 0] and entries[1] is M[0, 1]
    for k in range(20):
        M[0, 0] = x * y + k
        assert wire.decode(encode(M)).text == sympy.srepr(M)


def test_the_child_builds_every_sympy_input_of_the_hidden_tests_as_sympify_does():
    sympy = pytest.importorskip("sympy")
    from camtheory.grading import Grader

    grader = Grader(Course.find(ROOT))
    texts = [a.text for ex in grader.exercises.values() for p in grader.prepare(ex) for pc in p.cases
             for a in (*pc.case.args, *pc.case.kwargs.values()) if type(a).__name__ == "SympyInput"]
    assert len(texts) > 50
    for text in texts:
        built = wire.decode({"t": "sympy_in", "v": text}, sympy_inputs=True)
        expected = sympy.sympify(text)
        assert type(built) is type(expected) and sympy.srepr(built) == sympy.srepr(expected) == text
    for bad in ("__import__('os')", "Symbol('x').__class__", "open('f')", "Add(**d)", "Integer(", "[x for x in y]",
                "_sympify('x')"):
        with pytest.raises(wire.WireError):
            wire.decode({"t": "sympy_in", "v": bad}, sympy_inputs=True)


# ---------------------------------------------------------------------------------------------
# Symbolic answers are parsed as data in the grading process
# ---------------------------------------------------------------------------------------------


def test_symbolic_answers_are_parsed_and_evaluated_by_symbol_name():
    sympy = pytest.importorskip("sympy")
    x, y, t = sympy.symbols("x y t", real=True)
    expr = sympy.Matrix([[x * y, sympy.sin(t) / (x + 1)], [sympy.Rational(1, 3) * sympy.pi, sympy.sqrt(y)]])
    ans = SympyAnswer(sympy.srepr(expr))
    assert ans.error is None and ans.free == {"x", "y", "t"}
    got = ans.evaluate({"x": 2.0, "y": 3.0, "t": 0.5})
    want = np.array(expr.subs({x: 2.0, y: 3.0, t: 0.5}).evalf().tolist(), dtype=float)
    np.testing.assert_allclose(got, want, rtol=1e-12)
    with pytest.raises(ValueError, match="depends on t"):
        ans.evaluate({"x": 2.0, "y": 3.0})
    assert SympyAnswer(sympy.srepr(x + sympy.Float(1.5) - 2)).evaluate({"x": 1.0}) == pytest.approx(0.5)


@pytest.mark.parametrize("text", [
    "__import__('os').system('true')",
    "Symbol('x').__class__",
    "(lambda: 1)()",
    "Add(Symbol('x'), eval('1'))",
    "Function('f')(Symbol('x'))",
    "Symbol('x', evil=print)",
    "Integer(2) + Integer(3)",
    "Add(" * 300 + "Integer(1)" + ")" * 300,
    "Integer(1" + "0" * 5000 + ")",
])
def test_symbolic_text_outside_the_grammar_is_refused(text):
    with pytest.raises(SymbolicTextError):
        parse(text)
    assert SympyAnswer(text).error is not None


def test_symbolic_text_size_is_bounded():
    huge = "Add(" + ", ".join(["Symbol('x')"] * 250_000) + ")"
    assert "more than" in SympyAnswer(huge).error or "longer than" in SympyAnswer(huge).error


# ---------------------------------------------------------------------------------------------
# Comparisons and reference answers
# ---------------------------------------------------------------------------------------------


def test_compare_values_accepts_equal_and_rejects_with_a_reason():
    assert compare_values(np.eye(2), np.eye(2) + 1e-12) is None
    assert compare_values((1.0, np.zeros(3)), [1.0, [0.0, 0.0, 0.0]]) is None
    assert "shape (1, 2), expected shape (2,)" in compare_values(np.zeros(2), np.zeros((1, 2)))
    assert "should be a tuple of 2 values" in compare_values((np.zeros(2), np.eye(2)), np.zeros(2))
    assert "expected 1, got 1.1" in compare_values(1.0, 1.1)
    assert compare_values(np.array([np.nan]), np.array([np.nan])) is None
    assert "True or False" in compare_values(True, 1.0)
    assert "numeric" in compare_values(np.zeros(2), "zeros")


def test_expected_records_value_error_and_warnings():
    import warnings

    def reference(x):
        if x < 0:
            raise ValueError("x must be >= 0")
        if x == 0:
            warnings.warn("zero")
        return np.sqrt(x)

    assert expected_for(reference, Case(args=(4.0,))).value == 2.0
    assert expected_for(reference, Case(args=(-1.0,))).error.startswith("ValueError: x must be")
    assert expected_for(reference, Case(args=(0.0,))).warned
    with pytest.raises(ZeroDivisionError):  # a bug in a hidden test is loud, not a silent pass
        expected_for(lambda: 1 / 0, Case())
    # A mutant's other exceptions are recorded, not raised.
    assert expected_for(lambda: 1 / 0, Case(), reference=False).error.startswith("ZeroDivisionError")


def test_fmt_shows_at_most_four_significant_digits():
    assert fmt(0.1 + 0.2) == "0.3"
    assert fmt(3.14159265) == "3.142"
    assert fmt(np.array([[1.23456789, 2.0], [1e-9, -5.5]])) == "array([[1.235, 2], [1e-09, -5.5]])"
    assert fmt((1.0, [2.5, "x"])) == "(1, [2.5, 'x'])"
    assert len(fmt(np.zeros(10_000))) < 400


def test_a_task_refuses_groups_without_points_or_with_twin_names():
    with pytest.raises(ValueError, match="at least one Group"):
        Task("f", np.sqrt, [])
    with pytest.raises(ValueError, match="unique"):
        Task("f", np.sqrt, [Group("a", 1, lambda rng: []), Group("a", 1, lambda rng: [])])
    with pytest.raises(ValueError, match="positive"):
        Task("f", np.sqrt, [Group("a", 0, lambda rng: [])])
    assert Task("f", np.sqrt, [Group("a", 0.5, lambda rng: []), Group("b", 1, lambda rng: [])]).points == 1.5


# ---------------------------------------------------------------------------------------------
# Instructor sources
# ---------------------------------------------------------------------------------------------


def test_student_variant_replaces_the_region_by_an_indented_stub():
    src = "def f(x):\n    \"\"\"Doc.\"\"\"\n    ### BEGIN SOLUTION\n    return 2 * x\n    ### END SOLUTION\n"
    out = transform_code(src, "student")
    assert out == "def f(x):\n    \"\"\"Doc.\"\"\"\n    raise NotImplementedError(\"f: write your solution here\")\n"


def test_solution_variant_drops_only_the_markers():
    src = "def f(x):\n    ### BEGIN SOLUTION\n    return 2 * x\n    ### END SOLUTION\n"
    assert transform_code(src, "solution") == "def f(x):\n    return 2 * x\n"


@pytest.mark.parametrize("bad, words", [
    ("### BEGIN SOLUTION\nx = 1\n", "never closed"),
    ("x = 1\n### END SOLUTION\n", "without"),
    ("### BEGIN SOLUTION\n### BEGIN SOLUTION\n### END SOLUTION\n", "inside another"),
])
def test_unbalanced_markers_are_refused_with_the_line(bad, words):
    with pytest.raises(NotebookError, match=words):
        transform_code(bad, "student", where="src.md, cell 3")


# ---------------------------------------------------------------------------------------------
# Intake: regular files only, read and analysed by a bounded child
# ---------------------------------------------------------------------------------------------


def test_ipython_syntax_is_neutralised():
    strip = _inspect.strip_ipython
    assert strip("if True:\n    !ls -l\n%matplotlib inline\nx = 1") == "if True:\n    pass\npass\nx = 1"
    assert strip("%%timeit\nx = 1") == ""


def test_read_submission_skips_the_check_cell_and_reports_the_claimed_exercise(tmp_path):
    import nbformat

    nb = nbformat.v4.new_notebook(metadata={"camtheory": {"exercise": "ch6_rotations"}})
    nb.cells = [nbformat.v4.new_markdown_cell("text"), nbformat.v4.new_code_cell("x = 1"),
                nbformat.v4.new_code_cell("check()", metadata={"tags": ["skip-grading"]})]
    path = tmp_path / "renamed.ipynb"
    nbformat.write(nb, path)
    sub = read_submission(path)
    # Numbered from 1 over every cell, as the front ends count: the code cell is the notebook's second.
    assert sub.claimed_exercise == "ch6_rotations" and [c.index for c in sub.cells] == [2]
    assert read_submission(write_notebook(tmp_path / "ch2_frames.ipynb", ["y = 2"])).claimed_exercise is None


@pytest.mark.parametrize("text, words", [("[]", "no list of cells"), ("{bad json", "invalid JSON"),
                                         ('{"cells": [3]}', "is not a cell"), ("\xff\xfe", "not UTF-8"),
                                         ("[" * 100_000 + "]" * 100_000, "nested too deeply")])
def test_read_submission_refuses_what_is_not_a_notebook(tmp_path, text, words):
    path = tmp_path / "x.ipynb"
    path.write_bytes(text.encode("latin-1"))
    with pytest.raises(IntakeError, match=words):
        read_submission(path)


def test_only_regular_files_are_opened(tmp_path):
    real = write_notebook(tmp_path / "real.ipynb", ["x = 1"])
    (tmp_path / "link.ipynb").symlink_to(real)
    (tmp_path / "zero.ipynb").symlink_to("/dev/zero")
    os.mkfifo(tmp_path / "fifo.ipynb")
    (tmp_path / "dir.ipynb").mkdir()
    for name, words in [("link", "symbolic link"), ("zero", "symbolic link"), ("fifo", "a FIFO"),
                        ("dir", "a directory"), ("missing", "cannot read")]:
        with pytest.raises(IntakeError, match=words):
            open_regular(tmp_path / f"{name}.ipynb")
    with pytest.raises(IntakeError, match="more than the limit"):
        open_regular(real, max_bytes=10)
    fd, st = open_regular(real)
    os.close(fd)
    assert st.st_size > 0


def test_a_pathological_notebook_costs_the_grading_process_nothing(tmp_path):
    import resource
    import time

    source = "x = " + "a[" * 20_000 + "0" + "]" * 20_000
    path = write_notebook(tmp_path / "deep.ipynb", [source] * 40)
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    start = time.monotonic()
    try:
        sub = read_submission(path)
        assert len(sub.cells) == 40  # the parser gives up on the cells; the runner reports them
    except IntakeError:
        pass
    assert time.monotonic() - start < 60
    # Parsing happened in the bounded child: this process grew by well under 100 MB.
    assert resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before < 100_000


# ---------------------------------------------------------------------------------------------
# Static rules
# ---------------------------------------------------------------------------------------------


def _flags(sources, tasks):
    import ast

    trees = [(i, ast.parse(s)) for i, s in enumerate(sources, 1) if s]  # numbered as read_cells numbers them
    return _inspect.analyse(trees, tasks)


def test_flags_follow_aliases_strings_and_calls_but_not_innocent_code():
    flagged = _flags([
        "import numpy as np\nfrom camtheory.rotations import quaternion_to_matrix as q2m",
        "def a(q):\n    return q2m(q)",
        "def b(q):\n    return a(q) + 1",
        "c = __import__('camtheory').rotations.rotation_x",
        "def d(x):\n    return np.sqrt(x)",
        "def e(x):\n    import camtheory.frames\n    return x",
    ], [{"function": f} for f in "abcde"])
    assert set(flagged) == {"a", "b", "c", "e"}
    assert any("cell 1, line 2: imports from camtheory.rotations" in r for r in flagged["a"])  # counted from 1
    assert any("which b uses" in r for r in flagged["b"])


def test_forbidden_names_are_found_through_aliases_helpers_and_dynamic_code():
    tasks = [{"function": f, "forbid": ["sympy"]} for f in ("cross", "helper_user", "dyn", "innocent", "local")]
    flagged = _flags([
        "import numpy as np\nimport sympy as sp\nt, a = sp.symbols('t a')",
        "def cross(A, B):\n    return float(sp.Matrix(A).dot(sp.Matrix(B)))",
        "def _h(x):\n    from sympy import Matrix\n    return Matrix(x)\ndef helper_user(x):\n    return _h(x)",
        "def dyn(x):\n    m = __import__('sy' + 'mpy')\n    return m.sqrt(x)",
        "def innocent(x):\n    \"\"\"Unlike sympy, this is numeric.\"\"\"\n    return np.sqrt(x)",
        "def local(x):\n    t = x * 2\n    return t",  # a local t is not the top-level t = sp.symbols(...)
    ], tasks)
    assert set(flagged) == {"cross", "helper_user", "dyn"}
    assert any("dynamic code" in r for r in flagged["dyn"])


def test_a_rule_sees_every_definition_of_a_helper():
    flagged = _flags(["import sympy as sp\ndef h(x):\n    return sp.sqrt(x)", "def h(x):\n    return x",
                      "def f(x):\n    return h(x)"], [{"function": "f", "forbid": ["sympy"]}])
    assert "f" in flagged


# ---------------------------------------------------------------------------------------------
# Sanitising
# ---------------------------------------------------------------------------------------------


def test_unsafe_characters_are_escaped_visibly():
    assert clean_text("a\nb\x1b[31mred\udc80\u202eevil") == "a\\nb\\x1b[31mred\\udc80\\u202eevil"
    assert clean_text("line 1\nline 2\x07", keep_newlines=True) == "line 1\nline 2\\x07"
    row = Row.from_dict({"submission": "x\udc80.ipynb", "output": {"stdout_head": "a\nb"},
                         "tasks": [{"task": "\r9/9", "max_points": 1}]}).cleaned()
    assert row.submission == "x\\udc80.ipynb" and row.output.stdout_head == "a\nb" and row.tasks[0].task == "\\r9/9"
    json.dumps(row.to_dict(), ensure_ascii=False).encode("utf-8")  # no lone surrogate left


@pytest.mark.parametrize("cell", ["=HYPERLINK(\"http://x\")", "+1+1", "-2+3", "@SUM(A1)", "\tx", "\rx"])
def test_csv_cells_that_could_be_formulas_are_neutralised(cell):
    assert csv_cell(cell).startswith("'")
    assert csv_cell(3) == 3 and csv_cell(-2.5) == -2.5 and csv_cell("plain") == "plain"


# ---------------------------------------------------------------------------------------------
# Courses and names
# ---------------------------------------------------------------------------------------------


def _course(tmp_path, text='[course]\nname = "c"\nseed = 5\n', names=("ch1_pinhole", "ch4_approximations")):
    (tmp_path / "course.toml").write_text(text, encoding="utf-8")
    (tmp_path / "exercises").mkdir(exist_ok=True)
    for n in names:
        (tmp_path / "exercises" / f"{n}.ipynb").write_text("{}", encoding="utf-8")
    return Course.find(tmp_path)


def test_a_course_is_found_from_the_folder_its_parents_or_the_environment(tmp_path, monkeypatch):
    course = _course(tmp_path)
    assert course.seed == 5 and course.name == "c" and course.exercises_dir == tmp_path / "exercises"
    deep = tmp_path / "a" / "b"
    deep.mkdir(parents=True)
    assert Course.find(start=deep).root == tmp_path
    monkeypatch.setenv("CAMTHEORY_COURSE", str(tmp_path))
    assert Course.find().root == tmp_path
    monkeypatch.delenv("CAMTHEORY_COURSE")
    with pytest.raises(CourseError, match="no course.toml"):
        Course.find(start="/")
    with pytest.raises(CourseError, match="must be a folder holding course.toml"):
        Course.find(tmp_path / "a")


@pytest.mark.parametrize("text, words", [("[course]\nseed = -1\n", "seed"), ("[course]\nrole = 'x'\n", "role"),
                                         ("[grading]\ntimeout = 0\n", "timeout"), ("[course\n", "cannot read"),
                                         ("[grading]\npattern = 'x'\n", "pattern")])
def test_a_bad_course_file_is_refused_with_the_setting(tmp_path, text, words):
    with pytest.raises(CourseError, match=words):
        _course(tmp_path, text)


def test_the_instructor_naming_decides_student_and_exercise(tmp_path):
    course = _course(tmp_path, '[course]\nname = "c"\n[assignments]\n"HW 4" = "ch4_approximations"\n')
    assert identify("subs/alice_ch4.ipynb", course) == ("alice", "ch4_approximations")
    assert identify("subs/ch4_approximations (1).ipynb", course) == ("subs", "ch4_approximations")
    assert identify("subs/bob/ch1_pinhole.ipynb", course) == ("bob", "ch1_pinhole")
    assert identify("subs/notes.ipynb", course) == ("notes", None)
    assert identify("in/HW 4/carol.ipynb", course, "{exercise}/{student}.ipynb") == ("carol", "ch4_approximations")
    assert identify("in/x.ipynb", course, "{exercise}/{student}.ipynb") == ("x", None)


# ---------------------------------------------------------------------------------------------
# Judging: groups, partial credit, the stubbed helper, misconceptions
# ---------------------------------------------------------------------------------------------


def _double_wrong(f):
    def g(x):
        return 3 * x
    return g


def _prep():
    task = Task("f", lambda x: 2 * x, [Group("numbers", 1, lambda rng: []), Group("bad input", 0.5, lambda rng: [])],
                misconceptions=[Misconception("tripled", "You multiply by three instead of two here.",
                                              Section("01_pinhole", "sec-x", "X"), _double_wrong)])
    cases = (PreparedCase("numbers", True, Case(args=(1.0,)), Expected(value=2.0), (Expected(value=3.0),)),
             PreparedCase("numbers", True, Case(args=(2.0,)), Expected(value=4.0), (Expected(value=6.0),)),
             PreparedCase("numbers", False, Case(args=(0.5,), note="simple"), Expected(value=1.0), (Expected(value=1.5),)),
             PreparedCase("bad input", True, Case(args=(-1.0,)), Expected(error="ValueError: x < 0"),
                          (Expected(value=-3.0),)))
    return Prepared(task=task, cases=cases, payload={})


def _ok(v):
    return {"ok": wire.encode(v), "warnings": []}


def _answers(prep, results):
    """The child's two task_end events for `results` (one per case, in the cases' order): scored, then ladder."""
    scored = [r for pc, r in zip(prep.cases, results) if pc.scored]
    ladder = [r for pc, r in zip(prep.cases, results) if not pc.scored]
    return {"results": scored, "module": "__main__"}, {"results": ladder, "module": "__main__"}


def test_groups_give_partial_credit_and_name_the_misconception():
    from camtheory.grading.diagnose import make_diagnose

    prep = _prep()
    raises = {"error": {"type": "ValueError", "value_error": True}}
    right, _ = _answers(prep, [_ok(2.0), _ok(4.0), _ok(1.0), raises])
    assert judge(prep, right, None, {})["points"] == 1.5
    no_check, ladder = _answers(prep, [_ok(2.0), _ok(4.0), _ok(1.0), _ok(-2.0)])
    out = judge(prep, no_check, None, {}, make_diagnose(), ladder=ladder)
    assert out["status"] == "partial" and out["points"] == 1
    tripled, ladder = _answers(prep, [_ok(3.0), _ok(6.0), _ok(1.5), raises])
    out = judge(prep, tripled, None, {}, make_diagnose("https://book.example/"), ladder=ladder)
    numbers, bad = out["groups"]
    # The input check alone earns nothing: it counts once a value group passes (a raise-only body is no work).
    assert out["points"] == 0 and not numbers["passed"] and not bad["passed"]
    assert "count once the function also gets valid input right" in bad["failure"]["reason"]
    assert numbers["misconception"]["name"] == "tripled"
    assert numbers["misconception"]["url"] == "https://book.example/book/01_pinhole.html#sec-x"  # the pages are under book/
    assert numbers["simplest"]["call"] == "f(0.5)"


def test_the_ladder_is_asked_for_only_when_a_scored_case_fails_and_only_feeds_the_feedback():
    from camtheory.grading.diagnose import make_diagnose

    prep = _prep()
    raises = {"error": {"type": "ValueError", "value_error": True}}
    right, _ = _answers(prep, [_ok(2.0), _ok(4.0), _ok(1.0), raises])
    assert not needs_ladder(prep, judge_scored(prep, right))
    tripled, ladder = _answers(prep, [_ok(3.0), _ok(6.0), _ok(1.5), raises])
    judged = judge_scored(prep, tripled)
    assert needs_ladder(prep, judged) and [pc.scored for pc, *_ in judged] == [True, True, True]
    # A task without a ladder, or whose answers cannot be judged (missing, flagged), never asks for one.
    scored_only = Prepared(task=prep.task, cases=tuple(pc for pc in prep.cases if pc.scored), payload={})
    assert not needs_ladder(scored_only, judge_scored(scored_only, tripled))
    assert judge_scored(prep, {"missing": True}) is None and judge_scored(prep, tripled, ["a rule"]) is None
    # The judged cases are reused as they are; the ladder decides the simplest case, never the points.
    with_ladder = judge(prep, tripled, None, {}, make_diagnose(), ladder=ladder, judged=judged)
    assert with_ladder == judge(prep, tripled, None, {}, make_diagnose(), ladder=ladder)
    numbers = with_ladder["groups"][0]
    assert numbers["simplest"]["call"] == "f(0.5)" and numbers["misconception"]["name"] == "tripled"
    # Without its ladder (not run, or the child ended in it) the group keeps its failure and misconception.
    for missing in (None, {"killed": "the process crashed (SIGSEGV)", "timeout": False}):
        out = judge(prep, tripled, None, {}, make_diagnose(), ladder=missing)
        assert out["groups"][0]["simplest"] is None and out["groups"][0]["misconception"]["name"] == "tripled"
        assert out["points"] == with_ladder["points"] and out["groups"][0]["failure"] == numbers["failure"]
    # A ladder that answers wrongly where the scored cases were right changes nothing: it is not scored.
    _, wrong_ladder = _answers(prep, [_ok(2.0), _ok(4.0), _ok(99.0), raises])
    assert judge(prep, right, None, {}, make_diagnose(), ladder=wrong_ladder) == judge(prep, right, None, {})


def test_a_stubbed_helper_is_named():
    prep = _prep()
    stub = {"error": {"type": "NotImplementedError", "not_implemented": True, "stub": "rotation_x"}}
    out = judge(prep, {"results": [stub] * 3, "module": "__main__"}, None, {})
    assert out["status"] == "not_implemented"
    assert out["summary"] == "f calls rotation_x, which is not implemented yet (it raises NotImplementedError)"


def test_judge_flags_rules_and_the_reference_itself_and_survives_garbage():
    prep = _prep()
    ok = {"results": [_ok(2.0)] * 4, "module": "camtheory.rotations"}
    out = judge(prep, ok, None, {})
    assert out["status"] == "flagged" and out["points"] == 0 and "reference function itself" in out["summary"]
    out = judge(prep, dict(ok, module="__main__"), ["cell 2, line 1: uses sympy"], {})
    assert out["status"] == "flagged" and "uses sympy" in out["summary"]
    assert judge(prep, {"results": ["not a dict"] * 4, "module": "__main__"}, None, {})["status"] == "error"
    missing = judge(prep, {"missing": True}, None, {3: {"type": "SyntaxError", "message": "bad"}})
    assert missing["status"] == "missing" and "cell 3 raised SyntaxError" in missing["summary"]


# ---------------------------------------------------------------------------------------------
# Feedback and reports
# ---------------------------------------------------------------------------------------------


def _graded_row():
    from camtheory.grading.diagnose import make_diagnose

    prep = _prep()
    raw, ladder = _answers(prep, [_ok(3.0), _ok(6.0), _ok(1.5), {"error": {"type": "ValueError", "value_error": True}}])
    t = judge(prep, raw, None, {}, make_diagnose(), ladder=ladder)
    t["feedback"] = feedback.task_text(t)
    return {"submission": "sub/a<b>.ipynb", "student": "a", "exercise": "ex", "score": t["points"],
            "max_score": 1.5, "status": "graded", "reason": "", "tasks": [t], "notebook_errors": [], "flags": [],
            "output": {"stdout_head": "printed <here>\n"}}


def test_text_html_and_markdown_say_the_same_things():
    row = _graded_row()
    # With the hidden cases shown (a course's choice), as they are by default in a release's public checks.
    txt, md, page = (feedback.text(row, show_hidden=True), feedback.markdown(row, show_hidden=True),
                     feedback.html_page(row, show_hidden=True))
    from markdown_it import MarkdownIt

    read = html.unescape(re.sub(r"<[^>]+>", "", MarkdownIt("commonmark").render(md)))  # the Markdown as it reads
    for words in ("a<b>.ipynb (ex): 0 of 1.5 points", "numbers", "tripled", "f(0.5)", "chapter 1, section",
                  "these input checks count once"):
        assert words in txt and words in read, words
        assert feedback.html.escape(words, quote=True) in page, words
    assert "<b>" not in page.replace("<b>", "", 0) or "a&lt;b&gt;" in page  # student text is escaped
    assert "printed &lt;here&gt;" in page and "FAIL" in txt


def test_csv_groups_task_columns_by_exercise_and_survives_hostile_text():
    rows = [_graded_row(), dict(_graded_row(), submission="=HYPERLINK(1).ipynb", exercise="ex2"),
            {"submission": "c.ipynb", "exercise": None, "score": 0, "max_score": 0, "status": "error",
             "reason": "-cmd|x", "tasks": [], "flags": []}]
    table = list(csv.reader(io.StringIO(csv_text(rows))))
    assert table[0][-2:] == ["ex/f", "ex2/f"]
    assert table[2][0] == "'=HYPERLINK(1).ipynb" and table[3][7] == "'-cmd|x"


def test_the_gradebook_has_one_row_per_student_from_the_roster(tmp_path):
    course = _course(tmp_path, '[course]\nname = "c"\n[assignments]\n"HW 4" = "ch4_approximations"\n')
    roster = tmp_path / "roster.csv"
    roster.write_text("student,id,name\nalice,1001,Alice A\nbob,1002,Bob B\n", encoding="utf-8")

    def row(student, exercise, score):
        return {"submission": f"{student}_{exercise}.ipynb", "student": student, "exercise": exercise,
                "score": score, "max_score": 9, "status": "graded"}

    rows = [row("alice", "ch1_pinhole", 9), row("alice", "ch4_approximations", 4), row("alice", "ch4_approximations", 7),
            row("carol", "ch1_pinhole", 3)]
    text, notes = gradebook.gradebook(rows, course, gradebook.read_roster(roster))
    table = list(csv.reader(io.StringIO(text)))
    assert table[0] == ["student", "id", "name", "ch1_pinhole", "HW 4", "total", "flags"]
    assert table[2:] == [["alice", "1001", "Alice A", "9", "7", "16", ""],
                         ["bob", "1002", "Bob B", "missing", "missing", "0", ""]]
    assert any("more than once" in n for n in notes) and any("carol is not on the roster" in n for n in notes)


def test_feedback_files_stay_inside_their_folder(tmp_path):
    row = dict(_graded_row(), student="../../etc/x", exercise="../ex")
    md, page = report.feedback_paths(row, tmp_path / "fb")
    assert md.resolve().is_relative_to((tmp_path / "fb").resolve()) and md.suffix == ".md" and page.suffix == ".html"
    written = report.write_feedback([row, row], tmp_path / "fb")
    assert len(written) == 4 and all(p.exists() for p in written)


def test_atomic_write_leaves_the_old_report_when_writing_fails(tmp_path, monkeypatch):
    target = tmp_path / "grades.json"
    target.write_text("old report")

    def broken_replace(src, dst):
        raise OSError("disk full")

    monkeypatch.setattr(os, "replace", broken_replace)
    with pytest.raises(OSError):
        atomic_write_text(target, "new report")
    assert target.read_text() == "old report"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["grades.json"]  # no temporary file left behind
    monkeypatch.undo()
    atomic_write_text(target, "new report")
    assert target.read_text() == "new report"


# ---------------------------------------------------------------------------------------------
# Finding the notebook check() runs in
# ---------------------------------------------------------------------------------------------


def test_check_finds_its_notebook_whatever_its_name(tmp_path, monkeypatch):
    from camtheory.grading import locate

    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(locate, "_kernel_id", lambda: None)
    monkeypatch.delenv("JPY_SESSION_NAME", raising=False)
    with pytest.raises(locate.NotebookNotFound, match="check\\('your_notebook.ipynb'\\)"):
        locate.current_notebook()
    a = write_notebook(tmp_path / "alice ch4 (1).ipynb", ["x = 1"], exercise="ch4_approximations")
    write_notebook(tmp_path / "scratch.ipynb", ["x = 1"])  # no exercise metadata: never chosen
    # nbconvert's output of an earlier run (newer, same metadata): never the notebook being run
    write_notebook(tmp_path / "alice ch4 (1).nbconvert.ipynb", ["x = 1"], exercise="ch4_approximations")
    assert locate.current_notebook()[0] == a
    # Under a runner that names no notebook (nbclient, papermill), two candidates: no guess, both named.
    b = write_notebook(tmp_path / "other.ipynb", ["x = 2"], exercise="ch4_approximations")
    os.utime(a, (1, 1))
    with pytest.raises(locate.NotebookNotFound, match=r"2 exercise notebooks \(alice ch4 \(1\).ipynb, other.ipynb\)"):
        locate.current_notebook()
    monkeypatch.setenv("JPY_SESSION_NAME", str(a))
    assert locate.current_notebook() == (a, "the Jupyter session")
    monkeypatch.setattr(locate, "_ipython_namespace", lambda: {"__vsc_ipynb_file__": str(b)})
    assert locate.current_notebook() == (b, "VS Code")


# ---------------------------------------------------------------------------------------------
# Command line
# ---------------------------------------------------------------------------------------------


def test_cli_refuses_bad_arguments_before_grading(tmp_path, capsys):
    with pytest.raises(SystemExit) as exc:
        main(["grade", "x.ipynb", "--report", str(tmp_path / "r.json"), "--jobs", "0"])
    assert exc.value.code == 2
    assert main(["grade", "x.ipynb", "--report", str(tmp_path / "missing" / "r.json")]) == 2
    assert "does not exist" in capsys.readouterr().err
    assert not (tmp_path / "r.json").exists()
    assert main(["grade", "x.ipynb", "--report", str(tmp_path / "r.json"), "--task", "nothing"]) == 2
    assert "task must name a graded function" in capsys.readouterr().err


def test_cli_help_does_not_import_the_grader():
    import subprocess
    import sys

    code = ("import sys, contextlib, io\nfrom camtheory import cli\n"
            "with contextlib.suppress(SystemExit), contextlib.redirect_stdout(io.StringIO()):\n    cli.main(['--help'])\n"
            "print(sorted(m for m in sys.modules if m.startswith(('camtheory.grading', 'sympy'))))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


def test_the_grader_process_parses_python_only_under_the_ast_lock():
    # ast.parse from two grading threads at once can raise SystemError on CPython 3.11 (gh-106905): every
    # module that runs in the grader's own process must go through _inspect.parse_python.
    import ast as _ast

    folder = Path(__file__).resolve().parents[1] / "camtheory" / "grading"
    direct = []
    for path in sorted(folder.glob("*.py")):
        if path.name == "wire.py":  # its own process, one thread
            continue
        tree = _ast.parse(path.read_text(encoding="utf-8"))
        allowed = set()  # the lines of parse_python itself, the one place that calls ast.parse
        for fn in _ast.walk(tree):
            if isinstance(fn, _ast.FunctionDef) and fn.name == "parse_python" and path.name == "_inspect.py":
                allowed = set(range(fn.lineno, fn.end_lineno + 1))
        for node in _ast.walk(tree):
            if (isinstance(node, _ast.Call) and isinstance(node.func, _ast.Attribute) and node.func.attr == "parse"
                    and isinstance(node.func.value, _ast.Name) and node.func.value.id == "ast"
                    and node.lineno not in allowed):
                direct.append(f"{path.name}:{node.lineno}")
    assert direct == []



def test_html_feedback_brings_its_own_colours():
    # In a dark theme the page's light text would sit on this block's light table rows (axe: color-contrast):
    # the block sets its text and background, and its code, pre and links inherit or set a dark ink.
    import re

    page = feedback.to_html(_graded_row())
    box = re.match(r'<div class="camtheory-feedback" style="([^"]*)"', page)
    assert box, page[:200]
    style = dict(item.split(":", 1) for item in box.group(1).split(";") if item)

    def luminance(hex_colour):
        rgb = [int(hex_colour.lstrip("#")[i:i + 2], 16) / 255 for i in (0, 2, 4)]
        lin = [c / 12.92 if c <= 0.04045 else ((c + 0.055) / 1.055) ** 2.4 for c in rgb]
        return 0.2126 * lin[0] + 0.7152 * lin[1] + 0.0722 * lin[2]

    fg, bg = luminance(style["color"].replace("#111", "#111111")), luminance(style["background"].replace("#fff", "#ffffff"))
    assert (max(fg, bg) + 0.05) / (min(fg, bg) + 0.05) >= 4.5
    for tag in re.findall(r"<(?:pre|code)\b[^>]*>", page):
        assert "color:inherit" in tag, tag


def test_references_prepared_in_parallel_threads_keep_their_own_warnings(capfd):
    """--jobs 2 prepares cases in two threads; warnings.catch_warnings is process-wide, so it must not interleave."""
    import threading
    import time
    import warnings

    from camtheory.grading.spec import Case, expected_for

    def warns(x):
        time.sleep(0.0002)  # the other thread runs now, inside its own catch_warnings
        warnings.warn("behind the camera", UserWarning)
        return x

    def quiet(x):
        time.sleep(0.0002)
        return x

    results = {"warns": [], "quiet": []}

    def work(fn, key):
        for i in range(100):
            results[key].append(expected_for(fn, Case(args=(i,))).warned)

    threads = [threading.Thread(target=work, args=(fn, key)) for fn, key in [(warns, "warns"), (quiet, "quiet")] * 2]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert results["warns"] == [True] * 200 and results["quiet"] == [False] * 200
    assert "behind the camera" not in capfd.readouterr().err  # none escaped to the instructor's terminal


# ---------------------------------------------------------------------------------------------
# The grading process never imports sympy: the proof cases' sympy inputs are texts written once
# ---------------------------------------------------------------------------------------------


def _generator():
    import importlib.util

    spec = importlib.util.spec_from_file_location("generate_proof_texts", ROOT / "scripts" / "generate_proof_texts.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_proof_texts_are_the_srepr_of_every_point_the_cases_pass():
    pytest.importorskip("sympy")
    import sys

    from camtheory.grading import Grader

    Grader(Course.find(ROOT))  # loads the hidden tests
    tasks = sys.modules[next(m for m in sys.modules if m.endswith(".tasks_ch7_invariants"))]
    gen = _generator()
    keys = gen.used_keys(tasks)
    assert len(keys) > 20 and set(keys) == set(tasks.TEXTS), "run scripts/generate_proof_texts.py"
    assert gen.texts(tasks, keys) == tasks.TEXTS, "run scripts/generate_proof_texts.py"
    # A descriptor whose text is another point's would be caught: the texts are all different.
    assert len(set(tasks.TEXTS.values())) == len(tasks.TEXTS)


def test_the_grading_process_grades_a_sympy_exercise_without_importing_sympy(tmp_path):
    from camtheory.grading.testing import variant_notebook

    path = variant_notebook("ch7_invariants", tmp_path / "ch7_invariants.ipynb", variant="solution",
                            exercises_dir=ROOT / "exercises")
    code = (
        "import sys, json\n"
        "from camtheory.grading import Grader\n"
        "from camtheory.grading.course import Course\n"
        f"grader = Grader(Course.find({str(ROOT)!r}))\n"
        "assert not [m for m in sys.modules if m.split('.')[0] in ('sympy', 'mpmath')], 'loading imported sympy'\n"
        f"row = grader.grade({str(path)!r})\n"
        "print(json.dumps([row.score, row.max_score, sorted(m for m in sys.modules if m.split('.')[0] in "
        "('sympy', 'mpmath'))]))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr[-2000:]
    score, max_score, imported = json.loads(out.stdout.strip().splitlines()[-1])
    assert score == max_score > 0  # the proof task was graded, and passed
    assert imported == []
