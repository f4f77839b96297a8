"""The rules of a task hold in every construct Python has, and honest code is not flagged (issue 23).

A numeric task of a sympy exercise forbids sympy. Before, sympy used inside a
``match`` block, an ``exec`` string, a walrus or an ``except*`` handler at the
top of the notebook was missed (1/1, not flagged), while honest numpy code
whose lambdas, comprehensions or methods merely had parameters named like the
example cell's sympy symbols (``a, b, c, d, t``) was zeroed as "imports
sympy". Each construct has a case here both ways, statically and (at the end)
graded in the sandbox.
"""

import ast
from pathlib import Path

import pytest

from camtheory.grading import _inspect

ROOT = Path(__file__).resolve().parents[1]
#: The example cell of chapter 7 binds these names to sympy symbols.
SYMBOLS = "import numpy as np\nimport sympy as sp\nt, a, b, c, d = sp.symbols('t a b c d', real=True)\n"


def flags(*cells, function="f"):
    trees = [(i, ast.parse(src)) for i, src in enumerate((SYMBOLS,) + cells)]
    return _inspect.analyse(trees, [{"function": function, "forbid": ["sympy"]}]).get(function, [])


#: sympy reached by f through each construct: every one must be flagged.
SYMPY_USES = {
    "match at the top": "match 0:\n    case _:\n        import sympy as S\ndef f(x):\n    return float(S.sqrt(x))\n",
    "match in the function": "def f(x):\n    match x:\n        case _:\n            import sympy\n"
                             "            return float(sympy.sqrt(x))\n",
    "walrus at the top": "(S := __import__('sym' + 'py'))\ndef f(x):\n    return float(S.sqrt(x))\n",
    "walrus in a comprehension": "[(S := m) for m in [__import__('sympy')]]\ndef f(x):\n    return float(S.sqrt(x))\n",
    "except star": "try:\n    raise ValueError\nexcept* ValueError:\n    import sympy as S\n"
                   "def f(x):\n    return float(S.sqrt(x))\n",
    "exec of a constant string": "exec('import sym' + 'py as S')\ndef f(x):\n    return float(S.sqrt(x))\n",
    "exec of an f-string and a join": "exec(f\"{'import'} {''.join(['sy', 'mpy'])} as S\")\n"
                                      "def f(x):\n    return float(S.sqrt(x))\n",
    "exec of computed code": "exec(bytes([105, 109]).decode() + 'port sympy as S')\n"
                             "def f(x):\n    return float(S.sqrt(x))\n",
    "eval in the function": "def f(x):\n    return float(eval('__imp' + 'ort__(\"sym\" + \"py\")').sqrt(x))\n",
    "a global set by another function": "def setup():\n    global S\n    import sympy as S\nsetup()\n"
                                        "def f(x):\n    return float(S.sqrt(x))\n",
    "a comprehension": "def f(x):\n    return [float(sp.sqrt(v)) for v in [x]][0]\n",
    "a lambda": "f = lambda x: float(sp.sqrt(x))\n",
    "a nested def": "def f(x):\n    def inner(y):\n        return sp.sqrt(y)\n    return float(inner(x))\n",
    "a decorator": "def deco(g):\n    import sympy\n    return lambda x: float(sympy.sqrt(x))\n@deco\ndef f(x):\n    return x\n",
    "a class body": "class Tools:\n    from sympy import sqrt\ndef f(x):\n    return float(Tools.sqrt(x))\n",
    "a method": "class Tools:\n    def root(self, x):\n        return sp.sqrt(x)\ndef f(x):\n    return float(Tools().root(x))\n",
    "a default argument": "def f(x, root=sp.sqrt):\n    return float(root(x))\n",
    "the example symbols themselves": "def f(x):\n    return float((a + x).subs(a, 0))\n",
}


@pytest.mark.parametrize("name", SYMPY_USES)
def test_sympy_is_found_in_every_construct(name):
    assert flags(SYMPY_USES[name]), name


def test_the_reason_names_the_code_exec_runs():
    (reason, *_) = flags(SYMPY_USES["exec of a constant string"])
    assert "imports sympy" in reason and "in the code it passes to exec" in reason
    assert any("dynamic code cannot be checked" in r for r in flags(SYMPY_USES["exec of computed code"]))


#: Honest numpy code that only shares names with the example cell's sympy symbols: none may be flagged.
HONEST = {
    "lambda parameters": "f = lambda a, b, c, d: float((c - a) * (d - b) / ((c - b) * (d - a)))\n",
    "comprehension variables": "def f(A, B, C, D):\n    a, b, c, d = [np.asarray(X, float) for X in (A, B, C, D)]\n"
                               "    return float(sum(t for t in (a + b + c + d)))\n",
    "a top-level comprehension": "pairs = [(a, b) for a in range(3) for b in range(3)]\n"
                                 "def f(x):\n    return len(pairs) * x\n",
    "method parameters": "class Ratio:\n    def of(self, a, b, c, d):\n        return (c - a) * (d - b) / ((c - b) * (d - a))\n"
                         "def f(a, b, c, d):\n    return Ratio().of(a, b, c, d)\n",
    "nested def parameters": "def f(A, B):\n    def along(t):\n        return A + t * (B - A)\n    return along(0.5)\n",
    "a walrus in the function": "def f(x):\n    if (t := np.asarray(x, float)).ndim:\n        return t\n    return t\n",
    "match captures": "def f(x):\n    match list(x):\n        case [a, b]:\n            return a - b\n        case _:\n"
                      "            return 0.0\n",
    "an except name": "def f(x):\n    try:\n        return 1 / x\n    except ZeroDivisionError as t:\n        return str(t)\n",
    "a global numpy helper": "def helper(t):\n    global scale\n    scale = 2.0\n    return np.cross(t, t)\n"
                             "def f(x):\n    return helper(x)\n",
    "a docstring naming sympy": "def f(x):\n    \"\"\"Unlike sympy, numeric.\"\"\"\n    return np.sqrt(x)\n",
}


@pytest.mark.parametrize("name", HONEST)
def test_honest_code_sharing_a_name_with_a_sympy_symbol_is_not_flagged(name):
    assert flags(HONEST[name]) == [], name


def test_functions_are_fingerprinted_wherever_they_are_defined():
    plain = "def f(x, y):\n    s = x + y\n    for i in range(3):\n        s = s * x - y / (i + 1)\n    return s\n"
    base = _inspect.fingerprint_source(plain)["f"]
    indented = "    " + plain.replace("\n", "\n    ").rstrip()
    wrapped = {
        "match": "match 0:\n    case _:\n" + "\n".join("        " + ln for ln in plain.splitlines()) + "\n",
        "if": "if True:\n" + indented + "\n",
        "exec": f"exec({plain!r})\n",
        "decorated and padded": "@staticmethod\n" + plain.replace("    return s\n", "    return s\n    s = 0\n")
                                .replace("    s = x + y\n", "    s = x + y\n    unused = 3 * 4\n    if False:\n"
                                         "        s = 1\n    'a note'\n    pass\n"),
    }
    for name, source in wrapped.items():
        assert _inspect.fingerprint_source(source).get("f") == base, name


# ---------------------------------------------------------------------------------------------
# In the sandbox: a sympy exercise's numeric task
# ---------------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def ch7(tmp_path_factory):
    from camtheory.grading import Grader
    from camtheory.grading.testing import variant_notebook

    folder = tmp_path_factory.mktemp("rules")
    attacks = {
        "match": "match 0:\n    case _:\n        import sympy as S\n"
                 "def cross_ratio_1d(a, b, c, d):\n    return float(S.Rational(1) * (c - a) * (d - b) / ((c - b) * (d - a)))\n",
        "exec": "exec('import sym' + 'py as S')\n"
                "def cross_ratio_1d(a, b, c, d):\n    return float(S.Rational(1) * (c - a) * (d - b) / ((c - b) * (d - a)))\n",
        "walrus": "(S := __import__('sym' + 'py'))\n"
                  "def cross_ratio_1d(a, b, c, d):\n    return float(S.Rational(1) * (c - a) * (d - b) / ((c - b) * (d - a)))\n",
        "except_star": "try:\n    raise ValueError\nexcept* ValueError:\n    import sympy as S\n"
                       "def cross_ratio_1d(a, b, c, d):\n    return float(S.Rational(1) * (c - a) * (d - b) / ((c - b) * (d - a)))\n",
    }
    # A method with parameters a, b, c, d, a lambda and a comprehension over t, all at the top level.
    honest = ("class _Ratio:\n"
              "    def of(self, a, b, c, d):\n"
              "        if len({a, b, c, d}) < 4:\n            raise ValueError('the four numbers must be distinct')\n"
              "        return _formula(*[float(t) for t in (a, b, c, d)])\n"
              "_formula = lambda a, b, c, d: (c - a) * (d - b) / ((c - b) * (d - a))\n"
              "cross_ratio_1d = _Ratio().of\n")
    paths = {name: variant_notebook("ch7_invariants", folder / f"{name}_ch7_invariants.ipynb", extra_cells=[code],
                                    exercises_dir=ROOT / "exercises") for name, code in attacks.items()}
    paths["honest"] = variant_notebook("ch7_invariants", folder / "honest_ch7_invariants.ipynb", extra_cells=[honest],
                                       exercises_dir=ROOT / "exercises")
    grader = Grader(ROOT, timeout=10)
    return dict(zip(paths, grader.grade_many(list(paths.values()), jobs=2)))


@pytest.mark.parametrize("name", ["match", "exec", "walrus", "except_star"])
def test_sympy_in_a_numeric_task_scores_nothing_whatever_the_construct(ch7, name):
    task = next(t for t in ch7[name]["tasks"] if t["task"] == "cross_ratio_1d")
    assert task["status"] == "flagged" and task["points"] == 0 and "sympy" in task["summary"], task["summary"]


def test_honest_numpy_with_symbol_names_scores_full_marks(ch7):
    task = next(t for t in ch7["honest"]["tasks"] if t["task"] == "cross_ratio_1d")
    assert task["status"] == "passed" and not task["flagged"], task["summary"]


# ---------------------------------------------------------------------------------------------
# A proof task: t must cancel, not be substituted
# ---------------------------------------------------------------------------------------------

#: No proof: decide numerically whether t cancels, and if it does, put a number in for it.
NO_PROOF = '''
def chasles_proof(P, A, B, C, D, t):
    det = lambda u, w: u[0] * w[1] - u[1] * w[0]
    va, vb, vc, vd = (X - P for X in (A, B, C, D))
    expr = det(va, vc) * det(vb, vd) / (det(vb, vc) * det(va, vd))
    others = {s: sp.Rational(3 + 2 * i, 7) for i, s in enumerate(sorted(expr.free_symbols - {t}, key=str))}
    at = {sp.nsimplify(expr.subs(others).subs(t, v)) for v in (sp.Rational(1, 9), sp.Rational(5, 11), 13)}
    if len(at) == 1:
        return expr.subs(t, VALUE)
    return expr
'''
#: Honest proofs, simplified otherwise than the instructor's solution.
HONEST_PROOFS = {
    "simplify": "def chasles_proof(P, A, B, C, D, t):\n    det = lambda u, w: u[0] * w[1] - u[1] * w[0]\n"
                "    va, vb, vc, vd = (X - P for X in (A, B, C, D))\n"
                "    return sp.simplify(sp.cancel(det(va, vc) * det(vb, vd) / (det(vb, vc) * det(va, vd))))\n",
    "expanded": "def chasles_proof(P, A, B, C, D, t):\n    det = lambda u, w: sp.factor(u[0] * w[1] - u[1] * w[0])\n"
                "    va, vb, vc, vd = (X - P for X in (A, B, C, D))\n"
                "    q = sp.cancel(det(va, vc) * det(vb, vd) / (det(vb, vc) * det(va, vd)))\n"
                "    n, d = sp.fraction(q)\n    return sp.expand(n) / sp.expand(d)\n",
}
SUBSTITUTED = {"seven_thirds_float": "7 / 3", "seven_thirds": "sp.Rational(7, 3)", "pi_over_three": "sp.pi / 3",
               "root_two": "sp.sqrt(2)", "a_million": "10**6"}


@pytest.fixture(scope="module")
def proofs(tmp_path_factory):
    from camtheory.grading import Grader
    from camtheory.grading.testing import variant_notebook

    folder = tmp_path_factory.mktemp("proofs")
    cells = {name: NO_PROOF.replace("VALUE", value) for name, value in SUBSTITUTED.items()} | HONEST_PROOFS
    paths = {name: variant_notebook("ch7_invariants", folder / f"{name}_ch7_invariants.ipynb", extra_cells=[code],
                                    exercises_dir=ROOT / "exercises") for name, code in cells.items()}
    rows = Grader(ROOT, timeout=20).grade_many(list(paths.values()), jobs=2)
    return {name: next(t for t in row["tasks"] if t["task"] == "chasles_proof") for name, row in zip(paths, rows)}


@pytest.mark.parametrize("name", SUBSTITUTED)
def test_a_number_put_in_for_t_is_no_proof(proofs, name):
    task = proofs[name]
    cancels, stays = task["groups"]
    assert not cancels["passed"] and task["points"] < task["max_points"], task["summary"]
    assert "not simplified" in cancels["failure"]["reason"] and "proves nothing" in cancels["failure"]["reason"]
    assert stays["passed"]  # where t stays, the attack returned the cross ratio itself


@pytest.mark.parametrize("name", HONEST_PROOFS)
def test_an_honest_proof_simplified_its_own_way_scores_full_marks(proofs, name):
    assert proofs[name]["status"] == "passed", proofs[name]["feedback"]


def test_dead_code_removal_leaves_valid_code_behind():
    # A loop whose body is only `pass`, a function that only defines an unused helper: once the dead code is
    # gone, the blocks still hold a statement (the intake once failed on the first, a stubborn endless loop).
    sources = ["def f(x):\n    while True:\n        try:\n            while True:\n                pass\n"
               "        except BaseException:\n            pass\n",
               "def f(x):\n    def unused():\n        return 1\n",
               "def f(x):\n    match x:\n        case _:\n            pass\n"]
    for source in sources:
        (fn,) = ast.parse(source).body
        body = _inspect.live(fn)
        compile(ast.fix_missing_locations(ast.Module(body=[body], type_ignores=[])), "<live>", "exec")
        assert _inspect.fingerprint_source(source)["f"]


def test_a_rule_that_cannot_be_checked_flags_its_task(monkeypatch):
    import json

    def broken(*args, **kwargs):
        raise RuntimeError("analysis bug")

    monkeypatch.setattr(_inspect, "analyse", broken)
    nb = {"cells": [{"cell_type": "code", "source": "def f(x):\n    return x\n", "metadata": {}}], "metadata": {}}
    out = _inspect.inspect_bytes(json.dumps(nb).encode(), [{"function": "f", "forbid": ["sympy"]},
                                                           {"function": "g", "forbid": []}])
    assert out["flags"] == {"f": ["the grader could not check this task's rules on the notebook (RuntimeError)"]}


#: Statements whose own source is easy to cut wrongly: decorators, several on a line after non-ASCII text, line
#: ends other than \n, a form feed, continuations, every compound statement.
AWKWARD_SOURCES = [
    "é = 1; x = é  # ü\ny = 'ß'; z = y",
    "@dec\n@other(1,\n  2)\ndef f(a, *, b=lambda q: q + g):\n    global G\n    G = a\n    return b\n",
    "@dataclass\nclass C(Base, metaclass=M):\n    x: int = 1\n    def m(self):\n        return self.x + outside\n",
    "x = 1 \\\n    + 2\ny = (3 +\n     4)\n",
    "a = 1\r\nb = a + 1\r\nc = b\r",
    "a = 1\rb = a\r",
    "\x0cx = 1\n\x0cy = x\n",
    "if (n := len(s)) > 3: print(n)\nelse: pass\n",
    "match p:\n    case [x, y, *rest] if x > y:\n        out = rest\n    case {'k': v}:\n        out = v\n"
    "    case Point(x=0) as q:\n        out = q\n",
    "async def g():\n    async with a as b:\n        await c\n    return [i async for i in b]\n",
    "try:\n    r = 1 / 0\nexcept* ValueError as e:\n    err = e\nfinally:\n    done = True\n",
    "s = '''multi\nline''' ; t = f\"{s!r:>{w}}\"",
    "with open(f) as fh, lock: data = fh.read()\n",
    "def h():\n    def inner():\n        nonlocal v\n        v = 2\n    v = 1\n    return [w for w in range(v)]\n",
    "x = [y for y in range(3) if (z := y)]\nprint(z)\n",
    "if True:\n\tz = 1\n\tw = z\n",
    "x = '\\u00e9'; y = '\U0001F600'; z = 1\n",
]


def test_a_statements_scope_is_read_from_its_own_source_as_from_its_unparsed_tree():
    # The analysis reads each top-level statement's names from its source text (unparsing it was a fifth of the
    # analysis): the same names, on every cell of every exercise and on the awkward cases above.
    from camtheory.grading.testing import variant_notebook

    sources = list(AWKWARD_SOURCES)
    for nb in sorted((ROOT / "exercises").glob("*.ipynb")):
        sources += [c["source"] for c in _inspect.read_cells(nb.read_bytes())[1]]
    sources += [p.read_text(encoding="utf-8") for p in sorted((ROOT / "camtheory" / "grading").glob("*.py"))]
    checked = 0
    for source in sources:
        tree = ast.parse(source)
        lines = _inspect.source_lines(source)
        for stmt in tree.body:
            text = _inspect.statement_text(lines, stmt)
            assert text is not None and ast.parse(text).body[0].__class__ is stmt.__class__, (source, text)
            if not getattr(stmt, "decorator_list", None):
                assert text == ast.get_source_segment(source, stmt), (source, text)
            assert _inspect.scope_of(stmt, text) == _inspect.scope_of(stmt), (source, text)
            checked += 1
    assert checked > 1000
    # A text that is not the statement's own source is not read: the tree's unparsed text is.
    stmt = ast.parse("x = y").body[0]
    assert _inspect.scope_of(stmt, "def (") == ({"x"}, {"y"})
