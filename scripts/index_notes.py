"""Index the claim-bearing sentences of the source notes, for the claims ledger (camtheory.symbolic.ledger).

Usage::

    python scripts/index_notes.py NOTES.md            # rewrite camtheory/symbolic/ledger/notes_index.py
    python scripts/index_notes.py NOTES.md --check    # exit 1 if the shipped index differs from the notes
    python scripts/index_notes.py NOTES.md --show     # print every unit with its location (for writing records)

The notes are not part of the repository. This script reads them (path given on the command line) and writes
an index with one entry per *unit* that asserts something: every heading (a heading names a thing), every
sentence that contains an equation or a claim word, and every displayed equation. An entry holds the unit's
location, the SHA-256 of its normalised text and the claim words it contains, never the text itself. The
test tests/test_ledger.py then needs no copy of the notes: it checks that every entry of the index has a
ledger record written for the same text (same digest), and that every record's check exists and passes.

Locations
    ``<heading>`` for a heading (``<heading> [2]`` for its second occurrence, and so on);
    ``<heading> s<k>`` for the k-th sentence under that heading (a paragraph is split into sentences);
    ``eq. <N>`` for a display carrying the notes' number N, ``<heading> d<k>`` for the k-th unnumbered display.
"""

import argparse
import hashlib
import re
import sys
import unicodedata
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
INDEX = ROOT / "camtheory" / "symbolic" / "ledger" / "notes_index.py"

#: Words and phrases that make a sentence a claim (matched case-insensitively, on word boundaries).
CLAIM_WORDS = (
    "is", "are", "be", "been", "equals", "equal", "approximat\\w*", "called", "referred", "named",
    "simplification", "minimal", "special case", "means", "implies", "yields", "gives", "results?", "leads",
    "preserved", "invariant", "independent", "parameters?", "degrees? of freedom", "DOF", "has", "have",
    "depends?", "determine", "allow", "assumes?", "linear", "non-linear", "remains?", "defined", "represents?",
    "classified", "follows", "orthogonal", "normalized", "efficient", "preferred", "smooth", "important",
    "can", "may", "must", "derive", "rewritten", "expressed", "parameterized", "chosen", "useful",
    "theorem", "function", "only", "no longer", "not", "include", "specify", "constant", "scales", "relate",
    "produces",
)
_CLAIM_RE = re.compile(r"(?<![\w\\])(" + "|".join(CLAIM_WORDS) + r")(?!\w)", re.IGNORECASE)
#: A relation inside inline math makes a sentence contain an equation.
_RELATION_RE = re.compile(r"=|\\approx|\\neq|<|>|\\leq|\\geq|\\Rightarrow")
#: Short one-line paragraphs that are connectives, not headings.
CONNECTIVES = {"hence", "then", "where", "thus"}
_ABBREVIATIONS = ("i.e.", "e.g.", "w.r.t.", "w.r.t", "etc.", "vs.", "Eq.", "eq.", "..")
_EQNO_RE = re.compile(r"\\quad\s*\((\d+)\)\s*(\\end\{aligned\})?\s*\$\$\s*$")


def normalise(text):
    """The text that is hashed: Unicode NFC, whitespace collapsed, lower case."""
    return re.sub(r"\s+", " ", unicodedata.normalize("NFC", text)).strip().lower()


def digest(text):
    """SHA-256 (hex) of the normalised text."""
    return hashlib.sha256(normalise(text).encode("utf-8")).hexdigest()


def claim_words(text):
    """The claim words of a unit, in order of first occurrence, lower case, without repeats."""
    words = []
    prose = re.sub(r"\$[^$]*\$", " ", text)
    for m in _CLAIM_RE.finditer(prose):
        w = m.group(1).lower()
        if w not in words:
            words.append(w)
    return words


def has_equation(text):
    """True if the unit contains inline math with a relation (=, <, approx, ...)."""
    return any(_RELATION_RE.search(m) for m in re.findall(r"\$([^$]+)\$", text))


def split_sentences(paragraph):
    """Split a prose paragraph into sentences, keeping inline math and abbreviations whole."""
    masked = paragraph
    keep = {}

    def hide(m):
        key = f"\x00{len(keep)}\x00"
        keep[key] = m.group(0)
        return key

    masked = re.sub(r"\$[^$]*\$", hide, masked)
    for abbr in _ABBREVIATIONS:
        masked = re.sub(re.escape(abbr), hide, masked)
    parts = re.split(r"(?<=[.!?])\s+(?=[A-Z\[(*\\\x00-]|[a-z]_)", masked)
    out = []
    for part in parts:
        for key, value in keep.items():
            part = part.replace(key, value)
        # keys inside restored values (none are nested) need a second pass only when masking nested
        if part.strip():
            out.append(part.strip())
    return out


def _is_heading(lines, next_first, next_is_display=False):
    if len(lines) != 1:
        return False
    line = lines[0].strip()
    text = line[2:] if line.startswith("- ") else line
    if not text or text.startswith("$") or text[0].islower() or text.startswith("["):
        return False
    if text.rstrip()[-1] in ".:,;?!":
        return False
    if text.lower() in CONNECTIVES or len(text.split()) > 12:
        return False
    # a line continued by a paragraph that starts in lower case is a broken sentence
    if next_first and next_first[0].islower():
        return False
    # a lead-in to a display ("... yields", "... can be written as") ends in a lower-case word
    last = text.split()[-1]
    return not (next_is_display and last.isalpha() and last.islower())


def units(notes_text):
    """The units of the notes: a list of dicts with kind, location, text (heading, sentence or display)."""
    lines = notes_text.splitlines()
    blocks, current = [], []
    for line in lines:
        if line.strip():
            current.append(line.rstrip())
        elif current:
            blocks.append(current)
            current = []
    if current:
        blocks.append(current)

    # Split out displays ($$ ... $$ on one or more lines) into their own blocks.
    split = []
    for block in blocks:
        prose, i = [], 0
        while i < len(block):
            line = block[i].strip()
            if line.startswith("$$"):
                if prose:
                    split.append(("prose", prose))
                    prose = []
                display = [line]
                while not (display[-1].endswith("$$") and (len(display) > 1 or len(display[0]) > 2)):
                    i += 1
                    display.append(block[i].strip())
                split.append(("display", display))
            else:
                prose.append(block[i])
            i += 1
        if prose:
            split.append(("prose", prose))

    # Join a prose block to the previous prose block when it starts in lower case (a sentence broken by the page).
    joined = []
    for kind, blk in split:
        if (kind == "prose" and joined and joined[-1][0] == "prose" and blk[0].strip()[:1].islower()
                and not blk[0].strip().startswith("where")):
            joined[-1] = ("prose", joined[-1][1] + blk)
        else:
            joined.append((kind, blk))

    out, heading, seen, counts = [], "(opening)", {}, {}
    for j, (kind, blk) in enumerate(joined):
        nxt = next((b for k, b in joined[j + 1:] if k == "prose"), None)
        next_first = nxt[0].strip() if nxt and joined[j + 1][0] == "prose" else ""
        if kind == "display":
            text = " ".join(blk)
            m = _EQNO_RE.search(text)
            if m:
                location = f"eq. {m.group(1)}"
            else:
                counts[heading]["d"] += 1
                location = f"{heading} d{counts[heading]['d']}"
            out.append({"kind": "display", "location": location, "text": text, "section": heading})
            continue
        next_is_display = j + 1 < len(joined) and joined[j + 1][0] == "display"
        if len(blk) > 1 and blk[0].strip().startswith("- ") and _is_heading(blk[:1], ""):
            # a list item used as a sub-heading, followed by its first sentence
            name = blk[0].strip()[2:].strip()
            seen[name] = seen.get(name, 0) + 1
            heading = name if seen[name] == 1 else f"{name} [{seen[name]}]"
            counts[heading] = {"s": 0, "d": 0}
            out.append({"kind": "heading", "location": heading, "text": name, "section": heading})
            blk = blk[1:]
        elif _is_heading(blk, next_first, next_is_display):
            name = blk[0].strip().removeprefix("- ").strip()
            seen[name] = seen.get(name, 0) + 1
            heading = name if seen[name] == 1 else f"{name} [{seen[name]}]"
            counts[heading] = {"s": 0, "d": 0}
            out.append({"kind": "heading", "location": heading, "text": name, "section": heading})
            continue
        counts.setdefault(heading, {"s": 0, "d": 0})
        paragraph_lines = [ln.strip() for ln in blk]
        # list items are one unit each (references, frame headings followed by a lead-in)
        pieces, buf = [], []
        for ln in paragraph_lines:
            if ln.startswith("- "):
                if buf:
                    pieces.append((" ".join(buf), True))
                buf = [ln[2:]]
                pieces.append((" ".join(buf), False))
                buf = []
            else:
                buf.append(ln)
        if buf:
            pieces.append((" ".join(buf), True))
        for piece, prose in pieces:
            for sentence in (split_sentences(piece) if prose else [piece]):
                counts[heading]["s"] += 1
                out.append({"kind": "sentence", "location": f"{heading} s{counts[heading]['s']}", "text": sentence,
                            "section": heading})
    return out


def index(notes_text):
    """The index entries: (location, kind, sha256, claim words, has_equation) of every claim-bearing unit."""
    entries = []
    for u in units(notes_text):
        words = claim_words(u["text"]) if u["kind"] == "sentence" else []
        eq = u["kind"] == "display" or has_equation(u["text"])
        if u["kind"] == "sentence" and not (words or eq):
            continue
        entries.append((u["location"], u["kind"], digest(u["text"]), tuple(words), eq))
    return entries


def render_index(entries, total_units):
    lines = [
        '"""Index of the claim-bearing units of the source notes: generated by scripts/index_notes.py, do not edit.',
        "",
        "Each entry is (location, kind, sha256 of the normalised text, claim words, contains an equation).",
        "The notes' text itself is not stored.",
        '"""',
        "",
        f"#: Units (headings, sentences, displays) read from the notes, claim-bearing or not.",
        f"TOTAL_UNITS = {total_units}",
        "",
        "ENTRIES = (",
    ]
    for loc, kind, sha, words, eq in entries:
        lines.append(f"    ({loc!r}, {kind!r}, {sha!r}, {words!r}, {eq!r}),")
    lines.append(")")
    return "\n".join(lines) + "\n"


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("notes", type=Path, help="the notes (markdown)")
    parser.add_argument("--check", action="store_true", help="compare with the shipped index instead of writing")
    parser.add_argument("--show", action="store_true", help="print every unit with its location and claim words")
    args = parser.parse_args(argv)
    text = args.notes.read_text(encoding="utf-8")
    all_units = units(text)
    if args.show:
        indexed = {e[0] for e in index(text)}
        for u in all_units:
            mark = "*" if u["location"] in indexed else " "
            print(f"{mark} {u['location']:<55} {digest(u['text'])[:12]} | {u['text'][:150]}")
        return 0
    rendered = render_index(index(text), len(all_units))
    if args.check:
        same = INDEX.exists() and INDEX.read_text() == rendered
        print("index is current" if same else f"{INDEX} differs from the notes: rerun without --check")
        return 0 if same else 1
    INDEX.parent.mkdir(parents=True, exist_ok=True)
    INDEX.write_text(rendered)
    print(f"wrote {INDEX}: {len(index(text))} entries of {len(all_units)} units")
    return 0


if __name__ == "__main__":
    sys.exit(main())
