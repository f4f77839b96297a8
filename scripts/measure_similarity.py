"""Measure the similarity report on a planted class: copies with every evasion, honest independent solutions.

The class (``tests/planted_similarity.py``, chapter 1): one student's solution,
nine copies of it each with one evasion (renamed, reordered and commented,
dead code, dead decorators, wrapped in ``exec``, in ``match``, in ``if True:``,
verbatim, all at once), three solutions written independently, camtheory's own
code pasted, and two untouched handouts. It is graded with ``camtheory grade
--jobs 2``; the report must pair every copy with the original, pair no honest
or untouched notebook, and flag the pasted camtheory code. Writes a Markdown
report (default ``benchmarks/similarity.md``) and prints the totals.

    .venv/bin/python scripts/measure_similarity.py
"""

import argparse
import contextlib
import io
import json
import os
import sys
import tempfile
import time
from pathlib import Path

from camtheory.cli import main as camtheory_main
from camtheory.grading.similarity import PAIR_THRESHOLD

from bench_grading import processor  # noqa: E402 (scripts/ is on sys.path when a script runs)

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
from planted_similarity import EXERCISE, margins, planted_class, score  # noqa: E402


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", type=Path, default=ROOT / "benchmarks" / "similarity.md")
    parser.add_argument("-j", "--jobs", type=int, default=2)
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory(prefix="camtheory-similar-") as tmp:
        folder = Path(tmp)
        klass = planted_class(folder / "submissions", ROOT)
        report = folder / "grades.json"
        start = time.perf_counter()
        printed = io.StringIO()
        with contextlib.redirect_stdout(printed):
            rc = camtheory_main(["grade", str(folder / "submissions"), "--report", str(report), "--jobs",
                                 str(args.jobs), "--pattern", "{student}/{exercise}.ipynb", "--course", str(ROOT)])
        elapsed = time.perf_counter() - start
        doc = json.loads(report.read_text(encoding="utf-8"))
    found = score(doc["similarity"], klass)
    low_copy, high_honest, honest_pair = margins(doc["submissions"], klass)
    kinds = {}
    for name, (_, kind) in klass.items():
        kinds.setdefault(kind, []).append(name)
    lines = [
        "# The similarity report on a planted class",
        "",
        "Written by `scripts/measure_similarity.py`: the planted class of `tests/planted_similarity.py`"
        f" ({EXERCISE}), graded with `camtheory grade --jobs {args.jobs} --pattern '{{student}}/{{exercise}}.ipynb'`.",
        "",
        f"- Machine: {processor()}, {os.cpu_count()} cores; load average at the end {os.getloadavg()[0]:.2f}; "
        f"graded {len(doc['submissions'])} notebooks in {elapsed:.0f} s (exit status {rc}).",
        f"- Copies of one solution, each with an evasion: **{found['copies_found']} of {found['copies']}** paired "
        f"with the original" + (f" (missed: {', '.join(found['copies_missed'])})" if found["copies_missed"] else "")
        + ".",
        f"- Honest independent solutions ({', '.join(kinds.get('honest', []))}) and untouched handouts "
        f"({', '.join(kinds.get('untouched', []))}) in a pair: **{len(found['honest_pairs'])}**"
        + (f" ({'; '.join(' and '.join(p) for p in found['honest_pairs'])})" if found["honest_pairs"] else "") + ".",
        f"- camtheory's own code pasted: {'flagged' if found['camtheory_flagged'] else '**not flagged**'}; "
        f"other submissions flagged as close to camtheory: {len(found['camtheory_false'])}"
        + (f" ({', '.join(found['camtheory_false'])})" if found["camtheory_false"] else "") + "; "
        f"as close to the instructor's solution: {len(found['solution_false'])}"
        + (f" ({', '.join(found['solution_false'])})" if found["solution_false"] else "") + ".",
        f"- Margins (Jaccard of the graded code, the handout taken out; threshold "
        f"{PAIR_THRESHOLD:.2f}): the least similar copy {low_copy:.2f}; the most similar two independent "
        f"solutions {high_honest:.2f} ({' and '.join(honest_pair)}).",
        "",
        "The evasions: " + ", ".join(n for n in kinds.get("copy", [])) + ".",
        "",
        "What the terminal summary says of the original and of the pasted camtheory code (the copies also pair "
        "with each other):",
        "",
        "```text",
        *[ln.replace(str(folder) + "/", "") for ln in printed.getvalue().splitlines()
          if ln.startswith(("similar: alice", "similar: eve"))],
        "```",
    ]
    args.out.write_text("\n".join(lines) + "\n", encoding="utf-8")
    print("\n".join(lines[4:9]))
    ok = (rc == 0 and not found["copies_missed"] and not found["honest_pairs"] and found["camtheory_flagged"]
          and not found["camtheory_false"] and not found["solution_false"])
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
