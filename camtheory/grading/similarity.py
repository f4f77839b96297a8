"""Similarity report: submissions whose code is the same, or close to the instructor's or camtheory's.

A report for the instructor to look at, never an automatic zero. Code is
compared after normalisation (:func:`camtheory.grading._inspect.function_prints`:
dead code and decorators dropped, identifiers renamed by order of first use,
docstrings, comments and whitespace gone), as winnowed k-gram fingerprints (the
method of MOSS), function by function. The intake reads functions wherever a
notebook defines them: inside ``if``, ``try`` or ``match`` blocks, and in the
code of a constant string passed to ``exec``. For each exercise it lists

* pairs of submissions whose graded code (the graded functions and every
  function they call) has a Jaccard similarity of at least ``PAIR_THRESHOLD``
  (``identical`` when the fingerprints are the same);
* functions close to the instructor's solution of the same task (Jaccard),
  or contained in a function of camtheory's own code (containment), at least
  ``REFERENCE_THRESHOLD``: the book publishes camtheory's source (the
  student release installs only the checker, no model).

The handout is subtracted first: fingerprints of the notebook as handed out
(its stubs) never count, so two untouched notebooks are not similar. Short
code (fewer than ``MIN_PRINTS`` fingerprints of its own) is not compared: a
three-line function written by two students alike says nothing.

Pairs and references name the students (their roster key, as the naming
decided it, and the file), in the report, in the terminal summary and in the
rows (``review``, which only the instructor sees: the CSV has it, student
feedback never).
"""

import ast
import hashlib
import importlib
import inspect
import json
import os
from collections import Counter, defaultdict
from importlib import metadata
from itertools import combinations
from pathlib import Path

from camtheory.grading import _inspect

PAIR_THRESHOLD = 0.8
REFERENCE_THRESHOLD = 0.8
MIN_PRINTS = 12
#: A fingerprint shared by more submissions than this is boilerplate, not evidence.
COMMON = 50
#: camtheory's modules whose functions a submission is compared with (the numeric core and its shared layer).
CORE_MODULES = ("pinhole", "frames", "camera", "projective", "approximations", "affine", "rotations", "invariants",
                "conics", "homographies", "distortion", "finite", "poses", "_validate", "_numeric", "_depth")


def _notebook_functions(nb):
    cells = [c.source for c in nb.cells if c.cell_type == "code"]
    return _inspect.fingerprint_source("\n\n".join(cells))


#: Where the references of a course are kept between runs (see :func:`references`).
CACHE_DIR = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "camtheory"


def references(course, cache_dir=CACHE_DIR):
    """(handout prints per exercise, solution prints per (exercise, task), camtheory prints per function).

    They depend only on the course's exercise sources and camtheory's own
    code, and computing them (reading the sources needs jupytext, whose import
    alone costs more than grading a few submissions) is kept once per such
    state in `cache_dir` (None: not kept), under a name that is the digest of
    every source they are computed from, of camtheory's code and of the
    versions that read them. A file there that cannot be read is computed again.
    """
    key = _references_key(course)
    path = None if cache_dir is None else Path(cache_dir) / f"similarity-references-{key}.json"
    if path is not None:
        try:
            data = json.loads(path.read_text(encoding="utf-8"))
            return ({k: set(v) for k, v in data["stubs"].items()},
                    {(ex, fn): set(v) for ex, fn, v in data["solutions"]},
                    {k: set(v) for k, v in data["core"].items()})
        except (OSError, ValueError, KeyError, TypeError):
            pass
    stubs, solutions, core = _compute_references(course)
    if path is not None:
        data = {"stubs": {k: sorted(v) for k, v in stubs.items()},
                "solutions": [[ex, fn, sorted(v)] for (ex, fn), v in sorted(solutions.items())],
                "core": {k: sorted(v) for k, v in core.items()}}
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            from camtheory.grading.report import atomic_write_text

            atomic_write_text(path, json.dumps(data))
        except OSError:
            pass  # a cache that cannot be written is only slower
    return stubs, solutions, core


def _references_key(course):
    from camtheory.grading.fingerprint import digest, engine_digest

    src = course.exercises_dir / "src" if course.exercises_dir else None
    sources = {}
    if src is not None and src.is_dir():
        sources = {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in sorted(src.glob("*.md"))}
    try:
        jupytext = metadata.version("jupytext")
    except metadata.PackageNotFoundError:
        jupytext = None
    return digest({"engine": engine_digest(), "sources": sources, "jupytext": jupytext, "core": CORE_MODULES})


def _compute_references(course):
    from camtheory.grading.notebook import build_notebook

    stubs, solutions = {}, {}
    src = course.exercises_dir / "src" if course.exercises_dir else None
    if src is not None and src.is_dir():
        for path in sorted(src.glob("*.md")):
            stubs[path.stem] = {p for prints in _notebook_functions(build_notebook(path, "student")).values()
                                for p in prints}
            for fn, prints in _notebook_functions(build_notebook(path, "solution")).items():
                solutions[(path.stem, fn)] = set(prints)
    return stubs, solutions, core_prints()


def core_prints():
    """``{"camtheory.<module>.<function>": fingerprints}`` of camtheory's own functions (long enough to compare)."""
    core = {}
    for name in CORE_MODULES:
        module = importlib.import_module(f"camtheory.{name}")
        try:
            source = inspect.getsource(module)
        except OSError:
            continue
        for node in ast.walk(_inspect.parse_python(source)):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                prints = _inspect.function_prints(node)
                if len(prints) >= MIN_PRINTS:
                    core[f"camtheory.{name}.{node.name}"] = prints
    return core


def _name(student, submission):
    """How the report names a submission's author: the student and the file, or the file alone."""
    return f"{student} ({submission})" if student else str(submission)


def _own(prints, stub):
    return set(prints) - stub


def report(rows, refs=None):
    """``{"pairs": [...], "references": [...]}`` for the instructor (see the module docstring)."""
    stubs, solutions, core = refs if refs is not None else ({}, {}, {})
    by_exercise = defaultdict(list)
    for i, row in enumerate(rows):
        if row.get("status") == "graded" and row.get("similarity"):
            by_exercise[row["exercise"]].append(i)
    pairs = []
    for exercise, members in sorted(by_exercise.items()):
        stub = stubs.get(exercise, set())
        prints = {i: _own(rows[i]["similarity"].get("fingerprints", ()), stub) for i in members}
        members = [i for i in members if len(prints[i]) >= MIN_PRINTS]
        index = defaultdict(list)
        for i in members:
            for p in prints[i]:
                index[p].append(i)
        shared = Counter()
        for ids in index.values():
            if len(ids) <= COMMON:
                for a, b in combinations(ids, 2):
                    shared[(a, b)] += 1
        for (a, b), n in sorted(shared.items()):
            score = n / (len(prints[a]) + len(prints[b]) - n)
            if score >= PAIR_THRESHOLD:
                pairs.append({"exercise": exercise, "a": rows[a]["submission"], "b": rows[b]["submission"],
                              "student_a": rows[a].get("student"), "student_b": rows[b].get("student"),
                              "similarity": round(score, 3), "identical": prints[a] == prints[b]})
    found = []
    for row in rows:
        if row.get("status") != "graded" or not row.get("similarity"):
            continue
        stub = stubs.get(row.get("exercise"), set())
        for fn, fprints in sorted((row["similarity"].get("functions") or {}).items()):
            mine = _own(fprints, stub)
            if len(mine) < MIN_PRINTS:
                continue
            close = []
            sol = solutions.get((row.get("exercise"), fn))
            if sol:
                close.append((f"the instructor's solution of {fn}", len(mine & sol) / len(mine | sol)))
            close += [(name, len(mine & ref) / len(mine)) for name, ref in core.items()]
            for name, score in close:
                if score >= REFERENCE_THRESHOLD:
                    found.append({"submission": row["submission"], "student": row.get("student"), "function": fn,
                                  "close_to": name, "similarity": round(score, 3)})
    pairs.sort(key=lambda p: (-p["similarity"], p["a"], p["b"]))
    return {"pairs": pairs, "references": found}


def _pair_text(p, side):
    other = "b" if side == "a" else "a"
    whom = _name(p[f"student_{other}"], p[other])
    kind = "identical code" if p["identical"] else f"similarity {p['similarity']:.2f}"
    return f"similar to {whom} ({p['exercise']}): {kind}"


def review(rows, sim):
    """Put what the similarity report says about each submission into its row's ``review`` (instructor only).

    The review is the report's, of this run: a row kept from an earlier run (``--resume``) gets it anew.
    """
    by_submission = defaultdict(list)
    for p in sim.get("pairs", []):
        by_submission[p["a"]].append(_pair_text(p, "a"))
        by_submission[p["b"]].append(_pair_text(p, "b"))
    for r in sim.get("references", []):
        by_submission[r["submission"]].append(f"{r['function']} is close to {r['close_to']} ({r['similarity']:.2f})")
    for row in rows:
        row["review"] = by_submission.get(row["submission"], [])
    return rows


def describe(sim):
    """Lines for the terminal summary, naming the students."""
    lines = []
    for p in sim.get("pairs", []):
        kind = "identical code" if p["identical"] else f"similarity {p['similarity']:.2f}"
        lines.append(f"similar: {_name(p.get('student_a'), p['a'])} and {_name(p.get('student_b'), p['b'])} "
                     f"({p['exercise']}): {kind}")
    for r in sim.get("references", []):
        lines.append(f"similar: {_name(r.get('student'), r['submission'])}: {r['function']} is close to "
                     f"{r['close_to']} ({r['similarity']:.2f})")
    return lines
