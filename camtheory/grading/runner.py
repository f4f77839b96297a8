"""Run one submission in its own sandboxed child process and collect its outputs.

The parent (this module) forks the child from the zygote of the exercise's
import grant (:mod:`camtheory.grading.forkserver`: a warm
``python -s -S -B -c <wire, sandbox, zygote, _child>`` that has imported
numpy, and sympy where the grant has it), or starts that program afresh for
every child (the process-per-submission path). Either way the child runs in
a session of its own and a fresh temporary working folder, with a minimal
environment, locks itself down before it reads the request, and talks to the
parent over pipes:

* stdin carries the request (code cells and task inputs), then is closed;
* a dedicated result channel (a socket pair) carries one JSON event per line
  back; when the child has run every task of its request it says so
  (``wait``), and the parent answers on the same channel with one line of
  further tasks (the ladders of the tasks that failed, see
  :func:`run_submission`) or by closing its side, after which the child ends
  (``done``);
* stdout and stderr are drained continuously (until the child's end, after
  its last event too) and only their first bytes are kept, so megabytes of
  printing cost nothing but CPU time.

What the child may read is decided here and enforced by the kernel
(Landlock): a private folder of links to the standard library (without its
``site-packages``) and to exactly the packages the exercise grants (numpy,
and sympy where the exercise needs it). Whatever the submission does to
``sys.path`` or ``sys.meta_path``, scipy, OpenCV, scikit-image and camtheory
itself cannot be read, so they cannot be imported.

A watchdog enforces a time budget on every cell and every task (the child
has its own interval timer; the watchdog covers code that defeats it) and a
wall-clock limit on the whole submission, by killing the child's process
group. When the child dies or is killed while running a cell, that cell is
recorded and the child is restarted without it; while running a task, the
task is recorded and the child is restarted with the remaining tasks. Each
restart removes one cell or one task, so the loop ends.
"""

import atexit
import importlib.util
import json
import os
import select
import selectors
import shutil
import signal
import socket
import subprocess
import sys
import sysconfig
import tempfile
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

from camtheory.grading import _child, _inspect, forkserver, intake, wire, zygote
from camtheory.grading import sandbox as lockdown

#: Bytes of stdout and of stderr kept for the report.
OUTPUT_HEAD = 4096
#: Bytes one submission may send on the result pipe, all its child's restarts together.
MAX_RESULT_BYTES = 16_000_000
#: Longest line of every event but a task's results (a cell's end, a start, ready, done), in bytes.
MAX_EVENT_LINE = 65_536
#: Extra seconds granted beyond a budget before the watchdog kills.
GRACE = 1.0
#: Seconds a child may take to start (import numpy) and lock itself down.
STARTUP_TIMEOUT = 30.0
#: Seconds of harness work allowed between two cells or tasks.
HARNESS_SLACK = 10.0
#: Modules a submission may not import: a friendly message; the kernel enforces the rule (see _environment).
BLOCKED_MODULES = ("camtheory", "scipy", "cv2", "skimage", "sklearn", "torch", "transforms3d", "pytransform3d")
#: What each grantable package needs on disk besides itself.
PACKAGE_FILES = {"numpy": ("numpy", "numpy.libs"), "sympy": ("sympy", "mpmath")}
#: Entries of the standard-library folder the child never sees: installed packages live there.
HIDDEN_STDLIB = ("site-packages", "dist-packages")

DEFAULT_LIMITS = {
    "as": 3 * 1024**3,  # address space, bytes
    "fsize": 16 * 1024**2,  # largest file the submission may write, bytes
    "nofile": 256,
    "nproc": 0,
    "core": 0,
}
#: Disk quota of one submission: total bytes and number of files in its working folder.
DEFAULT_QUOTA = {"bytes": 64 * 1024**2, "files": 128}

#: The environment of every child (each adds its working folder as HOME and TMPDIR).
CHILD_ENV = {
    "PATH": "/usr/bin:/bin",
    "LANG": "C.UTF-8",
    "LC_ALL": "C.UTF-8",
    "PYTHONHASHSEED": "0",  # the same set and dict orders in every run
    "OPENBLAS_NUM_THREADS": "1",
    "OMP_NUM_THREADS": "1",
    "MKL_NUM_THREADS": "1",
    "MPLBACKEND": "Agg",
}
#: The interpreter's flags for the child: no user site, no site, no bytecode written.
CHILD_FLAGS = ("-s", "-S", "-B")
#: What a zygote of the grading child imports before it forks: the modules of every grant, then the harness's own.
#: Besides the packages, the modules they import lazily on first use, which every child would otherwise import
#: again: numpy.random (the harness seeds it), and what sympy's core arithmetic loads inside its functions
#: (Add.flatten the tensor module, relations the assumptions wrapper, exp and the trigonometric functions SetExpr).
PRELOAD = {"numpy": ("numpy", "numpy.random"),
           "sympy": ("sympy", "sympy.parsing.sympy_parser", "sympy.tensor.tensor", "sympy.assumptions.wrapper",
                     "sympy.sets.setexpr")}
HARNESS_MODULES = ("random", "signal", "time", "warnings", "ctypes", "resource", "platform", "struct", "types",
                   "base64")

_CHILD_SOURCE = lockdown.child_program(_child, [wire, lockdown, zygote, _inspect])
_ENV_LOCK = threading.Lock()
_ENVIRONMENTS = {}


def _stdlib_dirs():
    out = []
    for key in ("stdlib", "platstdlib"):
        p = sysconfig.get_paths().get(key)
        if p and os.path.isdir(p) and os.path.realpath(p) not in out:
            out.append(os.path.realpath(p))
    return out


def _package_dirs(name):
    """Real folders of package `name` and of what it needs (``numpy.libs``, ``mpmath``), as installed here."""
    out = []
    for part in PACKAGE_FILES[name]:
        base = part.split(".")[0]
        spec = importlib.util.find_spec(base)
        if spec is None or not spec.submodule_search_locations:
            if part == base:
                raise RuntimeError(f"the grader needs {base} installed to grade exercises that use it")
            continue
        folder = Path(list(spec.submodule_search_locations)[0]).resolve()
        target = folder if part == base else folder.parent / part
        if target.is_dir():
            out.append(target)
    return out


def _grant(packages):
    """The import grant of `packages`, as a key: numpy always, and what else the exercise grants."""
    return tuple(sorted(set(packages) | {"numpy"}))


def _environment(packages):
    """(sys.path, read paths) of the child for `packages`: a private folder of links, created once per set.

    ``stdlib/`` links every entry of the standard library except its
    ``site-packages``; ``packages/`` links exactly the granted packages. The
    read paths are the link folder and the links' real targets, nothing else.
    """
    key = _grant(packages)
    with _ENV_LOCK:
        if key in _ENVIRONMENTS:
            return _ENVIRONMENTS[key]
        root = Path(tempfile.mkdtemp(prefix="camtheory-grading-env-"))
        atexit.register(shutil.rmtree, root, True)
        sys_path, reads = [], [str(root)]
        for i, stdlib in enumerate(_stdlib_dirs()):
            link_dir = root / f"stdlib{i}"
            link_dir.mkdir()
            for entry in sorted(os.listdir(stdlib)):
                if entry in HIDDEN_STDLIB:
                    continue
                target = os.path.join(stdlib, entry)
                os.symlink(target, link_dir / entry)
                reads.append(os.path.realpath(target))
            sys_path += [str(link_dir), str(link_dir / "lib-dynload")]
        pkg_dir = root / "packages"
        pkg_dir.mkdir()
        for name in key:
            for target in _package_dirs(name):
                os.symlink(target, pkg_dir / target.name)
                reads.append(str(target))
        sys_path.append(str(pkg_dir))
        reads.append("/dev/urandom")
        _ENVIRONMENTS[key] = (sys_path, sorted(set(reads)))
        return _ENVIRONMENTS[key]


@dataclass
class Outcome:
    """Everything one child run (or a chain of restarts) reported, every event checked against its schema."""

    cell_errors: dict = field(default_factory=dict)
    tasks: dict = field(default_factory=dict)
    ladders: dict = field(default_factory=dict)  # task name -> the task_end of its follow-up (see run_submission)
    elapsed: dict = field(default_factory=dict)  # task name -> seconds between its start and end, by our clock
    sandbox: dict = field(default_factory=dict)
    stdout: bytes = b""
    stderr: bytes = b""
    stdout_bytes: int = 0
    stderr_bytes: int = 0
    restarts: int = 0
    fatal: str = ""


@dataclass
class Budget:
    """What one submission may still cost, every restart of its child together: result bytes and time."""

    deadline: float
    result_bytes: int = MAX_RESULT_BYTES


@dataclass
class _Run:
    plan: list  # (kind, key, budget, cases) of every cell and task, in the order the child runs them
    budget: Budget
    follow_up: object = None  # follow_up(run) -> the tasks to send when the child waits for more ([]: none)
    channel: object = None  # our end of the result channel
    events: list = field(default_factory=list)
    waiting: bool = False  # the child has said "wait" and been answered: only "done" may follow now
    outgoing: bytes = b""  # what we still have to write on the result channel (a follow-up request)
    elapsed: dict = field(default_factory=dict)
    ready: bool = False
    cursor: int = 0  # the unit of the plan that runs or starts next
    current: tuple = ()  # ("cell", index) or ("task", name) while one is running
    last: tuple = ()  # the unit that ran last: blamed for a message sent between two units
    unit_deadline: float = 0.0
    started: float = 0.0  # when the running unit started, by our clock
    done: bool = False
    killed: str = ""
    timed_out: bool = False
    returncode: int = None
    stdout: bytearray = field(default_factory=bytearray)
    stderr: bytearray = field(default_factory=bytearray)
    stdout_bytes: int = 0
    stderr_bytes: int = 0
    workdir: str = ""
    quota: dict = None
    quota_checked: float = 0.0
    watch_quota: bool = True
    status_lost: bool = False

    def line_limit(self):
        """Longest line the next event may be: only a task's results are large."""
        return self.budget.result_bytes if self.expected()[0] == "end" and self.current[0] == "task" else MAX_EVENT_LINE

    def expected(self):
        """What the child must say next (see :func:`camtheory.grading.wire.check_event`)."""
        if not self.ready:
            return ("ready",)
        if self.current:
            kind, key, _, cases = self.plan[self.cursor]
            return ("end", kind, key, cases)
        if self.cursor == len(self.plan):
            return ("done",) if self.waiting else ("wait",)
        kind, key, _, _ = self.plan[self.cursor]
        return ("start", kind, key)


def _describe_end(run):
    if run.killed:
        return run.killed
    code = run.returncode
    if code is None and run.status_lost:
        return "the process ended after its fork server had ended, so its exit status is unknown"
    if code is None:
        return "the process stopped answering"
    if code < 0:
        try:
            name = signal.Signals(-code).name
        except ValueError:
            name = f"signal {-code}"
        if -code == signal.SIGXCPU:
            return "the process used up its CPU time limit (SIGXCPU)"
        if -code == signal.SIGKILL:
            return "the process was killed (SIGKILL; out of memory?)"
        return f"the process crashed ({name})"
    return f"the process ended with exit status {code} (sys.exit or os._exit?)"


def _kill(proc):
    if isinstance(proc, forkserver.ForkedProcess):
        proc.kill()
        return
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass
    try:
        proc.kill()
    except OSError:
        pass


def _plan(request):
    """(kind, key, budget, cases) of every unit the child will run for `request`, in its order."""
    skip = set(request["skip_cells"])
    plan = [("cell", c["index"], float(request["cell_budget"]), 0) for c in request["cells"] if c["index"] not in skip]
    return plan + [("task", t["name"], float(t["budget"]), len(t["cases"])) for t in request["tasks"]]


def grading_zygote(packages):
    """The zygote that forks grading children for the import grant `packages` (one per grant in this process)."""
    key = _grant(packages)
    sys_path, _ = _environment(packages)
    preload = [m for name in key for m in PRELOAD.get(name, (name,))] + list(HARNESS_MODULES)
    return forkserver.get(("grade", key), f"grading ({' and '.join(key)})",
                          [sys.executable, *CHILD_FLAGS, "-c", _CHILD_SOURCE], CHILD_ENV, preload, sys_path)


class _Child:
    """One grading child as it runs: its process, our end of its result channel, its working folder."""

    def __init__(self, packages, limits, sandbox, quota, fork, intake=None):
        """Start it: forked from the zygote of `packages`, or a process of its own.

        `intake` (fork path only): ``(settings, descriptor)`` of the notebook it
        reads first (see :func:`start_reading`); the descriptor becomes its 4.
        """
        self.packages, self.limits, self.sandbox, self.quota, self.fork = packages, limits, sandbox, quota, fork
        self.proc = None
        self.workdir = tempfile.mkdtemp(prefix="camtheory-grade-")
        sys_path, read_paths = _environment(packages)
        # Both ways on one channel: the child's events, and our answer when it waits for more tasks.
        self.channel, theirs = socket.socketpair(socket.AF_UNIX, socket.SOCK_STREAM)
        w_fd = theirs.detach()
        config = {
            "result_fd": zygote.FIRST_EXTRA_FD if fork else w_fd,
            "sys_path": sys_path,
            "read_paths": read_paths,
            "write_paths": [self.workdir, os.devnull],
            "limits": limits,
            "quota": quota,
            "blocked_modules": list(BLOCKED_MODULES),
            "landlock": sandbox,
            "seccomp": sandbox,
            "private_tmpfs": sandbox,
            "die_with_parent": not fork,
        }
        extra = [w_fd]
        if intake is not None:
            config["intake"] = {**intake[0], "fd": zygote.FIRST_EXTRA_FD + 1}
            extra.append(intake[1])
        home = {"HOME": self.workdir, "TMPDIR": self.workdir}
        try:
            if fork:
                self.proc = grading_zygote(packages).spawn(json.dumps(config), self.workdir, home,
                                                           stdin=forkserver.PIPE, stdout=forkserver.PIPE,
                                                           stderr=forkserver.PIPE, extra=extra)
            else:
                self.proc = subprocess.Popen(
                    [sys.executable, *CHILD_FLAGS, "-c", _CHILD_SOURCE, json.dumps(config)],
                    stdin=subprocess.PIPE,
                    stdout=subprocess.PIPE,
                    stderr=subprocess.PIPE,
                    cwd=self.workdir,
                    env={**CHILD_ENV, **home},
                    pass_fds=(w_fd,),
                    start_new_session=True,
                )
        except BaseException:
            self.close()
            raise
        finally:
            os.close(w_fd)

    def close(self, run=None):
        """Kill the child (its process group) if it runs, reap it, and remove its folder; its end goes in `run`."""
        self.channel.close()
        proc, self.proc = self.proc, None
        if proc is not None:
            _kill(proc)
            try:
                proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                pass
            if run is not None:
                if run.returncode is None:
                    run.returncode = proc.returncode
                run.status_lost = getattr(proc, "lost", False)
            if self.fork:
                proc.close()
            for stream in (proc.stdin, proc.stdout, proc.stderr):
                try:
                    stream.close()
                except OSError:
                    pass
        shutil.rmtree(self.workdir, ignore_errors=True)


def _spawn_and_talk(request, *, budget, limits, sandbox, packages, quota, fork, follow_up=None, child=None):
    """Start one child (forked from a zygote, or a process of its own), feed it `request`, collect its events.

    `child`: a child already started (see :func:`start_reading`), used instead of a new one.
    """
    run = _Run(plan=_plan(request), budget=budget, follow_up=follow_up)
    payload = json.dumps(request).encode("utf-8")
    if child is None:
        child = _Child(packages, limits, sandbox, quota, fork)
    run.workdir, run.quota, run.channel = child.workdir, quota, child.channel
    try:
        _talk(child.proc, child.channel, payload, run, budget)
    finally:
        child.close(run)
    return run


class Reading:
    """A grading child forked to read its notebook first: the intake in the same warm child.

    Made by :func:`start_reading`; ``submission`` is what it read. It waits
    (blocked on its standard input, before any of the submission runs) for the
    request that :func:`run_submission` sends it with ``started=``; ``close()``
    ends it where the submission goes no further.
    """

    def __init__(self, child, submission):
        self.child, self.submission = child, submission
        self.meanwhile = None

    def close(self):
        if self.child is not None:
            self.child.close()
            self.child = None


def _limits(limits, total_timeout):
    limits = dict(DEFAULT_LIMITS if limits is None else limits)
    limits.setdefault("cpu", int(total_timeout) + 2)
    return limits


def start_reading(path, rules, *, packages, total_timeout, limits=None, sandbox=True, quota=None,
                  max_bytes=intake.MAX_NOTEBOOK_BYTES, meanwhile=None):
    """Open the notebook `path` and fork the grading child of `packages`, which reads and analyses it first.

    The child parses the notebook once it is locked down, under the intake's
    own limits (:data:`camtheory.grading.intake.INTAKE_MEMORY` and
    ``INTAKE_CPU``, and ``INTAKE_WALL`` seconds by this process's clock), and
    sends its answer as its first event; a notebook that cannot be read gets
    the same :class:`~camtheory.grading.intake.IntakeError` as
    :func:`~camtheory.grading.intake.read_submission` gives it. One fork per
    submission, where the intake child was a second one. Fork path only.

    Parameters
    ----------
    path : str or Path
    rules : list of dict
        ``{"function", "forbid"}`` of each task: the static rules.
    packages, total_timeout, limits, sandbox, quota
        As :func:`run_submission` gets them (its first child is this one). The
        CPU limit has the reading's ``INTAKE_CPU`` seconds added.
    meanwhile : callable, optional
        Called while the child reads (this process would only wait): its
        value is the Reading's ``meanwhile``.

    Returns
    -------
    Reading

    Raises
    ------
    IntakeError
    """
    fd, st = intake.open_regular(path, max_bytes)
    limits = _limits(limits, total_timeout)
    limits["cpu"] += intake.INTAKE_CPU
    settings = {"max_bytes": max_bytes, "tasks": list(rules), "memory": intake.INTAKE_MEMORY,
                "cpu": intake.INTAKE_CPU}
    try:
        child = _Child(packages, limits, sandbox, DEFAULT_QUOTA if quota is None else dict(quota), True,
                       intake=(settings, fd))
    finally:
        os.close(fd)
    try:
        early = meanwhile() if meanwhile is not None else None
        returncode, answer = _read_answer(child)
        reading = Reading(child, intake.submission_of(path, st, returncode, answer))
    except BaseException:
        child.close()
        raise
    reading.meanwhile = early
    return reading


def _read_answer(child):
    """(exit status or None, the child's first line): at most ``MAX_INTAKE_OUTPUT + 1`` bytes in ``INTAKE_WALL`` s.

    Raises IntakeError when the time is up. The exit status is None while the
    child runs (it sent its line and waits) or when its fork server lost it.
    """
    deadline = time.monotonic() + intake.INTAKE_WALL
    sock, buf = child.channel, bytearray()
    while b"\n" not in buf and len(buf) <= intake.MAX_INTAKE_OUTPUT:
        left = deadline - time.monotonic()
        if left <= 0 or not select.select([sock], [], [], left)[0]:
            raise intake.too_slow()
        try:
            chunk = sock.recv(1 << 20)
        except OSError:
            chunk = b""
        if not chunk:  # it ended without an answer: its exit status says why
            try:
                return child.proc.wait(timeout=max(0.0, deadline - time.monotonic())), bytes(buf)
            except subprocess.TimeoutExpired:
                raise intake.too_slow() from None
        buf += chunk
    line, _, rest = bytes(buf).partition(b"\n")
    return None, bytes(buf) if rest else line  # nothing may follow the answer: what does is unreadable


def _over_quota(run):
    """True when the working folder holds more than the quota (the watchdog, where no tmpfs holds it)."""
    total = count = 0
    stack = [run.workdir]
    while stack:
        try:
            entries = list(os.scandir(stack.pop()))
        except OSError:
            continue
        for entry in entries:
            count += 1
            if count > run.quota["files"]:
                return True
            try:
                if entry.is_dir(follow_symlinks=False):
                    stack.append(entry.path)
                else:
                    total += entry.stat(follow_symlinks=False).st_blocks * 512
            except OSError:
                continue
            if total > run.quota["bytes"]:
                return True
    return False


#: Seconds between two checks of the working folder by the quota watchdog.
QUOTA_INTERVAL = 0.2
#: Seconds the parent keeps reading stdout and stderr after the child's last event.
DRAIN_TIMEOUT = 2.0


def _talk(proc, channel, payload, run, budget):
    r_fd = channel.fileno()
    sel = selectors.DefaultSelector()
    for f in (proc.stdin, proc.stdout, proc.stderr):
        os.set_blocking(f.fileno(), False)
    os.set_blocking(r_fd, False)
    sel.register(proc.stdin, selectors.EVENT_WRITE, "stdin")
    sel.register(proc.stdout, selectors.EVENT_READ, "stdout")
    sel.register(proc.stderr, selectors.EVENT_READ, "stderr")
    sel.register(r_fd, selectors.EVENT_READ, "result")
    view = memoryview(payload)
    buf = bytearray()
    activity_deadline = time.monotonic() + STARTUP_TIMEOUT
    drain_until = None
    open_streams = {"stdout", "stderr", "result"}
    try:
        while open_streams:
            now = time.monotonic()
            if run.done:
                # The child sent its last event: keep what it printed, for a moment, then stop.
                if "stdout" not in open_streams and "stderr" not in open_streams or now >= drain_until:
                    return
            elif run.quota and run.watch_quota and now - run.quota_checked >= QUOTA_INTERVAL:
                run.quota_checked = now
                if _over_quota(run):
                    run.killed = (f"the submission wrote more than its disk quota "
                                  f"({run.quota['bytes'] // 1024**2} MiB in at most {run.quota['files']} files)")
                    return
            if now >= budget.deadline:
                run.killed = "the submission used up its total time limit"
                run.timed_out = True
                return
            if now >= activity_deadline:
                if run.current:
                    run.killed = f"{run.current[0]} {run.current[1]} did not finish within its time limit"
                    run.timed_out = True
                else:
                    run.killed = "the process stopped answering"
                return
            timeout = min(budget.deadline, activity_deadline, drain_until or budget.deadline) - now
            if run.quota and run.watch_quota and not run.done:
                timeout = min(timeout, QUOTA_INTERVAL)
            for key, mask in sel.select(timeout=timeout):
                name = key.data
                if name == "result" and mask & selectors.EVENT_WRITE:
                    try:
                        run.outgoing = run.outgoing[os.write(r_fd, run.outgoing[:65536]):]
                    except BlockingIOError:
                        pass
                    except OSError:
                        run.outgoing = b""
                    if not run.outgoing:
                        sel.modify(r_fd, selectors.EVENT_READ, "result")
                    if not mask & selectors.EVENT_READ:
                        continue
                if name == "stdin":
                    try:
                        n = os.write(proc.stdin.fileno(), view[:65536])
                        view = view[n:]
                    except BlockingIOError:
                        continue
                    except (BrokenPipeError, OSError):
                        view = view[:0]
                    if not view:
                        sel.unregister(proc.stdin)
                        proc.stdin.close()
                    continue
                fd = r_fd if name == "result" else key.fileobj.fileno()
                try:
                    chunk = os.read(fd, 65536)
                except BlockingIOError:
                    continue
                except OSError:
                    chunk = b""
                if not chunk:
                    sel.unregister(key.fileobj)
                    open_streams.discard(name)
                    continue
                if name in ("stdout", "stderr"):
                    head = run.stdout if name == "stdout" else run.stderr
                    if len(head) < OUTPUT_HEAD:
                        head.extend(chunk[: OUTPUT_HEAD - len(head)])
                    if name == "stdout":
                        run.stdout_bytes += len(chunk)
                    else:
                        run.stderr_bytes += len(chunk)
                    continue
                budget.result_bytes -= len(chunk)
                if budget.result_bytes < 0:
                    run.killed = _over_budget()
                    return
                # Only the new chunk is searched for line ends: a line without one costs no rescans.
                start = len(buf)
                buf.extend(chunk)
                while (end := buf.find(b"\n", start)) >= 0 or len(buf) > run.line_limit():
                    if end < 0 or end > run.line_limit():
                        run.killed = (_over_budget() if run.line_limit() != MAX_EVENT_LINE else
                                      f"the process sent a malformed or out-of-order message to the grader (a line "
                                      f"of more than {MAX_EVENT_LINE} bytes where {run.expected()[0]} "
                                      f"{' '.join(map(str, run.expected()[1:3]))} was due)")
                        return
                    line = bytes(buf[:end])
                    del buf[:end + 1]
                    start = 0
                    new_deadline = _handle_event(line, run)
                    if run.killed:
                        return
                    if new_deadline is not None:
                        activity_deadline = new_deadline
                    if run.outgoing:
                        sel.modify(r_fd, selectors.EVENT_READ | selectors.EVENT_WRITE, "result")
                    if run.done and drain_until is None:
                        drain_until = time.monotonic() + DRAIN_TIMEOUT
                        activity_deadline = drain_until + 1
            if run.done:
                continue
            if "result" not in open_streams:
                # The child closed its result pipe: wait briefly for it to exit, then report.
                try:
                    run.returncode = proc.wait(timeout=2)
                except subprocess.TimeoutExpired:
                    run.killed = "the process closed its result pipe and kept running"
                return
    finally:
        sel.close()


def _end_requests(channel):
    """Tell the child that no more tasks come: our side of the channel is closed for writing."""
    if channel is None:
        return
    try:
        channel.shutdown(socket.SHUT_WR)
    except OSError:
        pass


def _over_budget():
    return f"the process sent more than the {MAX_RESULT_BYTES // 10**6} MB of results the grader accepts from one submission"


def _handle_event(line, run):
    """Check one event line against its schema and the plan, apply it to `run`; return the next deadline.

    Nothing in an event is trusted: it must be exactly the event the plan
    expects next (each cell and task starts once, in order), every field
    of it must follow its schema (types, sizes, nesting, finite numbers),
    and the time limits are the parent's own. A unit's deadline is fixed
    when it starts; an end event can only shorten the wait that follows.
    Any other message ends the child, and the unit that ran is blamed.
    """
    try:
        ev = wire.parse_event(line)
        wire.check_event(ev, run.expected())
    except wire.WireError as exc:
        run.killed = f"the process sent a malformed or out-of-order message to the grader ({exc})"
        return None
    now = time.monotonic()
    kind = ev["ev"]
    if kind == "ready":
        run.ready = True
        # Sent before any submission code runs, so it tells the truth about the quota.
        run.watch_quota = ev["sandbox"].get("quota") != "tmpfs"
        run.events.append(ev)
        return now + HARNESS_SLACK
    if kind == "done":
        run.done = True
        return None
    if kind == "wait":
        more = run.follow_up(run) if run.follow_up is not None else []
        if more:
            run.plan += [("task", t["name"], float(t["budget"]), len(t["cases"])) for t in more]
            run.outgoing = (json.dumps({"tasks": more}) + "\n").encode("utf-8")
            # Every scored task has its answers: a message out of turn from now on costs the follow-ups, never them.
            run.last = ("task", more[0]["name"])
        else:
            run.waiting = True
            _end_requests(run.channel)
        return now + HARNESS_SLACK
    unit, key, budget, _ = run.plan[run.cursor]
    run.events.append(ev)
    if kind == unit:
        run.current = run.last = (unit, key)
        run.unit_deadline = now + budget + GRACE
        run.started = now
        return run.unit_deadline
    run.current = ()
    run.cursor += 1
    if unit == "task":
        run.elapsed[key] = now - run.started
    return min(now, run.unit_deadline) + HARNESS_SLACK


def _ran_out(task_end):
    """Whether a task's answers stopped at its time limit (the child's last answer says so)."""
    results = task_end.get("results") if isinstance(task_end, dict) else None
    return bool(results) and isinstance(results[-1], dict) and bool(results[-1].get("error", {}).get("timeout"))


def run_submission(cells, tasks, *, cell_budget, total_timeout, limits=None, sandbox=True, packages=("numpy",),
                   quota=None, fork_server=None, follow_ups=None, started=None):
    """Run a submission's cells and tasks in child processes, restarting after fatal errors.

    Parameters
    ----------
    cells : sequence of notebook.CodeCell
        Code to execute, in order.
    tasks : sequence of dict
        ``{"name", "function", "budget", "cases": [{"args", "kwargs"}]}``
        with arguments already encoded by :func:`camtheory.grading.wire.encode`.
    cell_budget : float
        Seconds each top-level cell may run.
    total_timeout : float
        Wall-clock seconds for the whole submission, restarts included.
    limits : dict, optional
        Resource limits for the child (see ``DEFAULT_LIMITS``); the CPU
        limit is derived from `total_timeout`.
    sandbox : bool
        Apply Landlock, seccomp and the private tmpfs where available.
    packages : sequence of str
        Third-party packages the child may read (see ``PACKAGE_FILES``).
    quota : dict, optional
        ``{"bytes", "files"}`` of the working folder (default ``DEFAULT_QUOTA``).
    fork_server : bool, optional
        Fork each child from the zygote of its import grant (:mod:`camtheory.grading.forkserver`)
        rather than start a process of its own; by default where the platform
        has fork servers, unless ``CAMTHEORY_FORK_SERVER=0``.
    follow_ups : callable, optional
        ``follow_ups(outcomes)``, called once, when every task of `tasks` has
        its outcome (``{name: its task_end event, or how it ended}``): the
        tasks to run next, in the same child (its namespace as the cells left
        it), each ``{"name", "function", "cases"}`` with the name of the task
        it follows. Each runs within what that task left of its budget (by
        this process's clock; none where it stopped at its time limit), and
        the submission's time limit and result bytes cover them too; their
        task_end events are ``Outcome.ladders``.
    started : Reading, optional
        The child that read the notebook (:func:`start_reading`, with the same
        `packages`, `sandbox` and `quota`): the first child; closed here.

    Returns
    -------
    Outcome
        With the time limit and the result bytes (``MAX_RESULT_BYTES``)
        shared by every restart of the child.
    """
    limits = _limits(limits, total_timeout)
    quota = dict(DEFAULT_QUOTA if quota is None else quota)
    first = None
    if started is not None:
        first, started.child = started.child, None
        if first is not None and (_grant(first.packages), first.sandbox, first.quota) != (_grant(packages), sandbox,
                                                                                          quota):
            first.close()
            raise ValueError(f"started must be a child of this submission's packages, sandbox and quota, got "
                             f"{first.packages}, {first.sandbox}, {first.quota} for {packages}, {sandbox}, {quota}")
    fork = forkserver.enabled(fork_server) or first is not None
    budget = Budget(deadline=time.monotonic() + total_timeout)
    out = Outcome()
    pending = list(tasks)
    budgets = {t["name"]: float(t["budget"]) for t in tasks}
    follows = {}  # the name of each follow-up task -> the name of the task it follows
    asked = follow_ups is None

    def record(name, outcome):
        if name in follows:
            out.ladders[follows[name]] = outcome
        else:
            out.tasks[name] = outcome

    def follow_up(run):
        """The follow-up tasks, asked for once every task has its outcome (a child waiting, or none left)."""
        nonlocal asked
        if asked:
            return []
        asked = True
        if time.monotonic() >= budget.deadline:
            return []
        outcomes, elapsed = dict(out.tasks), dict(out.elapsed)
        if run is not None:
            outcomes.update((ev["name"], ev) for ev in run.events if ev["ev"] == "task_end")
            elapsed.update(run.elapsed)
        more = []
        for t in follow_ups(outcomes):
            left = budgets[t["name"]] - elapsed.get(t["name"], budgets[t["name"]])
            if left <= 0 or _ran_out(outcomes.get(t["name"])):
                out.ladders[t["name"]] = {"killed": "its checks used up its time limit", "timeout": True}
                continue
            name = f"{t['name']} (ladder)"  # no function's name has a space: it cannot be a task's
            follows[name] = t["name"]
            more.append({"name": name, "function": t["function"], "budget": left, "cases": t["cases"]})
        pending.extend(more)  # what a restarted child runs, if this one dies in them
        return more

    cell_list = [{"index": c.index, "source": c.source} for c in cells]
    skip = []
    runs = 0
    while True:
        if runs and not pending:
            follow_up(None)  # every task has its outcome, but no child waited to be asked (it ended in the last)
            if not pending:
                return out
        request = {"cells": cell_list, "skip_cells": skip, "cell_budget": cell_budget, "tasks": pending}
        run = _spawn_and_talk(request, budget=budget, limits=limits, sandbox=sandbox, packages=packages, quota=quota,
                              fork=fork, follow_up=follow_up, child=first if runs == 0 else None)
        if runs == 0:
            out.stdout, out.stderr = bytes(run.stdout), bytes(run.stderr)
        else:
            out.restarts += 1
        runs += 1
        out.stdout_bytes += run.stdout_bytes
        out.stderr_bytes += run.stderr_bytes
        for ev in run.events:
            if ev["ev"] == "ready" and not out.sandbox:
                out.sandbox = ev["sandbox"]
            elif ev["ev"] == "cell_end" and ev.get("error") and ev["index"] not in out.cell_errors:
                out.cell_errors[ev["index"]] = ev["error"]
            elif ev["ev"] == "task_end":
                record(ev["name"], ev)
        out.elapsed.update((k, v) for k, v in run.elapsed.items() if k not in follows)
        pending[:] = [t for t in pending if t["name"] not in out.tasks and follows.get(t["name"]) not in out.ladders]
        if not pending:
            continue
        if run.done:  # a child that said it was done has run every task it was given: nothing is left
            for t in pending:
                record(t["name"], {"killed": "the process ended without running it", "timeout": False})
            return out
        reason = _describe_end(run)
        if time.monotonic() >= budget.deadline:
            for t in pending:
                record(t["name"], {"killed": "the submission used up its total time limit", "timeout": True})
            return out
        kind, key = run.current or run.last or (None, None)
        if kind == "cell":
            kind_of_end = "Timeout" if run.timed_out else "Killed" if run.killed else "ProcessEnded"
            out.cell_errors[key] = {"type": kind_of_end, "message": f"{reason}; the cell was skipped", "fatal": True}
            skip.append(key)
        elif kind == "task":  # also one whose (forged) end was taken: it is the one that ran
            record(key, {"killed": reason, "timeout": run.timed_out})
            pending[:] = [t for t in pending if t["name"] != key]
        else:
            out.fatal = reason
            for t in pending:
                record(t["name"], {"killed": reason, "timeout": run.timed_out})
            return out
