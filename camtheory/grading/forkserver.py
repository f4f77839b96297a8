"""The grading process's fork servers (zygotes): started once, forked per submission, restarted when they end.

Starting Python, numpy and (for two exercises) sympy for every child costs
more than grading most submissions does. A zygote
(:mod:`camtheory.grading.zygote`) is a process that has done that once, and
forks one child per request; this module starts zygotes, asks them for
children and watches them. There is one zygote per kind of child and import
grant, in each process that grades (the grading process, or each Dask
worker):

* ``("grade", ("numpy",))`` and ``("grade", ("numpy", "sympy"))``: the
  grading child's program (:mod:`camtheory.grading._child`) with numpy, or
  numpy and sympy, imported; a submission whose exercise does not grant
  sympy is forked from a zygote that never imported it, so it cannot reach
  it through ``sys.modules`` either;
* ``("intake",)``: the intake child's program
  (:mod:`camtheory.grading._inspect`), standard library only.

Each child applies the same sandbox as a child process of its own would,
itself, before it reads the submission. A child is a :class:`ForkedProcess`,
which the runner and the intake use as they use a ``subprocess.Popen``.

The process-per-submission path (a fresh ``python`` per child, as before)
stays: ``camtheory grade --process-per-submission``, ``Grader(...,
fork_server=False)`` or the environment variable ``CAMTHEORY_FORK_SERVER=0``
choose it, and it is the only path where the platform has no fork server
(not Linux, or a kernel without pidfds). Debugging a child is easier there:
each child is a process of its own, started from nothing.
"""

import atexit
import json
import os
import select
import signal
import socket
import subprocess
import sys
import threading
import time


#: Seconds a zygote may take to start (import numpy and sympy) and say it is ready.
START_TIMEOUT = 60.0
#: Seconds the grading process waits for a zygote to answer a fork request.
FORK_TIMEOUT = 30.0
#: The environment variable that chooses the path: "0" (or "no", "off", "false") for a process per submission.
ENV_SWITCH = "CAMTHEORY_FORK_SERVER"

PIPE = subprocess.PIPE
DEVNULL = subprocess.DEVNULL


class ZygoteError(RuntimeError):
    """A zygote could not be started, or could not fork a child."""


def available():
    """Whether this platform has what a fork server needs (Linux: pidfds, descriptor passing, sequenced sockets)."""
    return (sys.platform.startswith("linux") and hasattr(os, "pidfd_open") and hasattr(socket, "send_fds")
            and hasattr(signal, "pidfd_send_signal") and hasattr(socket, "SOCK_SEQPACKET"))


def enabled(choice=None):
    """Whether children are forked from zygotes: `choice` if it is given, else the environment's choice (default on).

    Raises
    ------
    ValueError
        If ``CAMTHEORY_FORK_SERVER`` is set to something other than a yes or a no.
    """
    if choice is None:
        text = os.environ.get(ENV_SWITCH, "1").strip().lower()
        if text in ("1", "yes", "on", "true", ""):
            choice = True
        elif text in ("0", "no", "off", "false"):
            choice = False
        else:
            raise ValueError(f"{ENV_SWITCH} must be 1 or 0 (yes or no), got {text!r}")
    return bool(choice) and available()


class ForkedProcess:
    """A child forked by a zygote, with the part of ``subprocess.Popen``'s interface the grader uses.

    Attributes
    ----------
    pid : int
    stdin, stdout, stderr : file or None
        The grading process's ends of the child's pipes (unbuffered), where asked for.
    returncode : int or None
        As ``Popen.returncode``: the exit status, or minus the signal that ended it.
    lost : bool
        The child ended, but its zygote died first: its exit status is unknown.
    """

    def __init__(self, pid, pidfd, status_fd, stdin, stdout, stderr):
        self.pid, self._pidfd, self._status = pid, pidfd, status_fd
        self.stdin, self.stdout, self.stderr = stdin, stdout, stderr
        self.returncode = None
        self.lost = False
        self._buf = b""

    def _ended(self):
        """Whether the child has ended (its pidfd is readable then), or None when there is no pidfd."""
        if self._pidfd is None:
            return None
        return bool(select.select([self._pidfd], [], [], 0)[0])

    def poll(self):
        try:
            return self.wait(timeout=0)
        except subprocess.TimeoutExpired:
            return None

    def wait(self, timeout=None):
        """The child's exit status, as its zygote reports it; None when it was lost (see ``lost``).

        Raises
        ------
        subprocess.TimeoutExpired
            If the child is still running after `timeout` seconds.
        """
        deadline = None if timeout is None else time.monotonic() + timeout
        while self.returncode is None and not self.lost:
            left = None if deadline is None else max(0.0, deadline - time.monotonic())
            if self._status is not None:
                if not select.select([self._status], [], [], left)[0]:
                    raise subprocess.TimeoutExpired("forked child", timeout)
                chunk = os.read(self._status, 64)
                self._buf += chunk
                if b"\n" in self._buf:
                    self.returncode = int(self._buf.split(b"\n", 1)[0])
                elif not chunk:  # the zygote ended before this child did: its status goes with it
                    os.close(self._status)
                    self._status = None
                continue
            # No zygote to report: wait for the child itself (its pidfd is readable once it has ended).
            if self._pidfd is not None and not select.select([self._pidfd], [], [], left)[0]:
                raise subprocess.TimeoutExpired("forked child", timeout)
            self.lost = True
        return self.returncode

    def kill(self):
        """Kill the child (SIGKILL) and its process group while it runs; nothing once it has ended."""
        if self.returncode is not None or self.lost or self._ended():
            return
        try:
            os.killpg(self.pid, signal.SIGKILL)  # the child leads its own group; it is alive, so this is its group
        except OSError:
            pass
        if self._pidfd is not None:
            try:
                signal.pidfd_send_signal(self._pidfd, signal.SIGKILL)
            except OSError:
                pass

    def close(self):
        for f in (self.stdin, self.stdout, self.stderr):
            if f is not None:
                try:
                    f.close()
                except OSError:
                    pass
        for fd in (self._pidfd, self._status):
            if fd is not None:
                os.close(fd)
        self._pidfd = self._status = None


def _stream(spec, mode, mine, theirs):
    """The descriptor the child gets for `spec` (PIPE, DEVNULL or a descriptor); our end of a pipe goes in `mine`."""
    if spec == PIPE:
        r, w = os.pipe()
        ours, child = (w, r) if mode == "wb" else (r, w)
        mine.append(open(ours, mode, buffering=0))
        theirs.append(child)
        return child
    mine.append(None)
    if spec == DEVNULL:
        fd = os.open(os.devnull, os.O_RDWR)
        theirs.append(fd)
        return fd
    return spec


class Zygote:
    """One fork server: its program, started on first use and again whenever it has ended.

    Parameters
    ----------
    name : str
        What it serves, for messages.
    argv : list of str
        The interpreter and its flags and program (``[python, "-s", "-S", "-B", "-c", text]``).
    env : dict
        Its environment (each child adds its own ``HOME`` and ``TMPDIR``).
    preload : list of str
        Modules it imports before it forks.
    sys_path : list of str, optional
        Its ``sys.path`` (the children's).
    """

    def __init__(self, name, argv, env, preload, sys_path=None):
        self.name, self.argv, self.env = name, list(argv), dict(env)
        self.preload, self.sys_path = list(preload), sys_path
        self.proc = None
        self.sock = None
        self.ready = False
        self.starts = 0
        self._lock = threading.Lock()

    @property
    def pid(self):
        return self.proc.pid if self.proc is not None else None

    def start(self):
        """Start the zygote unless it runs (it imports in the background; the first fork waits for it)."""
        with self._lock:
            if self.proc is None or self.proc.poll() is not None:
                self._start()

    def _start(self):
        self._stop()
        ours, theirs = socket.socketpair(socket.AF_UNIX, socket.SOCK_SEQPACKET)
        settings = {"control_fd": theirs.fileno(), "preload": self.preload}
        if self.sys_path is not None:
            settings["sys_path"] = list(self.sys_path)
        try:
            self.proc = subprocess.Popen(self.argv + [json.dumps({"zygote": settings})], stdin=DEVNULL,
                                         stdout=DEVNULL, stderr=DEVNULL, pass_fds=(theirs.fileno(),), cwd="/",
                                         env=self.env, start_new_session=True)
        finally:
            theirs.close()
        self.sock, self.ready = ours, False
        self.starts += 1

    def _hello(self):
        self.sock.settimeout(START_TIMEOUT)
        try:
            data = self.sock.recv(65536)
        except (socket.timeout, OSError) as exc:
            raise ZygoteError(f"the {self.name} zygote did not start ({type(exc).__name__})") from None
        if not data:
            raise ZygoteError(f"the {self.name} zygote ended as it started (exit status {self.proc.poll()})")
        hello = json.loads(data.decode("utf-8"))
        if not hello.get("ready"):
            raise ZygoteError(f"the {self.name} zygote could not start: {hello.get('error')}")
        self.ready = True

    def _stop(self, graceful=False):
        """Stop the zygote. Graceful: it sees its control socket close and ends its children too (at exit).

        Otherwise it is killed first, so that the children it is running (other
        submissions') live on: a zygote that cannot be trusted costs nobody a row.
        """
        if graceful and self.sock is not None:
            self.sock.close()
            self.sock = None
            if self.proc is not None:
                try:
                    self.proc.wait(timeout=2)
                except subprocess.TimeoutExpired:
                    pass
        if self.proc is not None:
            self.proc.kill()  # a no-op once it has been waited for
            try:
                self.proc.wait(timeout=5)
            except subprocess.TimeoutExpired:
                pass
            self.proc = None
        if self.sock is not None:
            self.sock.close()
            self.sock = None
        self.ready = False

    def close(self):
        with self._lock:
            self._stop(graceful=True)

    def spawn(self, argv, cwd, env, stdin=DEVNULL, stdout=DEVNULL, stderr=DEVNULL, extra=()):
        """Fork a child that runs the program's ``main()`` with ``sys.argv[1] = argv``, in `cwd` with `env` added.

        `stdin`, `stdout`, `stderr` are PIPE, DEVNULL or a descriptor; the
        descriptors `extra` become the child's 3, 4, ... (the caller closes
        its own copies). A zygote that has ended is started again first, and
        a fork that fails because the zygote ended meanwhile is tried once more.

        Returns
        -------
        ForkedProcess

        Raises
        ------
        ZygoteError
            If no zygote could fork the child.
        """
        mine, theirs = [], []
        fds = [_stream(stdin, "wb", mine, theirs), _stream(stdout, "rb", mine, theirs),
               _stream(stderr, "rb", mine, theirs)]
        status_r, status_w = os.pipe()
        theirs.append(status_w)
        fds += [status_w, *extra]
        message = json.dumps({"argv": argv, "cwd": str(cwd), "env": dict(env), "fds": len(fds)}).encode("utf-8")
        try:
            with self._lock:
                pid, pidfd = self._fork(message, fds)
        except BaseException:
            for f in mine:
                if f is not None:
                    f.close()
            os.close(status_r)
            raise
        finally:
            for fd in theirs:
                os.close(fd)
        return ForkedProcess(pid, pidfd, status_r, *mine)

    def _fork(self, message, fds):
        for attempt in (1, 2):
            if self.proc is None or self.proc.poll() is not None:
                self._start()
            try:
                if not self.ready:
                    self._hello()
                self.sock.settimeout(FORK_TIMEOUT)
                socket.send_fds(self.sock, [message], fds)
                data, got, _, _ = socket.recv_fds(self.sock, 65536, 1)
            except (ZygoteError, OSError, ValueError) as exc:
                self._stop()
                if attempt == 2:
                    raise exc if isinstance(exc, ZygoteError) else ZygoteError(
                        f"the {self.name} zygote could not fork a child ({type(exc).__name__}: {exc})") from None
                continue
            if not data:  # it ended while forking
                for fd in got:
                    os.close(fd)
                self._stop()
                if attempt == 2:
                    raise ZygoteError(f"the {self.name} zygote ended while forking a child")
                continue
            reply = json.loads(data.decode("utf-8"))
            if "error" in reply:
                for fd in got:
                    os.close(fd)
                self._stop()  # a zygote that cannot fork is not trusted to try again
                if attempt == 2:
                    raise ZygoteError(f"the {self.name} zygote could not fork a child: {reply['error']}")
                continue
            return int(reply["pid"]), (got[0] if got else None)
        raise AssertionError("unreachable")


_REGISTRY_LOCK = threading.Lock()
_ZYGOTES = {}


def get(key, name, argv, env, preload, sys_path=None):
    """The zygote of this process for `key` (one per kind of child and import grant), created on first use."""
    with _REGISTRY_LOCK:
        z = _ZYGOTES.get(key)
        if z is None:
            z = _ZYGOTES[key] = Zygote(name, argv, env, preload, sys_path)
        return z


def zygotes():
    """``{key: Zygote}`` of this process (tests and benchmarks look at them)."""
    with _REGISTRY_LOCK:
        return dict(_ZYGOTES)


def shutdown():
    """Stop every zygote of this process (they end their children)."""
    with _REGISTRY_LOCK:
        found = list(_ZYGOTES.values())
        _ZYGOTES.clear()
    for z in found:
        z.close()


atexit.register(shutdown)
