"""The grading child: runs one submission's code under limits and answers calls.

This file is the main program of the child process. The parent passes it
with ``python -s -S -B -c`` (so the child needs no path into the
repository), after its libraries (:mod:`~camtheory.grading.wire`, the wire
format; :mod:`~camtheory.grading.sandbox`, the lock-down; the fork server;
:mod:`~camtheory.grading._inspect`, the notebook's reader) loaded from their
text (:func:`camtheory.grading.sandbox.child_program`); a JSON configuration
comes as ``sys.argv[1]`` and the request (the notebook's code cells and the
inputs of every task) on stdin. On the fork path the child first reads the
notebook itself, once locked down (the intake's answer is its first event). The child

1. gives itself a private, size-limited working folder (a tmpfs in a mount
   namespace of its own: the disk quota of the submission), imports numpy,
   then locks itself down: resource limits, no capabilities, a Landlock
   file-system sandbox (read-only access to the standard library and to the
   packages the exercise grants, read-write access to the working folder,
   nothing else: no other package, no repository, no hidden tests; no TCP, no
   signals or ptrace outside the sandbox) and a seccomp filter (no fork, exec,
   sockets, mounts or reads of other processes' memory);
2. seeds ``random`` and ``numpy.random`` so that the same notebook behaves
   the same in every run, then executes the code cells one by one, recording
   each cell's error and going on, as "Run all" in Jupyter would;
3. calls each task's function on the inputs it was sent and writes the
   outputs back, one JSON line per event, on the result channel; then it
   says that it waits, and reads from the same channel either one line of
   further tasks (the parent sends the ladders of the tasks that failed:
   simple inputs that make the feedback, run in the same namespace) or the
   channel's end, after which it ends.

It never sees the expected answers, and it decides nothing: the parent
validates every event against its schema (:mod:`camtheory.grading.wire`),
decodes every output as data (a sympy answer travels as ``srepr`` text that
the parent parses without evaluating), compares and scores. So nothing the
submission does here (monkeypatching numpy or this program, forging events,
exiting) can turn a wrong answer into a pass.
"""

import json
import os
import sys

try:  # in the child: loaded by the program's first lines (sandbox.child_program)
    import camtheory_child__inspect as reader
    import camtheory_child_sandbox as sandbox
    import camtheory_child_wire as wire
    import camtheory_child_zygote as zygote
except ImportError:  # imported in the grading process (tests, documentation)
    from camtheory.grading import zygote
    from camtheory.grading import _inspect as reader
    from camtheory.grading import sandbox, wire

#: Exit status of a child that finished its request normally.
EXIT_DONE = 0


# Captured at start-up: a submission may rebind the builtins it sees (builtins.ValueError = ...).
_NOT_IMPLEMENTED, _VALUE_ERROR, _SYSTEM_EXIT = NotImplementedError, ValueError, SystemExit


class TimeLimitExceeded(BaseException):
    """Raised by the interval timer. A BaseException, so `except Exception` does not swallow it."""


class _Blocker:
    """Meta-path finder that refuses modules a submission may not use."""

    def __init__(self, names, message):
        self.names = frozenset(names)
        self.message = message

    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in self.names:
            raise ImportError(self.message.format(name=name), name=name)
        return None


def _describe_exception(exc):
    """Plain-data description of an exception raised by student code."""
    info = {"type": type(exc).__name__[:100], "message": wire.safe_repr(exc, 500)}
    try:
        info["message"] = str(exc)[:500]
    except BaseException:
        pass
    info["timeout"] = isinstance(exc, TimeLimitExceeded)
    info["not_implemented"] = isinstance(exc, _NOT_IMPLEMENTED)
    if info["not_implemented"]:
        owner = _stub_owner(exc)
        if owner:
            info["stub"] = owner[:100]
    info["value_error"] = isinstance(exc, _VALUE_ERROR)
    if isinstance(exc, _SYSTEM_EXIT):
        info["exit"] = wire.safe_repr(exc.code, 100)
    tb = exc.__traceback__
    line = None
    while tb is not None:
        if tb.tb_frame.f_code.co_filename.startswith("<cell "):
            line = (tb.tb_frame.f_code.co_filename, tb.tb_lineno)
        tb = tb.tb_next
    if line:
        info["where"] = f"{line[0][1:-1]}, line {line[1]}"[:200]
    return info


def _stub_owner(exc):
    """Name of the notebook function whose body raised `exc` (a NotImplementedError)."""
    name = None
    tb = exc.__traceback__
    while tb is not None:
        code = tb.tb_frame.f_code
        if code.co_filename.startswith("<cell ") and code.co_name != "<module>":
            name = code.co_name
        tb = tb.tb_next
    return name


class _Harness:
    """What the child's own code needs while the submission runs: bound at start-up, before any of it runs.

    (A submission may later replace ``json.dumps``, ``os.write`` or the signal module's functions.)
    """

    def __init__(self, result_fd):
        import signal

        self.result_fd = result_fd
        self.write, self.read, self.dumps, self.loads = os.write, os.read, json.dumps, json.loads
        self.setitimer, self.timer = signal.setitimer, signal.ITIMER_REAL

    def send(self, obj):
        data = (self.dumps(obj, allow_nan=False) + "\n").encode("utf-8")
        view = memoryview(data)
        while view:
            view = view[self.write(self.result_fd, view):]

    def next_request(self):
        """The parent's next request on the result channel (one JSON line), or None at the channel's end."""
        data = b""
        while not data.endswith(b"\n"):
            try:
                chunk = self.read(self.result_fd, 65536)
            except OSError:
                return None
            if not chunk:
                return None
            data += chunk
        return self.loads(data.decode("utf-8"))

    def run_with_limit(self, budget, fn, *args, **kwargs):
        self.setitimer(self.timer, max(budget, 1e-3))
        try:
            return fn(*args, **kwargs)
        finally:
            self.setitimer(self.timer, 0)

    def flush(self):
        for stream in (sys.stdout, sys.stderr):
            try:
                stream.flush()
            except BaseException:
                pass


def _start(config, harness):
    """Quota, imports, the lock-down, the notebook (fork path), the request: all before the submission runs."""
    quota = config.get("quota") or {}
    tmpfs = False
    if quota and config.get("private_tmpfs", True):
        tmpfs = sandbox.private_workdir(os.getcwd(), quota["bytes"], quota["files"])
    sys.path[:] = list(config["sys_path"])
    os.environ.update({"OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"})
    import numpy  # loaded before the sandbox closes the file system (a zygote's child has it already)
    import random
    import signal

    base = sandbox.address_space()  # read before Landlock closes /proc
    held = sandbox.lock_down(config)
    held["quota"] = "tmpfs" if tmpfs else "watchdog"
    if "intake" in config:  # the fork path: this child reads its notebook itself, then waits for the request
        harness.send({"ev": "intake", **reader.read_in_child(config["intake"], base)})
    # The submission is read only now, with every restriction in force.
    request = json.loads(sys.stdin.buffer.read().decode("utf-8"))
    devnull = os.open(os.devnull, os.O_RDONLY)
    os.dup2(devnull, 0)
    os.close(devnull)
    message = "{name} cannot be imported in a graded submission: write the function yourself with numpy"
    sys.meta_path.insert(0, _Blocker(config.get("blocked_modules", []), message))
    # The same notebook draws the same "random" numbers in every run.
    random.seed(0)
    numpy.random.seed(0)

    def on_alarm(signum, frame):
        raise TimeLimitExceeded("time limit exceeded")

    signal.signal(signal.SIGALRM, on_alarm)
    return request, held


def _run_cell(harness, cell, budget, namespace):
    """Execute one code cell; its error (or None), as plain data."""
    index = cell["index"]
    try:
        code = compile(cell["source"], f"<cell {index}>", "exec")
    except SyntaxError as exc:
        return {"type": type(exc).__name__, "message": f"{str(exc.msg)[:400]} (line {exc.lineno})", "syntax": True}
    except (ValueError, OverflowError, MemoryError, RecursionError) as exc:
        return {"type": type(exc).__name__, "message": str(exc)[:500], "syntax": True}
    try:
        harness.run_with_limit(budget, exec, code, namespace)
    except BaseException as exc:
        return _describe_exception(exc)
    return None


def _run_task(harness, task, namespace):
    """Call the task's function on each of its cases; the task_end event with every output encoded."""
    import time
    import warnings

    out = {"ev": "task_end", "name": task["name"], "results": []}
    fn = namespace.get(task["function"])
    if fn is None:
        out["missing"] = True
        return out
    if not callable(fn):
        out["not_callable"] = wire.safe_repr(fn, 100)
        return out
    module = getattr(fn, "__module__", None)
    out["module"] = module[:200] if isinstance(module, str) else wire.safe_repr(module, 200)
    deadline = time.monotonic() + float(task["budget"])
    encode = wire.Encoder()  # one per task: it may reuse the task's previous answer
    for case in task["cases"]:
        args = wire.decode(case["args"], sympy_inputs=True)
        kwargs = wire.decode(case["kwargs"], sympy_inputs=True)
        left = deadline - time.monotonic()
        if left <= 0:
            out["results"].append({"error": {"type": "TimeoutError", "message": "time limit exceeded",
                                             "timeout": True}})
            break
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            start = time.monotonic()
            try:
                value = harness.run_with_limit(left, fn, *args, **kwargs)
                res = {"ok": harness.run_with_limit(max(deadline - time.monotonic(), 0.5), encode, value)}
            except BaseException as exc:
                res = {"error": _describe_exception(exc)}
            res["seconds"] = time.monotonic() - start
            names = []
            for w in caught[:20]:
                try:
                    names.append([c.__name__ for c in w.category.__mro__][:8])
                except BaseException:
                    pass
            res["warnings"] = names
        out["results"].append(res)
        if res.get("error", {}).get("timeout"):
            break
    return out


def main():
    config = json.loads(sys.argv[1])
    harness = _Harness(int(config["result_fd"]))
    request, held = _start(config, harness)
    harness.send({"ev": "ready", "sandbox": held})
    namespace = {"__name__": "__main__", "__builtins__": __builtins__}
    skip = set(request.get("skip_cells", []))
    budget = float(request["cell_budget"])
    for cell in request["cells"]:
        if cell["index"] in skip:
            continue
        harness.send({"ev": "cell", "index": cell["index"], "budget": budget})
        error = _run_cell(harness, cell, budget, namespace)
        harness.flush()
        harness.send({"ev": "cell_end", "index": cell["index"], "error": error})
    tasks = request["tasks"]
    while tasks is not None:
        for task in tasks:
            harness.send({"ev": "task", "name": task["name"], "budget": float(task["budget"])})
            out = _run_task(harness, task, namespace)
            harness.flush()
            harness.send(out)
        harness.send({"ev": "wait"})
        more = harness.next_request()
        tasks = more["tasks"] if more else None
    harness.flush()
    harness.send({"ev": "done"})
    # Skip interpreter shutdown: no atexit handler or __del__ of the submission runs.
    os._exit(EXIT_DONE)


if __name__ == "__main__":
    zygote.run(main)
