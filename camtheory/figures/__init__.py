"""Figures of the book: matplotlib plots and pyvista 3-D scenes.

One submodule per chapter (``pinhole``, ``frames``, ``camera``,
``approximations``, ``affine``, ``rotations``, ``invariants``); each public
function returns the object it draws (a :class:`matplotlib.figure.Figure`, or
a :class:`pyvista.Plotter` for ``*_scene`` functions) so that tests can check
it and a notebook cell can show it by returning it.

Importing this package is cheap: the submodules are loaded on first
attribute access (``camtheory.figures.pinhole``), and pyvista is imported only
when a 3-D function is called. Inside IPython, importing this package
registers a PNG formatter for matplotlib figures
(:func:`~camtheory.figures._style.register_notebook_display`), so a returned
figure is shown as an image even with ``MPLBACKEND=Agg``.

Shared helpers, private to the figures: :mod:`camtheory.figures._style`
(matplotlib style, palette), :mod:`camtheory.figures._objects` (the box and
the book's default camera that chapters 2-5 and 7 photograph) and
:mod:`camtheory.figures._scene` (pyvista scene building blocks). What a book
page needs of them is public here: :func:`default_camera`,
:func:`interactive_iframe` and :func:`scene_figure` (loaded on first use, as
it imports pyvista). Interactive views are written to :func:`interactive_dir`:
while the book is built, the book's own ``book/_generated/interactive``
(named by ``$CAMTHEORY_INTERACTIVE_DIR``, :data:`INTERACTIVE_DIR_ENV`).
"""

import importlib

from ._objects import default_camera
from ._style import (COLORS, INTERACTIVE_DIR_ENV, animation_html, interactive_dir, interactive_iframe,
                     register_notebook_display)

register_notebook_display()

__all__ = [
    "COLORS", "INTERACTIVE_DIR_ENV", "animation_html", "default_camera", "interactive_dir", "interactive_iframe",
    "register_notebook_display", "scene_figure",
]

#: Public names defined in a private module that imports pyvista: loaded on first access.
_LAZY = {"scene_figure": "._scene"}


def __getattr__(name):
    # Lazy submodules: `figures.pinhole` imports camtheory.figures.pinhole on first use.
    if name.startswith("__"):
        raise AttributeError(name)
    if name in _LAZY:
        value = getattr(importlib.import_module(_LAZY[name], __name__), name)
        globals()[name] = value
        return value
    try:
        module = importlib.import_module(f"{__name__}.{name}")
    except ModuleNotFoundError as exc:
        if exc.name != f"{__name__}.{name}":
            raise  # the submodule exists but one of its imports is missing: say so
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}") from None
    globals()[name] = module
    return module
