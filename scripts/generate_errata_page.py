"""Regenerate the generated sections of book/errata.md and book/ledger.md from the claims ledger.

The errata page lists the ledger's records of verdict "erratum" (camtheory.symbolic.ledger.errata()); the ledger
page lists every record, by chapter (camtheory.symbolic.ledger.ledger_markdown()).

Usage: python scripts/generate_errata_page.py  (tests/test_errata_page.py and tests/test_ledger.py fail when a page
is stale).
"""

from pathlib import Path

BEGIN = "<!-- BEGIN GENERATED ERRATA: python scripts/generate_errata_page.py -->"
END = "<!-- END GENERATED ERRATA -->"
LEDGER_BEGIN = "<!-- BEGIN GENERATED LEDGER: python scripts/generate_errata_page.py -->"
LEDGER_END = "<!-- END GENERATED LEDGER -->"
BOOK_BEGIN = "<!-- BEGIN GENERATED BOOK CLAIMS: python scripts/generate_errata_page.py -->"
BOOK_END = "<!-- END GENERATED BOOK CLAIMS -->"
BOOK = Path(__file__).resolve().parent.parent / "book"
PAGE = BOOK / "errata.md"
LEDGER_PAGE = BOOK / "ledger.md"


def generated_section():
    """The generated part of the errata page: the ledger's errata, in the order of the notes."""
    from camtheory.symbolic.errata.render import errata_markdown
    from camtheory.symbolic.ledger import errata

    return f"{BEGIN}\n\n{errata_markdown(errata(), heading_level=2, labels=True)}\n{END}"


def generated_ledger_section():
    """The generated part of the ledger page: every record of the ledger, by chapter."""
    from camtheory.symbolic.ledger import ledger_markdown

    return f"{LEDGER_BEGIN}\n\n{ledger_markdown(heading_level=2)}\n{LEDGER_END}"


def generated_book_claims_section():
    """The generated part of the ledger page on the book's own claims (camtheory.symbolic.ledger.book_claims)."""
    from camtheory.symbolic.ledger.book_claims import book_claims_markdown

    return f"{BOOK_BEGIN}\n\n{book_claims_markdown(heading_level=2)}\n{BOOK_END}"


def split_page(text, begin=BEGIN, end=END, page=PAGE):
    """Return (before, generated, after) of the page text; ValueError if the markers are missing."""
    if begin not in text or end not in text:
        raise ValueError(f"{page} must contain the markers {begin!r} and {end!r}")
    before, rest = text.split(begin, 1)
    generated, after = rest.split(end, 1)
    return before, begin + generated + end, after


def main():
    for page, begin, end, make in ((PAGE, BEGIN, END, generated_section),
                                   (LEDGER_PAGE, LEDGER_BEGIN, LEDGER_END, generated_ledger_section),
                                   (LEDGER_PAGE, BOOK_BEGIN, BOOK_END, generated_book_claims_section)):
        before, _, after = split_page(page.read_text(), begin, end, page)
        page.write_text(before + make() + after)
        print(f"wrote {page}")


if __name__ == "__main__":
    main()
