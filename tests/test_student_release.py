"""The student release, as a student downloads and installs it (issue 22, item 1).

The release is the notebooks, a README, a requirements file and the course's checker, a wheel of the part of
the grader that check() needs (no reference implementation, no solution, no hidden test). These tests read the
release the way pip and a student would: every requirement must be installable (pinned to a version an index has,
or shipped in the folder), the wheel must be a valid wheel, and the installed checker must grade a notebook with
nothing of camtheory but what the wheel holds. The whole path with a fresh virtual environment, PyPI and a real
Jupyter kernel is scripts/check_readme_workflow.py (run by .ci/run).
"""

import ast
import base64
import csv
import hashlib
import io
import json
import os
import subprocess
import sys
import zipfile
from importlib import metadata
from pathlib import Path

import pytest

from camtheory.cli import main
from camtheory.grading import checker
from camtheory.grading.course import Course, CourseError
from camtheory.grading.exercises import sources, student_path
from camtheory.grading.notebook import BEGIN, END
from camtheory.grading.testing import variant_notebook

ROOT = Path(__file__).resolve().parents[1]
EXERCISES = ROOT / "exercises"
COURSE = Course.find(ROOT)
NUMERIC_CORE = [p for p in (ROOT / "camtheory").glob("*.py") if p.name not in ("__init__.py", "cli.py")]


@pytest.fixture(scope="module")
def release(tmp_path_factory):
    target = tmp_path_factory.mktemp("rel") / "student-release"
    assert main(["exercises", "release", str(target), "--course", str(ROOT)]) == 0
    return target


def _wheel(release):
    (wheel,) = release.glob("*.whl")
    return wheel


def _wheel_text(release):
    with zipfile.ZipFile(_wheel(release)) as zf:
        return {name: zf.read(name).decode("utf-8") for name in zf.namelist()}


def test_the_release_is_notebooks_a_readme_requirements_and_the_checker(release):
    names = {s.stem for s in sources(EXERCISES)}
    files = {p.relative_to(release).as_posix() for p in release.rglob("*") if p.is_file()}
    assert files == {f"{n}.ipynb" for n in names} | {"README.md", "requirements.txt", _wheel(release).name}
    assert _wheel(release).name == f"camtheory-{checker.version()}-py3-none-any.whl"
    readme = (release / "README.md").read_text(encoding="utf-8")
    assert "pip install -r requirements.txt" in readme and "jupyter lab" in readme


def test_every_requirement_is_on_an_index_at_its_pinned_version_or_shipped_in_the_folder(release):
    # Before: `camtheory==0.1.0`, a version no index has, so `pip install -r requirements.txt` failed.
    lines = [ln.strip() for ln in (release / "requirements.txt").read_text().splitlines()
             if ln.strip() and not ln.startswith("#")]
    shipped = [ln for ln in lines if ln.startswith("./")]
    assert shipped == [f"./{_wheel(release).name}"] and (release / shipped[0]).is_file()
    pinned = dict(ln.split("==") for ln in lines if ln not in shipped)
    assert set(pinned) == {"numpy", "sympy", "jupyterlab", "ipywidgets"}  # nothing of camtheory from an index
    for name, version in pinned.items():
        assert version == metadata.version(name)


def test_the_wheel_is_one_pip_accepts(release):
    files = {}
    with zipfile.ZipFile(_wheel(release)) as zf:
        files = {name: zf.read(name) for name in zf.namelist()}
    dist = f"camtheory-{checker.version()}.dist-info"
    meta = files[f"{dist}/METADATA"].decode()
    assert "Name: camtheory\n" in meta and f"Version: {checker.version()}\n" in meta
    assert "Requires-Dist: numpy" in meta
    assert b"camtheory = camtheory.cli:main" in files[f"{dist}/entry_points.txt"]
    record = list(csv.reader(io.StringIO(files[f"{dist}/RECORD"].decode())))
    assert {r[0] for r in record} == set(files)
    for name, digest, size in record:
        if name.endswith("RECORD"):
            continue
        data = files[name]
        want = "sha256=" + base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode()
        assert (digest, int(size)) == (want, len(data)), name


def test_two_releases_of_the_same_course_ship_the_same_wheel(release, tmp_path):
    assert main(["exercises", "release", str(tmp_path / "again"), "--course", str(ROOT)]) == 0
    assert _wheel(tmp_path / "again").read_bytes() == _wheel(release).read_bytes()


# ---------------------------------------------------------------------------------------------
# What the checker holds: what check() imports, and nothing of the models or the solutions
# ---------------------------------------------------------------------------------------------


def test_the_checker_ships_what_check_imports_found_from_the_engines_own_imports():
    modules = checker.checker_modules()
    # check() imports the grader inside the function (for an instructor's course): followed too.
    assert {"camtheory.grading", "camtheory.grading.public", "camtheory.grading.grader",
            "camtheory.grading.locate", "camtheory.grading.feedback"} <= set(modules)
    for name in modules:
        if name == "camtheory.grading" or name.startswith("camtheory.grading."):
            source = checker._module_file(name).read_text(encoding="utf-8")
            for module in checker._imported(name, ast.parse(source)):
                assert module in modules, f"{name} imports {module}, which the checker does not ship"
    outside = [m for m in modules if not m.startswith("camtheory.grading") and m not in ("camtheory", "camtheory.cli")]
    assert outside == []  # nothing of the numeric core, the figures, the symbolic derivations
    # The instructor's side stays out: building notebooks (jupytext), releasing, the class reports.
    for instructor in ("notebook", "release", "run", "report", "similarity", "testing", "exercises", "checker"):
        assert f"camtheory.grading.{instructor}" not in modules


def test_the_wheel_holds_no_reference_implementation_no_solution_and_no_hidden_test(release):
    text = "\n".join(_wheel_text(release).values())
    secret = []
    for path in NUMERIC_CORE + sorted((ROOT / "tests" / "grading").glob("*.py")):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            if isinstance(node, ast.FunctionDef):
                body = ast.get_source_segment(path.read_text(encoding="utf-8"), node) or ""
                secret += [ln.strip() for ln in body.splitlines()[1:] if len(ln.strip()) > 40
                           and not ln.strip().startswith(("#", '"', "raise ValueError", "return ", "if ", "for "))]
    for src in sources(EXERCISES):
        for region in [part.split(END)[0] for part in src.read_text(encoding="utf-8").split(BEGIN)[1:]]:
            secret += [ln.strip() for ln in region.splitlines() if len(ln.strip()) > 25]
    grading = "\n".join(p.read_text(encoding="utf-8") for p in (ROOT / "camtheory" / "grading").glob("*.py"))
    secret = [s for s in secret if s not in grading]  # a line the engine itself holds is no secret
    assert len(secret) > 300
    assert [s for s in secret if s in text or json.dumps(s)[1:-1] in text] == []
    names = set(_wheel_text(release))
    assert not any(n.startswith("camtheory/") and n.count("/") == 1 and n not in ("camtheory/__init__.py",
                                                                                  "camtheory/cli.py") for n in names)
    assert str(COURSE.seed) not in text


def _isolated_checker(release, tmp_path):
    """A Python that sees the installed wheel, numpy and sympy, and nothing else of this environment."""
    target = tmp_path / "site"
    subprocess.run([sys.executable, "-m", "pip", "install", "--quiet", "--no-deps", "--no-index", "--target",
                    str(target), str(_wheel(release))], check=True)
    links = tmp_path / "third-party"
    links.mkdir()
    import numpy
    import sympy

    for module in (numpy, sympy):
        folder = Path(module.__file__).parent
        for name in (folder.name, f"{folder.name}.libs", "mpmath" if module is sympy else None):
            if name and (folder.parent / name).exists():
                (links / name).symlink_to(folder.parent / name)
    return target, links


RUN_CHECK = """
import json, sys
sys.path[:0] = [sys.argv[1], sys.argv[2]]
from camtheory.grading import check
rows = [check(path).row for path in sys.argv[3:]]
try:
    import camtheory.pinhole
    core = "importable"
except ImportError:
    core = "absent"
print(json.dumps({"rows": [[r["mode"], r["exercise"], r["score"], r["max_score"]] for r in rows], "core": core,
                  "modules": sorted(m for m in sys.modules if m.split(".")[0] == "camtheory"),
                  "files": sorted({m.__file__ for m in sys.modules.values()
                                   if getattr(m, "__file__", None) and "camtheory" in m.__name__})}))
"""


def test_the_installed_checker_grades_a_notebook_alone_with_nothing_else_of_camtheory(release, tmp_path):
    target, links = _isolated_checker(release, tmp_path)
    lone = tmp_path / "Downloads"  # no course.toml anywhere above: the checker's own course is used
    lone.mkdir()
    solved = variant_notebook("ch6_rotations", lone / "ch6_rotations.ipynb", exercises_dir=EXERCISES)
    untouched = lone / "ch4 approximations.ipynb"
    untouched.write_bytes((release / "ch4_approximations.ipynb").read_bytes())
    proc = subprocess.run([sys.executable, "-I", "-S", "-c", RUN_CHECK, str(target), str(links), str(solved),
                           str(untouched)], cwd=lone, capture_output=True, text=True, timeout=300,
                          env={"PATH": os.environ.get("PATH", ""), "HOME": str(tmp_path)})
    assert proc.returncode == 0, proc.stderr[-3000:]
    got = json.loads(proc.stdout.strip().splitlines()[-1])
    (m6, e6, s6, max6), (m4, e4, s4, max4) = got["rows"]
    assert (m6, e6) == ("public", "ch6_rotations") and s6 == max6 > 0
    assert (m4, e4, s4) == ("public", "ch4_approximations", 0) and max4 > 0
    assert got["core"] == "absent"
    assert all(f.startswith(str(target)) for f in got["files"]), got["files"]
    assert set(got["modules"]) <= set(checker.checker_modules())


def test_without_a_course_or_the_checker_the_error_says_what_a_student_needs(tmp_path, monkeypatch):
    monkeypatch.delenv("CAMTHEORY_COURSE", raising=False)
    with pytest.raises(CourseError, match="student release installed"):
        Course.find(start=tmp_path)
    # A notebook downloaded alone names, in its check cell, what it needs.
    for nb in EXERCISES.glob("*.ipynb"):
        cells = json.loads(nb.read_text(encoding="utf-8"))["cells"]
        check_cell = "".join(cells[-1]["source"])
        assert "installed by the student release" in check_cell and "check()" in check_cell, nb.name


def test_the_checker_refuses_the_instructors_commands_in_a_sentence(release, tmp_path):
    target, links = _isolated_checker(release, tmp_path)
    code = ("import sys; sys.path[:0] = [sys.argv[1], sys.argv[2]]; from camtheory.cli import main; "
            "sys.exit(main(['grade', 'x.ipynb', '--report', 'r.json']))")
    proc = subprocess.run([sys.executable, "-I", "-S", "-c", code, str(target), str(links)], cwd=tmp_path,
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert "student checker runs `camtheory check` only" in proc.stderr


def test_nothing_of_the_release_holds_a_solution_or_a_hidden_test_not_even_inside_the_wheel(release):
    texts = [p.read_text(encoding="utf-8") for p in release.rglob("*") if p.suffix != ".whl" and p.is_file()]
    everything = "\n".join(texts + list(_wheel_text(release).values()))
    assert BEGIN not in everything and END not in everything
    secret = []
    for src in sources(EXERCISES):
        text = src.read_text(encoding="utf-8")
        for region in [part.split(END)[0] for part in text.split(BEGIN)[1:]]:
            secret += [ln.strip() for ln in region.splitlines() if len(ln.strip()) > 25]
    for hidden in (ROOT / "tests" / "grading").glob("*.py"):
        secret += [ln.strip() for ln in hidden.read_text(encoding="utf-8").splitlines()
                   if len(ln.strip()) > 40 and not ln.strip().startswith(("#", '"""', "from ", "import "))]
    # A line the handed-out notebooks hold anyway (a function's signature) is no secret.
    public = "\n".join(student_path(src).read_text(encoding="utf-8") for src in sources(EXERCISES))
    secret = [line for line in secret if json.dumps(line)[1:-1] not in public and line not in public]
    assert len(secret) > 100
    assert [line for line in secret if line in everything or json.dumps(line)[1:-1] in everything] == []


RUN_CLI = """
import sys
sys.path[:0] = [sys.argv[1], sys.argv[2]]
from camtheory.cli import main
sys.exit(main(["check", sys.argv[3]]))
"""


def test_camtheory_check_in_the_release_runs_the_public_checks_and_says_the_hidden_ones_come_later(release, tmp_path):
    target, links = _isolated_checker(release, tmp_path)
    untouched = subprocess.run([sys.executable, "-I", "-S", "-c", RUN_CLI, str(target), str(links),
                                "ch4_approximations.ipynb"], cwd=release, capture_output=True, text=True, timeout=300)
    assert untouched.returncode == 1, untouched.stderr[-2000:]
    assert "public checks" in untouched.stdout and "hidden checks" in untouched.stdout
    solved = variant_notebook("ch4_approximations", release / "mine.ipynb", exercises_dir=EXERCISES)
    try:
        done = subprocess.run([sys.executable, "-I", "-S", "-c", RUN_CLI, str(target), str(links), solved.name],
                              cwd=release, capture_output=True, text=True, timeout=300)
    finally:
        solved.unlink()
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
    examples = sum(len(list(t.examples())) for t in COURSE.exercises()["ch4_approximations"].tasks)
    assert f"{examples} of {examples} public checks" in done.stdout
