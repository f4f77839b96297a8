r"""The claims ledger of the source notes: every claim, where it is, its verdict and what decides it.

The notes are not shipped. :mod:`.notes_index` (written by ``scripts/index_notes.py`` from the notes) lists the
notes' claim-bearing units (headings, sentences that contain an equation or a claim word, displayed equations)
by location and SHA-256 digest, without their text. :mod:`.records` holds the records written for them, and
:data:`PINNED` the digest each location had when its records were written, so that a changed sentence of the
notes makes its records stale (tests/test_ledger.py fails) instead of silently wrong.

:func:`ledger` returns every record: the records of :mod:`.records` and, with verdict ``"erratum"``, one record
per erratum of :mod:`camtheory.symbolic.errata` (its id, its paraphrase of the notes as the claim, its proof as
the check). :func:`errata` returns the errata in the ledger's order, for the book's errata page;
:func:`ledger_markdown` renders the book's ledger page; :func:`run_check` runs a record's check.
"""

import ast
import importlib
from pathlib import Path

from ..errata import ERRATA
from .notes_index import ENTRIES, TOTAL_UNITS
from .pins import PINNED
from .records import ERRATUM_LOCATIONS, RECORDS, VERDICTS, Record

__all__ = [
    "Record", "VERDICTS", "CHAPTERS", "CHAPTER_PAGES", "ledger", "uncovered", "errata", "entries", "chapter_of", "verdict_counts", "resolve_check",
    "run_check", "ledger_markdown", "TOTAL_UNITS", "PINNED",
]

#: Book chapters, and the first heading of the notes that each one covers (the notes' order).
CHAPTERS = (
    (1, "The pinhole camera", "Camera Projection Models"),
    (4, "Approximations of perspective", "Weak Perspective Projection"),
    (2, "Frames and the projection process", "Perspective projection geometry"),
    (3, "Homogeneous coordinates and the projection matrix", "Homogeneous Coordinate System"),
    (4, "Approximations of perspective", "Weak Perspective Camera Model"),
    (5, "The affine camera and non-perspective cameras", "Affine Camera Model"),
    (6, "Rotations", "Rotation Matrix Representation: Euler angles"),
    (3, "Homogeneous coordinates and the projection matrix", "Interior Camera Parameters"),
    (7, "Perspective invariants", "Perspective Projection Invariants"),
    (0, "References", "References"),
)

#: The book page of each chapter number, for links.
CHAPTER_PAGES = {1: "01_pinhole", 2: "02_frames", 3: "03_projection_matrix", 4: "04_approximations",
                 5: "05_affine", 6: "06_rotations", 7: "07_invariants"}

_ERRATUM_BY_ID = {e.id: e for e in ERRATA}


def entries():
    """The index of the notes: a dict location -> (kind, sha256, claim words, has_equation), in the notes' order."""
    return {loc: (kind, sha, words, eq) for loc, kind, sha, words, eq in ENTRIES}


def _section_of(location):
    """The heading a location lies under (a heading is its own section; ``eq. N`` is found from the index order)."""
    order = [e[0] for e in ENTRIES]
    if location not in order:
        raise KeyError(f"location {location!r} is not in the notes' index")
    section = None
    for loc, kind, *_ in ENTRIES:
        if kind == "heading":
            section = loc
        if loc == location:
            return section
    raise KeyError(location)  # pragma: no cover


def chapter_of(location):
    """The book chapter (number, title) whose topic a location of the notes belongs to (0 for the references)."""
    section = _section_of(location)
    firsts = {first: (num, title) for num, title, first in CHAPTERS}
    current = None
    for loc, kind, *_ in ENTRIES:
        if kind == "heading" and loc in firsts:
            current = firsts[loc]
        if loc == section:
            return current
    raise KeyError(location)  # pragma: no cover


def uncovered(records=None):
    """The locations of the index that no record covers (an empty list when the ledger is complete)."""
    covered = {loc for r in (ledger() if records is None else records) for loc in r.locations}
    return [loc for loc, *_ in ENTRIES if loc not in covered]


def ledger():
    """Every record of the ledger, the errata included (verdict "erratum"), in the order of the notes."""
    out = list(RECORDS)
    for e in ERRATA:
        locations = ERRATUM_LOCATIONS.get(e.id)
        if not locations:
            raise ValueError(f"erratum {e.id!r} has no location in ERRATUM_LOCATIONS")
        out.append(Record(e.id, tuple(locations), e.notes, "erratum", f"erratum:{e.id}"))
    order = {loc: i for i, (loc, *_rest) in enumerate(ENTRIES)}
    return tuple(sorted(out, key=lambda r: min(order.get(x, len(order)) for x in r.locations)))


def errata():
    """The errata (``Erratum`` objects) of the ledger's erratum records, in the order of the notes."""
    return tuple(_ERRATUM_BY_ID[r.id] for r in ledger() if r.verdict == "erratum")


def verdict_counts(records=None):
    """A dict verdict -> number of records (every verdict of :data:`VERDICTS` present, possibly 0)."""
    counts = dict.fromkeys(VERDICTS, 0)
    for r in ledger() if records is None else records:
        counts[r.verdict] += 1
    return counts


def resolve_check(check, root=None):
    """What a check names: ("sympy", callable), ("erratum", Erratum) or ("test", path, test name).

    Raises ValueError naming the check when the function, the erratum or the test does not exist. ``root`` is the
    repository (for test ids); by default the one holding this package.
    """
    if check.startswith("erratum:"):
        eid = check.split(":", 1)[1]
        if eid not in _ERRATUM_BY_ID:
            raise ValueError(f"check {check!r}: no erratum with id {eid!r}")
        return ("erratum", _ERRATUM_BY_ID[eid])
    if "::" in check:
        path, name = check.split("::", 1)
        root = Path(root) if root else Path(__file__).resolve().parents[3]
        file = root / path
        if not (path.startswith("tests/") and file.is_file()):
            raise ValueError(f"check {check!r}: no test file {path!r} under {root}")
        tree = ast.parse(file.read_text(encoding="utf-8"))
        names = {n.name for n in ast.walk(tree) if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef))}
        if name not in names or not name.startswith("test_"):
            raise ValueError(f"check {check!r}: {path} has no test function {name!r}")
        return ("test", path, name)
    module, _, func = check.rpartition(".")
    if not module.startswith("camtheory.symbolic"):
        raise ValueError(f"check {check!r}: expected camtheory.symbolic.<module>.<function>, a test id or erratum:<id>")
    try:
        target = getattr(importlib.import_module(module), func)
    except (ImportError, AttributeError) as exc:
        raise ValueError(f"check {check!r} does not exist: {exc}") from exc
    if not callable(target):
        raise ValueError(f"check {check!r} is not callable")
    return ("sympy", target)


def run_check(check):
    """Run a sympy or erratum check and return True; raise AssertionError naming the check if it does not hold.

    A test id is not run here (the test suite runs it); it is only resolved, and True is returned.
    """
    kind, *what = resolve_check(check)
    if kind == "test":
        return True
    fn = what[0].check if kind == "erratum" else what[0]
    try:
        ok = fn()
    except AssertionError as exc:
        raise AssertionError(f"check {check!r}: {exc}") from exc
    if ok is not True:
        raise AssertionError(f"check {check!r} returned {ok!r} instead of True")
    return True


_VERDICT_WORDS = {
    "checked": "checked by code",
    "erratum": "erratum",
    "definition": "definition",
    "not checkable": "not checkable",
}


def _decided_by(record, numbers):
    if record.verdict == "erratum":
        return f"see {{ref}}`erratum E{numbers[record.id]} <erratum-{record.id}>` and its proof"
    if not record.check:
        return "nothing to prove" if record.verdict == "definition" else "an opinion or a remark about practice"
    if "::" in record.check:
        path, name = record.check.split("::")
        return f"used by the code, see `{name}` in `{path}`" if record.verdict == "definition" else \
            f"decided by the test `{name}` in `{path}`"
    return f"decided by `{record.check}()`"


def _item(record, numbers):
    where = ", ".join(f"`{loc}`" for loc in record.locations)
    claim = record.claim.replace("\n", " ")
    return f"- {where}: {claim} **{_VERDICT_WORDS[record.verdict]}**; {_decided_by(record, numbers)}."


def ledger_markdown(heading_level=2):
    """The ledger as MyST markdown: a table of verdict counts by chapter, then the records of each chapter.

    Each record is one list item: its locations in the notes, the claim, the verdict in words and what decides
    it. Returns the text (no page title).
    """
    if not (isinstance(heading_level, int) and 1 <= heading_level <= 5):
        raise ValueError(f"heading_level must be an integer from 1 to 5, got {heading_level!r}")
    hashes = "#" * heading_level
    numbers = {e.id: i for i, e in enumerate(errata(), start=1)}
    groups = {}
    for r in ledger():
        groups.setdefault(chapter_of(r.locations[0]), []).append(r)
    ordered = sorted(groups.items(), key=lambda kv: (kv[0][0] == 0, kv[0][0]))
    head = "| chapter | " + " | ".join(_VERDICT_WORDS[v] for v in VERDICTS) + " | records |"
    rows = [head, "|---|" + "---:|" * (len(VERDICTS) + 1)]
    for (num, title), recs in ordered:
        counts = verdict_counts(recs)
        name = f"[{num}. {title}](#ledger-chapter-{num})" if num else f"[{title}](#ledger-chapter-0)"
        rows.append(f"| {name} | " + " | ".join(str(counts[v]) for v in VERDICTS) + f" | {len(recs)} |")
    total = verdict_counts()
    rows.append("| **all** | " + " | ".join(f"**{total[v]}**" for v in VERDICTS) + f" | **{len(ledger())}** |")
    parts = ["\n".join(rows)]
    for (num, title), recs in ordered:
        counts = verdict_counts(recs)
        summary = ", ".join(f"{counts[v]} {_VERDICT_WORDS[v]}" for v in VERDICTS if counts[v])
        if num:
            lead = f"Taught in {{doc}}`{CHAPTER_PAGES[num]}`. {len(recs)} records: {summary}."
            name = f"Chapter {num}: {title}"
        else:
            lead, name = f"{len(recs)} record: {summary}.", title
        block = [f"(ledger-chapter-{num})=", f"{hashes} {name}", "", lead, ""]
        block += [_item(r, numbers) for r in recs]
        parts.append("\n".join(block))
    return "\n\n".join(parts) + "\n"
