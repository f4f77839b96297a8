"""Measure how well the grader names misconceptions: a planted class, one submission per catalogue entry.

Each submission is an instructor solution with one misconception's mutant
planted right after the function it concerns (where a student's mistake
sits), named as a student would hand it in. The class, plus one instructor
solution per exercise, is graded with ``camtheory grade --jobs 2``; then,
per entry, the feedback of the mutated task either names that misconception
(right), names another one (wrong), or names none (missed). Writes a
Markdown report (default ``benchmarks/misconceptions.md``) and prints the totals.

    .venv/bin/python scripts/measure_misconceptions.py
"""

import argparse
import json
import os
import tempfile
import time
from collections import Counter
from pathlib import Path

from camtheory.cli import main as camtheory_main
from camtheory.grading.course import Course
from camtheory.grading.testing import plant_notebook, variant_notebook

from bench_grading import processor  # noqa: E402 (scripts/ is on sys.path when a script runs)

ROOT = Path(__file__).resolve().parents[1]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", type=Path, default=ROOT / "benchmarks" / "misconceptions.md")
    parser.add_argument("-j", "--jobs", type=int, default=2)
    args = parser.parse_args(argv)
    course = Course.find(ROOT)
    exercises = course.exercises()
    with tempfile.TemporaryDirectory(prefix="camtheory-planted-") as tmp:
        folder = Path(tmp)
        plants, paths = [], []
        for name, ex in sorted(exercises.items()):
            for task in ex.tasks:
                for k, m in enumerate(task.misconceptions):
                    path = folder / f"{name}-{task.function}-{k:02d}.ipynb"
                    plant_notebook(name, path, task.function, m.plant_source(task.function),
                                   exercises_dir=course.exercises_dir)
                    plants.append((name, task.function, m.name))
                    paths.append(path)
        solutions = [variant_notebook(name, folder / f"{name}-solution.ipynb", exercises_dir=course.exercises_dir)
                     for name in sorted(exercises)]
        report = folder / "grades.json"
        start = time.perf_counter()
        rc = camtheory_main(["grade", *map(str, paths + solutions), "--report", str(report), "--jobs", str(args.jobs),
                             "--quiet", "--course", str(ROOT)])
        elapsed = time.perf_counter() - start
        rows = json.loads(report.read_text(encoding="utf-8"))["submissions"]
    outcome = Counter()
    by_exercise = {}
    details = []
    for (name, fn, mname), row in zip(plants, rows[: len(plants)]):
        task = next((t for t in row["tasks"] if t["task"] == fn), None)
        named = sorted({g["misconception"]["name"] for g in (task or {}).get("groups", []) if g.get("misconception")})
        verdict = "right" if named == [mname] else "missed" if not named else "wrong"
        outcome[verdict] += 1
        by_exercise.setdefault(name, Counter())[verdict] += 1
        if verdict != "right":
            details.append(f"| {name} | `{fn}` | {mname} | {verdict}: {', '.join(named) or 'nothing named'} |")
    false_alarms = sum(1 for row in rows[len(plants):]
                       for t in row["tasks"] for g in t["groups"] if g.get("misconception"))
    total = len(plants)
    share = outcome["right"] / total if total else 0.0
    lines = [
        "# Misconceptions named on a planted class",
        "",
        "Written by `scripts/measure_misconceptions.py`: one submission per catalogue entry (an instructor solution",
        "with that mutant planted after its function), plus one instructor solution per exercise, graded with",
        f"`camtheory grade --jobs {args.jobs}`.",
        "",
        f"- Machine: {processor()}, {os.cpu_count()} cores; load average at the end {os.getloadavg()[0]:.2f}; "
        f"graded {len(rows)} notebooks in {elapsed:.0f} s (exit status {rc}).",
        f"- Catalogue entries: **{total}**; the right misconception named: **{outcome['right']}** "
        f"({100 * share:.1f}%), another one named: {outcome['wrong']}, none named: {outcome['missed']}.",
        f"- Instructor solutions with a misconception named: **{false_alarms}** (of {len(solutions)}).",
        "",
        "| exercise | entries | right | wrong | none |",
        "|---|---|---|---|---|",
    ]
    for name, c in sorted(by_exercise.items()):
        lines.append(f"| {name} | {sum(c.values())} | {c['right']} | {c['wrong']} | {c['missed']} |")
    if details:
        lines += ["", "Entries not named right:", "", "| exercise | task | planted | outcome |", "|---|---|---|---|",
                  *details]
    args.out.write_text("\n".join(lines) + "\n", encoding="utf-8")
    print("\n".join(lines[6:9]))
    return 0 if rc == 0 and share >= 0.9 and false_alarms == 0 else 1


if __name__ == "__main__":
    raise SystemExit(main())
