"""Take in one submission: a regular file, opened safely, read and analysed by a bounded child.

The grading process never reads a submission's bytes itself. It opens the
path without following a symbolic link and without blocking (a FIFO or a
device cannot stall it), checks that what it opened is a regular file no
larger than the limit, and passes the open file to a child that parses the
notebook and analyses its code (:mod:`camtheory.grading._inspect`) under a
memory, CPU and wall-clock limit: whatever the file holds, intake costs at
most those limits. That child is the intake child (:func:`read_submission`:
forked from the intake zygote, or started afresh on the
process-per-submission path), or, on the fork path when the file's name
already decides the exercise, the submission's own grading child, which
reads the notebook once it is locked down and before anything of it runs
(:func:`camtheory.grading.runner.start_reading`): one fork per submission.
Both give the same :class:`Submission`, or the same :class:`IntakeError`
(:func:`submission_of`).
"""

import json
import os
import select
import stat
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

from camtheory.grading import _inspect, forkserver, sandbox, zygote

#: Largest notebook the grader will read, in bytes.
MAX_NOTEBOOK_BYTES = 20_000_000
#: Limits of the intake child: address space, CPU seconds, wall-clock seconds.
INTAKE_MEMORY = 2 * 1024**3
INTAKE_CPU = 20
INTAKE_WALL = 30.0
#: Largest answer accepted from the intake child (its JSON), in bytes.
MAX_INTAKE_OUTPUT = 4 * MAX_NOTEBOOK_BYTES

#: The intake child's interpreter flags and environment: isolated, no site, standard library only.
INTAKE_FLAGS = ("-I", "-S", "-B")
INTAKE_ENV = {"PATH": "/usr/bin:/bin", "LC_ALL": "C.UTF-8"}

_INSPECT_SOURCE = sandbox.child_program(_inspect, [sandbox, zygote])


class IntakeError(ValueError):
    """The file cannot be graded (not a regular file, too large, not a notebook, too costly to read)."""


@dataclass(frozen=True)
class CodeCell:
    """A code cell of a submission: its number among all cells (from 1, as the front ends count) and its source."""

    index: int
    source: str


@dataclass(frozen=True)
class Submission:
    """What the grader needs from a notebook file, as the intake child found it."""

    path: Path
    claimed_exercise: object
    cells: tuple
    flags: dict = field(default_factory=dict)
    fingerprints: tuple = ()
    function_fingerprints: dict = field(default_factory=dict)
    code_hash: str = ""
    digest: str = ""
    size: int = 0
    identity: tuple = ()

    @property
    def code(self):
        return "\n\n".join(c.source for c in self.cells)


def open_regular(path, max_bytes=MAX_NOTEBOOK_BYTES):
    """Open `path` for reading if it is a regular file of at most `max_bytes`; return (fd, stat).

    Symbolic links are refused (the file is not the student's own), as are
    FIFOs, devices, sockets and directories; the checks are made on the open
    file, so the file cannot be swapped between check and read.
    """
    path = os.fspath(path)
    try:
        before = os.lstat(path)
    except OSError as exc:
        raise IntakeError(f"cannot read the file: {exc.strerror or exc}") from None
    if stat.S_ISLNK(before.st_mode):
        raise IntakeError("the file is a symbolic link: only regular files are graded (submit the notebook itself)")
    if not stat.S_ISREG(before.st_mode):
        raise IntakeError(f"not a regular file ({_kind(before.st_mode)}): only regular files are graded")
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NOFOLLOW | os.O_NONBLOCK | os.O_NOCTTY | os.O_CLOEXEC)
    except OSError as exc:
        raise IntakeError(f"cannot open the file: {exc.strerror or exc}") from None
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode) or (st.st_dev, st.st_ino) != (before.st_dev, before.st_ino):
            raise IntakeError("the file changed while it was opened: only regular files are graded")
        if st.st_size > max_bytes:
            raise IntakeError(f"the notebook is {st.st_size} bytes, more than the limit of {max_bytes}")
        os.set_blocking(fd, True)
        return fd, st
    except BaseException:
        os.close(fd)
        raise


def file_digest(path):
    """SHA-256 of a regular file's bytes (opened as :func:`open_regular` opens it), as hex text.

    The bytes are hashed, never parsed: what the intake's reader gives as a
    submission's ``digest`` for the same bytes.
    """
    import hashlib

    fd, _ = open_regular(path)
    h = hashlib.sha256()
    with os.fdopen(fd, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def _kind(mode):
    for test, name in ((stat.S_ISDIR, "a directory"), (stat.S_ISFIFO, "a FIFO"), (stat.S_ISCHR, "a character device"),
                       (stat.S_ISBLK, "a block device"), (stat.S_ISSOCK, "a socket")):
        if test(mode):
            return name
    return "not a regular file"


def intake_zygote():
    """The zygote that forks intake children (standard library only; one in this process)."""
    return forkserver.get(("intake",), "intake", [sys.executable, *INTAKE_FLAGS, "-c", _INSPECT_SOURCE],
                          INTAKE_ENV, ["resource", "signal"])


def _forked_intake(config, fd):
    """(exit status, standard output) of an intake child forked with the notebook `fd` as its standard input.

    Reads at most ``MAX_INTAKE_OUTPUT + 1`` bytes and waits at most
    ``INTAKE_WALL`` seconds, as the process path does.
    """
    proc = intake_zygote().spawn(config, "/", {}, stdin=fd, stdout=forkserver.PIPE, stderr=forkserver.DEVNULL)
    deadline = time.monotonic() + INTAKE_WALL
    out = bytearray()
    try:
        while True:
            left = deadline - time.monotonic()
            if left <= 0 or not select.select([proc.stdout], [], [], left)[0]:
                raise subprocess.TimeoutExpired("intake", INTAKE_WALL)
            chunk = os.read(proc.stdout.fileno(), 1 << 20)
            if not chunk:
                break
            out += chunk
            if len(out) > MAX_INTAKE_OUTPUT:
                return None, bytes(out)  # too large, whatever it does next (killed below), as the process path says
        return proc.wait(timeout=max(0.0, deadline - time.monotonic())), bytes(out)
    finally:
        proc.kill()
        proc.close()


def read_submission(path, tasks=(), max_bytes=MAX_NOTEBOOK_BYTES, fork_server=None):
    """Open and analyse a submitted notebook; return its :class:`Submission`.

    Parameters
    ----------
    path : str or Path
    tasks : sequence of dict
        ``{"function", "forbid": [...]}`` for every graded function: the
        static rules the intake child checks.
    max_bytes : int
    fork_server : bool, optional
        Fork the intake child from the intake zygote (default where the
        platform has fork servers, see :mod:`camtheory.grading.forkserver`).

    Raises
    ------
    IntakeError
        With a reason a student can act on.
    """
    fd, st = open_regular(path, max_bytes)
    config = json.dumps({"max_bytes": max_bytes, "tasks": list(tasks),
                         "limits": {"as": INTAKE_MEMORY, "cpu": INTAKE_CPU, "core": 0, "fsize": 0}})
    try:
        if forkserver.enabled(fork_server):
            returncode, stdout = _forked_intake(config, fd)
        else:
            proc = subprocess.run([sys.executable, *INTAKE_FLAGS, "-c", _INSPECT_SOURCE, config],
                                  stdin=fd, capture_output=True, timeout=INTAKE_WALL, env=INTAKE_ENV)
            returncode, stdout = proc.returncode, proc.stdout
    except subprocess.TimeoutExpired:
        raise too_slow() from None
    finally:
        os.close(fd)
    return submission_of(path, st, returncode, stdout)


def too_slow():
    """The IntakeError of a notebook whose reading took longer than ``INTAKE_WALL`` seconds."""
    return IntakeError(f"reading the notebook took longer than {INTAKE_WALL:g} s (too complex to analyse)")


def submission_of(path, st, returncode, output):
    """The :class:`Submission` of the file `path` (`st` its stat) from what its reader answered.

    `returncode` is the reader's exit status (None: it still runs, or its fork
    server lost it; its answer still tells) and `output` its answer, the JSON
    that :func:`camtheory.grading._inspect.read_notebook` gives, whether an
    intake child printed it or the grading child sent it as its first event.

    Raises
    ------
    IntakeError
        For a reader that failed, an answer too large or unreadable, or the reader's own reason.
    """
    if returncode not in (0, None) or len(output) > MAX_INTAKE_OUTPUT:
        why = "it used up the memory or time limit of reading" if returncode else "its analysis is too large"
        raise IntakeError(f"the notebook could not be read ({why}); is it a real notebook?")
    try:
        answer = json.loads(output.decode("utf-8"))
    except (UnicodeDecodeError, ValueError):
        raise IntakeError("the notebook could not be read (its analysis was unreadable)") from None
    if "error" in answer:
        raise IntakeError(str(answer["error"])[:500])
    ok = answer["ok"]
    return Submission(
        path=Path(path),
        claimed_exercise=ok["claimed_exercise"],
        cells=tuple(CodeCell(index=c["index"], source=c["source"]) for c in ok["cells"]),
        flags={k: list(v) for k, v in ok["flags"].items()},
        fingerprints=tuple(ok["fingerprints"]),
        function_fingerprints={k: tuple(v) for k, v in ok["function_fingerprints"].items()},
        code_hash=ok["code_hash"],
        digest=ok["digest"],
        size=st.st_size,
        identity=(st.st_dev, st.st_ino),
    )
