"""Read one submitted notebook and analyse its code, inside a bounded child process.

This file is the main program of the intake child (standard library only,
so it starts in a few milliseconds; its resource limits come from
:mod:`camtheory.grading.sandbox`, loaded before it). The grader opens the submission itself
(regular files only, size checked) and hands the open file to this program
as its standard input; the program runs under a memory and CPU limit, so no
notebook (huge, deeply nested, pathological for the parser) can cost the
grading process more than those limits. It prints one JSON object:

``{"ok": {...}}`` with
    ``claimed_exercise``  the exercise named in the notebook's metadata (a cross-check only),
    ``cells``             runnable code cells ``[{"index", "source"}]`` (IPython syntax neutralised,
                          cells tagged ``skip-grading`` left out),
    ``flags``             ``{function: [reason, ...]}``: graded functions that use the camtheory
                          reference, a name their task forbids, or dynamic code where a rule applies,
    ``fingerprints``      winnowed hashes of the normalised code of the graded functions (similarity),
    ``function_fingerprints``  the same per graded function,
    ``code_hash``         hash of all normalised code,
    ``digest``            SHA-256 of the notebook's bytes (with the student, it draws the random cases);
``{"error": "..."}`` when the file is not a readable notebook.

The module is also imported by the grading process, for :func:`fingerprint_source`
(fingerprints of instructor code) and the tests.
"""

import ast
import hashlib
import json
import re
import sys
import threading
import zlib

try:  # in the intake child: loaded by the program's first lines (sandbox.child_program)
    import camtheory_child_sandbox as sandbox
except ImportError:  # imported in the grading process
    from camtheory.grading import sandbox

#: CPython 3.11 (3.11.7 here) keeps ast.parse's recursion depth in per-interpreter state (gh-106905): when a
#: garbage collection during one thread's parse lets another thread parse, the first fails with
#: "SystemError: AST constructor recursion depth mismatch" (seen with --jobs 2). Every parse in the
#: grader's process goes through this lock.
_AST_LOCK = threading.Lock()


def parse_python(source, mode="exec"):
    """:func:`ast.parse` under the process-wide lock (see :data:`_AST_LOCK`)."""
    with _AST_LOCK:
        return ast.parse(source, mode=mode)

SKIP_TAG = "skip-grading"
REFERENCE_PACKAGE = "camtheory"
#: Tokens per k-gram and k-grams per winnowing window.
KGRAM = 6
WINDOW = 4
#: Fingerprints kept per graded function and per notebook: the smallest hashes (a bottom-k sketch, so that
#: similarities are still estimated fairly), and a row of the report stays small whatever the notebook holds.
MAX_FUNCTION_PRINTS = 500
MAX_PRINTS = 2000
#: Calls through which a rule on names could be dodged.
DYNAMIC = ("eval", "exec", "compile", "__import__", "getattr", "globals", "vars", "locals", "setattr",
           "importlib", "modules", "__builtins__", "builtins", "__dict__", "__getattribute__")


class NotNotebook(ValueError):
    pass


# ---------------------------------------------------------------------------------------------
# Notebook -> code cells
# ---------------------------------------------------------------------------------------------


def strip_ipython(source):
    """Replace IPython-only lines (``!cmd``, ``%magic``) by ``pass``; drop ``%%`` cell magics."""
    lines = source.split("\n")
    first = next((ln.strip() for ln in lines if ln.strip()), "")
    if first.startswith("%%"):
        return ""
    out = []
    for line in lines:
        stripped = line.lstrip()
        if stripped.startswith(("!", "%")):
            out.append(line[: len(line) - len(stripped)] + "pass")
        else:
            out.append(line)
    return "\n".join(out)


def _source_text(cell, index):
    src = cell.get("source", "")
    if isinstance(src, list):
        if not all(isinstance(s, str) for s in src):
            raise NotNotebook(f"cell {index}: source must be text")
        return "".join(src)
    if not isinstance(src, str):
        raise NotNotebook(f"cell {index}: source must be text, got {type(src).__name__}")
    return src


def read_cells(data):
    """(claimed exercise or None, [{"index", "source"}]) of notebook bytes."""
    try:
        nb = json.loads(data.decode("utf-8"))
    except UnicodeDecodeError as exc:
        raise NotNotebook(f"not a notebook (not UTF-8 text at byte {exc.start})") from None
    except json.JSONDecodeError as exc:
        raise NotNotebook(f"not a notebook (invalid JSON: {exc.msg}, line {exc.lineno})") from None
    except RecursionError:
        raise NotNotebook("not a notebook (JSON nested too deeply)") from None
    if not isinstance(nb, dict) or not isinstance(nb.get("cells"), list):
        raise NotNotebook("not a notebook: no list of cells")
    meta = nb.get("metadata", {})
    tagged = meta.get("camtheory", {}) if isinstance(meta, dict) else {}
    claimed = tagged.get("exercise") if isinstance(tagged, dict) else None
    if not isinstance(claimed, str) or not 0 < len(claimed) <= 200:
        claimed = None
    cells = []
    for index, cell in enumerate(nb["cells"]):
        if not isinstance(cell, dict):
            raise NotNotebook(f"cell {index} is not a cell")
        if cell.get("cell_type") != "code":
            continue
        cmeta = cell.get("metadata", {})
        tags = cmeta.get("tags", []) if isinstance(cmeta, dict) else []
        if isinstance(tags, list) and SKIP_TAG in tags:
            continue
        source = strip_ipython(_source_text(cell, index))
        if source.strip():
            cells.append({"index": index, "source": source})
    return claimed, cells


# ---------------------------------------------------------------------------------------------
# Static rules: the camtheory reference, forbidden names, dynamic code
# ---------------------------------------------------------------------------------------------


def _module_parts(name):
    return (name or "").split(".")


def _docstrings(node):
    out = set()
    for sub in ast.walk(node):
        if isinstance(sub, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef, ast.Module)) and sub.body:
            if _is_docstring(sub.body[0]):
                out.add(id(sub.body[0].value))
    return out


def _touches(node, forbidden):
    """First (line, reason) where `node` uses the camtheory reference or a name of `forbidden`."""
    docs = _docstrings(node)
    for sub in ast.walk(node):
        if id(sub) in docs:
            continue
        line = getattr(sub, "lineno", 0)
        if isinstance(sub, ast.Import):
            for alias in sub.names:
                parts = _module_parts(alias.name)
                if parts[0] == REFERENCE_PACKAGE:
                    return line, "imports camtheory"
                hit = [p for p in parts if p in forbidden]
                if hit:
                    return line, f"imports {alias.name}, which this task forbids"
        elif isinstance(sub, ast.ImportFrom):
            parts = _module_parts(sub.module)
            if sub.level == 0 and parts[0] == REFERENCE_PACKAGE:
                return line, f"imports from {sub.module}"
            hit = [p for p in parts if p in forbidden] + [a.name for a in sub.names if a.name in forbidden]
            if hit:
                return line, f"imports {hit[0]}, which this task forbids"
        elif isinstance(sub, ast.Name) and sub.id in forbidden:
            return line, f"uses {sub.id}, which this task forbids"
        elif isinstance(sub, ast.Attribute) and sub.attr in forbidden:
            return line, f"uses .{sub.attr}, which this task forbids"
        elif isinstance(sub, ast.Constant) and isinstance(sub.value, str):
            if REFERENCE_PACKAGE in sub.value:
                return line, "names the camtheory package in a string"
            hit = [f for f in forbidden if f in sub.value]
            if hit:
                return line, f"names {hit[0]} in a string, which this task forbids"
    return None


def _dynamic(node):
    for sub in ast.walk(node):
        name = sub.id if isinstance(sub, ast.Name) else sub.attr if isinstance(sub, ast.Attribute) else None
        if name in DYNAMIC:
            return getattr(sub, "lineno", 0), f"uses {name}"
    return None


def _bound_names(stmt):
    if isinstance(stmt, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
        return [stmt.name]
    if isinstance(stmt, (ast.Assign, ast.AnnAssign, ast.AugAssign)):
        targets = stmt.targets if isinstance(stmt, ast.Assign) else [stmt.target]
        out = []
        for t in targets:
            for sub in ast.walk(t):
                if isinstance(sub, ast.Name):
                    out.append(sub.id)
        return out
    if isinstance(stmt, (ast.Import, ast.ImportFrom)):
        return [a.asname or a.name.split(".")[0] for a in stmt.names]
    if isinstance(stmt, (ast.For, ast.With, ast.If, ast.Try, ast.While)):
        out = []
        for sub in ast.walk(stmt):
            if isinstance(sub, (ast.FunctionDef, ast.ClassDef)):
                out.append(sub.name)
            elif isinstance(sub, ast.Name) and isinstance(sub.ctx, ast.Store):
                out.append(sub.id)
        return out
    return []


def _names_used(node):
    """Names `node` reads that it does not bind itself (a function's free names)."""
    loaded = {sub.id for sub in ast.walk(node) if isinstance(sub, ast.Name) and isinstance(sub.ctx, ast.Load)}
    if not isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda)):
        return loaded
    local = {a.arg for a in ast.walk(node.args) if isinstance(a, ast.arg)}
    for sub in ast.walk(node):
        if isinstance(sub, ast.Name) and isinstance(sub.ctx, (ast.Store, ast.Del)):
            local.add(sub.id)
        elif isinstance(sub, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)) and sub is not node:
            local.add(sub.name)
        elif isinstance(sub, (ast.Import, ast.ImportFrom)):
            local.update(a.asname or a.name.split(".")[0] for a in sub.names)
        elif isinstance(sub, ast.arg):
            local.add(sub.arg)
    # A name declared global is the module's, whatever the body does with it.
    for sub in ast.walk(node):
        if isinstance(sub, ast.Global):
            local.difference_update(sub.names)
    return loaded - local


def analyse(trees, tasks):
    """``{function: [reason]}`` for the graded functions that break a rule.

    Parameters
    ----------
    trees : list of (cell index, ast.Module)
    tasks : list of {"function": name, "forbid": [names], "dynamic": bool}
    """
    # Every top-level binding of a name, in order: later cells redefine earlier ones, but a
    # function that calls a name may see any of its bindings, so all of them are checked.
    bindings = {}
    for index, tree in trees:
        for stmt in tree.body:
            for name in _bound_names(stmt):
                bindings.setdefault(name, []).append((index, stmt))
    out = {}
    for task in tasks:
        fn = task["function"]
        forbidden = set(task.get("forbid", ()))
        reasons = []
        seen = set()
        todo = [(fn, (fn,))]
        while todo:
            name, path = todo.pop(0)
            if name in seen or name not in bindings:
                continue
            seen.add(name)
            for index, stmt in bindings[name]:
                through = f" through {', '.join(path[1:-1])}" if len(path) > 2 else ""
                via = "" if name == fn else f" (in {name}, which {fn} uses{through})"
                hit = _touches(stmt, forbidden)
                if hit:
                    reasons.append(f"cell {index}, line {hit[0]}: {hit[1]}{via}")
                if forbidden and task.get("dynamic", True):
                    dyn = _dynamic(stmt)
                    if dyn:
                        reasons.append(f"cell {index}, line {dyn[0]}: {dyn[1]}{via}: dynamic code cannot be "
                                       f"checked against this task's rule (no {', '.join(sorted(forbidden))})")
                todo.extend((used, path + (used,)) for used in sorted(_names_used(stmt) - seen))
        if reasons:
            out[fn] = sorted(set(reasons))[:5]
    return out


# ---------------------------------------------------------------------------------------------
# Fingerprints for the similarity report
# ---------------------------------------------------------------------------------------------


def _is_docstring(stmt):
    return isinstance(stmt, ast.Expr) and isinstance(stmt.value, ast.Constant) and isinstance(stmt.value.value, str)


def tokens(node):
    """Normalised token stream of `node`: identifiers renamed by first use, docstrings and comments gone."""
    names = {}
    out = []

    def canon(name):
        if name not in names:
            names[name] = f"v{len(names)}"
        return names[name]

    stack = [node]
    while stack:
        n = stack.pop()
        if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef)):
            out.append("def")
            canon(n.name)
            body = [s for i, s in enumerate(n.body) if not (i == 0 and _is_docstring(s))]
            children = [n.args] + body + list(n.decorator_list)
        elif isinstance(n, ast.Name):
            out.append(canon(n.id))
            continue
        elif isinstance(n, ast.arg):
            out.append("arg:" + canon(n.arg))
            continue
        elif isinstance(n, ast.Attribute):
            out.append("." + n.attr)
            children = [n.value]
        elif isinstance(n, ast.Constant):
            v = n.value
            out.append("S" if isinstance(v, str) else repr(v) if isinstance(v, (int, float, complex, bool)) else "C")
            continue
        elif isinstance(n, (ast.Load, ast.Store, ast.Del)):
            continue
        else:
            out.append(type(n).__name__)
            children = list(ast.iter_child_nodes(n))
        stack.extend(reversed(children))
    return out


def winnow(toks, k=KGRAM, w=WINDOW):
    """Winnowed k-gram hashes of a token stream (a set of ints)."""
    if len(toks) < k:
        return {zlib.crc32(" ".join(toks).encode())} if toks else set()
    hashes = [zlib.crc32("\x1f".join(toks[i:i + k]).encode()) for i in range(len(toks) - k + 1)]
    if len(hashes) <= w:
        return {min(hashes)}
    return {min(hashes[i:i + w]) for i in range(len(hashes) - w + 1)}


def fingerprint_source(source):
    """``{function name: fingerprints}`` of every top-level function of Python `source`."""
    try:
        tree = parse_python(source)
    except (SyntaxError, ValueError, RecursionError, MemoryError):
        return {}
    return {stmt.name: sorted(winnow(tokens(stmt))) for stmt in tree.body
            if isinstance(stmt, (ast.FunctionDef, ast.AsyncFunctionDef))}


def _fingerprints(trees, functions):
    """Per graded function (and the helpers it calls), fingerprints of its last definition."""
    last = {}
    for _, tree in trees:
        for stmt in tree.body:
            for name in _bound_names(stmt):
                last[name] = stmt
    per = {}
    for fn in functions:
        seen, todo, toks = set(), [fn], []
        while todo:
            name = todo.pop()
            if name in seen or name not in last:
                continue
            seen.add(name)
            toks.extend(tokens(last[name]))
            todo.extend(sorted(_names_used(last[name]) - seen))
        if toks:
            per[fn] = sorted(winnow(toks))[:MAX_FUNCTION_PRINTS]
    return per


# ---------------------------------------------------------------------------------------------
# The child's main program
# ---------------------------------------------------------------------------------------------


def inspect_bytes(data, tasks):
    claimed, cells = read_cells(data)
    trees = []
    for cell in cells:
        try:
            trees.append((cell["index"], parse_python(cell["source"])))
        except (SyntaxError, ValueError, RecursionError, MemoryError):
            continue  # the runner reports the cell's SyntaxError
    functions = [t["function"] for t in tasks]
    flags = analyse(trees, tasks)
    per = _fingerprints(trees, functions)
    everything = set()
    for prints in per.values():
        everything.update(prints)
    normal = hashlib.sha256(" ".join(" ".join(tokens(t)) for _, t in trees).encode()).hexdigest()
    return {
        "claimed_exercise": claimed,
        "cells": cells,
        "flags": flags,
        "fingerprints": sorted(everything)[:MAX_PRINTS],
        "function_fingerprints": per,
        "code_hash": normal,
        "digest": hashlib.sha256(data).hexdigest(),
    }


def main():
    config = json.loads(sys.argv[1])
    # Set before the first byte of the submission is read; without them, nothing is read.
    limits = config.get("limits", {})
    held = sandbox.set_limits(limits)
    if sorted(held) != sorted(limits):
        sys.stdout.write(json.dumps({"error": f"the grader could not limit its reading of the notebook "
                                              f"(limits held: {held})"}))
        return
    sys.setrecursionlimit(20000)
    limit = int(config["max_bytes"])
    data = sys.stdin.buffer.read(limit + 1)
    if len(data) > limit:
        out = {"error": f"the notebook is larger than the limit of {limit} bytes"}
    else:
        try:
            out = {"ok": inspect_bytes(data, config["tasks"])}
        except NotNotebook as exc:
            out = {"error": str(exc)}
        except (RecursionError, MemoryError) as exc:
            out = {"error": f"the notebook is too complex to analyse ({type(exc).__name__})"}
    sys.stdout.write(json.dumps(out))
    sys.stdout.flush()


if __name__ == "__main__":
    main()
