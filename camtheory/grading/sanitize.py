"""Every string that reaches a report, a terminal or a spreadsheet is made harmless here.

Submissions control a lot of text: file names, exception messages, printed
output, metadata. Before any of it is stored in a report row it is cleaned
(:meth:`camtheory.grading.row.Record.cleaned`):

* control characters (C0 and C1, DEL), lone surrogates and the bidirectional
  overrides that can disguise text are written as visible escapes
  (``\\x1b``, ``\\udc80``, ``\\u202e``), so a message cannot draw a fake
  line in the terminal summary, break a UTF-8 file, or reorder a cell;
* newlines are kept only in the captured output, where they belong, and
  escaped everywhere else.

CSV cells are also neutralised for spreadsheets (OWASP's rule): a cell
that begins with ``=``, ``+``, ``-``, ``@``, a tab or a carriage return is
prefixed with a single quote, so it is never run as a formula.
"""

import re

_BIDI = "\u061c\u200e\u200f\u202a\u202b\u202c\u202d\u202e\u2066\u2067\u2068\u2069"
_UNSAFE = re.compile(f"[\x00-\x09\x0b-\x1f\x7f-\x9f\ud800-\udfff{_BIDI}]")
_UNSAFE_NL = re.compile(f"[\x00-\x1f\x7f-\x9f\ud800-\udfff{_BIDI}]")
FORMULA_START = ("=", "+", "-", "@", "\t", "\r")


def _escape(m):
    ch = m.group(0)
    code = ord(ch)
    if code == 0x0A:
        return "\\n"
    if code == 0x09:
        return "\\t"
    if code == 0x0D:
        return "\\r"
    if code <= 0xFF:
        return f"\\x{code:02x}"
    return f"\\u{code:04x}"


def clean_text(text, keep_newlines=False):
    """`text` with every unsafe character written as a visible escape."""
    if not isinstance(text, str):
        text = str(text)
    return (_UNSAFE if keep_newlines else _UNSAFE_NL).sub(_escape, text)


def csv_cell(value):
    """A CSV cell: numbers as they are; text cleaned and neutralised against formula injection."""
    if value is None:
        return ""
    if isinstance(value, bool):
        return str(value)
    if isinstance(value, (int, float)):
        return value
    raw = value if isinstance(value, str) else str(value)
    text = clean_text(raw)
    return "'" + text if raw.startswith(FORMULA_START) or text.startswith(FORMULA_START) else text
