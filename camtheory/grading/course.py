"""The course: where the exercises, hidden tests and grading settings of a class live.

A course is a folder with a ``course.toml`` at its top::

    [course]
    name = "camtheory"
    seed = 12345               # fixes every random case of every grading run
    exercises = "exercises"    # student notebooks, and instructor sources in exercises/src
    hidden_tests = "tests/grading"
    book_url = ""              # where the built book is served; feedback links to its sections

    [grading]                  # every key optional; a command-line flag overrides its key
    timeout = 10               # seconds per task and per top-level cell
    total_timeout = 180        # wall-clock seconds of one submission
    jobs = 2                   # submissions graded at once
    submissions = "submissions"               # what `camtheory grade` grades when given no path
    pattern = "{student}/{exercise}.ipynb"   # how submissions are named
    roster = "roster.csv"      # an LMS export, or student, id, name
    roster_key = "SIS Login ID"   # the roster column that names students as the submissions do
    report = "grading/grades.json"
    csv = "grading/grades.csv"
    gradebook = "grading/gradebook.csv"
    gradebook_layout = "canvas"   # plain, canvas, moodle or gradescope
    feedback = "grading/feedback"
    show_hidden_cases = false  # may student feedback show a hidden case's inputs and values?

    [assignments]              # LMS column name -> exercise (optional)
    "Homework 4" = "ch4_approximations"

Paths are relative to the course folder.

It is found from ``--course DIR``, else ``$CAMTHEORY_COURSE``, else the
working directory or the nearest parent holding a ``course.toml``: never
from where the camtheory package is installed, with one exception. A student
release (``camtheory exercises release``) is a course too, with ``role =
"student"`` and public checks instead of hidden tests, and the checker it
installs carries that course inside the package, used when no folder names
one (a notebook downloaded alone).
"""

import os
import re
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Optional

from camtheory.grading.spec import load_exercises

COURSE_FILE = "course.toml"
COURSE_ENV = "CAMTHEORY_COURSE"
#: Folder of camtheory/grading/ where the student checker keeps its course (course.toml and checks/).
BUNDLED_COURSE = "_student_course"
#: Keys of course.toml's [grading] table (see the module docstring).
GRADING_KEYS = ("timeout", "total_timeout", "jobs", "submissions", "pattern", "roster", "roster_key", "report", "csv",
                "gradebook", "gradebook_layout", "feedback", "show_hidden_cases")
#: Layouts of the gradebook (camtheory.grading.gradebook.LAYOUTS, named here so that reading a course stays light).
GRADEBOOK_LAYOUTS = ("plain", "canvas", "moodle", "gradescope")
#: Seed of a course whose course.toml names none.
DEFAULT_SEED = 0
ROLES = ("instructor", "student")


class CourseError(ValueError):
    """The course folder or its course.toml cannot be used."""


def bundled_course_file():
    """The course.toml that the student checker carries (see :mod:`camtheory.grading.checker`), or None.

    Only the wheel of a student release has one: there the package is the
    course, so a notebook downloaded alone is checked as in the release.
    """
    file = Path(__file__).resolve().parent / BUNDLED_COURSE / COURSE_FILE
    return file if file.is_file() else None


@dataclass
class Course:
    """A course folder and its settings (see the module docstring for the file)."""

    root: Path
    name: str = "course"
    seed: int = DEFAULT_SEED
    role: str = "instructor"
    exercises_dir: Path = None
    hidden_dir: Optional[Path] = None
    checks_dir: Optional[Path] = None
    book_url: str = ""
    timeout: float = 10.0
    pattern: Optional[str] = None
    roster: Optional[Path] = None
    roster_key: Optional[str] = None
    total_timeout: float = 180.0
    jobs: int = 1
    submissions: tuple = ()
    report: Optional[Path] = None
    csv: Optional[Path] = None
    gradebook: Optional[Path] = None
    gradebook_layout: str = "plain"
    feedback: Optional[Path] = None
    show_hidden_cases: bool = False
    assignments: dict = field(default_factory=dict)
    _exercises: Optional[dict] = field(default=None, repr=False)

    # -----------------------------------------------------------------------------------------
    # Finding and reading
    # -----------------------------------------------------------------------------------------

    @classmethod
    def find(cls, explicit=None, start=None):
        """The course of `explicit` (a folder or a course.toml), ``$CAMTHEORY_COURSE``, or `start`'s nearest parent.

        Raises
        ------
        CourseError
            If no course.toml is found, naming where it was looked for.
        """
        if explicit is None and os.environ.get(COURSE_ENV):
            explicit = os.environ[COURSE_ENV]
        if explicit is not None:
            path = Path(explicit)
            file = path if path.name == COURSE_FILE else path / COURSE_FILE
            if not file.is_file():
                raise CourseError(f"course must be a folder holding {COURSE_FILE}, got {path} (no {file})")
            return cls.load(file)
        here = Path(start) if start is not None else Path.cwd()
        here = here.resolve()
        if here.is_file():
            here = here.parent
        for folder in (here, *here.parents):
            if (folder / COURSE_FILE).is_file():
                return cls.load(folder / COURSE_FILE)
        bundled = bundled_course_file()
        if bundled is not None:
            return cls.load(bundled)
        raise CourseError(f"no {COURSE_FILE} in {here} or any folder above it. A student checks a notebook with the "
                          f"student release installed (the book's Exercises page offers it); an instructor runs from "
                          f"inside the course folder, passes --course DIR, or sets ${COURSE_ENV}")

    @classmethod
    def load(cls, file):
        file = Path(file).resolve()
        try:
            data = tomllib.loads(file.read_text(encoding="utf-8"))
        except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError) as exc:
            raise CourseError(f"cannot read {file}: {exc}") from exc
        root = file.parent
        course = data.get("course", {})
        grading = data.get("grading", {})
        assignments = data.get("assignments", {})
        if not all(isinstance(d, dict) for d in (course, grading, assignments)):
            raise CourseError(f"{file}: [course], [grading] and [assignments] must be tables")

        def folder(key, default, table=course):
            value = table.get(key, default)
            if value is None:
                return None
            if not isinstance(value, str):
                raise CourseError(f"{file}: {key} must be a path, got {value!r}")
            return (root / value).resolve()

        seed = course.get("seed", DEFAULT_SEED)
        if not isinstance(seed, int) or isinstance(seed, bool) or not 0 <= seed < 2**63:
            raise CourseError(f"{file}: seed must be an integer in [0, 2**63), got {seed!r}")
        role = course.get("role", "instructor")
        if role not in ROLES:
            raise CourseError(f"{file}: role must be one of {ROLES}, got {role!r}")
        unknown = sorted(set(grading) - set(GRADING_KEYS))
        if unknown:
            raise CourseError(f"{file}: [grading] keys must be among {', '.join(GRADING_KEYS)}, got "
                              f"{', '.join(unknown)}")

        def seconds(key, default):
            value = grading.get(key, default)
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not value > 0:
                raise CourseError(f"{file}: {key} must be a positive number of seconds, got {value!r}")
            return float(value)

        timeout = seconds("timeout", 10.0)
        total_timeout = seconds("total_timeout", 180.0)
        jobs = grading.get("jobs", 1)
        if isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1:
            raise CourseError(f"{file}: jobs must be a positive whole number, got {jobs!r}")
        submissions = grading.get("submissions", [])
        submissions = [submissions] if isinstance(submissions, str) else submissions
        if not isinstance(submissions, list) or not all(isinstance(x, str) for x in submissions):
            raise CourseError(f"{file}: submissions must be a path or a list of paths, got {submissions!r}")
        layout = grading.get("gradebook_layout", "plain")
        if layout not in GRADEBOOK_LAYOUTS:
            raise CourseError(f"{file}: gradebook_layout must be one of {', '.join(GRADEBOOK_LAYOUTS)}, "
                              f"got {layout!r}")
        for key in ("show_hidden_cases",):
            if not isinstance(grading.get(key, False), bool):
                raise CourseError(f"{file}: {key} must be true or false, got {grading[key]!r}")
        roster_key = grading.get("roster_key")
        if roster_key is not None and not (isinstance(roster_key, str) and roster_key.strip()):
            raise CourseError(f"{file}: roster_key must name a column of the roster, got {roster_key!r}")
        pattern = grading.get("pattern")
        if pattern is not None:
            compile_pattern(pattern)
        for k, v in assignments.items():
            if not isinstance(v, str):
                raise CourseError(f"{file}: assignment {k!r} must name an exercise, got {v!r}")
        return cls(
            root=root,
            name=str(course.get("name", root.name)),
            seed=seed,
            role=role,
            exercises_dir=folder("exercises", "exercises"),
            hidden_dir=folder("hidden_tests", "tests/grading" if role == "instructor" else None),
            checks_dir=folder("checks", "checks" if role == "student" else None),
            book_url=str(course.get("book_url", "")),
            timeout=timeout,
            pattern=pattern,
            roster=folder("roster", None, grading),
            roster_key=roster_key,
            total_timeout=total_timeout,
            jobs=jobs,
            submissions=tuple((root / x).resolve() for x in submissions),
            report=folder("report", None, grading),
            csv=folder("csv", None, grading),
            gradebook=folder("gradebook", None, grading),
            gradebook_layout=layout,
            feedback=folder("feedback", None, grading),
            show_hidden_cases=grading.get("show_hidden_cases", False),
            assignments=dict(assignments),
        )

    # -----------------------------------------------------------------------------------------
    # What the course holds
    # -----------------------------------------------------------------------------------------

    @property
    def has_hidden_tests(self):
        return self.hidden_dir is not None and self.hidden_dir.is_dir() and any(self.hidden_dir.glob("tasks_*.py"))

    def exercises(self, hidden_dir=None):
        """``{name: Exercise}`` from the hidden tests (loaded once); `hidden_dir` replaces the course's."""
        if hidden_dir is not None and Path(hidden_dir).resolve() != self.hidden_dir:
            self.hidden_dir = Path(hidden_dir).resolve()
            self._exercises = None
        if self._exercises is None:
            if not self.has_hidden_tests:
                raise CourseError(f"this course ({self.root}) has no hidden tests: it is a student release; "
                                  f"`camtheory check` runs its public checks, grading happens at the instructor's")
            self._exercises = load_exercises(self.hidden_dir)
        return self._exercises

    def exercise_names(self):
        if self.has_hidden_tests:
            return sorted(self.exercises())
        if self.checks_dir is not None and self.checks_dir.is_dir():
            return sorted(p.stem for p in self.checks_dir.glob("*.json"))
        return sorted(p.stem for p in self.exercises_dir.glob("*.ipynb")) if self.exercises_dir else []

    def resolve_exercise(self, name):
        """An exercise name from an exercise name, an assignment name or a chapter prefix (``ch4``), or None."""
        if name is None:
            return None
        names = self.exercise_names()
        name = str(name)
        if name in names:
            return name
        if name in self.assignments:
            return self.assignments[name]
        prefixed = [n for n in names if n.split("_")[0] == name]
        return prefixed[0] if len(prefixed) == 1 else None

    def assignment_of(self, exercise):
        """The gradebook column of `exercise`: its assignment name if mapped, else the exercise name."""
        for assignment, ex in self.assignments.items():
            if ex == exercise:
                return assignment
        return exercise


# ---------------------------------------------------------------------------------------------
# Submission names: which student, which exercise
# ---------------------------------------------------------------------------------------------


def compile_pattern(pattern):
    """Regex of a submission pattern such as ``{student}/{exercise}.ipynb`` (matched on the path's tail)."""
    if not isinstance(pattern, str) or "{exercise}" not in pattern and "{student}" not in pattern:
        raise CourseError(f"pattern must contain {{student}} and/or {{exercise}}, got {pattern!r}")
    parts = re.split(r"(\{student\}|\{exercise\}|\{any\})", pattern)
    regex = ""
    for part in parts:
        if part == "{student}":
            regex += r"(?P<student>[^/]+?)"
        elif part == "{exercise}":
            regex += r"(?P<exercise>[^/]+?)"
        elif part == "{any}":
            regex += r"[^/]*?"
        else:
            regex += re.escape(part)
    return re.compile(r"(?:^|/)" + regex + r"$")


_TOKEN = re.compile(r"ch\d+(?:_[a-z]+)*|[A-Za-z0-9]+")


def _normal(text):
    """A name as the naming rules compare it: lower case, spaces and hyphens as underscores, copies' "(1)" dropped."""
    text = re.sub(r"\s*\(\d+\)\s*", " ", str(text)).strip()
    return re.sub(r"[\s\-]+", "_", text).casefold()


def identify(path, course, pattern=None, root=None):
    """(student, exercise) the instructor's naming gives `path`; either may be None.

    With a pattern, both come from it. Without one, the exercise is the
    exercise name or chapter prefix (``ch4``) found in the file name or its
    folder's name, compared as :func:`_normal` writes them (an LMS download
    ``Ch6 Rotations (1).ipynb`` is ``ch6_rotations``). The student is the
    first folder below the submissions folder `root`; only a file that lies
    in `root` itself (a flat folder of ``alice_ch4.ipynb`` files) is named by
    what remains of its file name. So ``mallory/bob_ch1.ipynb`` is
    Mallory's. Without a `root` (one file graded by itself), the file name
    names the student, else its folder.
    """
    path = Path(path)
    pattern = pattern or course.pattern
    if pattern:
        m = compile_pattern(pattern).search(path.as_posix())
        if not m:
            return None, None
        student = m.groupdict().get("student")
        exercise = course.resolve_exercise(m.groupdict().get("exercise")) if "exercise" in m.groupdict() else None
        return student, exercise
    names = course.exercise_names()
    found = set()
    stem = _normal(path.stem)
    for text in (stem, _normal(path.parent.name)):
        for name in names:
            if name.casefold() in text:
                found.add(name)
        if not found:
            for token in re.findall(r"ch\d+", text):
                ex = course.resolve_exercise(token)
                if ex:
                    found.add(ex)
        if found:
            break
    exercise = found.pop() if len(found) == 1 else None
    folders = _folders_below(path, root)
    if folders:
        return folders[0], exercise
    rest = re.sub(r"\(\d+\)", " ", path.stem)  # the name as written, its case kept
    if exercise:
        for token in (exercise, exercise.split("_")[0]):
            pattern = r"[\s_\-]+".join(re.escape(part) for part in token.split("_"))
            rest = re.sub(pattern, " ", rest, flags=re.IGNORECASE)
    rest = re.sub(r"[\s_\-.]+", " ", rest).strip()
    student = rest.replace(" ", "_") if rest else path.parent.name or None
    return student, exercise


def _folders_below(path, root):
    """The folders between `root` and the file `path` (none when the file lies in `root`, or there is no root)."""
    if root is None:
        return ()
    try:
        rel = Path(os.path.abspath(path)).relative_to(os.path.abspath(root))  # links are not followed
    except ValueError:
        return ()
    return rel.parts[:-1]
