r"""Errata of the source notes, as data, each with a proof.

Every :class:`Erratum` names the place in the notes (section and equation),
paraphrases what the notes say, states the correct version and why, and
carries a ``check``: a function that proves the correction with sympy (or
exact numbers) and returns True. :func:`errata_markdown` renders the list as
MyST markdown, math in ``$...$``, for the book's errata page;
:func:`check_errata` runs every proof.

The package has three parts: ``records`` (:class:`Erratum` and :data:`ERRATA`,
the data), ``proofs`` (the ``check_*`` functions that no derivation check of
another submodule already provides) and ``render`` (the markdown).

Statements of the notes that were checked and found correct (the
collinearity equations, eqs. 5-10 and 12-16, the quaternion and Rodrigues
matrices, the closed form of the Taylor Jacobian, the sign of the physical
pinhole, the cross-ratio invariances) are not errata; their proofs are the
derivation checks of the other submodules.
"""

from . import proofs, render
from .records import ERRATA, KINDS, Erratum  # noqa: F401 (KINDS: the allowed kinds of Erratum)

__all__ = ["Erratum", "ERRATA", "errata", "errata_markdown", "check_errata"]


def errata():
    """Return the errata records, in the order of the notes."""
    return ERRATA


def check_errata():
    """Run every erratum's proof. Returns True; raises AssertionError naming the erratum whose check failed."""
    for e in ERRATA:
        try:
            ok = e.check()
        except AssertionError as exc:
            raise AssertionError(f"erratum {e.id!r}: {exc}") from exc
        if ok is not True:
            raise AssertionError(f"erratum {e.id!r}: check returned {ok!r} instead of True")
    return True


def errata_markdown(heading_level=2, labels=True):
    """The errata of :data:`ERRATA` as MyST markdown (see :func:`camtheory.symbolic.errata.render.errata_markdown`)."""
    return render.errata_markdown(ERRATA, heading_level, labels)


def __getattr__(name):
    # The proofs lived in this module before it was split: camtheory.symbolic.errata.check_det_wr still works.
    if name in proofs.__all__:
        return getattr(proofs, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
