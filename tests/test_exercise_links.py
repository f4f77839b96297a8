"""The notebooks' links to the book work where a notebook is opened (issue 22, item 2).

Three places: `make lab` (JupyterLab serving the repository, the book built into _build/html), the student release
(links to the course's book_url), and the book's own downloads (the release's notebooks). Every link of every
notebook is resolved: to a page of the table of contents and a section label of that page's source, and, when the
book has been built here, to the built file and the element with that id. scripts/check_readme_workflow.py does the
same against a real build and a real Jupyter server.
"""

import json
import posixpath
import re
import zipfile
from pathlib import Path

import pytest

from camtheory.cli import main
from camtheory.grading.course import Course
from camtheory.grading.diagnose import describe_misconception
from camtheory.grading.notebook import markdown_links
from camtheory.grading.release import book_downloads

ROOT = Path(__file__).resolve().parents[1]
BUILT = ROOT / "_build" / "html"
TOC = (ROOT / "_toc.yml").read_text(encoding="utf-8")
URL = "https://books.example.org/camtheory/"
#: Links of the hints to the book, in the instructor sources.
SOURCE_LINKS = sum(p.read_text(encoding="utf-8").count("]({{ book }}/") for p in (ROOT / "exercises" / "src").glob("*.md"))


def _labels(page):
    source = ROOT / "book" / f"{page}.md"
    return set(re.findall(r"^\(([A-Za-z0-9_-]+)\)=\s*$", source.read_text(encoding="utf-8"), flags=re.M))


def _resolve(book_relative, where):
    """Assert that `book/<page>.html#<label>` (relative to the book's root) is a section of the book."""
    path, _, label = book_relative.partition("#")
    assert label, f"{where}: {book_relative} names no section"
    folder, page = posixpath.split(path)
    assert folder == "book" and page.endswith(".html"), f"{where}: {book_relative} is not a chapter page"
    page = page[: -len(".html")]
    assert f"file: book/{page}\n" in TOC, f"{where}: {page} is not in the table of contents"
    assert label in _labels(page), f"{where}: book/{page}.md has no label {label}"
    if (BUILT / "index.html").is_file():  # the book is built here: the file and the anchor too
        html = (BUILT / path).read_text(encoding="utf-8")
        assert f'id="{label}"' in html, f"{where}: {path} has no element with id {label}"


def _links(notebook_path):
    return markdown_links(json.loads(Path(notebook_path).read_text(encoding="utf-8")))


def test_make_lab_serves_the_repository_and_opens_the_exercises():
    makefile = (ROOT / "Makefile").read_text(encoding="utf-8")
    assert re.search(r"^LAB_ROOT := \.$", makefile, flags=re.M)
    recipe = makefile.split("\nlab:", 1)[1].split("\n\n", 1)[0]
    assert "--ServerApp.root_dir=$(LAB_ROOT)" in recipe and "/lab/tree/exercises" in recipe
    assert "_build/html/index.html" in recipe.splitlines()[0]  # the book exists before the links are followed


def test_every_link_of_the_committed_notebooks_stays_in_the_lab_and_names_a_section_of_the_book():
    count = 0
    for notebook in sorted((ROOT / "exercises").glob("*.ipynb")):
        for cell, text, target in _links(notebook):
            where = f"{notebook.name}, cell {cell + 1} ({text})"
            assert not target.startswith(("http:", "https:")), f"{where}: {target}"
            # Relative to the notebook's folder, inside the server's root (the repository): no "Could not find path".
            inside = posixpath.normpath(posixpath.join("exercises", target))
            assert not inside.startswith("../"), f"{where}: {target} leaves the repository"
            assert inside.startswith("_build/html/book/"), f"{where}: {target} is not the built book"
            _resolve(inside[len("_build/html/"):], where)
            count += 1
    assert count == SOURCE_LINKS > 40


def _release(tmp_path, *extra):
    target = tmp_path / "release"
    assert main(["exercises", "release", str(target), "--course", str(ROOT), *extra]) == 0
    return target


def test_the_release_links_every_hint_to_the_course_book_url(tmp_path):
    release = _release(tmp_path, "--book-url", URL)
    count = 0
    for notebook in sorted(release.glob("*.ipynb")):
        for cell, text, target in _links(notebook):
            where = f"{notebook.name}, cell {cell + 1} ({text})"
            assert target.startswith(URL + "book/"), f"{where}: {target}"
            _resolve(target[len(URL):], where)
            count += 1
    assert count == SOURCE_LINKS > 40


def test_a_release_without_a_book_address_warns_and_names_the_sections_without_dead_links(tmp_path, capsys):
    release = _release(tmp_path)
    assert "warning: the course names no book_url" in capsys.readouterr().err
    for notebook in sorted(release.glob("*.ipynb")):
        text = notebook.read_text(encoding="utf-8")
        assert _links(notebook) == [] and "_build" not in text, notebook.name
        assert "Book: chapter" in text  # the section is still named


def test_the_books_downloads_are_the_release_notebooks_with_the_same_links(tmp_path):
    course = Course.find(ROOT)
    course.book_url = URL
    made = book_downloads(course, tmp_path / "downloads")
    alone = sorted((tmp_path / "downloads" / "notebooks").glob("*.ipynb"))
    assert [p.name for p in alone] == sorted(p.name for p in made.files if p.suffix == ".ipynb")
    with zipfile.ZipFile(tmp_path / "downloads" / "camtheory-exercises.zip") as zf:
        for notebook in alone:
            assert zf.read(f"camtheory-exercises/{notebook.name}") == notebook.read_bytes()
        assert any(n.endswith(".whl") for n in zf.namelist())
    for notebook in alone:
        for cell, text, target in _links(notebook):
            _resolve(target[len(URL):], f"download {notebook.name}, cell {cell + 1}")


@pytest.mark.parametrize("url", [URL, URL.rstrip("/")])
def test_feedback_links_a_misconception_to_its_section_in_the_served_book(url):
    exercises = Course.find(ROOT).exercises()
    for ex in exercises.values():
        for task in ex.tasks:
            for m in task.misconceptions:
                link = describe_misconception(m, url)["url"]
                assert link.startswith(URL + "book/")
                _resolve(link[len(URL):], f"{task.function}: {m.name}")


def test_every_page_of_the_book_offers_the_release_notebooks_not_the_repositorys():
    offered = []
    for page in sorted((ROOT / "book").glob("*.md")):
        for target in re.findall(r"\{download\}`[^`<]*<([^>]+\.ipynb)>`", page.read_text(encoding="utf-8")):
            if target == f"_notebooks/{page.stem}.ipynb":
                continue  # the page itself as a notebook (book/_ext/chapter_notebooks.py), not an exercise
            assert target.startswith("_generated/downloads/notebooks/"), f"{page.name} offers {target}"
            offered.append(target)
    assert len(offered) >= 7  # each chapter's graded notebook (the Exercises page builds its table in code)
    config = (ROOT / "_config.yml").read_text(encoding="utf-8")
    assert "exercise_downloads: book/_ext" in config  # the extension that writes them before any page is read
