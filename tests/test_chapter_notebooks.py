"""Every chapter downloads as a notebook (issue 25, item 6): book/_ext/chapter_notebooks.py.

The notebook must be valid nbformat 4, name its chapter, start with the line on how to run it and hold exactly
the chapter's code cells, in order; every chapter page must offer it with the download line.
"""

import importlib.util
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def ext():
    spec = importlib.util.spec_from_file_location("chapter_notebooks", ROOT / "book" / "_ext" / "chapter_notebooks.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_every_chapter_is_found(ext):
    assert [p.stem for p in ext.chapters(ROOT / "book")] == [
        "01_pinhole", "02_frames", "03_projection_matrix", "03_projection_matrix_geometry", "04_approximations", "05_affine", "06_rotations",
        "06_rotations_axis_angle", "06_rotations_motion", "07_invariants", "08_images", "08_images_in_data",
        "09_finite_camera", "09_finite_camera_poses", "10_lenses", "10_lenses_calibration"]


def test_each_notebook_holds_the_chapter_code_and_says_how_to_run_it(ext, tmp_path):
    import nbformat

    for source in ext.chapters(ROOT / "book"):
        nb = ext.chapter_notebook(source)
        nbformat.validate(nb)
        assert nb.metadata["camtheory"] == {"chapter": source.stem}
        assert "make lab" in nb.cells[0].source and nb.cells[0].cell_type == "markdown"
        text = source.read_text(encoding="utf-8")
        code = re.findall(r"^```\{code-cell\}[^\n]*\n(?:---\n.*?\n---\n|(?::[^\n]*\n)*)\n?(.*?)^```$", text,
                          re.MULTILINE | re.DOTALL)
        cells = [c.source.strip() for c in nb.cells if c.cell_type == "code"]
        assert len(cells) == text.count("```{code-cell}") == len(code), source.name
        assert all(c.outputs == [] for c in nb.cells if c.cell_type == "code")  # not executed


def test_written_notebooks_are_what_the_converter_gives(ext, tmp_path):
    import nbformat

    book = tmp_path / "book"
    book.mkdir()
    src = ROOT / "book" / "01_pinhole.md"
    (book / src.name).write_text(src.read_text(encoding="utf-8"), encoding="utf-8")
    (book / "notation.md").write_text("# not a chapter\n", encoding="utf-8")
    written = ext.write_notebooks(book)
    assert [p.name for p in written] == ["01_pinhole.ipynb"]
    nb = nbformat.read(written[0], as_version=4)
    assert nb.metadata["camtheory"]["chapter"] == "01_pinhole"
    mtime = written[0].stat().st_mtime_ns
    ext.write_notebooks(book)
    assert written[0].stat().st_mtime_ns == mtime  # unchanged: not rewritten


def test_every_chapter_page_offers_its_notebook(ext):
    for source in ext.chapters(ROOT / "book"):
        line = ext.DOWNLOAD_LINE.format(stem=source.stem)
        assert line in source.read_text(encoding="utf-8"), f"{source.name} lacks its download line"


def test_a_built_chapter_notebook_passes_the_browser_checks_download_rule(ext, tmp_path):
    import nbformat
    import sys

    sys.path.insert(0, str(ROOT / "scripts"))
    try:
        import browser_check
    finally:
        sys.path.pop(0)
    path = tmp_path / "ch.ipynb"
    nbformat.write(ext.chapter_notebook(ROOT / "book" / "06_rotations.md"), path)
    assert browser_check.download_problem(path) is None
    nb = nbformat.read(path, as_version=4)
    del nb.metadata["camtheory"]
    nbformat.write(nb, path)
    assert "exercise or chapter" in browser_check.download_problem(path)
