"""No page contradicts an erratum (issue 14, item 2).

For every erratum, the phrases of the wrong statement it corrects (``WRONG_PHRASES`` in
camtheory/symbolic/errata/records.py) are searched in the book's pages, the exercise sources, the docstrings of
the package and the ledger's and errata's own texts; a hit fails, naming the place. A sentence that reports what
"the notes" say is not the book's claim and is skipped. The generated notebooks and the grader's strings (misconceptions, hints) are searched too, since students read
them. The errata page and the ledger page are not searched as
pages: they quote the notes on purpose, and what they say in the book's own words (each erratum's correction and
explanation, each ledger claim) is searched field by field.
"""

import ast
import json
import re
from functools import lru_cache
from pathlib import Path

import pytest

from camtheory.symbolic import ledger
from camtheory.symbolic.errata import ERRATA
from camtheory.symbolic.errata.records import WRONG_PHRASES

ROOT = Path(__file__).resolve().parent.parent
QUOTING_PAGES = {"errata.md", "ledger.md"}
REPORTS_THE_NOTES = re.compile(r"\bnotes\b", re.IGNORECASE)
SENTENCE_END = re.compile(r"(?<=[.!?])\s+(?=[A-Z(`$*\\])")


def _sentences(text):
    """The sentences of a text: paragraphs and headings first (blank lines, lines that start a heading or a
    MyST label), then sentence ends inside each paragraph."""
    out = []
    for paragraph in re.split(r"\n\s*\n|\n(?=#|\(\w[\w-]*\)=)", text):
        out += SENTENCE_END.split(re.sub(r"\s+", " ", paragraph).strip())
    return out


def _docstrings(path):
    tree = ast.parse(path.read_text(encoding="utf-8"))
    for node in ast.walk(tree):
        if isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)):
            doc = ast.get_docstring(node, clean=False)
            if doc:
                yield getattr(node, "name", "module"), doc


@lru_cache(maxsize=1)
def texts():
    """(where, text) of everything searched, as a tuple."""
    return tuple(_texts())


def _texts():
    for page in sorted((ROOT / "book").glob("*.md")):
        if page.name not in QUOTING_PAGES:
            yield f"book/{page.name}", page.read_text(encoding="utf-8")
    for src in sorted((ROOT / "exercises" / "src").glob("*.md")):
        yield f"exercises/src/{src.name}", src.read_text(encoding="utf-8")
    for nb in sorted((ROOT / "exercises").glob("*.ipynb")):
        cells = json.loads(nb.read_text(encoding="utf-8"))["cells"]
        yield f"exercises/{nb.name}", "\n\n".join("".join(c["source"]) for c in cells if c["cell_type"] == "markdown")
    # What the grader tells a student (misconceptions, hints) is read like a page: every string of the task files.
    for py in sorted((ROOT / "tests" / "grading").glob("tasks_*.py")) + sorted((ROOT / "camtheory" / "grading").rglob("*.py")):
        strings = [n.value for n in ast.walk(ast.parse(py.read_text(encoding="utf-8")))
                   if isinstance(n, ast.Constant) and isinstance(n.value, str) and " " in n.value]
        yield f"{py.relative_to(ROOT)}", "\n\n".join(strings)
    for py in sorted((ROOT / "camtheory").rglob("*.py")):
        if py.name in ("records.py", "notes_index.py", "pins.py") and "symbolic" in py.parts:
            continue  # data: searched field by field below
        for name, doc in _docstrings(py):
            yield f"{py.relative_to(ROOT)}:{name}", doc
    for e in ERRATA:
        yield f"erratum {e.id}", "\n".join((e.title, e.correct, e.explanation))
    for r in ledger.ledger():
        if r.verdict != "erratum":
            yield f"ledger record {r.id}", r.claim


def hits(patterns, corpus):
    """(where, sentence) of every sentence of the corpus that states one of the patterns as its own claim."""
    compiled = [re.compile(p, re.IGNORECASE) for p in patterns]
    out = []
    for where, text in corpus:
        for sentence in _sentences(text):
            if any(c.search(sentence) for c in compiled) and not REPORTS_THE_NOTES.search(sentence):
                out.append((where, sentence[:200]))
    return out


def test_every_erratum_names_the_phrases_it_corrects():
    assert set(WRONG_PHRASES) == {e.id for e in ERRATA}
    for eid, patterns in WRONG_PHRASES.items():
        assert patterns, f"erratum {eid!r} names no phrase"
        for p in patterns:
            re.compile(p)


@pytest.mark.parametrize("eid", sorted(WRONG_PHRASES))
def test_no_page_states_what_the_erratum_corrects(eid):
    found = hits(WRONG_PHRASES[eid], texts())
    assert not found, f"erratum {eid!r} is contradicted:\n" + "\n".join(f"  {w}: {s}" for w, s in found)


@pytest.mark.parametrize("eid, sentence", [
    ("affine-is-not-taylor", "The affine camera is the first-order approximation of full perspective."),
    ("affine-is-not-taylor", "Its matrix M is the Jacobian of the perspective map."),
    ("affine-is-not-taylor", "the affine camera as a first-order Taylor expansion, relative coordinates"),
    ("conic-type", "a circle becomes a hyperbola when its plane meets the camera's focal plane, i.e. when part"),
    ("ground-plane-five-points", "If one of the five points is not on the plane, the image points are no longer "
                                 "related by one homography and the values drift."),
    ("focal-length", "Here f is the lens focal length."),
    ("pan-tilt-swing", "The angles are called pan, tilt and swing."),
    ("eq13-zbar", r"with $\bar{z}_c = \mathbf{r}_3 \mathbf{X} + t_z$ for every point"),
    ("orthographic-f-over-zc", r"Orthographic projection sets $f / z_c = 1$."),
])
def test_the_slips_of_the_first_edition_are_caught(eid, sentence):
    assert hits(WRONG_PHRASES[eid], [("example", sentence)])


@pytest.mark.parametrize("eid, sentence", [
    ("affine-is-not-taylor", "The first-order Taylor expansion is para-perspective; both are affine cameras."),
    ("conic-type", "It is the curve that must meet the focal plane, not the plane the curve lies in."),
    ("ground-plane-five-points", "If one of the five points is not on the plane and the camera translates between "
                                 "the frames, the values drift."),
    ("orthographic-f-over-zc", r"Orthographic projection sets $f / \bar z_c = 1$."),
    ("pan-tilt-swing", "The notes call them pan, tilt and swing; they are tilt, pan and swing."),
])
def test_corrections_and_reports_of_the_notes_pass(eid, sentence):
    assert not hits(WRONG_PHRASES[eid], [("example", sentence)])


def test_the_corpus_covers_book_exercises_and_docstrings():
    wheres = [w for w, _ in texts()]
    assert any(w.startswith("book/05_affine") for w in wheres)
    assert any(w.startswith("exercises/src/ch5_affine") for w in wheres)
    assert any(w.startswith("camtheory/affine.py:") for w in wheres)
    assert any(w.startswith("exercises/ch5_affine.ipynb") for w in wheres)
    assert any(w.startswith("tests/grading/tasks_ch5_affine.py") for w in wheres)
    assert not any(w.startswith("book/errata") for w in wheres)
