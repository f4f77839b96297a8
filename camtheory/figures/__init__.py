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

Shared helpers: :mod:`camtheory.figures._style` (matplotlib style, palette)
and :mod:`camtheory.figures._scene` (pyvista scene building blocks).
"""

import importlib

from ._style import COLORS, animation_html, interactive_iframe, register_notebook_display

register_notebook_display()

__all__ = ["COLORS", "animation_html", "interactive_iframe", "register_notebook_display"]


def __getattr__(name):
    # Lazy submodules: `figures.pinhole` imports camtheory.figures.pinhole on first use.
    if name.startswith("__"):
        raise AttributeError(name)
    try:
        module = importlib.import_module(f"{__name__}.{name}")
    except ModuleNotFoundError as exc:
        if exc.name != f"{__name__}.{name}":
            raise  # the submodule exists but one of its imports is missing: say so
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}") from None
    globals()[name] = module
    return module
