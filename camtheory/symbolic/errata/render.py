"""The errata as MyST markdown: the generated part of the book's errata page (book/errata.md)."""

__all__ = ["errata_markdown"]


def errata_markdown(records, heading_level=2, labels=True):
    """Render the errata as MyST markdown, one section per erratum, math in $...$.

    Parameters
    ----------
    records : sequence of Erratum
        The errata, in the order they are numbered (E1, E2, ...).
    heading_level : int
        Markdown heading level of each erratum (2 gives ``## ...``).
    labels : bool
        If True, each section is preceded by a MyST target ``(erratum-<id>)=``
        so that other pages can link to it.

    Returns
    -------
    str
        The markdown text; it does not include a page title.
    """
    if not (isinstance(heading_level, int) and 1 <= heading_level <= 6):
        raise ValueError(f"heading_level must be an integer from 1 to 6, got {heading_level!r}")
    hashes = "#" * heading_level
    parts = []
    for i, e in enumerate(records, start=1):
        where = e.section + (f", {e.equation}" if e.equation else "")
        block = []
        if labels:
            block.append(f"(erratum-{e.id})=")
        block += [
            f"{hashes} E{i}. {e.title}",
            "",
            f"**Where:** {where} ({e.kind})",
            "",
            f"**The notes:** {e.notes}",
            "",
            f"**Correct:** {e.correct}",
            "",
            f"**Why:** {e.explanation}",
            "",
            f"**Proof:** `{e.check.__module__}.{e.check.__name__}()` returns True.",
        ]
        parts.append("\n".join(block))
    return "\n\n".join(parts) + "\n"
