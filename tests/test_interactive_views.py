"""Where the interactive 3-D views go: into the book being built, never where camtheory is installed.

The book's Sphinx extension (book/_ext/interactive_views.py) names the views' folder to the kernels that
execute the chapters, through $CAMTHEORY_INTERACTIVE_DIR, and fails a -W build when a page embeds a view
that is not in the build. These tests check that path logic quickly; the slow proof, a clean clone built
with camtheory installed non-editable from another checkout, is scripts/check_installed_build.py.
"""

import importlib.util
import os
from pathlib import Path
from types import SimpleNamespace

import pytest
import yaml

from camtheory import figures
from camtheory.figures import _style

ROOT = Path(__file__).resolve().parents[1]
_spec = importlib.util.spec_from_file_location("interactive_views", ROOT / "book" / "_ext" / "interactive_views.py")
ext = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(ext)


def test_views_go_to_the_named_folder_while_a_book_is_built(monkeypatch, tmp_path):
    monkeypatch.setenv(figures.INTERACTIVE_DIR_ENV, str(tmp_path / "views"))
    assert figures.interactive_dir() == tmp_path / "views"


def test_views_go_to_the_working_directory_otherwise(monkeypatch, tmp_path):
    monkeypatch.delenv(figures.INTERACTIVE_DIR_ENV, raising=False)
    monkeypatch.chdir(tmp_path)
    assert figures.interactive_dir() == tmp_path / "interactive"


def test_no_figure_module_derives_a_folder_from_where_camtheory_is_installed():
    for path in (ROOT / "camtheory" / "figures").glob("*.py"):
        text = path.read_text()
        assert "__file__" not in text, f"{path.name} derives a path from its own location"


def test_the_extension_names_the_book_folder_to_the_kernels(monkeypatch, tmp_path):
    monkeypatch.delenv(figures.INTERACTIVE_DIR_ENV, raising=False)
    config = SimpleNamespace(html_extra_path=["book/_generated"])
    ext._name_views_dir(SimpleNamespace(confdir=str(tmp_path)), config)
    named = Path(os.environ[figures.INTERACTIVE_DIR_ENV])
    assert named == (tmp_path / "book" / "_generated" / "interactive").resolve() and named.is_dir()
    assert ext.INTERACTIVE_DIR_ENV == figures.INTERACTIVE_DIR_ENV


def test_the_book_copies_that_folder_to_where_its_iframes_point():
    # _config.yml copies html_extra_path[0] to the site root; chapters are built to _build/html/book/, and
    # interactive_iframe points from there to ../interactive/, the extension's VIEWS folder.
    config = yaml.safe_load((ROOT / "_config.yml").read_text())
    assert "interactive_views" in config["sphinx"]["local_extensions"]
    extra = config["sphinx"]["config"]["html_extra_path"]
    assert ext.views_dir(ROOT, extra) == (ROOT / "book" / "_generated" / ext.VIEWS).resolve()
    src = ext.iframe_sources(figures.interactive_iframe("a_view", "A view")._repr_html_())
    assert src == [f"../{ext.VIEWS}/a_view.html"]
    assert ext.views_dir(ROOT, []) is None


def _site(tmp_path):
    (tmp_path / "interactive").mkdir()
    (tmp_path / "interactive" / "there.html").write_text("<html></html>")
    (tmp_path / "book").mkdir()
    (tmp_path / "book" / "page.html").write_text(
        '<p><iframe src="../interactive/there.html" title="ok"></iframe>'
        '<iframe title="missing" src="../interactive/gone.html"></iframe>'
        '<iframe src="https://example.org/x.html"></iframe><iframe src="/interactive/there.html#view"></iframe></p>')
    (tmp_path / "index.html").write_text('<iframe src="interactive/also_gone.html"></iframe>')
    return tmp_path


def test_missing_iframe_targets_are_found(tmp_path):
    site = _site(tmp_path)
    assert ext.missing_iframe_targets(site) == [("book/page.html", "../interactive/gone.html"),
                                                ("index.html", "interactive/also_gone.html")]
    (site / "interactive" / "gone.html").write_text("")
    (site / "interactive" / "also_gone.html").write_text("")
    assert ext.missing_iframe_targets(site) == []


def test_a_missing_view_is_a_build_warning(monkeypatch, tmp_path):
    warnings = []
    monkeypatch.setattr(ext, "logger", SimpleNamespace(warning=lambda msg, **kw: warnings.append((msg, kw))))
    app = SimpleNamespace(builder=SimpleNamespace(format="html"), outdir=str(_site(tmp_path)), confdir=str(tmp_path),
                          config=SimpleNamespace(html_extra_path=[]))
    ext._check_iframes(app, None)
    assert len(warnings) == 2 and "gone.html" in warnings[0][0] and warnings[0][1]["subtype"] == "iframe"
    warnings.clear()
    ext._check_iframes(app, RuntimeError("the build failed already"))
    ext._check_iframes(SimpleNamespace(builder=SimpleNamespace(format="latex"), outdir=app.outdir), None)
    assert warnings == []


def test_a_view_is_exported_to_the_named_folder(monkeypatch, tmp_path):
    pytest.importorskip("pyvista")
    from camtheory.figures import _scene
    from camtheory.figures import pinhole as fpinhole

    monkeypatch.setenv(figures.INTERACTIVE_DIR_ENV, str(tmp_path / "built"))
    monkeypatch.setattr(_scene, "INTERACTIVE_DIR", None)
    fig = fpinhole.image_planes_figure(interactive="planes_test")
    assert fig.axes and (tmp_path / "built" / "planes_test.html").is_file()
    assert _style.interactive_dir() == tmp_path / "built"


def test_a_missing_view_fails_a_sphinx_build_with_W(monkeypatch, tmp_path):
    # The extension in a real (tiny) Sphinx build: a page embeds interactive/view.html.
    from sphinx.cmd.build import build_main

    monkeypatch.setenv(figures.INTERACTIVE_DIR_ENV, "restored after the test")
    src = tmp_path / "src"
    src.mkdir()
    (src / "conf.py").write_text(f"import sys\nsys.path.insert(0, {str(ROOT / 'book' / '_ext')!r})\n"
                                 "extensions = ['interactive_views']\nhtml_extra_path = ['_generated']\n")
    (src / "index.rst").write_text('A page\n======\n\n.. raw:: html\n\n   <iframe src="interactive/view.html"></iframe>\n')
    assert build_main([str(src), str(tmp_path / "out1"), "-W", "-q", "-b", "html"]) != 0
    named = Path(os.environ[figures.INTERACTIVE_DIR_ENV])
    assert named == (src / "_generated" / "interactive").resolve()
    (named / "view.html").write_text("<html></html>")  # what a chapter's figure would have written
    assert build_main([str(src), str(tmp_path / "out2"), "-W", "-q", "-b", "html"]) == 0
    assert (tmp_path / "out2" / "interactive" / "view.html").is_file()
    # A view no page embeds any more (a chapter stopped drawing it) is left out of the build and deleted.
    (named / "stale.html").write_text("<html></html>")
    assert build_main([str(src), str(tmp_path / "out3"), "-W", "-q", "-b", "html"]) == 0
    assert sorted(p.name for p in (tmp_path / "out3" / "interactive").iterdir()) == ["view.html"]
    assert not (named / "stale.html").exists() and (named / "view.html").is_file()


def test_a_view_only_linked_to_is_still_referenced(tmp_path):
    site = tmp_path / "site"
    (site / "interactive").mkdir(parents=True)
    (site / "book").mkdir()
    for name in ("embedded", "linked", "stale"):
        (site / "interactive" / f"{name}.html").write_text(f'<a href="{name}.html">itself</a>')
    (site / "book" / "page.html").write_text('<iframe src="../interactive/embedded.html"></iframe>'
                                             '<a href="/interactive/linked.html#top">open alone</a>'
                                             '<a href="https://example.org/interactive/stale.html">elsewhere</a>')
    assert [p.name for p in ext.unreferenced_views(site)] == ["stale.html"]
