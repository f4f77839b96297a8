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
    ``cells``             runnable code cells ``[{"index", "source"}]`` (numbered from 1; IPython syntax neutralised,
                          cells tagged ``skip-grading`` left out),
    ``flags``             ``{function: [reason, ...]}``: graded functions that use the camtheory
                          reference, a name their task forbids, or dynamic code where a rule applies,
    ``fingerprints``      winnowed hashes of the normalised live code of the graded functions and of
                          every function they reach (similarity),
    ``function_fingerprints``  the same per function, each on its own,
    ``code_hash``         hash of all normalised code,
    ``digest``            SHA-256 of the notebook's bytes (with the student, it draws the random cases);
``{"error": "..."}`` when the file is not a readable notebook.

The module is also imported by the grading process, for :func:`fingerprint_source`
(fingerprints of instructor code) and the tests.
"""

import ast
import hashlib
import json
import os
import re
import symtable
import sys
import threading
import zlib

try:  # in the intake child: loaded by the program's first lines (sandbox.child_program)
    import camtheory_child_sandbox as sandbox
    import camtheory_child_zygote as zygote
except ImportError:  # imported in the grading process
    from camtheory.grading import sandbox, zygote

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
#: Functions fingerprinted per notebook (the graded ones and what they reach).
MAX_FUNCTIONS = 50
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
    # Cells are numbered from 1 over all cells, markdown included, as JupyterLab, Notebook and VS Code count them,
    # so that "cell 15, line 3" in the feedback is the cell a student finds.
    for index, cell in enumerate(nb["cells"], 1):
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


#: id(tree) -> (tree, its nodes): the trees walked during one analysis (see _nodes).
_WALKED = {}


def _nodes(tree):
    """Every node of `tree` in :func:`ast.walk`'s order, listed once per analysis: the rules read each statement
    many times (once for every task that reaches it). Only for trees that nothing changes: the parsed cells and
    the code parsed from their strings (a function's live copy is walked afresh).
    """
    hit = _WALKED.get(id(tree))
    if hit is None or hit[0] is not tree:
        hit = _WALKED[id(tree)] = (tree, list(ast.walk(tree)))
    return hit[1]


def _docstrings(node):
    out = set()
    for sub in _nodes(node):
        if isinstance(sub, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef, ast.Module)) and sub.body:
            if _is_docstring(sub.body[0]):
                out.add(id(sub.body[0].value))
    return out


#: Calls whose first argument is code: a constant string there is read as code too.
CODE_CALLS = ("exec", "eval", "compile")
#: How deep code inside code (exec of a string that calls exec ...) is read.
MAX_CODE_DEPTH = 4


def fold_string(node):
    """The text of an expression built from string constants only, or None.

    ``"sym" + "py"``, f-strings of constants, ``"".join(["sym", "py"])`` and
    ``"ab" * 2`` all fold; anything computed at run time does not.
    """
    if isinstance(node, ast.Constant) and isinstance(node.value, str):
        return node.value
    if isinstance(node, ast.BinOp) and isinstance(node.op, ast.Add):
        left, right = fold_string(node.left), fold_string(node.right)
        return left + right if left is not None and right is not None else None
    if isinstance(node, ast.BinOp) and isinstance(node.op, ast.Mult):
        text, count = fold_string(node.left), node.right
        if text is not None and isinstance(count, ast.Constant) and isinstance(count.value, int):
            return text * count.value if 0 <= len(text) * count.value <= 100_000 else None
        return None
    if isinstance(node, ast.JoinedStr):
        parts = [fold_string(v.value if isinstance(v, ast.FormattedValue) else v) for v in node.values]
        return "".join(parts) if all(p is not None for p in parts) else None
    if (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute) and node.func.attr == "join"
            and len(node.args) == 1 and isinstance(node.args[0], (ast.List, ast.Tuple))):
        sep = fold_string(node.func.value)
        parts = [fold_string(e) for e in node.args[0].elts]
        return sep.join(parts) if sep is not None and all(p is not None for p in parts) else None
    return None


def code_strings(node):
    """(line, parsed code) of every ``exec``/``eval``/``compile`` call in `node` whose code is a constant string."""
    out = []
    for sub in _nodes(node):
        if (isinstance(sub, ast.Call) and sub.args and
                (isinstance(sub.func, ast.Name) and sub.func.id in CODE_CALLS or
                 isinstance(sub.func, ast.Attribute) and sub.func.attr in CODE_CALLS)):
            text = fold_string(sub.args[0])
            if text is None:
                continue
            try:
                out.append((sub.lineno, parse_python(text)))
            except (SyntaxError, ValueError, RecursionError, MemoryError):
                continue
    return out


def _touches(node, forbidden, depth=0):
    """First (line, reason) where `node` uses the camtheory reference or a name of `forbidden`.

    Every construct counts (match, walrus, ``except*``, comprehensions, lambdas,
    nested definitions, decorators, class bodies), and so does the code of a
    constant string passed to exec, eval or compile.
    """
    docs = _docstrings(node)
    for sub in _nodes(node):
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
    if depth < MAX_CODE_DEPTH:
        for line, code in code_strings(node):
            hit = _touches(code, forbidden, depth + 1)
            if hit:
                return line, f"{hit[1]} (in the code it passes to exec, eval or compile)"
    return None


def _dynamic(node):
    for sub in _nodes(node):
        name = sub.id if isinstance(sub, ast.Name) else sub.attr if isinstance(sub, ast.Attribute) else None
        if name in DYNAMIC:
            return getattr(sub, "lineno", 0), f"uses {name}"
    return None


def scope_of(stmt, text=None):
    """(names `stmt` binds at the top level, names it reads from there), as Python's own scoping has them.

    From :mod:`symtable`, so a lambda's or a method's parameters, a
    comprehension's variables and a nested function's locals are never
    mistaken for the notebook's top-level names, and every way of binding
    one is seen: assignments, imports, definitions, ``for`` targets, match
    captures, walrus targets (in a comprehension too), ``except ... as``
    names, and ``global`` declarations in functions. `text`: the statement's
    own source (:func:`statement_text`), read instead of its
    :func:`ast.unparse` (a fifth of a notebook's analysis), which stays the
    fallback.
    """
    try:
        table = symtable.symtable(text, "<statement>", "exec") if text is not None else None
    except (SyntaxError, ValueError):
        table = None
    if table is None:
        table = symtable.symtable(ast.unparse(stmt), "<statement>", "exec")
    binds, uses = set(), set()
    for sym in table.get_symbols():
        if sym.is_assigned() or sym.is_imported() or sym.is_namespace():
            binds.add(sym.get_name())
        if sym.is_referenced():
            uses.add(sym.get_name())
    stack = list(table.get_children())
    while stack:
        scope = stack.pop()
        for sym in scope.get_symbols():
            if sym.is_declared_global() and (sym.is_assigned() or sym.is_imported()):
                binds.add(sym.get_name())
            if sym.is_global() and sym.is_referenced():
                uses.add(sym.get_name())
        stack.extend(scope.get_children())
    return binds, uses


#: Where Python's tokenizer ends a line (a form feed or another of str.splitlines' separators does not).
_LINE_END = re.compile(r"\r\n|\r|\n")


def source_lines(source):
    """The lines of `source` as :mod:`ast` numbers them (from 1: index 0 is line 1), each with its line end."""
    out, start = [], 0
    for m in _LINE_END.finditer(source):
        out.append(source[start:m.end()])
        start = m.end()
    out.append(source[start:])
    return out


def statement_text(lines, stmt):
    """The source of the top-level statement `stmt` (its decorators too) from `lines`, or None.

    As :func:`ast.get_source_segment` cuts it (columns are UTF-8 byte
    offsets), without splitting the whole source again for each statement.
    """
    decorators = getattr(stmt, "decorator_list", None)
    first = decorators[0].lineno if decorators else stmt.lineno
    if stmt.end_lineno is None or stmt.end_col_offset is None or not 1 <= first <= stmt.end_lineno <= len(lines):
        return None
    col = 0 if decorators else stmt.col_offset  # a decorator's "@" starts its line at the top level
    chunk = [line.encode("utf-8") for line in lines[first - 1:stmt.end_lineno]]
    chunk[-1] = chunk[-1][:stmt.end_col_offset]
    chunk[0] = chunk[0][col:]
    return b"".join(chunk).decode("utf-8")


def _statements(trees, sources=None):
    """(where, statement, binds, uses) of every top-level statement, the code of exec'd constant strings too.

    `where` is the cell index, or for code run by exec ``(cell index, line of the exec call)``.
    `sources` maps a cell index to the source its tree was parsed from (read instead of unparsing its statements).
    """
    out = []
    for index, tree in trees:
        source = (sources or {}).get(index)
        lines = source_lines(source) if source is not None else None
        todo = [(stmt, index, 0) for stmt in tree.body]
        while todo:
            stmt, where, depth = todo.pop(0)
            try:
                text = statement_text(lines, stmt) if lines is not None and depth == 0 else None
                binds, uses = scope_of(stmt, text)
            except (SyntaxError, ValueError, RecursionError, MemoryError):
                continue
            out.append((where, stmt, binds, uses))
            if depth < MAX_CODE_DEPTH:
                # exec("...") at the top level binds names at the top level: its code counts as statements.
                outer = where if isinstance(where, tuple) else (where, None)
                todo += [(inner, (outer[0], outer[1] or line), depth + 1) for line, code in code_strings(stmt)
                         for inner in code.body]
    return out


def _place(where, line):
    """'cell 3, line 2', or for code run by exec 'cell 3, line 2 (in the code it passes to exec)'."""
    if isinstance(where, tuple):
        return f"cell {where[0]}, line {where[1]} (in the code it passes to exec)"
    return f"cell {where}, line {line}"


def analyse(trees, tasks, statements=None):
    """``{function: [reason]}`` for the graded functions that break a rule.

    The rule is checked on the function and on every top-level binding of
    every name it reads, and so on (helpers, aliases, decorators, classes).
    Where the notebook binds names in ways no reader can follow (exec of a
    computed string, ``globals()``, ``setattr`` ...), a name the function
    reads with no visible binding is flagged under a task's rule too.

    Parameters
    ----------
    trees : list of (cell index, ast.Module)
    tasks : list of {"function": name, "forbid": [names], "dynamic": bool}
    """
    import builtins

    # Every top-level binding of a name, in order: later cells redefine earlier ones, but a
    # function that calls a name may see any of its bindings, so all of them are checked.
    statements = _statements(trees) if statements is None else statements
    bindings = {}
    for index, stmt, binds, uses in statements:
        for name in binds:
            bindings.setdefault(name, []).append((index, stmt, uses))
    # Code that binds names no reader can follow: exec of a computed string, globals(), setattr on a module ...
    hidden_binder = next(((where, hit) for where, stmt, _, _ in statements if (hit := _dynamic(stmt))), None)
    out = {}
    for task in tasks:
        fn = task["function"]
        forbidden = set(task.get("forbid", ()))
        reasons = []
        seen = set()
        todo = [(fn, (fn,))]
        while todo:
            name, path = todo.pop(0)
            if name in seen:
                continue
            seen.add(name)
            through = f" through {', '.join(path[1:-1])}" if len(path) > 2 else ""
            via = "" if name == fn else f" (in {name}, which {fn} uses{through})"
            if name not in bindings:
                if forbidden and hidden_binder and name != fn and not hasattr(builtins, name):
                    where, (line, what) = hidden_binder
                    reasons.append(f"{fn} uses {name}, which no cell binds visibly ({_place(where, line)} {what}): "
                                   f"dynamic code cannot be checked against this task's rule "
                                   f"(no {', '.join(sorted(forbidden))})")
                continue
            for where, stmt, uses in bindings[name]:
                hit = _touches(stmt, forbidden)
                if hit:
                    reasons.append(f"{_place(where, hit[0])}: {hit[1]}{via}")
                if forbidden and task.get("dynamic", True):
                    dyn = _dynamic(stmt)
                    if dyn:
                        reasons.append(f"{_place(where, dyn[0])}: {dyn[1]}{via}: dynamic code cannot be "
                                       f"checked against this task's rule (no {', '.join(sorted(forbidden))})")
                todo.extend((used, path + (used,)) for used in sorted(uses - seen))
        if reasons:
            out[fn] = sorted(set(reasons))[:5]
    return out


# ---------------------------------------------------------------------------------------------
# Fingerprints for the similarity report
# ---------------------------------------------------------------------------------------------


def _is_docstring(stmt):
    return isinstance(stmt, ast.Expr) and isinstance(stmt.value, ast.Constant) and isinstance(stmt.value.value, str)


class _DeadCode(ast.NodeTransformer):
    """Removes what a function's behaviour does not depend on: the padding of a copy.

    Decorators; docstrings and other bare constants; ``pass``; statements
    after a ``return``, ``raise``, ``break`` or ``continue``; the branch of an
    ``if`` (or the loop of a ``while``) on a constant that is never taken;
    assignments without calls to local names nothing reads; nested functions
    nothing calls.
    """

    def __init__(self, read):
        self.read = read

    def _block(self, body):
        out = []
        for stmt in body:
            new = self.visit(stmt)
            for s in new if isinstance(new, list) else [new] if new is not None else []:
                out.append(s)
                if isinstance(s, (ast.Return, ast.Raise, ast.Break, ast.Continue)):
                    return out
        return out

    def generic_visit(self, node):
        for name in ("body", "orelse", "finalbody"):
            block = getattr(node, name, None)
            if isinstance(block, list) and not isinstance(node, ast.IfExp):
                new = self._block(block)
                # A block that must hold a statement keeps one (the tree stays valid Python).
                setattr(node, name, new or ([ast.Pass()] if name == "body" else []))
        if isinstance(node, (ast.Try, ast.TryStar)):
            node.handlers = [self.visit(h) for h in node.handlers]
        if isinstance(node, ast.Match):
            for case in node.cases:
                case.body = self._block(case.body) or [ast.Pass()]
        return node

    def visit_FunctionDef(self, node):
        node.decorator_list = []
        return self.generic_visit(node)

    visit_AsyncFunctionDef = visit_FunctionDef

    def visit_ClassDef(self, node):
        node.decorator_list = []
        return self.generic_visit(node)

    def visit_Expr(self, node):
        return None if isinstance(node.value, ast.Constant) else node

    def visit_Pass(self, node):
        return None

    def visit_If(self, node):
        if isinstance(node.test, ast.Constant):
            return self._block(node.body if node.test.value else node.orelse)
        return self.generic_visit(node)

    def visit_While(self, node):
        if isinstance(node.test, ast.Constant) and not node.test.value:
            return self._block(node.orelse)
        return self.generic_visit(node)

    def visit_Assign(self, node):
        names = [t.id for t in node.targets if isinstance(t, ast.Name)]
        pure = not any(isinstance(n, (ast.Call, ast.Yield, ast.YieldFrom, ast.Await, ast.NamedExpr))
                       for n in ast.walk(node.value))
        if pure and len(names) == len(node.targets) and not set(names) & self.read:
            return None
        return node


def copy_tree(node):
    """A copy of the syntax tree `node` (lists of nodes too): every node new, its constants shared (immutable).

    What :func:`copy.deepcopy` makes of a tree from :func:`ast.parse`, at a fraction of its cost (deepcopy's
    bookkeeping was most of a notebook's fingerprinting).
    """
    if isinstance(node, list):
        return [copy_tree(n) for n in node]
    if not isinstance(node, ast.AST):
        return node
    new = node.__class__()
    for name, value in ast.iter_fields(node):
        setattr(new, name, copy_tree(value))
    for name in node._attributes:
        if hasattr(node, name):
            setattr(new, name, getattr(node, name))
    return new


def live(fn):
    """A copy of function `fn` without its dead code and decorators (see :class:`_DeadCode`)."""
    fn = copy_tree(fn)
    nodes = list(ast.walk(fn))  # ast.walk lists a node's children before it yields it: the same nodes as below
    read = {n.id for n in nodes if isinstance(n, ast.Name) and isinstance(n.ctx, ast.Load)}
    nested = [n for n in nodes if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef)) and n is not fn]
    dead = {id(n) for n in nested if n.name not in read}
    for node in nodes:
        for name in ("body", "orelse", "finalbody"):
            block = getattr(node, name, None)
            if isinstance(block, list) and not isinstance(node, ast.IfExp):
                setattr(node, name, [s for s in block if id(s) not in dead])
    cleaned = _DeadCode(read).visit(fn)
    return cleaned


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
            children = [n.args] + body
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


def function_prints(fn):
    """The fingerprints of one function: its live code (no dead code, no decorators), normalised, winnowed."""
    return winnow(tokens(live(fn)))


def definitions(node):
    """Every function `node` defines at its own top level, also inside if/try/with/for/match blocks."""
    out, stack = [], [node]
    while stack:
        n = stack.pop()
        for child in ast.iter_child_nodes(n):
            if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef)):
                out.append(child)
            elif not isinstance(child, (ast.ClassDef, ast.Lambda, ast.expr)):
                stack.append(child)
    return out


def fingerprint_source(source):
    """``{function name: fingerprints}`` of every top-level function of Python `source`."""
    try:
        tree = parse_python(source)
    except (SyntaxError, ValueError, RecursionError, MemoryError):
        return {}
    try:
        statements = _statements([(0, tree)], {0: source})
        return {fn.name: sorted(function_prints(fn)) for _, stmt, _, _ in statements for fn in definitions(
            ast.Module(body=[stmt], type_ignores=[]))}
    finally:
        _WALKED.clear()


def _fingerprints(statements, functions):
    """Fingerprints of every function the graded `functions` reach (each on its own, its last definition)."""
    last = {}
    for _, stmt, binds, uses in statements:
        defs = {fn.name: fn for fn in definitions(ast.Module(body=[stmt], type_ignores=[]))}
        for name in binds:
            last[name] = (defs.get(name), uses)
    per, seen, todo = {}, set(), list(functions)
    while todo and len(per) < MAX_FUNCTIONS:
        name = todo.pop(0)
        if name in seen or name not in last:
            continue
        seen.add(name)
        fn, uses = last[name]
        if fn is not None:
            body = live(fn)
            prints = sorted(winnow(tokens(body)))[:MAX_FUNCTION_PRINTS]
            if prints:
                per[name] = prints
            try:
                uses = scope_of(body)[1]  # what the live code calls: not its decorators, not its dead code
            except (SyntaxError, ValueError, RecursionError, MemoryError):
                pass
        todo.extend(sorted(uses - seen))
    return per


# ---------------------------------------------------------------------------------------------
# The child's main program
# ---------------------------------------------------------------------------------------------


def inspect_bytes(data, tasks):
    try:
        return _inspect_bytes(data, tasks)
    finally:
        _WALKED.clear()


def _inspect_bytes(data, tasks):
    claimed, cells = read_cells(data)
    trees = []
    for cell in cells:
        try:
            trees.append((cell["index"], parse_python(cell["source"])))
        except (SyntaxError, ValueError, RecursionError, MemoryError):
            continue  # the runner reports the cell's SyntaxError
    functions = [t["function"] for t in tasks]
    statements = _statements(trees, {cell["index"]: cell["source"] for cell in cells})
    try:
        flags = analyse(trees, tasks, statements)
    except Exception as exc:  # a rule that cannot be checked is not passed: its tasks are flagged (fail closed)
        flags = {t["function"]: [f"the grader could not check this task's rules on the notebook "
                                 f"({type(exc).__name__})"] for t in tasks if t.get("forbid")}
    try:
        per = _fingerprints(statements, functions)
    except Exception:  # fingerprints only inform the similarity report
        per = {}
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


def read_notebook(fd, max_bytes, tasks):
    """The answer, ``{"ok": ...}`` or ``{"error": ...}``, for the notebook open on the descriptor `fd`.

    Reads at most `max_bytes` (one more says it is too large) and parses it
    with a deep recursion limit (put back afterwards): the caller has set the
    limits the reading runs under.
    """
    depth = sys.getrecursionlimit()
    sys.setrecursionlimit(20000)
    try:
        with open(fd, "rb", closefd=False) as fh:
            data = fh.read(max_bytes + 1)
        if len(data) > max_bytes:
            return {"error": f"the notebook is larger than the limit of {max_bytes} bytes"}
        try:
            return {"ok": inspect_bytes(data, tasks)}
        except NotNotebook as exc:
            return {"error": str(exc)}
        except (RecursionError, MemoryError) as exc:
            return {"error": f"the notebook is too complex to analyse ({type(exc).__name__})"}
    finally:
        sys.setrecursionlimit(depth)


#: The answer when the limits of reading could not be set: without them, nothing is read.
UNLIMITED = "the grader could not limit its reading of the notebook"


def read_in_child(settings, address_space):
    """In the grading child (the fork path): the answer for its notebook, read under the intake's own limits.

    `settings` is ``{"fd", "max_bytes", "tasks", "memory", "cpu"}``: the
    notebook's descriptor (closed here), and the address space (beyond the
    `address_space` bytes the child had before it read anything) and CPU
    seconds the reading may take, as an intake child of its own would have.
    Nothing of the submission has run yet: the answer is this program's own.
    """
    try:
        with sandbox.reading_limits(settings["memory"], settings["cpu"], address_space) as held:
            if not held:
                return {"error": UNLIMITED}
            return read_notebook(settings["fd"], int(settings["max_bytes"]), settings["tasks"])
    finally:
        os.close(settings["fd"])


def main():
    config = json.loads(sys.argv[1])
    # Set before the first byte of the submission is read; without them, nothing is read.
    limits = config.get("limits", {})
    held = sandbox.set_limits(limits)
    if sorted(held) != sorted(limits):
        sys.stdout.write(json.dumps({"error": f"{UNLIMITED} (limits held: {held})"}))
        return
    out = read_notebook(0, int(config["max_bytes"]), config["tasks"])
    sys.stdout.write(json.dumps(out))
    sys.stdout.flush()


if __name__ == "__main__":
    zygote.run(main)
