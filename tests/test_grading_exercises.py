"""The committed student notebooks are exactly what their instructor sources generate."""

import json
import shutil
from pathlib import Path

from camtheory.cli import main
from camtheory.grading.exercises import build, sources, stale, student_path
from camtheory.grading.notebook import BEGIN, build_notebook, notebook_text

ROOT = Path(__file__).resolve().parents[1]
EXERCISES = ROOT / "exercises"


def test_committed_student_notebooks_match_their_sources():
    assert stale(EXERCISES) == [], "a student notebook drifted from its source: run `camtheory exercises build`"


def test_a_changed_source_or_a_hand_edited_notebook_is_detected(tmp_path):
    shutil.copytree(EXERCISES, tmp_path / "exercises")
    folder = tmp_path / "exercises"
    (tmp_path / "course.toml").write_text('[course]\nname = "copy"\nexercises = "exercises"\n', encoding="utf-8")
    assert main(["exercises", "check", "--course", str(tmp_path)]) == 0
    src = folder / "src" / "ch1_pinhole.md"
    src.write_text(src.read_text(encoding="utf-8").replace("Task 1 (2 points)", "Task 1 (3 points)"), encoding="utf-8")
    assert stale(folder) == [folder / "ch1_pinhole.ipynb"]
    assert main(["exercises", "check", "--course", str(tmp_path)]) == 1
    assert main(["exercises", "build", "--course", str(tmp_path)]) == 0
    assert stale(folder) == []
    nb = folder / "ch2_frames.ipynb"
    nb.write_text(nb.read_text(encoding="utf-8").replace("raise NotImplementedError", "pass  #"), encoding="utf-8")
    assert stale(folder) == [nb]
    # build rewrites only what changed and reports it; a second build has nothing to do.
    assert build(folder) == [nb] and stale(folder) == []
    assert build(folder) == []


def test_student_notebooks_are_clean_and_hold_no_solution():
    for src in sources(EXERCISES):
        nb = json.loads(student_path(src).read_text(encoding="utf-8"))
        assert nb["metadata"]["camtheory"]["variant"] == "student"
        for cell in nb["cells"]:
            text = "".join(cell["source"])
            assert BEGIN not in text
            if cell["cell_type"] == "code":
                assert cell["outputs"] == [] and cell["execution_count"] is None
        # Every line that only the solution has is absent from the student version.
        solution = notebook_text(build_notebook(src, "solution"))
        student = student_path(src).read_text(encoding="utf-8")
        assert len(student) < len(solution)
        source = src.read_text(encoding="utf-8")
        regions = [part.split("### END SOLUTION")[0] for part in source.split(BEGIN)[1:]]
        body = [ln.strip() for region in regions for ln in region.splitlines() if len(ln.strip()) > 20]
        assert body and not any(json.dumps(line)[1:-1] in student for line in body), src.name


def test_the_build_is_deterministic():
    src = EXERCISES / "src" / "ch6_rotations.md"
    assert notebook_text(build_notebook(src)) == notebook_text(build_notebook(src))


# ---------------------------------------------------------------------------------------------
# What a task's text promises matches what is graded
# ---------------------------------------------------------------------------------------------

import re  # noqa: E402

import pytest  # noqa: E402

from camtheory.grading.course import Course  # noqa: E402

COURSE = Course.find(ROOT)
HIDDEN = COURSE.exercises()


def _task_sections(src):
    """[(header points, section text)] of the ``## Task`` sections of an instructor source, in order."""
    text = src.read_text(encoding="utf-8")
    parts = re.split(r"^## Task \d+ \(", text, flags=re.M)[1:]
    out = []
    for part in parts:
        points = float(re.match(r"([\d.]+) points?", part).group(1))
        out.append((points, part.split("\n## ")[0]))
    return out


def _labels():
    return {p.stem: set(re.findall(r"^\(([A-Za-z0-9_-]+)\)=$", p.read_text(encoding="utf-8"), re.M))
            for p in (ROOT / "book").glob("*.md")}


@pytest.mark.parametrize("name", [s.stem for s in sources(EXERCISES)])
def test_each_task_states_its_graded_groups_rules_and_hints(name):
    tasks = HIDDEN[name].tasks
    sections = _task_sections(EXERCISES / "src" / f"{name}.md")
    assert len(sections) == len(tasks), f"{name}: {len(sections)} task sections for {len(tasks)} graded tasks"
    labels = _labels()
    for task, (points, text) in zip(tasks, sections):
        assert points == task.points, f"{task.function}: the header says {points} points, the grader {task.points}"
        assert f"`{task.function}(" in text, f"the section of {task.function} does not name it"
        graded = re.search(r"^Graded: (.*)$", text, re.M)
        assert graded, f"{task.function}: no 'Graded:' line"
        items = [i.strip() for i in graded.group(1).rstrip(".").split(";")]
        said = []
        for item in items:
            m = re.match(r"(.*) \(([\d.]+) points?\)$", item)
            assert m, f"{task.function}: cannot read {item!r} (expected 'name (N points)')"
            said.append((m.group(1).replace("`", "").lower(), float(m.group(2))))
        want = [(g.name.replace("`", "").lower(), float(g.points)) for g in task.groups]
        assert said == want, f"{task.function}: the text says {said}, the grader grades {want}"
        for name_ in task.forbid:
            assert name_ in text, f"{task.function} forbids {name_}, but its text does not say so"
        hints = re.findall(r"<details><summary>Hint \d+</summary>(.*?)</details>", text, re.S)
        assert hints, f"{task.function}: no hints"
        link = re.search(r"\{\{ book \}\}/([0-9a-z_]+)\.html#([a-z0-9-]+)", hints[-1])
        assert link, f"{task.function}: the last hint must link a section of the book"
        assert link.group(2) in labels.get(link.group(1), ()), f"{task.function}: no label {link.group(2)}"
