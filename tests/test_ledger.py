"""The claims ledger: every claim-bearing sentence of the notes has a record, and every record's check exists and holds.

The notes are not in the repository; the shipped index (camtheory/symbolic/ledger/notes_index.py, written by
scripts/index_notes.py) stands for them. The indexer itself is tested here on a small synthetic text.
"""

import importlib.util
import re
from pathlib import Path

import pytest

from camtheory.symbolic import ledger as L
from camtheory.symbolic.errata import ERRATA
from camtheory.symbolic.ledger.records import Record

ROOT = Path(__file__).resolve().parent.parent


def _script(name):
    spec = importlib.util.spec_from_file_location(name, ROOT / "scripts" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


# -- coverage -------------------------------------------------------------------------------------------------------


def test_every_indexed_claim_of_the_notes_has_a_record():
    assert L.uncovered() == [], "sentences of the notes without a ledger record (add records in ledger/records.py)"


def test_every_record_points_at_indexed_locations():
    index = L.entries()
    for r in L.ledger():
        for loc in r.locations:
            assert loc in index, f"record {r.id!r}: location {loc!r} is not in the notes' index"


def test_records_were_written_for_the_current_text_of_each_sentence():
    index = L.entries()
    assert set(L.PINNED) == set(index), "pins.py and notes_index.py list different locations"
    for loc, (_kind, sha, _words, _eq) in index.items():
        assert sha.startswith(L.PINNED[loc]), f"{loc!r} changed since its records were written: review them, re-pin"


def test_index_entries_are_claims():
    for loc, (kind, sha, words, eq) in L.entries().items():
        assert kind in ("heading", "sentence", "display")
        assert re.fullmatch(r"[0-9a-f]{64}", sha)
        if kind == "sentence":
            assert words or eq, f"{loc!r} is indexed without a claim word or an equation"
    assert L.TOTAL_UNITS >= len(L.entries())


def test_a_missing_record_is_reported():
    records = [r for r in L.ledger() if "eq. 13" not in r.locations]
    assert "eq. 13" in L.uncovered(records)


# -- the records ----------------------------------------------------------------------------------------------------


def test_ids_are_unique_and_every_erratum_is_a_record():
    ids = [r.id for r in L.ledger()]
    duplicates = {i for i in ids if ids.count(i) > 1}
    assert not duplicates, f"duplicate record ids: {duplicates}"
    erratum_records = {r.id: r for r in L.ledger() if r.verdict == "erratum"}
    assert set(erratum_records) == {e.id for e in ERRATA}
    for e in ERRATA:
        assert erratum_records[e.id].check == f"erratum:{e.id}" and erratum_records[e.id].claim == e.notes


def test_errata_are_in_the_order_of_the_notes_and_keep_their_ids():
    assert sorted(e.id for e in L.errata()) == sorted(e.id for e in ERRATA)
    order = list(L.entries())
    firsts = [min(order.index(loc) for loc in r.locations) for r in L.ledger() if r.verdict == "erratum"]
    assert firsts == sorted(firsts)


def test_every_check_exists():
    for r in L.ledger():
        if r.check:
            L.resolve_check(r.check)
        else:
            assert r.verdict in ("definition", "not checkable"), f"record {r.id!r} ({r.verdict}) has no check"


def test_every_proof_named_by_the_ledger_holds():
    proofs = sorted({r.check for r in L.ledger() if r.check and "::" not in r.check})
    assert len(proofs) > 30
    for check in proofs:
        assert L.run_check(check) is True


def test_named_tests_are_collected_and_not_skipped():
    for r in L.ledger():
        if "::" in r.check:
            path, name = r.check.split("::")
            source = (ROOT / path).read_text()
            decorators = re.search(rf"((?:@.*\n)*)def {name}\(", source).group(1)
            assert "skip" not in decorators, f"{r.check} is skipped, so it decides nothing"


def test_claims_are_written_and_math_balanced():
    for r in L.ledger():
        assert len(r.claim) > 10, r.id
        assert r.claim.count("$") % 2 == 0, f"record {r.id!r}: unbalanced $"


def test_counts_by_verdict():
    counts = L.verdict_counts()
    assert set(counts) == set(L.VERDICTS) and sum(counts.values()) == len(L.ledger())
    assert counts["erratum"] == len(ERRATA)


def test_every_location_belongs_to_a_chapter():
    for loc in L.entries():
        num, title = L.chapter_of(loc)
        assert 0 <= num <= 8 and title


# -- errors ---------------------------------------------------------------------------------------------------------


@pytest.mark.parametrize("check, message", [
    ("camtheory.symbolic.affine.check_nothing", "does not exist"),
    ("numpy.linalg.norm", "expected camtheory.symbolic"),
    ("tests/test_ledger.py::test_not_there", "has no test function"),
    ("tests/no_such_file.py::test_x", "no test file"),
    ("erratum:no-such-erratum", "no erratum"),
])
def test_bad_checks_are_named(check, message):
    with pytest.raises(ValueError, match=message):
        L.resolve_check(check)


def test_a_failing_proof_is_reported(monkeypatch):
    import camtheory.symbolic.affine as affine

    monkeypatch.setattr(affine, "check_taylor", lambda: False)
    with pytest.raises(AssertionError, match="returned False"):
        L.run_check("camtheory.symbolic.affine.check_taylor")


def test_record_validates_its_fields():
    with pytest.raises(ValueError, match="verdict must be one of"):
        Record("x", ("eq. 1",), "some claim here", "true")
    with pytest.raises(ValueError, match="needs a check"):
        Record("x", ("eq. 1",), "some claim here", "checked")
    with pytest.raises(ValueError, match="locations"):
        Record("x", (), "some claim here", "definition")


# -- the indexer ----------------------------------------------------------------------------------------------------

NOTES = r"""
Some Camera Model

The image of a point is its ray's hit on the plane. We like cameras.

$$u = f x \quad (3)$$

where $u = f x_c / z_c$, i.e., the projection

$$v = f y$$

Second Heading

Weak perspective is a simplification. See the book.

Some Camera Model
"""


def test_indexer_locations_digests_and_claim_words():
    ix = _script("index_notes")
    entries = {e[0]: e for e in ix.index(NOTES)}
    assert list(entries) == ["Some Camera Model", "Some Camera Model s1", "eq. 3", "Some Camera Model s3",
                             "Some Camera Model d1", "Second Heading", "Second Heading s1", "Some Camera Model [2]"]
    # "We like cameras." asserts nothing and is not indexed; "See the book." neither.
    assert entries["Some Camera Model s1"][3] == ("is",)
    assert entries["Second Heading s1"][3] == ("is", "simplification")
    assert entries["Some Camera Model s3"][4] is True  # inline equation
    assert entries["eq. 3"][2] == ix.digest(r"$$u = f x \quad (3)$$")
    assert ix.digest("A  b\nC") == ix.digest("a b c")  # normalised: whitespace and case


def test_indexer_splits_sentences_but_not_abbreviations_or_math():
    ix = _script("index_notes")
    assert ix.split_sentences(r"It is $a. B$ here, i.e., fine. Eq. 9 is so. Next one.") == [
        r"It is $a. B$ here, i.e., fine.", "Eq. 9 is so.", "Next one."]


def test_index_module_is_what_the_indexer_writes():
    ix = _script("index_notes")
    text = ix.render_index(ix.index(NOTES), 9)
    namespace = {}
    exec(compile(text, "notes_index", "exec"), namespace)
    assert namespace["TOTAL_UNITS"] == 9
    assert [e[0] for e in namespace["ENTRIES"]] == [e[0] for e in ix.index(NOTES)]
    assert "ray's hit" not in text  # the notes' text is not stored


# -- the page -------------------------------------------------------------------------------------------------------


def test_ledger_page_is_current_and_lists_every_record():
    gen = _script("generate_errata_page")
    text = (ROOT / "book" / "ledger.md").read_text()
    _, generated, _ = gen.split_page(text, gen.LEDGER_BEGIN, gen.LEDGER_END, gen.LEDGER_PAGE)
    assert generated == gen.generated_ledger_section(), "book/ledger.md is stale: run scripts/generate_errata_page.py"
    for r in L.ledger():
        assert f"`{r.locations[0]}`" in generated
    assert "| chapter | checked by code | erratum | definition | not checkable | records |" in generated
    for num in L.CHAPTER_PAGES:
        assert f"(ledger-chapter-{num})=" in generated
