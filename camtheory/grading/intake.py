"""Take in one submission: a regular file, opened safely, read and analysed by a bounded child.

The grading process never reads a submission's bytes itself. It opens the
path without following a symbolic link and without blocking (a FIFO or a
device cannot stall it), checks that what it opened is a regular file no
larger than the limit, and passes the open file as standard input to the
intake child (:mod:`camtheory.grading._inspect`), which parses the notebook
and analyses its code under a memory, CPU and wall-clock limit. Whatever
the file holds, intake costs at most those limits.
"""

import json
import os
import stat
import subprocess
import sys
from dataclasses import dataclass, field
from pathlib import Path

from camtheory.grading import _inspect, sandbox

#: Largest notebook the grader will read, in bytes.
MAX_NOTEBOOK_BYTES = 20_000_000
#: Limits of the intake child: address space, CPU seconds, wall-clock seconds.
INTAKE_MEMORY = 2 * 1024**3
INTAKE_CPU = 20
INTAKE_WALL = 30.0
#: Largest answer accepted from the intake child (its JSON), in bytes.
MAX_INTAKE_OUTPUT = 4 * MAX_NOTEBOOK_BYTES

_INSPECT_SOURCE = sandbox.child_program(_inspect, [sandbox])


class IntakeError(ValueError):
    """The file cannot be graded (not a regular file, too large, not a notebook, too costly to read)."""


@dataclass(frozen=True)
class CodeCell:
    """A code cell of a submission: its index among all cells and its runnable source."""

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


def _kind(mode):
    for test, name in ((stat.S_ISDIR, "a directory"), (stat.S_ISFIFO, "a FIFO"), (stat.S_ISCHR, "a character device"),
                       (stat.S_ISBLK, "a block device"), (stat.S_ISSOCK, "a socket")):
        if test(mode):
            return name
    return "not a regular file"


def read_submission(path, tasks=(), max_bytes=MAX_NOTEBOOK_BYTES):
    """Open and analyse a submitted notebook; return its :class:`Submission`.

    Parameters
    ----------
    path : str or Path
    tasks : sequence of dict
        ``{"function", "forbid": [...]}`` for every graded function: the
        static rules the intake child checks.
    max_bytes : int

    Raises
    ------
    IntakeError
        With a reason a student can act on.
    """
    fd, st = open_regular(path, max_bytes)
    config = json.dumps({"max_bytes": max_bytes, "tasks": list(tasks),
                         "limits": {"as": INTAKE_MEMORY, "cpu": INTAKE_CPU, "core": 0, "fsize": 0}})
    try:
        proc = subprocess.run(
            [sys.executable, "-I", "-S", "-B", "-c", _INSPECT_SOURCE, config],
            stdin=fd, capture_output=True, timeout=INTAKE_WALL,
            env={"PATH": "/usr/bin:/bin", "LC_ALL": "C.UTF-8"},
        )
    except subprocess.TimeoutExpired:
        raise IntakeError(f"reading the notebook took longer than {INTAKE_WALL:g} s (too complex to analyse)") from None
    finally:
        os.close(fd)
    if proc.returncode != 0 or len(proc.stdout) > MAX_INTAKE_OUTPUT:
        why = "it used up the memory or time limit of reading" if proc.returncode else "its analysis is too large"
        raise IntakeError(f"the notebook could not be read ({why}); is it a real notebook?")
    try:
        answer = json.loads(proc.stdout.decode("utf-8"))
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
