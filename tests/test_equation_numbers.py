"""One equation numbering (issue 25): every equation of a chapter is (chapter.k), the notes' ones included."""

import importlib.util
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
LABEL = re.compile(r"^\$\$\s*\((eq-[A-Za-z0-9-]+)\)\s*$", re.MULTILINE)


def _ext():
    spec = importlib.util.spec_from_file_location("equation_numbers", ROOT / "book" / "_ext" / "equation_numbers.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_every_equation_of_a_chapter_counts_in_one_sequence():
    ext = _ext()
    sphinx = {"equation-eq-weak-uv": (4, 1), "equation-eq-11": (4, 2), "equation-eq-12": (4, 3),
              "equation-eq-orth-uv": (4, 4), "equation-eq-scaled-orth": (4, 5)}
    assert ext.book_numbering(sphinx) == {"equation-eq-weak-uv": (4, 1), "equation-eq-11": (4, 2),
                                          "equation-eq-12": (4, 3), "equation-eq-orth-uv": (4, 4),
                                          "equation-eq-scaled-orth": (4, 5)}


def test_a_chapter_split_over_pages_numbers_on_in_reading_order():
    ext = _ext()
    secnumbers = {"book/06_rotations": {"": (6,)}, "book/06_rotations_axis_angle": {"": (6, 5)},
                  "book/06_rotations_motion": {"": (6, 6)}, "book/notation": {}}
    order = ext.reading_order(secnumbers, ["book/06_rotations_motion", "book/notation", "book/06_rotations",
                                           "book/06_rotations_axis_angle"])
    assert order == ["book/notation", "book/06_rotations", "book/06_rotations_axis_angle", "book/06_rotations_motion"]
    counter = {}
    first = ext.book_numbering({"equation-a": (6, 1), "equation-b": (6, 2)}, "book/06_rotations", counter)
    second = ext.book_numbering({"equation-c": (6, 5, 1)}, "book/06_rotations_axis_angle", counter)
    assert first == {"equation-a": (6, 1), "equation-b": (6, 2)} and second == {"equation-c": (6, 3)}


def test_a_page_outside_the_chapters_numbers_by_its_initial():
    ext = _ext()
    assert ext.book_numbering({"equation-eq-opengl": (1,), "equation-x": (2,)}, "book/conventions") == {
        "equation-eq-opengl": ("C", 1), "equation-x": ("C", 2)}


def test_labels_that_look_like_notes_numbers_are_the_notes_equations():
    assert _ext().NOTES_LABEL.match("equation-eq-17") and not _ext().NOTES_LABEL.match("equation-eq-17b")


def test_every_numbered_equation_of_the_notes_is_labelled_once_in_the_book():
    labels = []
    for page in sorted((ROOT / "book").glob("*.md")):
        labels += LABEL.findall(page.read_text())
    notes = [int(m.group(1)) for m in map(re.compile(r"^eq-(\d+)$").match, labels) if m]
    assert sorted(notes) == list(range(1, 18)), "each of the notes' eqs. 1-17 needs exactly one label eq-N"
    assert len(labels) == len(set(labels)), "an equation label is used twice"


def test_chapters_name_no_equation_by_the_notes_number():
    # "eq. 17" or "equation 13 of the notes" in a chapter would be a second numbering; {eq}`eq-17` shows the book's.
    pattern = re.compile(r"\b(eqs?\.|equations?)\s+\d+\b", re.IGNORECASE)
    found = [(p.name, m.group(0)) for p in sorted((ROOT / "book").glob("[0-9][0-9]_*.md"))
             for m in pattern.finditer(p.read_text(encoding="utf-8"))]
    assert found == []


def test_the_ledger_page_maps_the_notes_numbers_to_the_books():
    page = (ROOT / "book" / "ledger.md").read_text(encoding="utf-8")
    for n in range(1, 18):
        assert f"| {n} | {{eq}}`eq-{n}` |" in page
