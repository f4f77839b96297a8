"""Similarity report: submissions whose code is the same, or close to the instructor's or camtheory's.

A report for the instructor to look at, never an automatic zero. Code is
compared after normalisation (:func:`camtheory.grading._inspect.tokens`:
identifiers renamed by order of first use, docstrings, comments and
whitespace gone), as winnowed k-gram fingerprints (the method of MOSS). For
each exercise it lists

* pairs of submissions with identical normalised code, or with a Jaccard
  similarity of their graded functions' fingerprints of at least
  ``PAIR_THRESHOLD``;
* graded functions close to the instructor's solution of the same task, or
  contained in a function of camtheory's own code (containment at least
  ``REFERENCE_THRESHOLD``).

Fingerprints of the handed-out stubs are removed first, and short functions
(fewer than ``MIN_PRINTS`` fingerprints) are not compared with references:
a three-line function written by two students alike says nothing.
"""

import ast
import inspect
from collections import Counter, defaultdict
from itertools import combinations
from pathlib import Path

from camtheory.grading import _inspect

PAIR_THRESHOLD = 0.8
REFERENCE_THRESHOLD = 0.8
MIN_PRINTS = 12
#: A fingerprint shared by more submissions than this is boilerplate, not evidence.
COMMON = 50
CORE_MODULES = ("pinhole", "frames", "camera", "approximations", "affine", "rotations", "invariants")


def _prints(row, stubs):
    sim = row.get("similarity") or {}
    return set(sim.get("fingerprints", ())) - stubs.get(row.get("exercise"), set())


def _notebook_functions(nb):
    cells = [c.source for c in nb.cells if c.cell_type == "code"]
    return _inspect.fingerprint_source("\n\n".join(cells))


def references(course):
    """(stub prints per exercise, solution prints per (exercise, task), camtheory prints per function)."""
    from camtheory.grading.notebook import build_notebook

    stubs, solutions = {}, {}
    src = course.exercises_dir / "src" if course.exercises_dir else None
    if src is not None and src.is_dir():
        for path in sorted(src.glob("*.md")):
            stubs[path.stem] = {p for prints in _notebook_functions(build_notebook(path, "student")).values()
                                for p in prints}
            for fn, prints in _notebook_functions(build_notebook(path, "solution")).items():
                solutions[(path.stem, fn)] = set(prints)
    core = {}
    import importlib

    for name in CORE_MODULES:
        module = importlib.import_module(f"camtheory.{name}")
        try:
            source = inspect.getsource(module)
        except OSError:
            continue
        tree = _inspect.parse_python(source)
        for stmt in ast.walk(tree):
            if isinstance(stmt, (ast.FunctionDef, ast.AsyncFunctionDef)):
                prints = _inspect.winnow(_inspect.tokens(stmt))
                if len(prints) >= MIN_PRINTS:
                    core[f"camtheory.{name}.{stmt.name}"] = prints
    return stubs, solutions, core


def report(rows, refs=None):
    """``{"pairs": [...], "references": [...]}`` for the instructor (see the module docstring)."""
    stubs, solutions, core = refs if refs is not None else ({}, {}, {})
    by_exercise = defaultdict(list)
    for i, row in enumerate(rows):
        if row.get("status") == "graded" and row.get("similarity"):
            by_exercise[row["exercise"]].append(i)
    pairs = []
    for exercise, members in sorted(by_exercise.items()):
        prints = {i: _prints(rows[i], stubs) for i in members}
        index = defaultdict(list)
        for i in members:
            for p in prints[i]:
                index[p].append(i)
        shared = Counter()
        for ids in index.values():
            if len(ids) <= COMMON:
                for a, b in combinations(ids, 2):
                    shared[(a, b)] += 1
        hashes = defaultdict(list)
        for i in members:
            hashes[rows[i]["similarity"].get("code_hash")].append(i)
        identical = {tuple(sorted(p)) for ids in hashes.values() if len(ids) > 1 for p in combinations(ids, 2)}
        for a, b in sorted(set(shared) | identical):
            n = shared.get((a, b), 0)
            union = len(prints[a]) + len(prints[b]) - n
            score = 1.0 if (a, b) in identical else (n / union if union else 0.0)
            if (a, b) in identical or (score >= PAIR_THRESHOLD and min(len(prints[a]), len(prints[b])) >= MIN_PRINTS):
                pairs.append({"exercise": exercise, "a": rows[a]["submission"], "b": rows[b]["submission"],
                              "similarity": round(score, 3), "identical": (a, b) in identical})
    found = []
    for row in rows:
        sim = row.get("similarity") or {}
        stub = stubs.get(row.get("exercise"), set())
        for fn, fprints in sorted((sim.get("functions") or {}).items()):
            mine = set(fprints) - stub
            if len(mine) < MIN_PRINTS:
                continue
            sol = solutions.get((row.get("exercise"), fn))
            if sol:
                j = len(mine & sol) / len(mine | sol)
                if j >= REFERENCE_THRESHOLD:
                    found.append({"submission": row["submission"], "function": fn,
                                  "close_to": f"the instructor's solution of {fn}", "similarity": round(j, 3)})
            for name, ref in core.items():
                c = len(mine & ref) / len(mine)
                if c >= REFERENCE_THRESHOLD:
                    found.append({"submission": row["submission"], "function": fn, "close_to": name,
                                  "similarity": round(c, 3)})
    pairs.sort(key=lambda p: (-p["similarity"], p["a"], p["b"]))
    return {"pairs": pairs, "references": found}


def describe(sim):
    """Lines for the terminal summary."""
    lines = []
    for p in sim.get("pairs", []):
        kind = "identical code" if p["identical"] else f"similarity {p['similarity']:.2f}"
        lines.append(f"similar: {Path(p['a']).name} and {Path(p['b']).name} ({p['exercise']}): {kind}")
    for r in sim.get("references", []):
        lines.append(f"similar: {Path(r['submission']).name}: {r['function']} is close to {r['close_to']} "
                     f"({r['similarity']:.2f})")
    return lines
