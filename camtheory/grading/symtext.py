"""Symbolic answers as data: parse sympy's ``srepr`` text without evaluating it, and evaluate it numerically.

A symbolic task's answer leaves the sandboxed child as the text of
``sympy.srepr(answer)``. Everything that decides the grade happens here, in
the grading process, on that text alone:

* :func:`parse` reads it with :func:`ast.parse` (which never runs code) and
  accepts only a fixed grammar: calls of whitelisted sympy constructors
  (``Add``, ``Mul``, ``Pow``, ``Symbol``, ``Integer``, ``Rational``, ``Float``,
  a few functions, matrices) with literal arguments. Anything else is refused.
* :class:`SympyAnswer` knows the answer's free symbols (so "t must cancel"
  is decided on the student's expression, not on what the child claims) and
  evaluates it in complex floating point at given symbol values.

No sympy is needed here, and no input can make the grading process run
code, allocate without bound (size and node limits) or loop (evaluation is
one pass over a tree).
"""

import ast
import cmath
import math

import numpy as np

from camtheory.grading._inspect import parse_python

#: Longest answer text accepted, in characters.
MAX_TEXT = 1_000_000
#: Most nodes an answer may have.
MAX_NODES = 200_000

_FUNCTIONS = {
    "sin": cmath.sin, "cos": cmath.cos, "tan": cmath.tan, "asin": cmath.asin, "acos": cmath.acos,
    "atan": cmath.atan, "sinh": cmath.sinh, "cosh": cmath.cosh, "tanh": cmath.tanh, "exp": cmath.exp,
    "log": cmath.log, "sqrt": cmath.sqrt, "Abs": lambda z: complex(abs(z)),
    "sec": lambda z: 1 / cmath.cos(z), "csc": lambda z: 1 / cmath.sin(z), "cot": lambda z: 1 / cmath.tan(z),
}
_CONSTANTS = {"pi": math.pi, "E": math.e, "I": 1j, "Half": 0.5, "One": 1.0, "Zero": 0.0, "NegativeOne": -1.0,
              "oo": math.inf, "nan": math.nan, "zoo": complex(math.inf, math.inf)}
_MATRICES = ("ImmutableDenseMatrix", "MutableDenseMatrix", "Matrix", "ImmutableMatrix")
_SYMBOL_ASSUMPTIONS = {"real", "positive", "negative", "nonnegative", "nonzero", "integer", "finite", "commutative",
                       "extended_real", "complex", "rational"}


class SymbolicTextError(ValueError):
    """The text is not an expression of the accepted grammar."""


class _Budget:
    def __init__(self):
        self.nodes = 0

    def take(self):
        self.nodes += 1
        if self.nodes > MAX_NODES:
            raise SymbolicTextError(f"the expression has more than {MAX_NODES} parts")


def _literal(node, kind):
    if not isinstance(node, ast.Constant) or not isinstance(node.value, kind) or isinstance(node.value, bool):
        raise SymbolicTextError(f"expected a {kind.__name__ if isinstance(kind, type) else 'literal'} here")
    return node.value


def _int(node):
    # srepr writes Integer(-3) as a unary minus on a literal.
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub):
        return -_int(node.operand)
    return _literal(node, int)


def _convert(node, budget):
    """AST node -> tree: ("num", complex) | ("sym", name) | (op, [children]) | ("matrix", rows)."""
    budget.take()
    if isinstance(node, ast.Name):
        if node.id in _CONSTANTS:
            return ("num", complex(_CONSTANTS[node.id]))
        raise SymbolicTextError(f"unknown name {node.id[:40]!r}")
    if not isinstance(node, ast.Call) or not isinstance(node.func, ast.Name):
        raise SymbolicTextError("expected a sympy constructor call")
    name = node.func.id
    args = node.args
    if name == "Symbol" or name == "Dummy":
        if len(args) != 1:
            raise SymbolicTextError("Symbol takes one name")
        for kw in node.keywords:
            if kw.arg not in _SYMBOL_ASSUMPTIONS:
                raise SymbolicTextError(f"unknown Symbol assumption {str(kw.arg)[:40]!r}")
            if not (isinstance(kw.value, ast.Constant) and isinstance(kw.value.value, bool)):
                raise SymbolicTextError("a Symbol assumption must be True or False")
        sym = _literal(args[0], str)
        if not sym or len(sym) > 100:
            raise SymbolicTextError("a symbol name must have 1 to 100 characters")
        return ("sym", sym)
    if node.keywords and name != "Float":
        raise SymbolicTextError(f"{name} takes no keyword arguments")
    if name == "Integer":
        if len(args) != 1:
            raise SymbolicTextError("Integer takes one number")
        return ("num", complex(float(_int(args[0]))))
    if name == "Rational":
        if len(args) != 2:
            raise SymbolicTextError("Rational takes two integers")
        p, q = _int(args[0]), _int(args[1])
        if q == 0:
            raise SymbolicTextError("Rational with denominator 0")
        return ("num", complex(p / q))
    if name == "Float":
        if not args or len(args) > 2:
            raise SymbolicTextError("Float takes a number")
        value = args[0]
        raw = _literal(value, str) if isinstance(value, ast.Constant) and isinstance(value.value, str) else None
        try:
            number = float(raw) if raw is not None else float(_literal(value, (int, float)))
        except (ValueError, OverflowError) as exc:
            raise SymbolicTextError("Float takes a decimal number") from exc
        return ("num", complex(number))
    if name in _MATRICES:
        if len(args) != 1 or not isinstance(args[0], ast.List):
            raise SymbolicTextError(f"{name} takes a list of rows")
        rows = []
        for row in args[0].elts:
            if not isinstance(row, ast.List):
                raise SymbolicTextError("a matrix row must be a list")
            rows.append([_convert(e, budget) for e in row.elts])
        widths = {len(r) for r in rows}
        if len(widths) > 1:
            raise SymbolicTextError("matrix rows of different lengths")
        return ("matrix", rows)
    if name in ("Add", "Mul"):
        if not args:
            raise SymbolicTextError(f"{name} needs arguments")
        return (name, [_convert(a, budget) for a in args])
    if name == "Pow":
        if len(args) != 2:
            raise SymbolicTextError("Pow takes two arguments")
        return ("Pow", [_convert(args[0], budget), _convert(args[1], budget)])
    if name in _FUNCTIONS:
        if len(args) != 1:
            raise SymbolicTextError(f"{name} takes one argument")
        return (name, [_convert(args[0], budget)])
    if name == "atan2":
        if len(args) != 2:
            raise SymbolicTextError("atan2 takes two arguments")
        return ("atan2", [_convert(args[0], budget), _convert(args[1], budget)])
    raise SymbolicTextError(f"{name[:40]} is not accepted in an answer (unevaluated or unknown object)")


def parse(text):
    """Parse ``srepr`` text into a tree; raise SymbolicTextError if it is not in the accepted grammar."""
    if not isinstance(text, str):
        raise SymbolicTextError("the answer text must be a string")
    if len(text) > MAX_TEXT:
        raise SymbolicTextError(f"the expression text is longer than {MAX_TEXT} characters")
    try:
        tree = parse_python(text, mode="eval")
    except (SyntaxError, ValueError, RecursionError, MemoryError) as exc:
        raise SymbolicTextError(f"the expression text does not parse ({type(exc).__name__})") from None
    try:
        return _convert(tree.body, _Budget())
    except RecursionError:
        raise SymbolicTextError("the expression is nested too deeply") from None


def _free(tree, out):
    kind = tree[0]
    if kind == "sym":
        out.add(tree[1])
    elif kind == "matrix":
        for row in tree[1]:
            for e in row:
                _free(e, out)
    elif kind != "num":
        for child in tree[1]:
            _free(child, out)
    return out


def _size(tree):
    count, stack = 0, [tree]
    while stack:
        node = stack.pop()
        count += 1
        if node[0] == "matrix":
            stack.extend(e for row in node[1] for e in row)
        elif node[0] not in ("num", "sym"):
            stack.extend(node[1])
    return count


def _eval(tree, values):
    kind = tree[0]
    if kind == "num":
        return tree[1]
    if kind == "sym":
        if tree[1] not in values:
            raise KeyError(tree[1])
        return complex(values[tree[1]])
    if kind == "matrix":
        raise SymbolicTextError("a matrix inside an expression")
    children = [_eval(c, values) for c in tree[1]]
    if kind == "Add":
        return sum(children, 0j)
    if kind == "Mul":
        out = 1 + 0j
        for c in children:
            out *= c
        return out
    if kind == "Pow":
        base, exp = children
        if base == 0 and exp.real < 0:
            return complex(math.inf, 0)
        try:
            return base ** exp
        except (OverflowError, ZeroDivisionError):
            return complex(math.inf, 0)
    if kind == "atan2":
        y, x = children
        return complex(math.atan2(y.real, x.real))
    try:
        return _FUNCTIONS[kind](children[0])
    except (ValueError, OverflowError, ZeroDivisionError):
        return complex(math.nan, 0)


_PRECEDENCE = {"Add": 1, "Mul": 2, "Pow": 3}


def _show(tree, parent=0):
    kind = tree[0]
    if kind == "num":
        z = tree[1]
        text = f"{z.real:.6g}" if z.imag == 0 else f"({z.real:.6g}{z.imag:+.6g}*I)"
        return f"({text})" if z.real < 0 and parent >= 2 else text
    if kind == "sym":
        return tree[1]
    if kind == "matrix":
        return "Matrix([" + ", ".join("[" + ", ".join(_show(e) for e in row) + "]" for row in tree[1]) + "])"
    if kind in _PRECEDENCE:
        level = _PRECEDENCE[kind]
        sep = {"Add": " + ", "Mul": "*", "Pow": "**"}[kind]
        text = sep.join(_show(c, level) for c in tree[1])
        return f"({text})" if level <= parent else text
    return f"{kind}(" + ", ".join(_show(c) for c in tree[1]) + ")"


class SympyAnswer:
    """A student's sympy answer, parsed in the grading process.

    Attributes
    ----------
    free : set of str
        Names of the symbols the expression contains.
    size : int
        How many parts (numbers, symbols, operations) the expression has: how simplified it is.
    error : str or None
        Why the text could not be read (then the answer is wrong).
    """

    def __init__(self, text):
        self.text = text if isinstance(text, str) else ""
        self.error = None
        self.free = set()
        self.size = 0
        self._tree = None
        try:
            self._tree = parse(text)
            self.free = _free(self._tree, set())
            self.size = _size(self._tree)
        except SymbolicTextError as exc:
            self.error = f"the answer could not be read as a sympy expression: {exc}"

    def evaluate(self, values):
        """Numeric value at ``values`` (symbol name -> number): a complex, or an array for a matrix.

        Values whose imaginary parts are within rounding of zero come back real.

        Raises
        ------
        ValueError
            If a symbol has no value, or the answer could not be read.
        """
        if self._tree is None:
            raise ValueError(self.error)
        try:
            if self._tree[0] == "matrix":
                rows = self._tree[1]
                arr = np.array([[_eval(e, values) for e in row] for row in rows], dtype=complex)
                arr = arr.reshape(len(rows), len(rows[0]) if rows else 0)
            else:
                arr = np.asarray(_eval(self._tree, values), dtype=complex)
        except KeyError as exc:
            raise ValueError(f"it depends on {exc.args[0]}, which has no value here") from None
        with np.errstate(invalid="ignore"):
            small = np.all(np.abs(arr.imag) <= 1e-9 * np.maximum(1.0, np.abs(arr.real)))
        if small:
            arr = arr.real
        return arr[()] if arr.ndim == 0 else arr

    def __repr__(self):
        if self._tree is None:
            return "<unreadable sympy answer>"
        text = _show(self._tree)
        return text if len(text) <= 300 else text[:297] + "..."
