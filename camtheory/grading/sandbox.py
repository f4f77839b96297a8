"""The sandbox of a child process: resource limits, capabilities, Landlock, seccomp, a private tmpfs.

Used by both children the grader starts: the grading child
(:mod:`camtheory.grading._child`, the whole sandbox) and the intake child
(:mod:`camtheory.grading._inspect`, resource limits only). Standard library
only: a child loads this module from its text (:func:`child_program`),
because it runs with ``-s -S`` and no path into the repository. Linux only;
every step is best effort and reports what it achieved.
"""

import os
import sys


def set_limits(limits):
    """Set the resource limits of this process; return the names of those that hold.

    `limits` maps ``cpu`` (seconds), ``as`` (address space, bytes), ``fsize``
    (largest file, bytes), ``nproc``, ``nofile`` and ``core`` to their values.
    The CPU soft limit sends SIGXCPU and the hard limit, a second later,
    kills; a write past ``fsize`` fails with an OSError instead of killing.
    """
    import resource
    import signal

    table = {
        "cpu": resource.RLIMIT_CPU,
        "as": resource.RLIMIT_AS,
        "fsize": resource.RLIMIT_FSIZE,
        "nproc": resource.RLIMIT_NPROC,
        "nofile": resource.RLIMIT_NOFILE,
        "core": resource.RLIMIT_CORE,
    }
    unknown = sorted(set(limits) - set(table))
    if unknown:
        raise ValueError(f"limits must name only {sorted(table)}, got {unknown}")
    done = []
    for key, which in table.items():
        if key not in limits:
            continue
        soft = int(limits[key])
        hard = soft + 1 if key == "cpu" else soft
        try:
            resource.setrlimit(which, (soft, hard))
            done.append(key)
        except (ValueError, OverflowError, OSError):
            pass
    signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
    return done


def address_space():
    """Bytes of address space this process has mapped (0 where /proc cannot say: read it before Landlock)."""
    try:
        with open("/proc/self/statm", "rb") as fh:
            return int(fh.read().split()[0]) * os.sysconf("SC_PAGE_SIZE")
    except (OSError, ValueError, IndexError):
        return 0


class reading_limits:
    """While the grading child reads its notebook: the intake's own memory and CPU limits, then its own again.

    Lowers the soft limits only (an unprivileged process may raise a soft
    limit again up to its hard limit, never the hard limit itself): the
    address space to `base` + `memory` bytes and the CPU time to what the
    process has used + `cpu` seconds, each at most what it was. ``with``
    gives whether both hold; leaving puts the soft limits back.
    """

    def __init__(self, memory, cpu, base):
        import resource

        self._resource = resource
        used = resource.getrusage(resource.RUSAGE_SELF)
        self._wanted = {resource.RLIMIT_AS: int(base) + int(memory),
                        resource.RLIMIT_CPU: int(used.ru_utime + used.ru_stime) + 1 + int(cpu)}
        self._saved = {}

    def __enter__(self):
        r = self._resource
        try:
            for which, value in self._wanted.items():
                soft, hard = self._saved[which] = r.getrlimit(which)
                r.setrlimit(which, (value if soft == r.RLIM_INFINITY else min(value, soft), hard))
        except (ValueError, OverflowError, OSError):
            return False
        return True

    def __exit__(self, *exc):
        for which, limits in self._saved.items():
            try:
                self._resource.setrlimit(which, limits)
            except (ValueError, OverflowError, OSError):
                pass
        return False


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
    if config.get("die_with_parent", True):
        # A child process of the grader dies with it; a zygote's child does not die with its zygote (which
        # ends its children itself when the grader goes): a zygote that dies costs no submission anything.
        try:
            _, libc = _libc()
            libc.prctl(1, 9, 0, 0, 0)  # PR_SET_PDEATHSIG SIGKILL
        except OSError:
            pass
    report["limits"] = set_limits(config.get("limits", {}))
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
# Starting a child: its program text (parent side)
# --------------------------------------------------------------------------------------

#: The name under which a child finds each library module it is given.
CHILD_MODULE = "camtheory_child_{}"

_BOOTSTRAP = """\
def _load_libraries(pairs):
    import sys, types
    for name, source in pairs:
        module = types.ModuleType(name)
        module.__file__ = "<" + name + ">"
        sys.modules[name] = module
        exec(compile(source, module.__file__, "exec"), module.__dict__)


_load_libraries({libraries!r})
del _load_libraries
"""


def child_program(main, libraries=()):
    """Text of a ``python -c`` program: the modules `libraries`, then `main`, each from its source file.

    A child runs with ``-s -S`` (or ``-I``) and no path into the repository:
    the libraries (modules of this package that use nothing but the standard
    library and numpy) are loaded from their text under the names
    ``camtheory_child_<name>``, where `main` imports them.
    """
    from pathlib import Path

    pairs = [(CHILD_MODULE.format(m.__name__.rsplit(".", 1)[-1]), Path(m.__file__).read_text(encoding="utf-8"))
             for m in libraries]
    return _BOOTSTRAP.format(libraries=pairs) + Path(main.__file__).read_text(encoding="utf-8")

