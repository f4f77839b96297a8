"""Shared fixtures of the test suite: a seeded random generator, and the 3-D scene helpers of the figure tests.

The reference scenes (the chapter tests' camera, the adversarial matrix's scene) are declared once,
in tests/reference.py, which test modules import: their parametrize lists need the values at import.
"""

import numpy as np
import pytest

#: Seed of the ``rng`` fixture: every test that takes it draws the same numbers.
RNG_SEED = 20240517


@pytest.fixture
def calls_of(monkeypatch):
    """``calls_of(module, name)``: the list of argument tuples of every later call of ``module.name``.

    For tests that an argument is checked once: the check is wrapped where the
    calling module looks it up, and still runs.
    """

    def record(module, name):
        seen, original = [], getattr(module, name)

        def recording(*args, **kwargs):
            seen.append(args)
            return original(*args, **kwargs)

        monkeypatch.setattr(module, name, recording)
        return seen

    return record


@pytest.fixture
def rng():
    """A fresh random generator, seeded with :data:`RNG_SEED`."""
    return np.random.default_rng(RNG_SEED)


@pytest.fixture(scope="session")
def scene():
    """``camtheory.figures._scene``, the pyvista building blocks; tests that take it are skipped without pyvista."""
    pytest.importorskip("pyvista")
    from camtheory.figures import _scene

    return _scene


@pytest.fixture(scope="session")
def assert_picture():
    """A check that a rendered image is a real picture: RGB(A) bytes, not blank, with many colours."""

    def check(img):
        assert img.ndim == 3 and img.shape[2] in (3, 4) and img.dtype == np.uint8
        assert img.std() > 10  # not a blank window
        assert len(np.unique(img.reshape(-1, img.shape[2]), axis=0)) > 50

    return check


@pytest.fixture(scope="session")
def render(scene):
    """Render a pyvista plotter to an image array (see ``scene.render``), then close it."""

    def run(pl):
        img = scene.render(pl)
        pl.close()
        return img

    return run


@pytest.fixture(scope="module", params=[True, False], ids=["fork-server", "process-per-submission"])
def fork_server(request):
    """Both ways the grader starts its sandboxed children: forked from a warm zygote, or a fresh process each.

    The grading tests that take it (the hostile, untrusted and integrity suites) run unchanged on both paths.
    """
    from camtheory.grading import forkserver

    if request.param and not forkserver.available():
        pytest.skip("this platform has no fork server (Linux with pidfds): the process path alone is used")
    return request.param


@pytest.fixture(scope="module")
def path_flags(fork_server):
    """The `camtheory grade` flags of the path `fork_server` names."""
    return [] if fork_server else ["--process-per-submission"]
