"""The parallel book build (scripts/build_book.py, called by `make book`) and its one Sphinx fix."""

import importlib
import importlib.util
import types
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


def _load(name, path):
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def build_book():
    pytest.importorskip("jupyter_book")
    return _load("build_book", ROOT / "scripts" / "build_book.py")


def test_make_book_builds_through_the_parallel_script_with_warnings_as_errors():
    recipe = (ROOT / "Makefile").read_text().split("\nbook:", 1)[1].split("\n\n", 1)[0]
    assert "scripts/build_book.py . -W -n --keep-going" in recipe
    assert "jupyter-book build" not in recipe


def test_jobs_default_to_the_cpus_capped_at_four(build_book):
    assert build_book.book_jobs({}, cpus=2) == 2
    assert build_book.book_jobs({}, cpus=1) == 1
    assert build_book.book_jobs({}, cpus=64) == 4
    assert build_book.book_jobs({"CAMTHEORY_BOOK_JOBS": "3"}, cpus=2) == 3


@pytest.mark.parametrize("raw", ["0", "-2", "two", "", "1.5"])
def test_a_bad_job_count_is_refused_by_name(build_book, raw):
    with pytest.raises(ValueError, match=r"CAMTHEORY_BOOK_JOBS must be a whole number >= 1, got " + repr(raw)):
        build_book.book_jobs({"CAMTHEORY_BOOK_JOBS": raw})


def test_every_page_is_its_own_chunk_in_order(build_book):
    pages = [f"book/{i:02d}" for i in range(17)]
    assert build_book.one_page_chunks(pages, 2) == [[p] for p in pages]
    # Sphinx's own rule would have put the first eight pages (the heavy chapters) into one process
    from sphinx.util.parallel import make_chunks
    assert make_chunks(pages, 2)[0] == pages[:8]


def test_an_undeclared_extension_is_declared_safe_and_still_set_up(build_book):
    calls = []
    module = types.SimpleNamespace(setup=lambda app: calls.append(app))  # returns None, as the real ones do
    build_book.declare_parallel_safe(module)
    assert module.setup("app") == {"parallel_read_safe": True, "parallel_write_safe": True}
    assert calls == ["app"]

    versioned = types.SimpleNamespace(setup=lambda app: {"version": "1.0", "parallel_read_safe": False})
    build_book.declare_parallel_safe(versioned)
    assert versioned.setup(None) == {"version": "1.0", "parallel_read_safe": True, "parallel_write_safe": True}


def test_the_undeclared_extensions_are_installed_and_still_undeclared(build_book):
    """When an upgrade makes one declare itself, it leaves UNDECLARED (and the reason written there goes)."""
    for name in build_book.UNDECLARED:
        module = importlib.import_module(name)
        source = Path(module.__file__).read_text()
        assert "parallel_read_safe" not in source, f"{name} now declares its parallel safety itself"


def test_viewcode_forgets_a_module_no_object_links_to():
    ext = _load("camtheory_sphinx", ROOT / "book" / "_ext" / "camtheory_sphinx.py")
    modules = {
        "camtheory.images": ("code", {"f": ("def", 1, 2)}, {}, "camtheory.images"),  # looked up, nothing linked
        "camtheory.camera": ("code", {"Camera": ("class", 1, 9)}, {"Camera": "book/api"}, "camtheory.camera"),
        "camtheory.broken": False,  # could not be analysed: viewcode skips it itself
    }
    assert ext.drop_unlinked_sources(modules) == ["camtheory.images"]
    assert sorted(modules) == ["camtheory.broken", "camtheory.camera"]
    assert ext.drop_unlinked_sources(modules) == []


def test_sidebar_toggles_get_a_name():
    ext = _load("camtheory_sphinx", ROOT / "book" / "_ext" / "camtheory_sphinx.py")
    html = ('<li class="toctree-l1 has-children"><a href="x.html">3. A chapter</a><details><summary><span '
            'class="toctree-toggle" role="presentation"><i class="fa-solid fa-chevron-down"></i></span></summary>'
            '<ul><li><a href="y.html">3.6. Its second page</a></li></ul></details></li>')
    named = ext.name_toggles(html)
    assert '<summary aria-label="Show or hide the pages of this chapter">' in named
    assert named.count("<summary") == 1 and ext.name_toggles(named) == named  # once, and idempotent

    calls = []
    context = {"generate_toctree_html": lambda *a, **k: calls.append((a, k)) or html}
    ext._name_sidebar_toggles(None, "page", "page.html", context, None)
    assert "aria-label" in context["generate_toctree_html"]("sidebar", startdepth=1)
    assert calls == [(("sidebar",), {"startdepth": 1})]
