"""The fork server (zygote): a warm parent that forks one child per submission and never runs student code.

Standard library only: like :mod:`~camtheory.grading.sandbox`, this module
is loaded from its text into the programs of both children the grader
starts (:mod:`~camtheory.grading._child` and :mod:`~camtheory.grading._inspect`),
whose last line is ``zygote.run(main)``. Started with a configuration that
holds ``"zygote"`` (``sys.argv[1]``), the program does not grade anything:
it imports what its children need (numpy, and sympy where that zygote's
import grant has it), reports that it is ready on its control socket, and
then waits for fork requests from the grading process
(:mod:`camtheory.grading.forkserver`). Started without it, the program is
one child, as before (``main()`` at once).

A fork request carries the child's configuration (the same JSON a child
process gets as ``sys.argv[1]``), its working folder and environment, and
its file descriptors (standard input, output and error, a status pipe, and
any others, such as the result pipe) as ``SCM_RIGHTS``. The zygote forks;
the child (:func:`_become_child`) starts a session of its own, puts its file
descriptors in place and closes every other one (the control socket, the
status pipes of its siblings), resets the signal handlers the zygote set,
moves to its working folder and environment, and then runs ``main()``
exactly as a fresh process would: the child applies its whole sandbox
itself, before it reads a byte of the submission. The zygote answers with
the child's pid and a pidfd of it (so the grading process can kill it
without a race on pid reuse), reaps it when it ends and writes its exit
status on its status pipe.

What a fork inherits, and why it is harmless here: the zygote holds no
course data (no expected answer, hidden test or seed: the request with the
submission goes from the grading process straight to the child's standard
input); its memory is the imported modules, copied on write, so nothing a
child changes reaches the zygote or a sibling; it is single-threaded
(checked before every fork); it is not sandboxed itself (no Landlock domain,
no seccomp filter), so each child adds its own, and its limits are the
grading process's. The random generators are seeded in the child
(:mod:`~camtheory.grading._child`), as in a fresh process.

The zygote ends when the grading process closes its control socket (or
dies), killing the children it still has. A child does not end with its
zygote (its status is then lost, and the grading process says so): a
zygote that dies costs no submission anything.
"""

import json
import os
import select
import signal
import socket
import sys

#: The descriptor numbers of a forked child: 0, 1, 2 are its standard streams, then its extra descriptors.
FIRST_EXTRA_FD = 3
#: Largest fork request, in bytes (a configuration of paths and limits), and most descriptors in one.
MAX_REQUEST = 1 << 20
MAX_FDS = 8


def run(main):
    """The program's start: a fork server if its configuration asks for one, else `main` at once."""
    config = json.loads(sys.argv[1]) if len(sys.argv) > 1 else {}
    if isinstance(config, dict) and "zygote" in config:
        serve(main, config["zygote"])
    else:
        main()


def _threads():
    try:
        return len(os.listdir("/proc/self/task"))
    except OSError:
        return 1


def serve(main, settings):
    """Import what the children need, say so, then fork a child running `main` for each request."""
    sock = socket.socket(fileno=int(settings["control_fd"]))
    try:
        sys.path[:] = list(settings.get("sys_path", sys.path))
        for name in settings.get("preload", []):
            __import__(name)
        import gc

        gc.collect()
        gc.freeze()  # the imported modules stay out of the children's collections: fewer pages copied
        threads = _threads()
        if threads != 1:
            raise RuntimeError(f"the zygote has {threads} threads after its imports; it forks only with one")
        hello = {"ready": True, "pid": os.getpid()}
    except BaseException as exc:
        hello = {"ready": False, "error": f"{type(exc).__name__}: {exc}"[:2000]}
    sock.send(json.dumps(hello).encode())
    if not hello["ready"]:
        os._exit(1)
    _loop(sock, main)


def _loop(sock, main):
    wake_r, wake_w = os.pipe()
    os.set_blocking(wake_w, False)
    os.set_blocking(wake_r, False)
    signal.set_wakeup_fd(wake_w)
    signal.signal(signal.SIGCHLD, lambda signum, frame: None)
    children = {}  # pid -> the write end of its status pipe
    while True:
        _reap(children)
        ready, _, _ = select.select([sock, wake_r], [], [])
        if wake_r in ready:
            try:
                while os.read(wake_r, 4096):
                    pass
            except BlockingIOError:
                pass
        if sock not in ready:
            continue
        try:
            data, fds, _, _ = socket.recv_fds(sock, MAX_REQUEST, MAX_FDS)
        except OSError:
            data, fds = b"", []
        if not data:
            break  # the grading process is gone: so are its submissions
        try:
            request = json.loads(data.decode("utf-8"))
            if len(fds) != request.get("fds"):
                raise ValueError(f"the request names {request.get('fds')} descriptors, {len(fds)} came")
            if len(fds) < 4:
                raise ValueError("a child needs its standard streams and a status pipe")
            if _threads() != 1:
                raise RuntimeError("the zygote is no longer single-threaded")
            sys.stdout.flush()
            sys.stderr.flush()
            pid = os.fork()
        except BaseException as exc:
            for fd in fds:
                os.close(fd)
            try:
                sock.send(json.dumps({"error": f"{type(exc).__name__}: {exc}"[:2000]}).encode())
            except OSError:
                break
            continue
        if pid == 0:
            _become_child(sock, (wake_r, wake_w), request, fds, main)  # never returns
        try:
            pidfd = os.pidfd_open(pid)
        except OSError:
            pidfd = None
        status_w = fds[3]
        for fd in fds[:3] + fds[4:]:
            os.close(fd)
        children[pid] = status_w
        reply = json.dumps({"pid": pid}).encode()
        try:
            socket.send_fds(sock, [reply], [pidfd] if pidfd is not None else [])
        except OSError:
            break
        finally:
            if pidfd is not None:
                os.close(pidfd)
    for pid in children:
        try:
            os.killpg(pid, signal.SIGKILL)
        except OSError:
            pass
    os._exit(0)


def _reap(children):
    """Collect every child that ended and write its exit status (as subprocess gives it) on its status pipe."""
    while True:
        try:
            pid, status = os.waitpid(-1, os.WNOHANG)
        except ChildProcessError:
            return
        if pid == 0:
            return
        fd = children.pop(pid, None)
        if fd is None:
            continue
        try:
            os.write(fd, f"{os.waitstatus_to_exitcode(status)}\n".encode())
        except OSError:
            pass  # the grading process stopped listening
        os.close(fd)


def _become_child(sock, wake, request, fds, main):
    """In the forked child: a fresh process's descriptors, signals, folder and environment, then `main`."""
    code = 1
    try:
        os.setsid()
        signal.set_wakeup_fd(-1)
        signal.signal(signal.SIGCHLD, signal.SIG_DFL)
        sock.detach()  # closed below with every other inherited descriptor; the object must not close a reused one
        # Standard streams, then the extra descriptors (the status pipe, fds[3], is the zygote's alone).
        wanted = fds[:3] + fds[4:]
        top = max(wanted + [FIRST_EXTRA_FD + len(wanted)]) + 1
        import fcntl

        moved = [fcntl.fcntl(fd, fcntl.F_DUPFD, top) for fd in wanted]
        for target, fd in enumerate(moved):
            os.dup2(fd, target)
        os.closerange(len(moved), 1 << 20)
        os.chdir(request["cwd"])
        os.environ.update(request.get("env", {}))
        if "tempfile" in sys.modules:
            sys.modules["tempfile"].tempdir = None  # found again from TMPDIR
        sys.argv[:] = ["-c", request["argv"]]
        del sock, wake, fds, request
        main()
        code = 0
    except SystemExit as exc:
        code = 0 if exc.code is None else exc.code if isinstance(exc.code, int) else 1
    except BaseException:
        try:
            import traceback

            traceback.print_exc()
        except BaseException:
            pass
    finally:
        for stream in (sys.stdout, sys.stderr):
            try:
                stream.flush()
            except BaseException:
                pass
        os._exit(code)
