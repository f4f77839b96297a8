"""The wire format between the grading child and the grading process: plain JSON values, never code.

Both sides use this module: the child (:mod:`camtheory.grading._child`) to
:func:`encode` what a student's function returned, the grading process to
:func:`encode` the inputs it sends and to :func:`decode` the answers. It
needs only the standard library and numpy, because the child loads it from
its text before the sandbox closes the file system
(:func:`camtheory.grading.sandbox.child_program`).

:func:`decode` never evaluates code or unpickles: it only rebuilds plain
containers, strings, sympy text and numeric arrays of four fixed dtypes.
"""

import base64

#: The only dtypes that cross the pipe, as numpy dtype strings.
WIRE_DTYPES = ("|b1", "<i8", "<f8", "<c16")
#: Caps that keep one output from flooding the pipe.
MAX_ELEMENTS = 1_000_000
MAX_ITEMS = 1_000
MAX_DEPTH = 8
MAX_STR = 10_000
MAX_SYMPY_TEXT = 1_000_000


class WireError(ValueError):
    """A message on the pipe does not follow the wire format."""


def safe_repr(obj, limit=300):
    try:
        text = repr(obj)
    except BaseException as exc:  # a hostile __repr__ must not stop the harness
        text = f"<unrepresentable {type(obj).__name__}: {type(exc).__name__}>"
    if not isinstance(text, str):
        text = "<repr did not return a str>"
    return text if len(text) <= limit else text[:limit] + "..."


def _encode_array(np, arr, scalar):
    kind = arr.dtype.kind
    if kind == "b":
        arr = arr.astype("|b1")
    elif kind in "iu":
        if arr.size and (arr.max() > 2**63 - 1 or arr.min() < -(2**63)):
            arr = arr.astype("<f8")
        else:
            arr = arr.astype("<i8")
    elif kind == "f":
        arr = arr.astype("<f8")
    elif kind == "c":
        arr = arr.astype("<c16")
    else:
        return None
    if arr.size > MAX_ELEMENTS:
        return {"t": "toolarge", "shape": [int(n) for n in arr.shape]}
    data = np.ascontiguousarray(arr).tobytes()
    return {
        "t": "nd",
        "dtype": arr.dtype.str,
        "shape": [int(n) for n in arr.shape],
        "scalar": bool(scalar),
        "b64": base64.b64encode(data).decode("ascii"),
    }


def is_sympy(obj):
    module = getattr(type(obj), "__module__", "") or ""
    return isinstance(module, str) and module.split(".")[0] == "sympy"


def encode(obj, depth=0):
    """Encode `obj` as a JSON-able value of the wire format.

    Numbers and numeric arrays become base64 buffers of a fixed dtype;
    tuples, lists and dicts with string keys are encoded item by item; a
    sympy object becomes its ``srepr`` text; a sympy input for the child
    (an object with a ``sympy_text`` attribute) travels as that text;
    anything else becomes its type name and a short repr.
    """
    import numpy as np

    if depth > MAX_DEPTH:
        return {"t": "object", "type": type(obj).__name__, "repr": "<nested too deeply>"}
    if obj is None:
        return {"t": "none"}
    if isinstance(obj, bool):
        return {"t": "bool", "v": obj}
    if isinstance(obj, str):
        return {"t": "str", "v": obj[:MAX_STR]}
    if type(obj).__name__ == "SympyInput" and isinstance(getattr(obj, "text", None), str):
        return {"t": "sympy_in", "v": obj.text}
    if is_sympy(obj):
        return _encode_sympy(obj)
    if isinstance(obj, (int, float, complex, np.generic)) and not isinstance(obj, (str, bytes)):
        try:
            out = _encode_array(np, np.asarray(obj), scalar=True)
        except (OverflowError, ValueError, TypeError):
            out = None
        if out is not None:
            return out
    if isinstance(obj, np.ndarray):
        out = _encode_array(np, obj, scalar=False)
        if out is not None:
            return out
    if isinstance(obj, (tuple, list)):
        if len(obj) > MAX_ITEMS:
            return {"t": "toolarge", "shape": [len(obj)]}
        return {"t": type(obj).__name__, "v": [encode(x, depth + 1) for x in obj]}
    if isinstance(obj, dict):
        if len(obj) > MAX_ITEMS:
            return {"t": "toolarge", "shape": [len(obj)]}
        return {
            "t": "dict",
            "v": [[str(k)[:200], encode(v, depth + 1)] for k, v in obj.items()],
        }
    return {"t": "object", "type": type(obj).__name__[:100], "repr": safe_repr(obj)}


class Encoder:
    """:func:`encode`, remembering the previous answer: one made of the very same sympy objects reuses its text.

    A symbolic function called on each case of a task often returns the same expression (sympy keeps the
    objects it made, a matrix's entries too), and its ``srepr`` costs more than the call.
    """

    def __init__(self):
        self._last = (None, None, None)  # the previous answer's identity, the answer itself, its encoding

    def __call__(self, value):
        key, objects = self._identity(value)
        if key is not None and key == self._last[0]:
            return self._last[2]
        encoded = encode(value)
        # The objects whose ids make the key are kept alive, so that no later object can take one of their
        # ids: a mutable matrix changed in place keeps its identity but not its entries.
        self._last = (key, objects, encoded)
        return encoded

    @staticmethod
    def _identity(value):
        """``(key, objects)``: the key of the sympy objects an answer is made of, and those objects; (None, None)."""
        if not is_sympy(value):
            return None, None
        if hasattr(value, "shape"):  # a matrix or an array: iterable entry by entry
            entries = tuple(value)
            return (type(value), tuple(value.shape), tuple(id(e) for e in entries)), entries
        return (type(value), id(value)), value


def _encode_sympy(obj):
    import sympy

    text = sympy.srepr(obj)
    if not isinstance(text, str) or len(text) > MAX_SYMPY_TEXT:
        return {"t": "toolarge", "shape": [len(text) if isinstance(text, str) else 0]}
    return {"t": "sympy", "v": text}


def sympy_from_srepr(text):
    """The sympy object whose ``srepr`` is `text` (a sympy input, in the child): its constructor calls, made.

    What ``sympify`` of the text gives, a fifth of its cost (it tokenizes and transforms the text, then
    evaluates it): the text is read with :mod:`ast`, and only calls of sympy's public names on literals,
    lists and tuples of them are made.

    Raises
    ------
    WireError
        If the text is not such calls.
    """
    import ast

    import sympy

    def build(node):
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Name):
            return name(node.func.id)(*[build(a) for a in node.args],
                                      **{kw.arg: build(kw.value) for kw in node.keywords if _keyword(kw)})
        if isinstance(node, ast.Name):
            return name(node.id)
        if isinstance(node, ast.Constant):
            return node.value
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub):
            return -build(node.operand)
        if isinstance(node, (ast.List, ast.Tuple)):
            items = [build(e) for e in node.elts]
            return items if isinstance(node, ast.List) else tuple(items)
        raise WireError(f"not srepr text ({type(node).__name__})")

    def name(text):
        _need(not text.startswith("_") and hasattr(sympy, text), f"not a sympy name: {text[:40]!r}")
        return getattr(sympy, text)

    try:
        tree = ast.parse(text, mode="eval")
    except (SyntaxError, ValueError, RecursionError, MemoryError) as exc:
        raise WireError(f"not srepr text ({type(exc).__name__})") from None
    return build(tree.body)


def _keyword(kw):
    _need(kw.arg is not None, "not srepr text (**)")
    return True


class SympyText:
    """A sympy answer as it arrives in the parent: ``srepr`` text, parsed later as data."""

    def __init__(self, text):
        self.text = text

    def __repr__(self):
        return f"sympy {self.text[:120]}"


class Opaque:
    """An output that is neither numeric, nor a container, nor sympy."""

    def __init__(self, type_name, text):
        self.type_name = type_name
        self.text = text

    def __repr__(self):
        return f"<{self.type_name} {self.text}>"


class TooLarge:
    """An output larger than the wire format carries."""

    def __init__(self, shape):
        self.shape = tuple(shape)

    def __repr__(self):
        return f"<output too large, shape {self.shape}>"


def _need(cond, what):
    if not cond:
        raise WireError(what)


def decode(msg, depth=0, sympy_inputs=False):
    """Rebuild a value from :func:`encode`'s output, validating every field.

    Raises
    ------
    WireError
        If `msg` is not well formed. Nothing in `msg` is ever executed.
    """
    import numpy as np

    _need(depth <= MAX_DEPTH + 1, "nested too deeply")
    _need(isinstance(msg, dict) and isinstance(msg.get("t"), str), "not a tagged value")
    tag = msg["t"]
    if tag == "none":
        return None
    if tag == "bool":
        _need(isinstance(msg.get("v"), bool), "bad bool")
        return msg["v"]
    if tag == "str":
        _need(isinstance(msg.get("v"), str), "bad str")
        return msg["v"]
    if tag == "nd":
        dtype, shape, b64 = msg.get("dtype"), msg.get("shape"), msg.get("b64")
        _need(dtype in WIRE_DTYPES, f"dtype {dtype!r} not allowed")
        _need(isinstance(shape, list) and len(shape) <= 32, "bad shape")
        _need(all(isinstance(n, int) and not isinstance(n, bool) and n >= 0 for n in shape), "bad shape")
        _need(isinstance(b64, str), "bad data")
        count = 1
        for n in shape:
            count *= n
        _need(count <= MAX_ELEMENTS, "array too large")
        try:
            raw = base64.b64decode(b64.encode("ascii"), validate=True)
        except (ValueError, UnicodeEncodeError) as exc:
            raise WireError("bad base64") from exc
        dt = np.dtype(dtype)
        _need(len(raw) == count * dt.itemsize, "data does not match shape")
        arr = np.frombuffer(raw, dtype=dt).reshape(shape).copy()
        if msg.get("scalar") is True and arr.ndim == 0:
            return arr[()].item()
        return arr
    if tag in ("tuple", "list"):
        items = msg.get("v")
        _need(isinstance(items, list) and len(items) <= MAX_ITEMS, "bad sequence")
        seq = [decode(x, depth + 1, sympy_inputs) for x in items]
        return tuple(seq) if tag == "tuple" else seq
    if tag == "dict":
        items = msg.get("v")
        _need(isinstance(items, list) and len(items) <= MAX_ITEMS, "bad dict")
        out = {}
        for pair in items:
            _need(isinstance(pair, list) and len(pair) == 2 and isinstance(pair[0], str), "bad dict item")
            out[pair[0]] = decode(pair[1], depth + 1, sympy_inputs)
        return out
    if tag == "sympy":
        _need(isinstance(msg.get("v"), str) and len(msg["v"]) <= MAX_SYMPY_TEXT, "bad sympy text")
        return SympyText(msg["v"])
    if tag == "sympy_in":
        _need(sympy_inputs and isinstance(msg.get("v"), str), "unexpected sympy input")
        return sympy_from_srepr(msg["v"])
    if tag == "object":
        _need(isinstance(msg.get("type"), str) and isinstance(msg.get("repr"), str), "bad object")
        return Opaque(msg["type"][:100], msg["repr"][:400])
    if tag == "toolarge":
        shape = msg.get("shape")
        _need(isinstance(shape, list) and all(isinstance(n, int) for n in shape), "bad shape")
        return TooLarge(shape[:32])
    raise WireError(f"unknown tag {tag!r}")


# --------------------------------------------------------------------------------------
# Events: what the child may say on the result pipe, checked by the grading process
# --------------------------------------------------------------------------------------

#: Largest event line the grading process reads, and the deepest nesting and most values it accepts in one.
MAX_EVENT_DEPTH = 2 * MAX_DEPTH + 12
MAX_EVENT_VALUES = 4 * MAX_ITEMS * MAX_ITEMS
#: Longest text of each field of an error description (the child cuts its texts shorter).
ERROR_TEXT = {"type": 120, "message": 600, "stub": 120, "exit": 120, "where": 200}
ERROR_FLAGS = ("timeout", "not_implemented", "value_error", "syntax")
#: What the child may report about its sandbox (ready event).
SANDBOX_LIMITS = ("cpu", "as", "fsize", "nproc", "nofile", "core")


def _reject_constant(name):
    raise WireError(f"{name} is not a number of the wire format")


def _finite_float(text):
    value = float(text)
    if value != value or value in (float("inf"), float("-inf")):
        raise WireError(f"the number {text[:40]} is not finite")
    return value


def parse_event(line):
    """The JSON object of one event line, strictly: no NaN or infinity, bounded nesting and size.

    Raises
    ------
    WireError
        If the line is not such an object.
    """
    import json

    try:
        ev = json.loads(line.decode("utf-8"), parse_constant=_reject_constant, parse_float=_finite_float)
    except WireError:
        raise
    except (ValueError, UnicodeDecodeError, RecursionError, MemoryError) as exc:
        raise WireError(f"not a JSON line ({type(exc).__name__})") from None
    _need(isinstance(ev, dict) and isinstance(ev.get("ev"), str), "not an event")
    _bounded(ev)
    return ev


def _bounded(value):
    """Raise WireError if `value` nests deeper than MAX_EVENT_DEPTH or holds more than MAX_EVENT_VALUES values."""
    stack, count = [(value, 0)], 0
    while stack:
        item, depth = stack.pop()
        count += 1
        _need(depth <= MAX_EVENT_DEPTH, "nested too deeply")
        _need(count <= MAX_EVENT_VALUES, "too many values")
        if isinstance(item, dict):
            stack.extend((v, depth + 1) for v in item.values())
        elif isinstance(item, list):
            stack.extend((v, depth + 1) for v in item)


def _text(value, limit, what):
    _need(isinstance(value, str) and len(value) <= limit, f"{what} must be text of at most {limit} characters")
    return value


def _only(ev, keys, what):
    extra = sorted(set(ev) - set(keys))
    _need(not extra, f"{what} has unknown fields {extra[:5]}")


def check_error(err, what="error"):
    """An error description of student code (as the child's ``_describe_exception`` makes it), checked."""
    _need(isinstance(err, dict), f"{what} must be an object")
    _only(err, (*ERROR_TEXT, *ERROR_FLAGS), what)
    _text(err.get("type"), ERROR_TEXT["type"], f"{what}.type")
    for key, limit in ERROR_TEXT.items():
        if key in err:
            _text(err[key], limit, f"{what}.{key}")
    for key in ERROR_FLAGS:
        if key in err:
            _need(isinstance(err[key], bool), f"{what}.{key} must be true or false")
    return err


def _check_result(res, i):
    what = f"result {i}"
    _need(isinstance(res, dict), f"{what} must be an object")
    _only(res, ("ok", "error", "seconds", "warnings"), what)
    _need(("ok" in res) != ("error" in res), f"{what} must hold either ok or error")
    if "error" in res:
        check_error(res["error"], f"{what}.error")
    else:
        _need(isinstance(res["ok"], dict) and isinstance(res["ok"].get("t"), str), f"{what}.ok must be a value")
    seconds = res.get("seconds", 0.0)
    _need(isinstance(seconds, (int, float)) and not isinstance(seconds, bool) and seconds >= 0,
          f"{what}.seconds must be a non-negative number")
    warned = res.get("warnings", [])
    _need(isinstance(warned, list) and len(warned) <= 20, f"{what}.warnings must be a list of at most 20")
    for names in warned:
        _need(isinstance(names, list) and len(names) <= 8 and all(isinstance(n, str) and len(n) <= 100 for n in names),
              f"{what}.warnings must list class names")


def check_sandbox(held):
    """The child's description of its sandbox (ready event), checked."""
    _need(isinstance(held, dict), "sandbox must be an object")
    _only(held, ("limits", "capabilities", "landlock", "seccomp", "quota"), "sandbox")
    limits = held.get("limits", [])
    _need(isinstance(limits, list) and all(n in SANDBOX_LIMITS for n in limits), "sandbox.limits must name limits")
    for key in ("capabilities", "seccomp"):
        _need(isinstance(held.get(key, False), bool), f"sandbox.{key} must be true or false")
    landlock = held.get("landlock", 0)
    _need(isinstance(landlock, int) and not isinstance(landlock, bool) and 0 <= landlock < 100,
          "sandbox.landlock must be an ABI version")
    _need(held.get("quota", "watchdog") in ("tmpfs", "watchdog"), "sandbox.quota must be tmpfs or watchdog")
    return held


def check_event(ev, expected):
    """Check event `ev` (from :func:`parse_event`) against what the grading process expects next.

    `expected` is ``("ready",)``, ``("start", kind, key)`` (the next cell or
    task may start), ``("wait",)`` once every one has run (the child waits
    for more tasks), ``("done",)`` once it has been told that none come, or
    ``("end", kind, key, cases)``; an event that is not exactly the expected
    one, or whose fields do not follow the schema, raises WireError.
    """
    kind = ev["ev"]
    if expected[0] == "ready":
        _need(kind == "ready", f"{kind} before ready")
        _only(ev, ("ev", "sandbox"), "ready")
        check_sandbox(ev.get("sandbox"))
        return
    if expected[0] == "wait":
        _need(kind == "wait", f"{kind} after the last task")
        _only(ev, ("ev",), "wait")
        return
    if expected[0] == "done":
        _need(kind == "done", f"{kind} after the last task")
        _only(ev, ("ev",), "done")
        return
    unit, key = expected[1], expected[2]
    field = "index" if unit == "cell" else "name"
    if expected[0] == "start":
        _need(kind == unit, f"{kind} where {unit} {key} should start")
        _only(ev, ("ev", field, "budget"), kind)
        _need(ev.get(field) == key and type(ev.get(field)) is type(key), f"{kind} names another {unit}")
        return
    _need(kind == f"{unit}_end", f"{kind} while {unit} {key} runs")
    _need(ev.get(field) == key and type(ev.get(field)) is type(key), f"{kind} names another {unit}")
    if unit == "cell":
        _only(ev, ("ev", "index", "error"), kind)
        if ev.get("error") is not None:
            check_error(ev["error"], "error")
        return
    _only(ev, ("ev", "name", "results", "missing", "not_callable", "module"), kind)
    results = ev.get("results", [])
    _need(isinstance(results, list) and len(results) <= expected[3], f"results must list at most {expected[3]}")
    for i, res in enumerate(results):
        _check_result(res, i)
    if "missing" in ev:
        _need(ev["missing"] is True, "missing must be true")
    if "not_callable" in ev:
        _text(ev["not_callable"], 120, "not_callable")
    if "module" in ev:
        _text(ev["module"], 220, "module")
