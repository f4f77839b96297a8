"""The chapters teach on their own (issue 25, items 2 and 4).

Each chapter (its pages book/NN_*.md together) opens with what it teaches, closes with a summary, and has at least
six exercises, at least one of them a proof, each with a worked solution that opens on demand; it names the lecture
notes at most once, and no page is a wall of text (chapter 6 is three pages).
"""

import re
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PAGES = sorted((ROOT / "book").glob("[0-9][0-9]_*.md"))
#: The longest a page may be, in words (code included): chapter 6 was 7,700 words on one page.
MAX_WORDS = 5000


def chapters():
    out = defaultdict(list)
    for page in PAGES:
        out[page.name[:2]].append(page)
    return out


def _text(pages):
    return "\n".join(p.read_text(encoding="utf-8") for p in pages)


def exercises(text):
    """(label, body) of every exercise directive, and the labels that have a dropdown solution."""
    found = re.findall(r"^`{3,4}\{exercise\}\n:label: ([\w-]+)\n(.*?)^`{3,4}$", text, re.MULTILINE | re.DOTALL)
    solved = set(re.findall(r"^`{3,4}\{solution\} ([\w-]+)\n:class: dropdown\n", text, re.MULTILINE))
    return found, solved


def test_there_are_ten_chapters():
    assert sorted(chapters()) == [f"{i:02d}" for i in range(1, 11)]


def test_each_chapter_says_what_it_teaches_and_sums_up():
    for num, pages in chapters().items():
        first, text = pages[0].read_text(encoding="utf-8"), _text(pages)
        assert "```{admonition} What you will learn" in first, f"chapter {num}: no learning objectives"
        objectives = first.split("```{admonition} What you will learn", 1)[1].split("```", 1)[0]
        assert len(re.findall(r"^- ", objectives, re.MULTILINE)) >= 3, f"chapter {num}: fewer than 3 objectives"
        assert re.search(r"^## Summary$", text, re.MULTILINE), f"chapter {num}: no summary"
        assert text.index("## Summary") < text.index("## Exercises"), f"chapter {num}: summary after the exercises"


def test_each_chapter_has_six_exercises_with_solutions_and_a_proof():
    for num, pages in chapters().items():
        found, solved = exercises(_text(pages))
        labels = [label for label, _ in found]
        assert len(labels) >= 6, f"chapter {num}: {len(labels)} exercises"
        assert set(labels) <= solved, f"chapter {num}: exercises without a dropdown solution: {set(labels) - solved}"
        proofs = [label for label, body in found if re.search(r"\b(Prove|Show that|Derive)\b", body)]
        assert proofs, f"chapter {num}: no exercise asks for a proof"


def test_the_notes_are_named_at_most_once_a_chapter():
    for num, pages in chapters().items():
        mentions = re.findall(r"\bnotes\b", _text(pages), re.IGNORECASE)
        assert len(mentions) <= 1, f"chapter {num} names the notes {len(mentions)} times"


def test_no_page_is_a_wall_of_text():
    for page in PAGES:
        words = len(page.read_text(encoding="utf-8").split())
        assert words <= MAX_WORDS, f"{page.name}: {words} words"


def test_the_checks_catch_a_chapter_without_apparatus():
    text = "```{exercise}\n:label: ex-a\n\nCompute it.\n```\n\n```{solution} ex-a\n:class: dropdown\n\nDone.\n```\n"
    found, solved = exercises(text)
    assert [label for label, _ in found] == ["ex-a"] and solved == {"ex-a"}
    assert not re.search(r"\b(Prove|Show that|Derive)\b", found[0][1])
    assert exercises(text.replace(":class: dropdown\n", ""))[1] == set()
