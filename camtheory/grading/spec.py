"""Vocabulary of the hidden tests: cases, check groups, misconceptions, tasks, exercises.

A hidden-test module (``tests/grading/tasks_<exercise>.py``) defines

``EXERCISE``
    The exercise name, e.g. ``"ch6_rotations"``.
``TITLE``
    A human title.
``PACKAGES`` (optional)
    The third-party packages a submission may import, default ``("numpy",)``.
    The grading sandbox lets the child read exactly these (and the standard
    library); ``("numpy", "sympy")`` for the symbolic exercises.
``TASKS``
    A list of :class:`Task`.

A task is graded by named :class:`Group` s of checks, each with its points:
"random poses" (1 point), "zbar <= 0 raises ValueError" (1 point). A group
scores its points when every one of its cases passes, so a task earns partial
credit group by group. Random cases come from a generator seeded by the
course seed, the student and the notebook's bytes, so the same notebook
always gets the same cases and another one others; edge cases are fixed and
always run.

Feedback is built from two more things a task may carry:

* each group's *ladder* (``Group.simple``): a few simple inputs (identity
  rotation, quarter turns, integer points, f = 1), simplest first. They are
  never scored, and run (in the same child, after the scored cases) only when
  a scored case of the task fails; then the simplest ladder case that still
  fails is shown, so the student can redo it by hand.
* the task's catalogue of :class:`Misconception` s, each a *mutant* of the
  reference (R transposed, Euler factors reversed, degrees for radians ...).
  When the student's outputs agree with a mutant on every failing case, the
  feedback names the misconception and points to the book's section on it.

The expected answer of a case is whatever the reference returns, or the
ValueError it raises, computed in the grading process. Only the inputs are
ever sent to the process that runs the submission.
"""

import importlib.util
import inspect
import re
import sys
import textwrap
import threading
import warnings
import zlib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Iterable, Mapping, Optional

import numpy as np

#: Default tolerances of :func:`close`: results are compared in float64.
RTOL = 1e-7
ATOL = 1e-9
#: Third-party packages a submission may import unless its exercise says otherwise.
DEFAULT_PACKAGES = ("numpy",)
#: Packages an exercise may grant (each brings what it needs: sympy needs mpmath).
KNOWN_PACKAGES = ("numpy", "sympy")


@dataclass(frozen=True)
class Case:
    """One call of a student's function.

    Parameters
    ----------
    args, kwargs
        The student's function is called as ``fn(*args, **kwargs)``. Values
        must be numbers, numpy arrays, strings, None, sympy objects
        (:class:`SympyInput`), or tuples, lists and dicts of those.
    note
        Short description shown in the feedback, e.g. ``"gimbal lock"``.
    evaluate
        For symbolic tasks: symbol name -> number. The sympy result is
        evaluated at these values in the grading process and the number compared.
    ref_args, ref_kwargs
        Arguments of the reference when they differ from the student's.
    tags
        Free labels a comparator may read (e.g. ``("t cancels",)``).
    """

    args: tuple = ()
    kwargs: Mapping[str, Any] = field(default_factory=dict)
    note: str = ""
    evaluate: Optional[Mapping[str, float]] = None
    ref_args: Optional[tuple] = None
    ref_kwargs: Optional[Mapping[str, Any]] = None
    tags: tuple = ()

    def reference_call(self):
        args = self.args if self.ref_args is None else self.ref_args
        kwargs = self.kwargs if self.ref_kwargs is None else self.ref_kwargs
        return tuple(args), dict(kwargs)


@dataclass(frozen=True)
class SympyInput:
    """A sympy expression or matrix passed to a student's function, given as sympy source text.

    The child (which may import sympy) builds it with ``sympy.sympify``; the
    grading process never evaluates the text.
    """

    text: str


@dataclass(frozen=True)
class Expected:
    """What the reference (or a mutant) did for one case: returned `value`, or raised `error`, and whether it warned."""

    value: Any = None
    error: Optional[str] = None
    warned: bool = False


@dataclass(frozen=True)
class Group:
    """A named group of checks of one task, worth `points` when all its cases pass.

    Parameters
    ----------
    name
        Shown to the student, e.g. ``"off-axis centroid"`` or ``"bad input raises ValueError"``.
    points
        Points of the group (a task's points are the sum over its groups).
    cases
        ``cases(rng)`` yields the group's :class:`Case` objects; `rng` is the
        group's generator for one submission (see :func:`group_rng`), so the
        cases are the same in every run for the same notebook and course seed.
    simple
        ``simple()`` yields the group's ladder: simple inputs, simplest first,
        never scored; the simplest one that fails is shown when the group fails.
    """

    name: str
    points: float
    cases: Callable[[np.random.Generator], Iterable[Case]]
    simple: Optional[Callable[[], Iterable[Case]]] = None


#: Folder of the chapter pages in a built book (jupyter-book keeps the sources' folder, book/).
BOOK_PAGES = "book"


def book_pages(book_url):
    """Address of the folder of the chapter pages of a book built at `book_url` (a URL or a relative path)."""
    return f"{book_url.rstrip('/')}/{BOOK_PAGES}"


@dataclass(frozen=True)
class Section:
    """A section of the book: the page (file stem under ``book/``), its label and its title."""

    page: str
    label: str
    title: str

    def url(self, book_url):
        """Link to the section in a built book served at `book_url` (its root), or None without one."""
        if not book_url:
            return None
        return f"{book_pages(book_url)}/{self.page}.html#{self.label}"

    def text(self):
        chapter = self.page.split("_")[0].lstrip("0")
        where = f"chapter {chapter}" if chapter.isdigit() else self.page
        return f"{where}, section “{self.title}”"


@dataclass(frozen=True)
class Misconception:
    """A common mistake, written as a mutant of the reference.

    Parameters
    ----------
    name
        Short name, e.g. ``"R transposed"``.
    explain
        One sentence for the student, e.g. "Your matrix is what you get with
        R^T in place of R: ...".
    section
        Where the book explains the point.
    make
        ``make(reference)`` returns the mutant: a function with the
        reference's signature that makes the mistake. `make` must be a
        top-level function of its module that uses only numpy (``np``) and
        its argument, so that its source, applied to the student's own
        function, also plants the mistake in a notebook (see :meth:`plant_source`).
    plant
        Notebook code that plants the mistake, when the default (the source
        of `make` applied to the task's function) does not fit, e.g. for a
        sympy task whose reference is numeric.
    """

    name: str
    explain: str
    section: Section
    make: Callable[[Callable], Callable]
    plant: Optional[str] = None

    def mutant(self, reference):
        return self.make(reference)

    def plant_source(self, function):
        """Code cell that turns a correct ``function`` of a notebook into this mutant."""
        if self.plant is not None:
            return textwrap.dedent(self.plant).strip() + "\n"
        source = textwrap.dedent(inspect.getsource(self.make))
        return f"{source}\n{function} = {self.make.__name__}({function})\n"


@dataclass(frozen=True)
class Task:
    """A graded function of an exercise.

    Parameters
    ----------
    function
        Name of the function the student defines in the notebook.
    reference
        Callable computing the expected answer from the case's arguments.
    groups
        The task's :class:`Group` s; the task's points are their sum.
    compare
        ``compare(expected_value, got, case)`` returns None when `got` is
        right, else a short reason. Defaults to :func:`close`.
    warns
        If True, the student's function must issue a warning (any
        ``Warning``) on every case where the reference warns.
    symbolic
        If True the function returns a sympy object, sent back as text and
        evaluated at ``case.evaluate`` by the grading process.
    misconceptions
        The catalogue of common mistakes of this task.
    examples
        ``examples()`` yields the public checks: the cases of the notebook's
        example cells, released to students with their expected values.
    forbid
        Names the task's code may not use (checked statically over the
        function and every function of the notebook it calls), e.g.
        ``("sympy",)`` for a numeric task of a sympy exercise.
    """

    function: str
    reference: Callable
    groups: tuple
    compare: Optional[Callable] = None
    warns: bool = False
    symbolic: bool = False
    misconceptions: tuple = ()
    examples: Optional[Callable[[], Iterable[Case]]] = None
    forbid: tuple = ()

    def __post_init__(self):
        object.__setattr__(self, "groups", tuple(self.groups))
        object.__setattr__(self, "misconceptions", tuple(self.misconceptions))
        object.__setattr__(self, "forbid", tuple(self.forbid))
        if not self.groups:
            raise ValueError(f"task {self.function}: groups must hold at least one Group, got none")
        names = [g.name for g in self.groups]
        if len(set(names)) != len(names):
            raise ValueError(f"task {self.function}: group names must be unique, got {names}")
        for g in self.groups:
            if not g.points > 0:
                raise ValueError(f"task {self.function}, group {g.name!r}: points must be positive, got {g.points}")
        mnames = [m.name for m in self.misconceptions]
        if len(set(mnames)) != len(mnames):
            raise ValueError(f"task {self.function}: misconception names must be unique, got {mnames}")

    @property
    def points(self):
        return sum(g.points for g in self.groups)

    def comparator(self):
        return self.compare if self.compare is not None else close()

    def group(self, name):
        for g in self.groups:
            if g.name == name:
                return g
        raise KeyError(name)


@dataclass(frozen=True)
class Exercise:
    """The hidden tests of one notebook."""

    name: str
    title: str
    tasks: tuple
    path: Path
    packages: tuple = DEFAULT_PACKAGES

    @property
    def max_score(self):
        return sum(t.points for t in self.tasks)

    def task(self, function):
        for t in self.tasks:
            if t.function == function:
                return t
        raise KeyError(function)


# ---------------------------------------------------------------------------------------------
# Expected answers
# ---------------------------------------------------------------------------------------------


#: One reference (or mutant) call at a time records its warnings.
_WARNINGS = threading.Lock()


def expected_for(fn, case, *, reference=True):
    """Run `fn` (a reference or a mutant) on `case` and record its answer, its ValueError, or its warning.

    With ``reference=True`` any exception other than ValueError is a bug in the
    hidden tests and propagates; a mutant's other exceptions are recorded as
    errors (a mutant need not handle every input).
    """
    args, kwargs = case.reference_call()
    # catch_warnings swaps the process's warning filters: two threads of `--jobs 2` preparing cases at once
    # would lose each other's warnings (a wrong `warned`, and the reference's warning on the terminal).
    with _WARNINGS, warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            value = fn(*args, **kwargs)
        except ValueError as exc:
            return Expected(error=f"ValueError: {exc}", warned=bool(caught))
        except Exception as exc:
            if reference:
                raise
            return Expected(error=f"{type(exc).__name__}: {exc}", warned=bool(caught))
    return Expected(value=value, warned=any(issubclass(w.category, Warning) for w in caught))


def group_rng(seed, exercise, function, group, submission=b""):
    """Independent, reproducible generator for one group of one task: fixed by the course seed and `submission`.

    `submission` (bytes, see :func:`camtheory.grading.grader.submission_key`)
    names whose cases these are; empty, the generator is the course's own.
    """
    key = zlib.crc32(f"{exercise}/{function}/{group}".encode())
    words = [int.from_bytes(submission[i:i + 4], "little") for i in range(0, len(submission), 4)]
    return np.random.default_rng([int(seed) & 0xFFFFFFFF, (int(seed) >> 32) & 0xFFFFFFFF, key, *words])


# ---------------------------------------------------------------------------------------------
# Comparisons. Each returns None when `got` matches `expected`, else a short reason.
# ---------------------------------------------------------------------------------------------

#: Below this fraction of the largest magnitude beside it, a number is rounding noise and shown as 0
#: (cos(pi/2) = 6.1e-17 in a rotation matrix).
NOISE = 1e-12
#: A number alone is rounding noise below this magnitude (a few float64 epsilons).
SCALAR_NOISE = 1e-15
#: Significant digits of the numbers a comparison's reason quotes.
REASON_DIGITS = 6


def denoised(arr):
    """`arr` (float or complex) as a person reads it: rounding noise set to 0, -0 written as 0.

    Noise is an entry below ``NOISE`` times the largest finite magnitude of the
    array, or, for a number alone, below ``SCALAR_NOISE``.
    """
    arr = np.array(arr, dtype=complex if np.iscomplexobj(arr) else float)
    finite = np.isfinite(arr)
    scale = float(np.max(np.abs(arr[finite]))) if finite.any() else 0.0
    limit = SCALAR_NOISE if arr.size == 1 else NOISE * scale
    arr[finite & (np.abs(arr) < limit)] = 0
    return arr + 0.0  # -0.0 + 0.0 is 0.0


def number_text(x, digits):
    """`x` to `digits` significant digits, ``0`` for either zero."""
    text = f"{x:.{digits}g}"
    return "0" if text in ("-0", "0", "-0j", "0j") else text


def _numeric(got):
    """Return `got` as a numeric ndarray, or None if it is not numbers."""
    if isinstance(got, bool):
        return None
    if isinstance(got, (int, float, complex, np.ndarray, np.generic)):
        arr = np.asarray(got)
    elif isinstance(got, (list, tuple)):
        try:
            arr = np.asarray(got, dtype=float)
        except (TypeError, ValueError):
            return None
    else:
        return None
    return arr if arr.dtype.kind in "iufcb" else None


def describe(got):
    """A few words on what `got` is (for feedback)."""
    if isinstance(got, np.ndarray):
        return f"an array of shape {got.shape}"
    if isinstance(got, (tuple, list)):
        return f"a {type(got).__name__} of length {len(got)}"
    if got is None:
        return "None"
    return f"a {type(got).__name__}"


def compare_values(expected, got, rtol=RTOL, atol=ATOL, where="the result"):
    """Compare nested tuples of numbers and arrays elementwise with ``np.isclose``.

    Shapes must match exactly; a scalar is shape ``()``; NaN matches NaN.
    """
    if isinstance(expected, (tuple, list)) and not _is_number_list(expected):
        if not isinstance(got, (tuple, list)) or len(got) != len(expected):
            return f"{where} should be a tuple of {len(expected)} values, got {describe(got)}"
        for i, (e, g) in enumerate(zip(expected, got)):
            reason = compare_values(e, g, rtol, atol, where=f"item {i} of {where}")
            if reason:
                return reason
        return None
    if isinstance(expected, (bool, np.bool_)):
        if not isinstance(got, (bool, np.bool_)):
            return f"{where} should be True or False, got {describe(got)}"
        return None if bool(got) == bool(expected) else f"{where} is {bool(got)}, expected {bool(expected)}"
    exp = np.asarray(expected)
    arr = _numeric(got)
    if arr is None:
        return f"{where} should be numeric with shape {exp.shape}, got {describe(got)}"
    if arr.shape != exp.shape:
        return f"{where} has shape {arr.shape}, expected shape {exp.shape}"
    if exp.dtype.kind == "b":
        wrong = int(np.count_nonzero(arr.astype(bool) != exp))
        return f"{where}: {wrong} of {exp.size} entries differ" if wrong else None
    with np.errstate(all="ignore"):
        ok = np.isclose(arr, exp, rtol=rtol, atol=atol, equal_nan=True)
    if np.all(ok):
        return None
    first = tuple(int(i) for i in np.argwhere(~ok)[0])
    # Each number as a person reads it beside the rest of its array (no 5.8e-17 for a zero).
    e, g = denoised(exp)[first], denoised(arr)[first] if arr.dtype.kind in "fciub" else arr[first]
    at = f" at index {first}" if first else ""
    return (f"{where}: {int(np.count_nonzero(~ok))} of {exp.size} entries differ; first{at}: "
            f"expected {number_text(e, REASON_DIGITS)}, got {number_text(g, REASON_DIGITS)} "
            f"(tolerance rtol={rtol:g}, atol={atol:g})")


def _is_number_list(x):
    return all(isinstance(v, (int, float, np.number)) and not isinstance(v, bool) for v in x) and len(x) > 0


def close(rtol=RTOL, atol=ATOL):
    """Comparator: same structure and shapes, values equal to within ``atol + rtol |expected|``."""

    def compare(expected, got, case):
        return compare_values(expected, got, rtol, atol)

    compare.tolerance = (rtol, atol)
    return compare


def symbolic(rtol=RTOL, atol=ATOL, must_contain=(), must_not_contain=(), max_parts=None):
    """Comparator for a sympy result: its value at ``case.evaluate`` must match the reference.

    The student's expression arrives as text, is parsed by
    :mod:`camtheory.grading.symtext` in the grading process (never evaluated
    as code) and evaluated there. `must_not_contain` lists symbol names the
    result may not depend on (they must cancel); `must_contain` lists names it
    must still contain. Either may be a callable ``case -> names``. With
    `max_parts`, the result must be simplified: at most that many parts
    (numbers, symbols and operations; :attr:`~camtheory.grading.symtext.SympyAnswer.size`).
    """

    def names(spec, case):
        return tuple(spec(case)) if callable(spec) else tuple(spec)

    def compare(expected, got, case):
        from camtheory.grading.symtext import SympyAnswer

        if not isinstance(got, SympyAnswer):
            return f"the result should be a sympy expression or matrix, got {describe(got)}"
        if got.error:
            return got.error
        left = sorted(set(names(must_not_contain, case)) & got.free)
        if left:
            return f"the result still contains {', '.join(left)}: it should cancel"
        missing = sorted(set(names(must_contain, case)) - got.free)
        if missing:
            return f"the result no longer contains {', '.join(missing)}: it should depend on it here"
        if max_parts is not None and got.size > max_parts:
            return (f"the result is not simplified: it has {got.size} parts, where the simplified answer has at "
                    f"most {max_parts}")
        try:
            value = got.evaluate(dict(case.evaluate or {}))
        except ValueError as exc:
            return f"could not evaluate the expression numerically ({exc})"
        return compare_values(expected, value, rtol, atol, where="its value")

    compare.tolerance = (rtol, atol)
    return compare


# ---------------------------------------------------------------------------------------------
# Loading the hidden tests
# ---------------------------------------------------------------------------------------------


#: The package the hidden-test modules are loaded into: the hidden-tests folder, so that a module there imports
#: the course's own helpers (``from .cases import random_rotation``).
HIDDEN_PACKAGE = "camtheory_hidden_tests"


def _hidden_package(hidden_dir):
    """Make :data:`HIDDEN_PACKAGE` the package of `hidden_dir`, forgetting modules of another folder."""
    import types

    for name in [n for n in sys.modules if n.startswith(HIDDEN_PACKAGE + ".")]:
        file = getattr(sys.modules[name], "__file__", None)
        if file is None or Path(file).resolve().parent != hidden_dir:
            del sys.modules[name]
    package = types.ModuleType(HIDDEN_PACKAGE)
    package.__path__ = [str(hidden_dir)]
    sys.modules[HIDDEN_PACKAGE] = package


#: A hidden-test module's PACKAGES, written on one line as a literal (what :func:`declared_grants` reads).
_PACKAGES_LINE = re.compile(r"^PACKAGES\s*=\s*(.+?)\s*(?:#.*)?$", re.MULTILINE)


def declared_grants(hidden_dir):
    """The import grants that the ``tasks_*.py`` modules of `hidden_dir` declare, read from their text.

    Before the modules load (they import sympy, and load for a good part of a
    second), the grader starts the fork server of every grant they declare,
    so that it imports while they load. A guess only: a module whose
    ``PACKAGES`` is not a one-line literal counts as the default grant, and
    what the loaded modules define decides (:func:`load_exercises`).

    Returns
    -------
    set of tuple of str
        Each grant sorted, numpy in every one.
    """
    import ast

    if hidden_dir is None:  # no hidden tests (a student release): nothing to guess from
        return {DEFAULT_PACKAGES}
    grants = set()
    for path in sorted(Path(hidden_dir).glob("tasks_*.py")):
        try:
            found = _PACKAGES_LINE.search(path.read_text(encoding="utf-8"))
            packages = ast.literal_eval(found.group(1)) if found else DEFAULT_PACKAGES
            grant = tuple(sorted(set(packages) | {"numpy"}))
        except (OSError, UnicodeDecodeError, ValueError, TypeError, SyntaxError, MemoryError, RecursionError):
            grant = DEFAULT_PACKAGES
        if set(grant) <= set(KNOWN_PACKAGES):
            grants.add(grant)
    return grants


def load_exercises(hidden_dir):
    """Load every ``tasks_*.py`` module of `hidden_dir` and return ``{name: Exercise}``.

    The modules are loaded as the package :data:`HIDDEN_PACKAGE`, so they can
    share the course's helpers by relative imports (the random inputs of this
    course are in ``tests/grading/cases.py``).

    Raises
    ------
    ValueError
        If the directory holds no hidden tests, or a module lacks EXERCISE,
        TITLE or TASKS, or two modules claim the same exercise.
    """
    hidden_dir = Path(hidden_dir).resolve()
    files = sorted(hidden_dir.glob("tasks_*.py"))
    if not files:
        raise ValueError(f"hidden_dir must hold tasks_*.py hidden-test modules, got none in {hidden_dir}")
    _hidden_package(hidden_dir)
    out = {}
    for path in files:
        module_name = f"{HIDDEN_PACKAGE}.{path.stem}"
        spec = importlib.util.spec_from_file_location(module_name, path)
        module = importlib.util.module_from_spec(spec)
        # Registered so that inspect.getsource finds the mutants' source.
        sys.modules[module_name] = module
        spec.loader.exec_module(module)
        for attr in ("EXERCISE", "TITLE", "TASKS"):
            if not hasattr(module, attr):
                raise ValueError(f"{path} must define {attr}")
        name = module.EXERCISE
        if name in out:
            raise ValueError(f"exercise {name!r} is defined twice: {out[name].path} and {path}")
        tasks = tuple(module.TASKS)
        functions = [t.function for t in tasks]
        if len(set(functions)) != len(functions):
            raise ValueError(f"{path}: task functions must be unique, got {functions}")
        packages = tuple(getattr(module, "PACKAGES", DEFAULT_PACKAGES))
        unknown = sorted(set(packages) - set(KNOWN_PACKAGES))
        if unknown or "numpy" not in packages:
            raise ValueError(f"{path}: PACKAGES must include numpy and name only {KNOWN_PACKAGES}, got {packages}")
        out[name] = Exercise(name=name, title=module.TITLE, tasks=tasks, path=path, packages=packages)
    return out
