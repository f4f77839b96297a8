"""The report row: one submission's grade, in one schema for the JSON report, the CSV, the gradebook and feedback.

A :class:`Row` holds everything the grader found about one submission: its
score, status and reason, and per task (:class:`TaskResult`) and check group
(:class:`GroupResult`) the points, the failing case (:class:`Detail`), the
simplest failing case and the misconception it points to (:class:`Found`).
The grading pipeline makes rows, the reports write them
(:meth:`Row.to_dict` gives the JSON object of the report), and ``--resume``
and ``--task`` read them back (:meth:`Row.from_dict`, which checks every
field's type and refuses anything else: a damaged or forged report row is
refused, never trusted).

Every field also reads and writes by its JSON key (``row["score"]``), as the
report's readers always have; a key that is not a field is an error, so no
module can add a key the schema does not declare.

:func:`points` is the one rounding rule of the grader: points are rounded to
six decimals, whole numbers written as integers, and only finite numbers
are points.
"""

import math
import typing
from dataclasses import MISSING, dataclass, field, fields
from functools import cache
from typing import Optional

from camtheory.grading.sanitize import clean_text

#: Fields whose text keeps its newlines (printed output); everywhere else newlines are escaped.
MULTILINE = ("stdout_head", "stderr_head")
#: Longest text a row read back from a report may hold in one field, in characters.
MAX_TEXT = 1_000_000


def points(x):
    """`x` as points: rounded to 6 decimals, an int when whole; ValueError for NaN, infinity or non-numbers."""
    if isinstance(x, bool) or not isinstance(x, (int, float)):
        raise ValueError(f"points must be a number, got {type(x).__name__}")
    x = round(float(x), 6)
    if not math.isfinite(x):
        raise ValueError(f"points must be finite, got {x}")
    return int(x) if x == int(x) else x


class Record:
    """Base of the row's parts: typed fields, also readable and writable by their JSON key."""

    #: Fields left out of the JSON object while they are None (keys that only some rows have).
    OPTIONAL = ()

    @classmethod
    @cache
    def keys(cls):
        return tuple(f.name for f in fields(cls))

    def __getitem__(self, key):
        if key not in self.keys():
            raise KeyError(key)
        return getattr(self, key)

    def __setitem__(self, key, value):
        if key not in self.keys():
            raise KeyError(f"{type(self).__name__} has no field {key!r} (fields: {', '.join(self.keys())})")
        setattr(self, key, value)

    def get(self, key, default=None):
        value = getattr(self, key) if key in self.keys() else None
        return default if value is None else value

    def __contains__(self, key):
        return key in self.keys() and getattr(self, key) is not None

    def to_dict(self):
        """The JSON object of this record (nested records too); optional fields that are None are left out."""
        out = {}
        for key in self.keys():
            value = getattr(self, key)
            if value is None and key in self.OPTIONAL:
                continue
            out[key] = _plain(value)
        return out

    @classmethod
    def from_dict(cls, data):
        """The record of a JSON object, every field checked against its type.

        Raises
        ------
        ValueError
            Naming the field, what it must be and what it holds.
        """
        return _convert(cls, data, cls.__name__)

    def cleaned(self):
        """A copy with every text field made harmless (:func:`camtheory.grading.sanitize.clean_text`)."""
        return type(self)(**{key: _clean(getattr(self, key), key) for key in self.keys()})


def _plain(value):
    if isinstance(value, Record):
        return value.to_dict()
    if isinstance(value, list):
        return [_plain(v) for v in value]
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    return value


def _clean(value, key):
    if isinstance(value, str):
        return clean_text(value, keep_newlines=key in MULTILINE)
    if isinstance(value, Record):
        return value.cleaned()
    if isinstance(value, list):
        return [_clean(v, key) for v in value]
    if isinstance(value, dict):
        return {clean_text(k): _clean(v, k) for k, v in value.items()}
    return value


@cache
def _hints(cls):
    return typing.get_type_hints(cls)


def _convert(tp, value, where):
    """`value` (from JSON) as type `tp` of the schema; the recursion follows the types, not the data."""
    origin, args = typing.get_origin(tp), typing.get_args(tp)
    if origin is typing.Union:  # Optional[X]
        if value is None:
            return None
        return _convert(next(a for a in args if a is not type(None)), value, where)
    if isinstance(tp, type) and issubclass(tp, Record):
        if not isinstance(value, dict):
            raise ValueError(f"{where} must be an object, got {type(value).__name__}")
        hints = _hints(tp)
        kwargs = {}
        for f in fields(tp):
            if f.name in value:
                kwargs[f.name] = _convert(hints[f.name], value[f.name], f"{where}.{f.name}")
            elif f.default is MISSING and f.default_factory is MISSING:
                raise ValueError(f"{where} must have the field {f.name!r}, got only {sorted(value)[:20]}")
        return tp(**kwargs)
    if origin is list:
        if not isinstance(value, list):
            raise ValueError(f"{where} must be a list, got {type(value).__name__}")
        return [_convert(args[0], v, f"{where}[{i}]") for i, v in enumerate(value)]
    if origin is dict:
        if not isinstance(value, dict) or not all(isinstance(k, str) for k in value):
            raise ValueError(f"{where} must be an object with text keys, got {type(value).__name__}")
        return {k: _convert(args[1], v, f"{where}.{k}") for k, v in value.items()}
    if tp is float:  # a number: points, seconds
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise ValueError(f"{where} must be a finite number, got {value!r:.40}")
        return value
    if tp is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ValueError(f"{where} must be an integer, got {value!r:.40}")
        return value
    if tp is bool:
        if not isinstance(value, bool):
            raise ValueError(f"{where} must be true or false, got {value!r:.40}")
        return value
    if tp is str:
        if not isinstance(value, str) or len(value) > MAX_TEXT:
            raise ValueError(f"{where} must be text of at most {MAX_TEXT} characters, got {type(value).__name__}")
        return value
    if tp is typing.Any:  # the sandbox's description: flat text, numbers, booleans, lists of text
        if isinstance(value, (str, bool, int)) or (isinstance(value, list) and all(isinstance(v, str) for v in value)):
            return value
        raise ValueError(f"{where} must be text, a number, true/false or a list of text, got {type(value).__name__}")
    raise TypeError(f"no rule for {tp!r}")


# ---------------------------------------------------------------------------------------------
# The schema
# ---------------------------------------------------------------------------------------------


@dataclass
class Detail(Record):
    """One case as the feedback shows it: the call, what was expected, what came back and why it fails.

    ``hidden`` is True for a case of the hidden tests (drawn for this
    submission, or a fixed edge case or ladder input), False for one of the
    notebook's public examples: rendering decides what a student may see.
    A rule about a whole group has an empty ``call``.
    """

    call: str = ""
    note: str = ""
    expected: str = ""
    got: str = ""
    reason: str = ""
    stub: Optional[str] = None
    hidden: Optional[bool] = None

    OPTIONAL = ("stub", "hidden")


@dataclass
class Found(Record):
    """The misconception a failed group points to, and the book section that explains it."""

    name: str
    explain: str
    section: str
    url: Optional[str] = None


@dataclass
class GroupResult(Record):
    """One check group of a task: its points and, when it failed, why."""

    name: str
    max_points: float
    points: float = 0
    passed: bool = False
    cases_passed: int = 0
    cases_total: int = 0
    failure: Optional[Detail] = None
    simplest: Optional[Detail] = None
    misconception: Optional[Found] = None
    status: str = "not_run"


@dataclass
class TaskResult(Record):
    """One graded function: its points, status, summary, groups, the rules it breaks, and its feedback text."""

    task: str
    max_points: float
    points: float = 0
    status: str = "not_run"
    summary: str = ""
    groups: list[GroupResult] = field(default_factory=list)
    flags: list[str] = field(default_factory=list)
    flagged: bool = False
    cases_passed: int = 0
    cases_total: int = 0
    feedback: str = ""


@dataclass
class NotebookError(Record):
    """An error of one of the notebook's cells (counted as the grader counts cells, from 0)."""

    cell: int
    type: str
    message: str = ""
    where: str = ""


@dataclass
class Output(Record):
    """What the notebook printed: the byte counts and the first bytes of each stream."""

    stdout_bytes: int = 0
    stderr_bytes: int = 0
    stdout_head: str = ""
    stderr_head: str = ""


@dataclass
class Fingerprints(Record):
    """The code's fingerprints, for the similarity report (see :mod:`camtheory.grading.similarity`)."""

    code_hash: str = ""
    fingerprints: list[int] = field(default_factory=list)
    functions: dict[str, list[int]] = field(default_factory=dict)


@dataclass
class Row(Record):
    """One submission's row of the report.

    ``status`` is ``"graded"`` or ``"error"`` (with ``reason`` saying why);
    ``flags`` are what the student's feedback shows too (a notebook that
    names another exercise), ``review`` what only the instructor sees
    (similar submissions, code close to a solution).
    """

    submission: str
    student: Optional[str] = None
    exercise: Optional[str] = None
    claimed_exercise: Optional[str] = None
    score: float = 0
    max_score: float = 0
    status: str = "error"
    reason: str = ""
    tasks: list[TaskResult] = field(default_factory=list)
    notebook_errors: list[NotebookError] = field(default_factory=list)
    flags: list[str] = field(default_factory=list)
    review: list[str] = field(default_factory=list)
    seed: Optional[int] = None
    seconds: float = 0.0
    exercise_from: Optional[str] = None
    sandbox: Optional[dict[str, typing.Any]] = None
    restarts: Optional[int] = None
    output: Optional[Output] = None
    similarity: Optional[Fingerprints] = None
    mode: Optional[str] = None
    digest: Optional[str] = None
    regraded_tasks: Optional[list[str]] = None

    OPTIONAL = ("exercise_from", "sandbox", "restarts", "output", "similarity", "mode", "digest", "regraded_tasks")


def as_row(row):
    """`row` as a :class:`Row` (a row read back from a report is a plain dict)."""
    return row if isinstance(row, Row) else Row.from_dict(row)
