"""Build the book from a clean clone with camtheory installed non-editable from another checkout.

The book must not depend on where camtheory is installed: its interactive 3-D views must land in
the book being built, and every page must build with -W. This script proves it the slow way:

1. clones the repository twice into a temporary folder, at the same commit: ``installed/``, the
   checkout camtheory is installed from, and ``book/``, the clean clone whose book is built;
2. makes a virtual environment, installs the pinned requirements (without ``-e .``), then
   camtheory itself from ``installed/`` as a normal, non-editable package, and deletes
   ``installed/`` so that nothing can point back at it;
3. builds ``book/`` as ``make book`` does (scripts/build_book.py, parallel ``jupyter-book build``) with
   ``--path-output OUT -W -n --keep-going``;
4. checks that the build succeeded, that camtheory was imported from site-packages, that every
   iframe of the HTML has its target, and that every interactive view the chapters embed is there;
5. grades the instructor solution of exercise 6 with the installed ``camtheory grade``, run from a
   folder outside the clone and given ``--course`` (the clone): it must score full marks.

Usage (from the repository; takes a few minutes, most of it the pip install and the build)::

    python scripts/check_installed_build.py                 # the committed HEAD
    python scripts/check_installed_build.py --ref BRANCH --keep /tmp/installed-build

Exit status 0 when every check passes. Only committed work is checked (the clones are of `--ref`).
"""

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def run(cmd, **kwargs):
    print("+", " ".join(str(c) for c in cmd), flush=True)
    return subprocess.run([str(c) for c in cmd], check=True, **kwargs)


#: Run in the new environment: the book extension's own iframe check on the built HTML, as JSON.
CHECK = """
import json, sys
from pathlib import Path
sys.path.insert(0, sys.argv[2])
from interactive_views import missing_iframe_targets, page_urls
html = Path(sys.argv[1])
pages = page_urls(html)
embedded = sorted({src for _page, sources, _links in pages for src in sources})
print(json.dumps({"missing": missing_iframe_targets(html, pages), "embedded": embedded,
                  "views": sorted(p.name for p in (html / "interactive").glob("*.html"))}))
"""


def requirements_without_self(path, out):
    lines = [line for line in Path(path).read_text().splitlines() if not line.strip().startswith("-e")]
    Path(out).write_text("\n".join(lines) + "\n")
    return out


#: Run in the new environment: the instructor's solution of one exercise, written from the course's sources.
SOLUTION = """
import sys
from pathlib import Path
from camtheory.grading.testing import variant_notebook
variant_notebook(sys.argv[1], Path(sys.argv[2]), variant="solution", exercises_dir=Path(sys.argv[3]))
"""


def grade_from_the_install(venv, course, work, env):
    """`camtheory grade` of the installed package, run outside the course, finds it through --course alone."""
    failures = []
    outside = work / "grading"
    outside.mkdir()
    notebook = outside / "ch6_rotations.ipynb"
    subprocess.run([venv / "bin" / "python", "-c", SOLUTION, "ch6_rotations", notebook, course / "exercises"],
                   cwd=outside, env=env, check=True)
    report = outside / "grades.json"
    graded = subprocess.run([venv / "bin" / "camtheory", "grade", notebook, "--report", report,
                             "--course", course, "--quiet"], cwd=outside, env=env)
    if graded.returncode:
        return [f"camtheory grade --course {course} exited with status {graded.returncode}"]
    row = json.loads(report.read_text())["submissions"][0]
    print(f"camtheory grade from the install: {row['status']}, {row['score']} of {row['max_score']}")
    if row["status"] != "graded" or row["score"] != row["max_score"] or not row["max_score"]:
        failures.append(f"the instructor solution graded from the install scored {row['score']} of "
                        f"{row['max_score']} ({row['status']}: {row.get('reason', '')})")
    return failures


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--ref", default="HEAD", help="commit or branch to check (default HEAD)")
    parser.add_argument("--python", default="python3.11", help="interpreter for the virtual environment")
    parser.add_argument("--keep", type=Path, help="work in this folder and keep it (default: a temporary one)")
    args = parser.parse_args(argv)

    work = args.keep or Path(tempfile.mkdtemp(prefix="camtheory-installed-build-"))
    if work.exists() and any(work.iterdir()):
        sys.exit(f"{work} is not empty")
    work.mkdir(parents=True, exist_ok=True)
    commit = subprocess.run(["git", "-C", ROOT, "rev-parse", args.ref], check=True, capture_output=True,
                            text=True).stdout.strip()
    installed, book, venv, out = work / "installed", work / "book", work / "venv", work / "out"
    failures = []
    try:
        for clone in (installed, book):
            run(["git", "clone", "--quiet", "--no-hardlinks", ROOT, clone])
            run(["git", "-C", clone, "checkout", "--quiet", commit])
        run([args.python, "-m", "venv", venv])
        pip = [venv / "bin" / "python", "-m", "pip", "install", "--quiet"]
        run(pip + ["-r", requirements_without_self(book / "requirements.txt", work / "requirements.txt")])
        run(pip + ["--no-deps", installed])  # a normal install: a copy in site-packages
        shutil.rmtree(installed)

        env = dict(os.environ, PYVISTA_OFF_SCREEN="true", MPLBACKEND="Agg",
                   VTK_DEFAULT_OPENGL_WINDOW="vtkEGLRenderWindow")
        env.pop("CAMTHEORY_INTERACTIVE_DIR", None)
        env.pop("PYTHONPATH", None)
        where = subprocess.run([venv / "bin" / "python", "-c", "import camtheory; print(camtheory.__file__)"],
                               cwd=work, env=env, check=True, capture_output=True, text=True).stdout.strip()
        print(f"camtheory is imported from {where}")
        if "site-packages" not in where:
            failures.append(f"camtheory is imported from {where}, not from site-packages")

        build = subprocess.run([venv / "bin" / "python", book / "scripts" / "build_book.py", book,
                                "--path-output", out, "-W", "-n", "--keep-going"], cwd=work, env=env)
        if build.returncode:
            failures.append(f"jupyter-book build -W -n exited with status {build.returncode}")

        html = out / "_build" / "html"
        found = json.loads(subprocess.run([venv / "bin" / "python", "-c", CHECK, html, book / "book" / "_ext"],
                                          cwd=work, env=env, check=True, capture_output=True, text=True).stdout)
        failures += [f"{page}: iframe target {src} is missing" for page, src in found["missing"]]
        views = found["views"]
        print(f"iframes in the book: {found['embedded']}; views in _build/html/interactive: {views}")
        if not found["embedded"]:
            failures.append("no page embeds an interactive view: nothing was checked")
        written = sorted(p.name for p in (book / "book" / "_generated" / "interactive").glob("*.html"))
        if written != views:
            failures.append(f"views written into the clone {written} differ from the views in the build {views}")

        failures += grade_from_the_install(venv, book, work, env)
    finally:
        if args.keep is None and not failures:
            shutil.rmtree(work, ignore_errors=True)
    if failures:
        print(f"\nFAILED ({commit[:12]}, work folder kept: {work}):", *failures, sep="\n  ")
        return 1
    print(f"\nOK: {commit[:12]} builds with -W -n from a clean clone, camtheory installed non-editable, "
          "every interactive view is in the build, and camtheory grade works from the install given --course")
    return 0


if __name__ == "__main__":
    sys.exit(main())
