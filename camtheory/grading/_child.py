"""The grading child: runs one submission's code under limits and answers calls.

This file is the whole program of the child process. The parent passes its
text with ``python -s -S -B -c`` (so the child needs no path into the
repository), a JSON configuration as ``sys.argv[1]`` and the request (the
notebook's code cells and the inputs of every task) on stdin. The child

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
   outputs back, one JSON line per event, on the result pipe.

It never sees the expected answers, and it decides nothing: the parent
decodes every output as data (a sympy answer travels as ``srepr`` text that
the parent parses without evaluating), compares and scores. So nothing the
submission does here (monkeypatching numpy or this program, forging events,
exiting) can turn a wrong answer into a pass.

The module is also imported by the parent for :func:`encode` and
:func:`decode`, the wire format shared by both sides. :func:`decode` never
evaluates code or unpickles: it only rebuilds plain containers, strings,
sympy text and numeric arrays of four fixed dtypes.
"""

import base64
import json
import os
import sys

#: Exit status of a child that finished its request normally.
EXIT_DONE = 0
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


# --------------------------------------------------------------------------------------
# Wire format, shared with the parent
# --------------------------------------------------------------------------------------


def _safe_repr(obj, limit=300):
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


def _is_sympy(obj):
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
    if _is_sympy(obj):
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
    return {"t": "object", "type": type(obj).__name__[:100], "repr": _safe_repr(obj)}


def _encode_sympy(obj):
    import sympy

    text = sympy.srepr(obj)
    if not isinstance(text, str) or len(text) > MAX_SYMPY_TEXT:
        return {"t": "toolarge", "shape": [len(text) if isinstance(text, str) else 0]}
    return {"t": "sympy", "v": text}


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
        import sympy

        return sympy.sympify(msg["v"])
    if tag == "object":
        _need(isinstance(msg.get("type"), str) and isinstance(msg.get("repr"), str), "bad object")
        return Opaque(msg["type"][:100], msg["repr"][:400])
    if tag == "toolarge":
        shape = msg.get("shape")
        _need(isinstance(shape, list) and all(isinstance(n, int) for n in shape), "bad shape")
        return TooLarge(shape[:32])
    raise WireError(f"unknown tag {tag!r}")


# --------------------------------------------------------------------------------------
# Lock-down (Linux). Each step is best effort and reports what it achieved.
# --------------------------------------------------------------------------------------


def _set_limits(limits):
    import resource
    import signal

    done = []
    table = {
        "cpu": resource.RLIMIT_CPU,
        "as": resource.RLIMIT_AS,
        "fsize": resource.RLIMIT_FSIZE,
        "nproc": resource.RLIMIT_NPROC,
        "nofile": resource.RLIMIT_NOFILE,
        "core": resource.RLIMIT_CORE,
    }
    for key, which in table.items():
        if key not in limits:
            continue
        soft = int(limits[key])
        # CPU: the soft limit sends SIGXCPU, the hard limit one second later kills.
        hard = soft + 1 if key == "cpu" else soft
        try:
            resource.setrlimit(which, (soft, hard))
            done.append(key)
        except (ValueError, OSError):
            pass
    # A write past RLIMIT_FSIZE then fails with an OSError instead of killing the process.
    signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
    return done


def _libc():
    import ctypes

    libc = ctypes.CDLL(None, use_errno=True)
    libc.syscall.restype = ctypes.c_long
    libc.prctl.restype = ctypes.c_int
    return ctypes, libc


def _drop_capabilities():
    # Without CAP_SYS_RESOURCE a root child cannot raise its hard limits again.
    ctypes, libc = _libc()

    class Header(ctypes.Structure):
        _fields_ = [("version", ctypes.c_uint32), ("pid", ctypes.c_int)]

    class Data(ctypes.Structure):
        _fields_ = [("effective", ctypes.c_uint32), ("permitted", ctypes.c_uint32), ("inheritable", ctypes.c_uint32)]

    header = Header(0x20080522, 0)  # _LINUX_CAPABILITY_VERSION_3
    data = (Data * 2)()
    return libc.capset(ctypes.byref(header), data) == 0


def _no_new_privs():
    ctypes, libc = _libc()
    return libc.prctl(38, 1, 0, 0, 0) == 0  # PR_SET_NO_NEW_PRIVS


def _landlock(read_paths, write_paths):
    """Restrict the file system to `read_paths` (read-only) and `write_paths` (full access).

    Returns the Landlock ABI version in force, or 0 if Landlock is unavailable.
    """
    ctypes, libc = _libc()
    sys_create, sys_add, sys_restrict = 444, 445, 446  # same numbers on every architecture
    abi = libc.syscall(sys_create, None, 0, 1)  # LANDLOCK_CREATE_RULESET_VERSION
    if abi < 1:
        return 0
    fs = (1 << 13) - 1  # ABI 1: execute .. make_sym
    if abi >= 2:
        fs |= 1 << 13  # refer
    if abi >= 3:
        fs |= 1 << 14  # truncate
    if abi >= 5:
        fs |= 1 << 15  # ioctl_dev
    net = 0b11 if abi >= 4 else 0  # bind_tcp, connect_tcp
    scoped = 0b11 if abi >= 6 else 0  # abstract unix sockets, signals

    class RulesetAttr(ctypes.Structure):
        _fields_ = [("fs", ctypes.c_uint64), ("net", ctypes.c_uint64), ("scoped", ctypes.c_uint64)]

    class PathBeneath(ctypes.Structure):
        _pack_ = 1
        _fields_ = [("allowed", ctypes.c_uint64), ("parent_fd", ctypes.c_int32)]

    size = 8 if abi < 4 else 16 if abi < 6 else 24
    attr = RulesetAttr(fs, net, scoped)
    ruleset = libc.syscall(sys_create, ctypes.byref(attr), size, 0)
    if ruleset < 0:
        return 0
    read_rights = (1 << 0) | (1 << 2) | (1 << 3)  # execute, read_file, read_dir
    file_rights = fs & ((1 << 0) | (1 << 1) | (1 << 2) | (1 << 14) | (1 << 15))
    rules = [(p, read_rights) for p in read_paths] + [(p, fs) for p in write_paths]
    for path, rights in rules:
        try:
            fd = os.open(path, os.O_PATH | os.O_CLOEXEC)
        except OSError:
            continue
        try:
            if not os.path.isdir(path):
                rights &= file_rights
            rule = PathBeneath(rights & fs, fd)
            libc.syscall(sys_add, ruleset, 1, ctypes.byref(rule), 0)  # LANDLOCK_RULE_PATH_BENEATH
        finally:
            os.close(fd)
    ok = libc.syscall(sys_restrict, ruleset, 0) == 0
    os.close(ruleset)
    return abi if ok else 0


def _seccomp(block_signals):
    """Forbid fork, exec, sockets and (if asked) signals to other processes; x86-64 only."""
    import platform
    import struct

    if platform.machine() != "x86_64":
        return False
    ctypes, libc = _libc()
    blocked = [56, 57, 58, 59, 322, 435,  # clone, fork, vfork, execve, execveat, clone3
               41, 53, 101, 425, 272, 308, 165,  # socket, socketpair, ptrace, io_uring_setup, unshare, setns, mount
               166, 428, 429, 430, 431, 432, 442,  # umount2, open_tree, move_mount, fsopen, fsconfig, fsmount, mount_setattr
               310, 311, 312, 434, 438,  # process_vm_readv/writev, kcmp, pidfd_open, pidfd_getfd
               298, 321, 323, 248, 249, 250]  # perf_event_open, bpf, userfaultfd, add_key, request_key, keyctl
    if block_signals:
        blocked += [62, 200, 234, 129, 297]  # kill, tkill, tgkill, rt_sigqueueinfo, rt_tgsigqueueinfo
    n = len(blocked)
    prog = [
        (0x20, 0, 0, 4),  # ld arch
        (0x15, 1, 0, 0xC000003E),  # jeq AUDIT_ARCH_X86_64
        (0x06, 0, 0, 0x80000000),  # ret KILL_PROCESS
        (0x20, 0, 0, 0),  # ld nr
        (0x35, n + 1, 0, 0x40000000),  # jge x32 ABI -> errno
    ]
    for i, nr in enumerate(blocked):
        prog.append((0x15, n - i, 0, nr))  # jeq nr -> errno
    prog.append((0x06, 0, 0, 0x7FFF0000))  # ret ALLOW
    prog.append((0x06, 0, 0, 0x00050001))  # ret ERRNO(EPERM)
    raw = b"".join(struct.pack("HBBI", *ins) for ins in prog)
    buf = ctypes.create_string_buffer(raw, len(raw))

    class Prog(ctypes.Structure):
        _fields_ = [("len", ctypes.c_ushort), ("filter", ctypes.c_void_p)]

    fprog = Prog(len(prog), ctypes.cast(buf, ctypes.c_void_p))
    return libc.prctl(22, 2, ctypes.byref(fprog), 0, 0) == 0  # PR_SET_SECCOMP, SECCOMP_MODE_FILTER


def private_workdir(workdir, size, files):
    """Mount a tmpfs of `size` bytes and `files` inodes on `workdir`, in a mount namespace of this process's own.

    This is the submission's disk quota: writing more fails with ENOSPC. It
    must run while the process is still single-threaded (before numpy).
    Returns True if the quota holds; the parent then also watches the folder
    when it does not.
    """
    if not sys.platform.startswith("linux"):
        return False
    ctypes, libc = _libc()
    libc.mount.argtypes = [ctypes.c_char_p, ctypes.c_char_p, ctypes.c_char_p, ctypes.c_ulong, ctypes.c_char_p]
    CLONE_NEWNS, CLONE_NEWUSER = 0x00020000, 0x10000000
    MS_NOSUID, MS_NODEV, MS_REC, MS_PRIVATE = 2, 4, 1 << 14, 1 << 18
    uid, gid = os.getuid(), os.getgid()
    if libc.unshare(CLONE_NEWNS) != 0:
        # Without CAP_SYS_ADMIN: a user namespace of our own, mapping our ids to themselves.
        if libc.unshare(CLONE_NEWUSER | CLONE_NEWNS) != 0:
            return False
        try:
            with open("/proc/self/setgroups", "w") as fh:
                fh.write("deny")
            with open("/proc/self/uid_map", "w") as fh:
                fh.write(f"{uid} {uid} 1")
            with open("/proc/self/gid_map", "w") as fh:
                fh.write(f"{gid} {gid} 1")
        except OSError:
            return False
    if libc.mount(b"none", b"/", None, MS_REC | MS_PRIVATE, None) != 0:
        return False
    options = f"size={int(size)},nr_inodes={int(files) + 1},mode=0700".encode()
    if libc.mount(b"tmpfs", os.fsencode(workdir), b"tmpfs", MS_NOSUID | MS_NODEV, options) != 0:
        return False
    os.chdir(workdir)  # the old working directory is the folder beneath the mount
    return True


def lock_down(config):
    """Apply every restriction the platform offers; return a description of what holds."""
    report = {"limits": [], "capabilities": False, "landlock": 0, "seccomp": False}
    if not sys.platform.startswith("linux"):
        return report
    try:
        _, libc = _libc()
        libc.prctl(1, 9, 0, 0, 0)  # PR_SET_PDEATHSIG SIGKILL: die with the grader
    except OSError:
        pass
    report["limits"] = _set_limits(config.get("limits", {}))
    try:
        report["capabilities"] = _drop_capabilities()
        _no_new_privs()
        if config.get("landlock", True):
            report["landlock"] = _landlock(config.get("read_paths", []), config.get("write_paths", []))
        if config.get("seccomp", True):
            report["seccomp"] = _seccomp(block_signals=report["landlock"] < 6)
    except (OSError, AttributeError):
        pass
    return report


# --------------------------------------------------------------------------------------
# The child's main program
# --------------------------------------------------------------------------------------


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
    info = {"type": type(exc).__name__[:100], "message": _safe_repr(exc, 500)}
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
        info["exit"] = _safe_repr(exc.code, 100)
    tb = exc.__traceback__
    line = None
    while tb is not None:
        if tb.tb_frame.f_code.co_filename.startswith("<cell "):
            line = (tb.tb_frame.f_code.co_filename, tb.tb_lineno)
        tb = tb.tb_next
    if line:
        info["where"] = f"{line[0][1:-1]}, line {line[1]}"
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


def main():
    config = json.loads(sys.argv[1])
    result_fd = int(config["result_fd"])
    # Bound now: the submission may later replace json.dumps or os.write.
    write, dumps = os.write, json.dumps

    def send(obj):
        data = (dumps(obj, allow_nan=False) + "\n").encode("utf-8")
        view = memoryview(data)
        while view:
            n = write(result_fd, view)
            view = view[n:]

    quota = config.get("quota") or {}
    tmpfs = False
    if quota and config.get("private_tmpfs", True):
        tmpfs = private_workdir(os.getcwd(), quota["bytes"], quota["files"])
    sys.path[:] = list(config["sys_path"])
    os.environ.update({"OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"})
    import numpy  # loaded before the sandbox closes the file system
    import random
    import signal
    import time
    import warnings

    request = json.loads(sys.stdin.buffer.read().decode("utf-8"))
    devnull = os.open(os.devnull, os.O_RDONLY)
    os.dup2(devnull, 0)
    os.close(devnull)

    sandbox = lock_down(config)
    sandbox["quota"] = "tmpfs" if tmpfs else "watchdog"
    sys.meta_path.insert(
        0,
        _Blocker(
            config.get("blocked_modules", []),
            "{name} cannot be imported in a graded submission: write the function yourself with numpy",
        ),
    )
    send({"ev": "ready", "sandbox": sandbox})
    # The same notebook draws the same "random" numbers in every run.
    random.seed(0)
    numpy.random.seed(0)

    def on_alarm(signum, frame):
        raise TimeLimitExceeded("time limit exceeded")

    signal.signal(signal.SIGALRM, on_alarm)

    def run_with_limit(budget, fn, *args, **kwargs):
        signal.setitimer(signal.ITIMER_REAL, max(budget, 1e-3))
        try:
            return fn(*args, **kwargs)
        finally:
            signal.setitimer(signal.ITIMER_REAL, 0)

    def flush():
        for stream in (sys.stdout, sys.stderr):
            try:
                stream.flush()
            except BaseException:
                pass

    namespace = {"__name__": "__main__", "__builtins__": __builtins__}
    skip = set(request.get("skip_cells", []))
    cell_budget = float(request["cell_budget"])
    for cell in request["cells"]:
        index = cell["index"]
        if index in skip:
            continue
        send({"ev": "cell", "index": index, "budget": cell_budget})
        error = None
        try:
            code = compile(cell["source"], f"<cell {index}>", "exec")
        except SyntaxError as exc:
            error = {"type": type(exc).__name__, "message": f"{exc.msg} (line {exc.lineno})", "syntax": True}
        except (ValueError, OverflowError, MemoryError, RecursionError) as exc:
            error = {"type": type(exc).__name__, "message": str(exc)[:500], "syntax": True}
        else:
            try:
                run_with_limit(cell_budget, exec, code, namespace)
            except BaseException as exc:
                error = _describe_exception(exc)
        flush()
        send({"ev": "cell_end", "index": index, "error": error})

    for task in request["tasks"]:
        name = task["name"]
        budget = float(task["budget"])
        send({"ev": "task", "name": name, "budget": budget})
        fn = namespace.get(task["function"])
        out = {"ev": "task_end", "name": name, "results": []}
        if fn is None:
            out["missing"] = True
            send(out)
            continue
        if not callable(fn):
            out["not_callable"] = _safe_repr(fn, 100)
            send(out)
            continue
        module = getattr(fn, "__module__", None)
        out["module"] = module[:200] if isinstance(module, str) else _safe_repr(module, 200)
        deadline = time.monotonic() + budget
        for case in task["cases"]:
            args = decode(case["args"], sympy_inputs=True)
            kwargs = decode(case["kwargs"], sympy_inputs=True)
            left = deadline - time.monotonic()
            if left <= 0:
                out["results"].append({"error": {"type": "TimeoutError", "message": "time limit exceeded",
                                                 "timeout": True}})
                break
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always")
                start = time.monotonic()
                try:
                    value = run_with_limit(left, fn, *args, **kwargs)
                    res = {"ok": run_with_limit(max(deadline - time.monotonic(), 0.5), encode, value)}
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
        flush()
        send(out)
    flush()
    send({"ev": "done"})
    # Skip interpreter shutdown: no atexit handler or __del__ of the submission runs.
    os._exit(EXIT_DONE)


if __name__ == "__main__":
    main()
