"""Symbolic derivations of the notes' results, with sympy.

``import camtheory`` never loads sympy; ``import camtheory.symbolic`` does.
Each submodule covers one topic. A derivation function returns the sympy
objects the book displays (a dict of ``Eq`` objects and matrices, in the
order of the derivation), and a ``check_*`` function proves it, returning
True or raising AssertionError with the identity that failed:

======================  =========================================  ============================  ==========================
module                  derivation                                 numeric module (chapter)      check
======================  =========================================  ============================  ==========================
:mod:`.pinhole`         pinhole sign, thin lens                    ``camtheory.pinhole`` (1)     ``check_pinhole``,
                                                                                                 ``check_thin_lens``
:mod:`.collinearity`    eqs. 1-4, the collinearity equations       ``camtheory.frames`` (2)      ``check_collinearity``
:mod:`.homogeneous`     eqs. 5-10, P = W M, det(W R); points at    ``camtheory.camera`` (3)      ``check_homogeneous``,
                        infinity, lines, centre, rays; the                                       ``check_projective_geometry``,
                        hierarchy of cameras                                                     ``check_camera_hierarchy``
:mod:`.approximations`  weak perspective, orthographic, scaled     ``camtheory.approximations``  ``check_weak_perspective``
                        orthographic, para-perspective, their      (4)                           and four more
                        errors
:mod:`.affine`          Taylor expansion, eq. 17, non-perspective  ``camtheory.affine`` (5)      ``check_taylor`` and three
                        camera, parameter count                                                  more
:mod:`.rotations`       Euler, Rodrigues (derived step by step),   ``camtheory.rotations`` (6)   ``check_rotations``,
                        quaternion, q v q*                                                       ``check_rodrigues_derivation``,
                                                                                                 ``check_quaternion_rotation``
:mod:`.invariants`      cross ratio, pencils, Chasles              ``camtheory.invariants`` (7)  ``check_invariants``
:mod:`.real_cameras`    the distortion Jacobian, the back-         ``camtheory.distortion``,     ``check_distortion_jacobian``,
                        projected plane and cone, the sign of      ``camtheory.finite`` (9)      ``check_back_projection``,
                        the depth                                                                ``check_depth_sign``
:mod:`.errata`          the notes' mistakes, each with a proof     (all)                         ``check_errata``
======================  =========================================  ============================  ==========================

Two modules are named after the derivation rather than after their numeric
twin: ``collinearity`` derives what :mod:`camtheory.frames` computes (the
chain of frames that ends in the collinearity equations), and ``homogeneous``
derives what :mod:`camtheory.camera` computes (the homogeneous form
``P = W M``).

:func:`derivations` and :func:`checks` list them by name; :func:`check_all`
runs every check. The book calls ``init_printing(use_latex='mathjax')``
itself; everything returned here renders with ``sympy.latex``, and
:func:`show` displays a result under a label that says what it is.
"""

from . import affine, approximations, collinearity, errata, homogeneous, invariants, pinhole, real_cameras, rotations

__all__ = [
    "affine", "approximations", "collinearity", "errata", "homogeneous", "invariants", "pinhole", "real_cameras",
    "rotations",
    "derivations", "checks", "check_all", "show",
]

# name: (derivation, check), in the order of the notes.
_REGISTRY = {
    "pinhole": (pinhole.pinhole, pinhole.check_pinhole),
    "thin_lens": (pinhole.thin_lens, pinhole.check_thin_lens),
    "collinearity": (collinearity.collinearity, collinearity.check_collinearity),
    "homogeneous": (homogeneous.homogeneous_form, homogeneous.check_homogeneous),
    "projective_geometry": (homogeneous.projective_geometry, homogeneous.check_projective_geometry),
    "weak_perspective": (approximations.weak_perspective, approximations.check_weak_perspective),
    "orthographic": (approximations.orthographic, approximations.check_orthographic),
    "scaled_orthographic": (approximations.scaled_orthographic, approximations.check_scaled_orthographic),
    "paraperspective": (approximations.paraperspective, approximations.check_paraperspective),
    "taylor": (affine.taylor, affine.check_taylor),
    "non_perspective": (affine.non_perspective, affine.check_non_perspective),
    "parameter_count": (affine.parameter_count, affine.check_parameter_count),
    "approximation_error": (approximations.approximation_error, approximations.check_approximation_error),
    "rotations": (rotations.rotations, rotations.check_rotations),
    "rodrigues_derivation": (rotations.rodrigues_derivation, rotations.check_rodrigues_derivation),
    "quaternion_rotation": (rotations.quaternion_rotation, rotations.check_quaternion_rotation),
    "invariants": (invariants.invariants, invariants.check_invariants),
    "distortion_jacobian": (real_cameras.distortion_jacobian, real_cameras.check_distortion_jacobian),
    "back_projection": (real_cameras.back_projection, real_cameras.check_back_projection),
    "depth_sign": (real_cameras.depth_sign, real_cameras.check_depth_sign),
}


def derivations():
    """Return the derivation functions by name, in the order of the notes.

    Returns
    -------
    dict of str to callable
        Each callable takes no argument and returns a dict of sympy objects;
        its docstring says in plain words what is derived.
    """
    return {name: pair[0] for name, pair in _REGISTRY.items()}


def checks():
    """Return the check functions by name: the derivations' checks, plus ``"eq17"`` and ``"errata"``.

    Returns
    -------
    dict of str to callable
        Each callable takes no argument and returns True or raises AssertionError.
    """
    out = {name: pair[1] for name, pair in _REGISTRY.items()}
    out["eq17"] = affine.check_eq17
    out["camera_hierarchy"] = homogeneous.check_camera_hierarchy
    out["errata"] = errata.check_errata
    return out


def check_all():
    """Run every check; returns True or raises the first AssertionError."""
    for check in checks().values():
        check()
    return True


def show(label, expr, order=None):
    """Display a labelled result in a notebook: "label:  expr", typeset as LaTeX.

    The book's pages use it so that every displayed expression says what it
    is (``show("weak perspective, rank of J", pc["rank"])``) instead of a bare
    formula followed by "checked: True".

    Parameters
    ----------
    label : str
        Plain words (no TeX); shown upright before the expression.
    expr : sympy object or str
        The expression; a str is taken as LaTeX as it is.
    order : str, optional
        Passed to ``sympy.latex`` (``"none"`` keeps the order of a sum built
        with ``evaluate=False``).

    Returns
    -------
    None
        The result is displayed (``IPython.display.display``), so that several
        ``show`` calls in one cell all appear.
    """
    import sympy as sp
    from IPython.display import Math, display

    if not isinstance(label, str) or not label.strip():
        raise ValueError(f"label must be a non-empty str, got {label!r}")
    tex = expr if isinstance(expr, str) else sp.latex(expr, order=order)
    safe = label.replace("\\", "").replace("{", "(").replace("}", ")").replace("_", " ").replace("$", "")
    display(Math(labelled_tex(safe, tex)))


#: Above this many characters of label and (roughly) visible formula, :func:`show` puts the label on a line of its
#: own above the formula, so that the display fits the book's 688-pixel column.
ONE_LINE_CHARS = 70


def labelled_tex(label, tex):
    """The TeX of a labelled display: ``label: tex`` on one line, or the label above the formula when they are long."""
    import re

    visible = re.sub(r"\\[a-zA-Z]+|[{}^_&]|\\\\", "", tex)  # commands, braces and alignment take no width
    if len(label) + len(visible) <= ONE_LINE_CHARS:
        return rf"\text{{{label}:}}\quad {tex}"
    return rf"\begin{{gathered}}\text{{{label}:}}\\ {tex}\end{{gathered}}"
