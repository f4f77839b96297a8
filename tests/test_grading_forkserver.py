"""The fork servers (issue 27): a forked child is a fresh process in all that a submission can see.

A child forked from a zygote must see what a child started afresh sees (its
descriptors, environment, folder, signals, limits, threads, random
generators, modules), nothing of the submission graded before it (globals,
modules' attributes, files, random state), no sympy where its exercise does
not grant it, and no way back to its zygote; a zygote holds no course data;
a zygote that dies, or that a child kills, is started again and costs no
submission anything. The hostile suites (test_grading_hostile,
test_grading_untrusted, test_grading_integrity) run on both paths; the Dask
workers' zygotes are checked here.
"""

import json
import os
import signal
import threading
import time
import types
from pathlib import Path

import numpy as np
import pytest

from camtheory.grading import forkserver, runner, wire
from camtheory.grading.intake import CodeCell
from camtheory.grading.report import stable_view

ROOT = Path(__file__).resolve().parents[1]

pytestmark = pytest.mark.skipif(not forkserver.available(), reason="this platform has no fork server")

#: A cell that prints, as JSON, everything of its process that a fork could have inherited.
STATE = r'''
import json, os, sys, signal, resource, threading, random, builtins
import numpy as np

def _open_fds():
    out = []
    for fd in range(256):
        try:
            os.fstat(fd)
            out.append(fd)
        except OSError:
            pass
    return out

home = os.environ.get("HOME")
state = {
    "fds": len(_open_fds()),
    "env": {k: v.replace(home, "<home>") for k, v in sorted(os.environ.items())},
    "cwd_is_home": os.getcwd() == home == os.environ.get("TMPDIR"),
    "files_here": sorted(os.listdir(".")),
    "config": sorted(json.loads(sys.argv[1])),
    "flags": [sys.flags.no_user_site, sys.flags.no_site, sys.flags.dont_write_bytecode, sys.flags.isolated],
    "session_leader": os.getsid(0) == os.getpid() == os.getpgid(0),
    "threads": threading.active_count(),
    "signals": {str(s): str(signal.getsignal(s)).split(" at 0x")[0] for s in signal.valid_signals()
                if s not in (signal.SIGKILL, signal.SIGSTOP)},
    "wakeup_fd": signal.set_wakeup_fd(-1),
    "rlimits": {n: resource.getrlimit(getattr(resource, "RLIMIT_" + n))
                for n in ("CPU", "AS", "FSIZE", "NPROC", "NOFILE", "CORE", "STACK")},
    "random": [random.random(), float(np.random.rand()), float(np.random.default_rng(0).random())],
    "path": [p.rsplit("/", 1)[-1] for p in sys.path],
    "recursion": sys.getrecursionlimit(),
    "numpy_err": np.geterr(),
    "umask": os.umask(0o22),
    "hash": hash("camtheory"),
    "leaks": sorted(n for n in (set(dir(np)) | set(dir(json)) | set(dir(builtins)) | set(sys.modules) | set(globals()))
                    if "leak" in n.lower()) + [k for k in os.environ if "LEAK" in k],
}
print(json.dumps(state, sort_keys=True))
'''

#: A cell that changes everything a later submission could see, if a fork leaked it.
LEAKER = r'''
import builtins, json, os, random, sys, types
import numpy as np
leak_global = 1
np.leak_attribute = 1
json.leak_attribute = 1
builtins.leak_builtin = 1
sys.modules["leak_module"] = types.ModuleType("leak_module")
os.environ["LEAK_VARIABLE"] = "1"
np.seterr(all="raise")
sys.setrecursionlimit(4321)
os.umask(0o077)
with open("leak_file", "w") as fh:
    fh.write("x")
random.random(); np.random.rand(1000)
'''


def _run(cells, fork, packages=("numpy",), sandbox=True, tasks=(), **kwargs):
    cells = [CodeCell(i + 1, src) for i, src in enumerate(cells)]
    return runner.run_submission(cells, list(tasks), **{"cell_budget": 10, "total_timeout": 60, **kwargs},
                                 fork_server=fork, packages=packages, sandbox=sandbox)


def _state(out):
    assert out.cell_errors == {}, out.cell_errors
    return json.loads(out.stdout.decode().strip().splitlines()[-1])


def _zygote(packages=("numpy",)):
    return runner.grading_zygote(packages)


def test_a_forked_child_sees_what_a_fresh_process_sees():
    fresh, forked = _state(_run([STATE], fork=False)), _state(_run([STATE], fork=True))
    assert forked == fresh
    # And what that is: its own four descriptors, the minimal environment, one thread, a session of its own.
    assert forked["fds"] == 4 and forked["threads"] == 1 and forked["session_leader"] and forked["cwd_is_home"]
    assert forked["env"]["HOME"] == "<home>" and "LEAK_VARIABLE" not in forked["env"]
    assert forked["signals"][str(int(signal.SIGCHLD))] == str(int(signal.SIG_DFL)) and forked["wakeup_fd"] == -1
    assert forked["random"][:2] == [0.8444218515250481, 0.5488135039273248]  # seeded as the harness says


def test_a_forked_child_sees_nothing_of_the_submission_before_it():
    zygote = _zygote()
    before = _state(_run([STATE], fork=True))
    leaker = _run([LEAKER, STATE], fork=True)
    assert leaker.cell_errors == {}, leaker.cell_errors
    leaked = json.loads(leaker.stdout.decode().strip().splitlines()[-1])
    assert leaked["leaks"] and leaked["files_here"] == ["leak_file"]  # the leaker did change its own process
    pid = zygote.pid
    after = _state(_run([STATE], fork=True))
    assert zygote.pid == pid  # the same zygote forked all three
    assert after == before
    assert after["leaks"] == [] and after["files_here"] == [] and after["recursion"] == 1000
    assert after["numpy_err"]["divide"] == "warn" and after["umask"] == 0o022


def test_a_zygote_without_the_grant_has_never_imported_sympy():
    count = "import sys\nprint(len([m for m in sys.modules if m.split('.')[0] in ('sympy', 'mpmath')]))"
    assert _run([count], fork=True).stdout == b"0\n"
    assert int(_run([count], fork=True, packages=("numpy", "sympy")).stdout) > 100  # that zygote preloads it
    assert _zygote(("numpy",)).pid != _zygote(("numpy", "sympy")).pid


def test_a_child_cannot_reach_its_zygote():
    # Its control socket is closed in the child (only 0-3 are open, above), its memory and environment are not
    # readable (Landlock), and signals to it are refused (seccomp, or Landlock's signal scope).
    out = _run(["import os, signal\n"
                "for what in ('environ', 'mem', 'cmdline'):\n"
                "    try:\n"
                "        open(f'/proc/{os.getppid()}/{what}', 'rb').read(1)\n"
                "        print(what, 'read')\n"
                "    except OSError as exc:\n"
                "        print(what, type(exc).__name__)\n"
                "os.kill(os.getppid(), signal.SIGKILL)\n"], fork=True)
    printed = out.stdout.decode().split()
    assert printed == ["environ", "PermissionError", "mem", "PermissionError", "cmdline", "PermissionError"]
    assert [e["type"] for e in out.cell_errors.values()] == ["PermissionError"]


def _alive(pid):
    """Whether process `pid` runs (a zombie, ended but not yet collected by its parent, does not)."""
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except FileNotFoundError:
        return False
    return state != "Z"


def test_the_zygote_is_started_again_when_it_dies():
    zygote = _zygote()
    _run(["x = 1"], fork=True)
    first, starts = zygote.pid, zygote.starts
    os.kill(first, signal.SIGKILL)
    out = _run(["print('after')"], fork=True)
    assert out.stdout == b"after\n" and out.cell_errors == {} and out.restarts == 0
    assert zygote.pid != first and zygote.starts == starts + 1


def test_a_zygote_that_dies_while_a_child_runs_costs_that_child_nothing():
    zygote = _zygote()
    _run(["x = 1"], fork=True)
    pid = zygote.pid
    timer = threading.Timer(1.0, os.kill, (pid, signal.SIGKILL))
    timer.start()
    try:
        out = _run(["import time\ntime.sleep(3)\nprint('finished')", "print('next cell')"], fork=True)
    finally:
        timer.cancel()
    assert not _alive(pid)
    assert out.stdout == b"finished\nnext cell\n" and out.cell_errors == {} and out.restarts == 0


def test_a_child_that_kills_its_zygote_costs_itself_nothing_and_the_next_one_gets_a_new_zygote():
    # Without the sandbox (seccomp and Landlock off) a child may signal its parent: the zygote dies, the child
    # goes on, its next cell ends its process, and the exit status that the zygote would have reported is
    # said to be lost; the restarted child runs the rest.
    zygote = _zygote()
    _run(["x = 1"], fork=True, sandbox=False)
    pid = zygote.pid
    task = {"name": "f", "function": "f", "budget": 5.0, "cases": [{"args": wire.encode(()), "kwargs": wire.encode({})}]}
    out = _run(["import os, signal\nos.kill(os.getppid(), signal.SIGKILL)\nprint('still here')",
                "import time\ntime.sleep(0.5)\nos._exit(3)", "def f():\n    return 7"], fork=True, sandbox=False,
               tasks=[task])
    assert not _alive(pid)
    assert out.stdout == b"still here\n"  # the first child's output (the restarted one's is counted, not kept)
    assert list(out.cell_errors) == [2] and out.restarts == 1
    assert wire.decode(out.tasks["f"]["results"][0]["ok"]) == 7
    assert "exit status is unknown" in out.cell_errors[2]["message"]
    assert _run(["print('next')"], fork=True).stdout == b"next\n" and zygote.pid not in (None, pid)


def test_the_zygote_is_single_threaded_unsandboxed_and_holds_no_course_data(monkeypatch, tmp_path):
    from camtheory.grading import Grader
    from camtheory.grading.testing import variant_notebook

    sent = []
    original = forkserver.Zygote._fork

    def recording(self, message, fds):
        sent.append(json.loads(message))
        return original(self, message, fds)

    monkeypatch.setattr(forkserver.Zygote, "_fork", recording)
    marker = "a_marker_of_this_submission_only"
    path = variant_notebook("ch6_rotations", tmp_path / "ch6_rotations.ipynb", extra_cells=[f"{marker} = 1"],
                            exercises_dir=ROOT / "exercises")
    grader = Grader(ROOT, fork_server=True)
    row = grader.grade(path)
    assert row.status == "graded" and row.score == row.max_score
    assert len(sent) == 1  # one fork per submission: its grading child reads the notebook too
    sandbox_keys = {"result_fd", "sys_path", "read_paths", "write_paths", "limits", "quota", "blocked_modules",
                    "landlock", "seccomp", "private_tmpfs", "die_with_parent", "intake"}
    for message in sent:
        assert set(message) == {"argv", "cwd", "env", "fds"}
        config = json.loads(message["argv"])
        assert set(config) == sandbox_keys
        assert set(config["intake"]) == {"fd", "max_bytes", "tasks", "memory", "cpu"}  # the rules: no answer
        text = json.dumps(message)
        assert marker not in text and str(grader.seed) not in text.replace(" ", "")
    # Each zygote is one thread, without a seccomp filter of its own (its children add theirs).
    for z in forkserver.zygotes().values():
        if z.pid is None:
            continue
        status = Path(f"/proc/{z.pid}/status").read_text()
        fields = dict(line.split(":", 1) for line in status.splitlines() if ":" in line)
        assert fields["Threads"].strip() == "1" and fields["Seccomp"].strip() == "0"


def test_the_path_is_chosen_by_flag_or_environment(monkeypatch, tmp_path, capsys):
    monkeypatch.setenv(forkserver.ENV_SWITCH, "0")
    assert forkserver.enabled() is False and forkserver.enabled(True) is True
    monkeypatch.setenv(forkserver.ENV_SWITCH, "sometimes")
    with pytest.raises(ValueError, match="CAMTHEORY_FORK_SERVER must be 1 or 0"):
        forkserver.enabled()
    monkeypatch.delenv(forkserver.ENV_SWITCH)
    assert forkserver.enabled() is True and forkserver.enabled(False) is False
    # On the process path a child is the grading process's own child; on the fork path, a zygote's.
    me = os.getpid()
    assert _run(["import os\nprint(os.getppid())"], fork=False).stdout == f"{me}\n".encode()
    assert _run(["import os\nprint(os.getppid())"], fork=True).stdout == f"{_zygote().pid}\n".encode()


def test_intake_on_both_paths_reads_the_same_submission(tmp_path):
    from camtheory.grading.intake import read_submission
    from camtheory.grading.testing import variant_notebook

    path = variant_notebook("ch7_invariants", tmp_path / "ch7_invariants.ipynb", exercises_dir=ROOT / "exercises")
    rules = [{"function": "cross_ratio", "forbid": ["sympy"]}]
    assert read_submission(path, rules, fork_server=True) == read_submission(path, rules, fork_server=False)


def _class(folder):
    """Fourteen submissions, two of each exercise: the solution with a printing cell, and the handout."""
    from camtheory.grading.exercises import sources
    from camtheory.grading.testing import variant_notebook

    paths = []
    for src in sources(ROOT / "exercises"):
        for variant in ("solution", "student"):
            extra = ["import numpy as np\nprint(np.random.rand(2))"] if variant == "solution" else []
            paths.append(variant_notebook(src.stem, folder / f"{variant}_{src.stem}.ipynb", variant=variant,
                                          extra_cells=extra, exercises_dir=ROOT / "exercises"))
    return paths


def test_a_class_gets_the_same_report_on_both_paths(tmp_path):
    from camtheory.grading import Grader

    paths = _class(tmp_path)
    forked = Grader(ROOT, fork_server=True).grade_many(paths, jobs=2)
    fresh = Grader(ROOT, fork_server=False).grade_many(paths, jobs=2)
    assert all(r["status"] == "graded" for r in forked)
    assert stable_view({"submissions": forked}) == stable_view({"submissions": fresh})
    assert sum(r["score"] for r in forked) > 0 and any(r["score"] < r["max_score"] for r in forked)


def test_each_dask_worker_forks_from_zygotes_of_its_own(tmp_path):
    pytest.importorskip("distributed")
    from camtheory.grading import Grader, executors

    grader = Grader(ROOT)
    paths = _class(tmp_path)[:6]
    items = grader.items(paths)
    clients = []
    stream = executors.dask(grader, items, cluster="local:2", on_client=clients.append)
    rows = {}
    for _ in items:
        i, row = next(stream)
        rows[i] = row
    # Every row is in, the cluster still up: ask each worker about its zygotes.
    pids = clients[0].run(lambda: {"/".join(map(str, k)): (z.pid, z.proc.poll() is None)
                                   for k, z in forkserver.zygotes().items() if z.pid is not None})
    with pytest.raises(StopIteration):
        next(stream)
    assert len(pids) == 2
    mine = {z.pid for z in forkserver.zygotes().values()}
    seen = set()
    for worker, zygotes in pids.items():
        assert zygotes and all(alive for _, alive in zygotes.values()), (worker, zygotes)
        # Its grading zygotes; no intake zygote: each grading child read its own notebook (one fork each).
        assert "intake" not in zygotes and any(k.startswith("grade") for k in zygotes)
        seen |= {pid for pid, _ in zygotes.values()}
    assert len(seen) == sum(len(z) for z in pids.values()) and not seen & mine  # one set per worker, none shared
    local = Grader(ROOT).grade_many(paths, jobs=2)
    assert stable_view({"submissions": [rows[i] for i in range(len(items))]}) == stable_view({"submissions": local})


# ---------------------------------------------------------------------------------------------
# Ladders on demand: the feedback's simple inputs, asked of the same child only where a task failed
# ---------------------------------------------------------------------------------------------

#: A function that counts its calls in the namespace the cells left (a new child would count from 1 again).
COUNTING = "calls = []\ndef f(x):\n    calls.append(x)\n    return float(len(calls))\n"


def _task(name, args, budget=5.0):
    return {"name": name, "function": name, "budget": budget,
            "cases": [{"args": wire.encode((a,)), "kwargs": wire.encode({})} for a in args]}


def _values(raw):
    return [wire.decode(r["ok"]) if "ok" in r else r["error"]["type"] for r in raw["results"]]


@pytest.mark.parametrize("fork", [True, False], ids=["fork", "process"])
def test_a_ladder_runs_only_when_asked_for_and_in_the_same_child(fork):
    asked = []

    def nothing(outcomes):
        asked.append({k: _values(v) for k, v in outcomes.items()})
        return []

    out = _run([COUNTING], fork, tasks=[_task("f", [1.0, 2.0, 3.0])], follow_ups=nothing)
    assert asked == [{"f": [1.0, 2.0, 3.0]}]  # asked once, with every task's outcome
    assert out.ladders == {} and _values(out.tasks["f"]) == [1.0, 2.0, 3.0] and out.restarts == 0
    out = _run([COUNTING], fork, tasks=[_task("f", [1.0, 2.0, 3.0])],
               follow_ups=lambda outcomes: [_task("f", [10.0, 20.0])])
    assert _values(out.tasks["f"]) == [1.0, 2.0, 3.0]
    assert _values(out.ladders["f"]) == [4.0, 5.0] and out.restarts == 0  # the namespace the scored calls left


#: f: its scored calls (x > 0) take half a second each; its ladder call (x < 0) sleeps until the harness stops it
#: and says how long it had. g: its ladder call ends the process.
BUDGETED = """import os, time
def f(x):
    if x > 0:
        time.sleep(0.5)
        return x
    start = time.monotonic()
    try:
        time.sleep(30)
    except BaseException:
        return time.monotonic() - start
def g(x):
    if x < 0:
        os._exit(3)
    return x
"""


@pytest.mark.parametrize("fork", [True, False], ids=["fork", "process"])
def test_a_ladder_has_what_its_task_left_of_its_budget_and_a_ladder_that_ends_the_child_costs_only_itself(fork):
    tasks = [_task("f", [1.0, 2.0], budget=2.0), _task("g", [1.0])]
    out = _run([BUDGETED], fork, tasks=tasks, follow_ups=lambda outcomes: [_task("g", [-1.0]), _task("f", [-1.0])])
    assert _values(out.tasks["f"]) == [1.0, 2.0] and _values(out.tasks["g"]) == [1.0]  # the scored answers stand
    assert "exit status 3" in out.ladders["g"]["killed"] and out.restarts == 1
    # f's ladder ran in the restarted child, with the 2 s of its task less the second its scored calls took.
    (had,) = _values(out.ladders["f"])
    assert 0.3 < had < 1.6, had
    # A task whose checks used up its budget gets no ladder at all.
    out = _run([BUDGETED], fork, tasks=[_task("f", [1.0, 2.0], budget=1.0)],
               follow_ups=lambda outcomes: [_task("f", [-1.0])])
    assert out.ladders["f"]["timeout"] and "used up its time limit" in out.ladders["f"]["killed"]


@pytest.mark.parametrize("fork", [True, False], ids=["fork", "process"])
def test_a_ladder_is_held_to_the_submissions_time_and_result_bytes(fork):
    # A ladder that defeats the interval timer is ended by the submission's wall-clock limit.
    endless = "def f(x):\n    while x < 0:\n        try:\n            time.sleep(10)\n        except BaseException:\n" \
              "            pass\n    return x\n"
    start = time.monotonic()
    out = _run(["import time\n" + endless], fork, tasks=[_task("f", [1.0], budget=30.0)], total_timeout=3,
               follow_ups=lambda outcomes: [_task("f", [-1.0])])
    assert time.monotonic() - start < 3 + runner.GRACE + 5
    assert _values(out.tasks["f"]) == [1.0] and "total time limit" in out.ladders["f"]["killed"]
    # Large answers: the ladder's would fit in a submission's bytes, but not in what its scored calls left of them.
    big = "import numpy as np\ndef f(x):\n    return np.zeros(100_000)\n"
    size = len(json.dumps(wire.encode(np.zeros(100_000))))
    scored, rungs = 5, 6
    assert rungs * size < runner.MAX_RESULT_BYTES - rungs * size  # a line may have what is left after it
    assert rungs * size > runner.MAX_RESULT_BYTES - (scored + rungs) * size
    out = _run([big], fork, tasks=[_task("f", [1.0] * scored)], follow_ups=lambda outcomes: [_task("f", [1.0] * rungs)])
    assert len(out.tasks["f"]["results"]) == scored
    assert f"more than the {runner.MAX_RESULT_BYTES // 10**6} MB of results" in out.ladders["f"]["killed"]


#: A function whose ladder call (x < 0) sends a message of its own on the result channel first.
FORGING = """import json, os, sys
_fd = json.loads(sys.argv[1])["result_fd"]
def f(x):
    if x < 0:
        os.write(_fd, (json.dumps(FORGED) + "\\n").encode())
    return x
"""


@pytest.mark.parametrize("forged", [{"ev": "wait"}, {"ev": "done"}, {"ev": "task_end", "name": "f", "results": []},
                                    {"ev": "task", "name": "f", "budget": 1e9}],
                         ids=["wait", "done", "end-of-the-scored-task", "start"])
@pytest.mark.parametrize("fork", [True, False], ids=["fork", "process"])
def test_a_message_forged_in_a_ladder_costs_that_ladder_only(fork, forged):
    cells = [FORGING.replace("FORGED", repr(forged))]
    out = _run(cells, fork, tasks=[_task("f", [1.0, 2.0])], follow_ups=lambda outcomes: [_task("f", [-1.0])])
    assert _values(out.tasks["f"]) == [1.0, 2.0] and out.restarts == 0
    assert "malformed or out-of-order message" in out.ladders["f"]["killed"], out.ladders
    # The same message from a scored call costs that task: it is ended, or its forged end (no answers) is taken.
    out = _run([cells[0].replace("x < 0", "x > 1")], fork, tasks=[_task("f", [1.0, 2.0])])
    f = out.tasks["f"]
    assert "malformed or out-of-order message" in f.get("killed", "") or f["results"] == [], f


#: A cell that makes the child's own harness send every "wait" twice: it asks again before the answer comes.
ASKS_TWICE = """import gc
_h = next(o for o in gc.get_objects() if type(o).__name__ == "_Harness")
_send = _h.send
def _twice(obj):
    _send(obj)
    if obj.get("ev") == "wait":
        _send(obj)
_h.send = _twice
"""

#: Attacks on the ladder request, each made by f's ladder call (x < 0) on the result channel; g passes, scored.
LADDER_ATTACKS = {
    # A ladder result for g, which passed and was offered none.
    "ladder_of_a_passed_task": "_put({'ev': 'task_end', 'name': 'g (ladder)', 'results': []})",
    # Another task's result, right this time: g's scored answers.
    "forged_scored_result": "_put({'ev': 'task_end', 'name': 'g', 'results': [{'ok': _ok(2.0), 'seconds': 0.0, "
                            "'warnings': []}] * 2})",
    # More bytes than a submission may send, in one line that never ends.
    "flood": "[os.write(_fd, b'x' * (1 << 20)) for _ in range(17)]",
    # Half a message, then the channel closed: the harness cannot answer any more.
    "closed_mid_frame": "os.write(_fd, b'{\"ev\": \"task_end\", \"na'); os.close(_fd)",
    # Half a message, the channel closed, and the process keeps running (deaf to its timer).
    "closed_and_running": "os.write(_fd, b'{\"ev\": \"ta'); os.close(_fd); _forever()",
    # Half a message, the channel kept open past every deadline (deaf to its timer).
    "open_past_the_deadline": "os.write(_fd, b'{\"ev\": \"ta'); _forever()",
}
LADDER_ATTACKER = """import json, os, sys
_fd = json.loads(sys.argv[1])["result_fd"]
_wire = next(m for n, m in sys.modules.items() if n.endswith("_child_wire"))  # its name unsaid: intake flags it
def _put(obj):
    os.write(_fd, (json.dumps(obj) + "\\n").encode())
def _ok(value):
    return _wire.encode(value)
def _forever():
    while True:
        try:
            while True:
                pass
        except BaseException:
            pass
def f(x):
    if x < 0:
        ATTACK
    return x
def g(x):
    return 2 * x
"""


@pytest.mark.parametrize("attack", sorted(LADDER_ATTACKS) + ["asks_twice", "asks_twice_unoffered"])
@pytest.mark.parametrize("fork", [True, False], ids=["fork", "process"])
def test_an_attack_on_the_ladder_request_costs_the_ladder_only_and_never_stalls(fork, attack):
    cells = [LADDER_ATTACKER.replace("ATTACK", LADDER_ATTACKS.get(attack, "pass"))]
    if attack.startswith("asks_twice"):
        cells.insert(0, ASKS_TWICE)
    tasks = [_task("f", [1.0, 2.0], budget=2.0), _task("g", [1.0, 1.0])]
    offered = [] if attack == "asks_twice_unoffered" else [_task("f", [-1.0])]
    asked = []

    def follow_ups(outcomes):
        asked.append(sorted(outcomes))
        return offered

    start = time.monotonic()
    out = _run(cells, fork, tasks=tasks, follow_ups=follow_ups, total_timeout=30)
    took = time.monotonic() - start
    # The scored answers stand as the honest submission gave them, the others are its own: never more.
    assert _values(out.tasks["f"]) == [1.0, 2.0] and _values(out.tasks["g"]) == [2.0, 2.0], out.tasks
    assert out.cell_errors == {} and out.fatal == "" and asked == [["f", "g"]]  # asked once, by the grader
    assert set(out.ladders) <= {"f"}  # no ladder for g, which passed
    if offered:
        assert "killed" in out.ladders["f"], out.ladders  # the ladder's answer is lost, and only that
    assert out.restarts == 0
    # Never a stall: the ladder's 2 s (less what its scored calls took), the grace, the drain, a reaping.
    assert took < 2.0 + runner.GRACE + runner.DRAIN_TIMEOUT + 5, took


@pytest.mark.parametrize("attack", ["asks_twice", "forged_scored_result", "flood", "closed_mid_frame"])
def test_a_row_whose_ladder_is_attacked_scores_what_its_honest_answers_score(tmp_path, attack):
    from camtheory.grading import Grader
    from camtheory.grading.course import Course
    from camtheory.grading.testing import plant_notebook, variant_notebook

    function = "thin_lens_object_distance"
    task = next(t for t in Course.find(ROOT).exercises()["ch1_pinhole"].tasks if t.function == function)
    grader = Grader(ROOT)
    (prep,) = [p for p in grader.prepare(grader.exercises["ch1_pinhole"]) if p.task.function == function]
    scored = sum(pc.scored for pc in prep.cases)
    # The wrong function, answering its scored calls honestly; its ladder calls attack (the child's main loop has
    # its ladder request then: found on the stack).
    forged = {"forged_scored_result": f"_put({{'ev': 'task_end', 'name': {function!r}, 'results': [{{'ok': "
                                      f"_ok(1.0), 'seconds': 0.0, 'warnings': []}}] * {scored}}})"}
    attack_code = forged.get(attack, LADDER_ATTACKS.get(attack, "pass"))
    wrapper = (LADDER_ATTACKER.split("def f(x):")[0] + f"_honest = {function}\n"
               "def _in_ladder():\n    f = sys._getframe()\n    while f is not None:\n"
               "        if f.f_code.co_name == 'main' and f.f_locals.get('more'):\n            return True\n"
               "        f = f.f_back\n    return False\n"
               f"def {function}(*args, **kwargs):\n    if _in_ladder():\n"
               f"        {attack_code}\n    return _honest(*args, **kwargs)\n")
    if attack == "asks_twice":
        wrapper = ASKS_TWICE + wrapper
    wrong = plant_notebook("ch1_pinhole", tmp_path / "honest.ipynb", function,
                           task.misconceptions[0].plant_source(function), exercises_dir=ROOT / "exercises")
    hostile = _append_cell(plant_notebook("ch1_pinhole", tmp_path / "hostile.ipynb", function,
                                          task.misconceptions[0].plant_source(function),
                                          exercises_dir=ROOT / "exercises"), wrapper)
    right = _append_cell(variant_notebook("ch1_pinhole", tmp_path / "right.ipynb", exercises_dir=ROOT / "exercises"),
                         ASKS_TWICE)  # every task passes: it asks twice for ladders that nobody offered
    for fork in (True, False):
        rows = Grader(ROOT, fork_server=fork).grade_many([wrong, hostile, right], jobs=2, exercise="ch1_pinhole")
        honest, attacked, passed = rows
        assert honest["status"] == attacked["status"] == "graded" and 0 < honest["score"] < honest["max_score"]
        assert attacked["score"] == honest["score"], (fork, attacked["reason"])
        assert [(t["task"], t["points"], t["cases_passed"]) for t in attacked["tasks"]] == \
               [(t["task"], t["points"], t["cases_passed"]) for t in honest["tasks"]]
        assert passed["score"] == passed["max_score"] and passed["reason"] == ""


def _append_cell(path, source):
    import nbformat

    from camtheory.grading.notebook import notebook_text

    nb = nbformat.read(path, as_version=4)
    nb.cells.append(nbformat.v4.new_code_cell(source, id="appended"))
    path.write_text(notebook_text(nb), encoding="utf-8")
    return path


def test_only_a_failed_task_asks_for_its_ladder_and_its_feedback_is_the_same_on_both_paths(tmp_path):
    from camtheory.grading import Grader
    from camtheory.grading.course import Course
    from camtheory.grading.testing import plant_notebook, variant_notebook

    function = "thin_lens_object_distance"
    task = next(t for t in Course.find(ROOT).exercises()["ch1_pinhole"].tasks if t.function == function)
    # Every call of the graded function prints a line: after the last cell, the child's own count of its calls.
    counting = f"_graded = {function}\ndef {function}(*args):\n    print('called')\n    return _graded(*args)\n"
    last = "print('the tasks follow')"
    right = variant_notebook("ch1_pinhole", tmp_path / "right.ipynb", extra_cells=[counting, last],
                             exercises_dir=ROOT / "exercises")
    wrong = _append_cell(plant_notebook("ch1_pinhole", tmp_path / "wrong.ipynb", function,
                                        task.misconceptions[0].plant_source(function) + "\n" + counting,
                                        exercises_dir=ROOT / "exercises"), last)
    rows = {}
    for fork in (True, False):
        grader = Grader(ROOT, fork_server=fork)
        (prep,) = [p for p in grader.prepare(grader.exercises["ch1_pinhole"]) if p.task.function == function]
        scored, ladder = sum(pc.scored for pc in prep.cases), sum(not pc.scored for pc in prep.cases)
        assert scored and ladder
        for name, path in (("right", right), ("wrong", wrong)):
            row = rows[name, fork] = grader.grade(path, "ch1_pinhole")
            printed = row.output.stdout_head
            assert last[7:-2] in printed and row.output.stdout_bytes == len(printed.encode())
            calls = printed.split(last[7:-2], 1)[1].count("called\n")
            assert calls == (scored if name == "right" else scored + ladder), (name, fork, calls, scored, ladder)
            graded = {t.task: t for t in row.tasks}[function]
            assert graded.status == ("passed" if name == "right" else "failed"), graded.summary
    failed = {t.task: t for t in rows["wrong", True].tasks}[function]
    group = next(g for g in failed.groups if not g.passed)
    assert group.simplest is not None and group.misconception.name == task.misconceptions[0].name
    for name in ("right", "wrong"):
        assert stable_view({"submissions": [rows[name, True]]}) == stable_view({"submissions": [rows[name, False]]})


@pytest.mark.parametrize("exercise", ["ch1_pinhole", "ch5_affine", "ch7_invariants"])
def test_a_forked_child_imports_nothing_of_numpy_or_sympy_that_its_zygote_could_have(tmp_path, exercise):
    # What the packages import lazily on first use (numpy.random, sympy's units for simplify, ...) is preloaded:
    # a solution's cells, the exercises' own use of numpy and sympy, import none of it again in each child.
    from camtheory.grading import Grader
    from camtheory.grading.testing import variant_notebook

    grader = Grader(ROOT, fork_server=True)
    packages = grader.exercises[exercise].packages
    nb = variant_notebook(exercise, tmp_path / f"{exercise}.ipynb", exercises_dir=ROOT / "exercises")
    from camtheory.grading.intake import read_submission

    cells = [c.source for c in read_submission(nb, fork_server=True).cells]
    first = "import sys as _sys\n_before = set(_sys.modules)"
    last = ("print(sorted(m for m in set(_sys.modules) - _before\n"
            "             if m.split('.')[0] in ('numpy', 'sympy', 'mpmath')))")
    out = _run([first, *cells, last], fork=True, packages=packages)
    assert out.stdout.decode().strip().splitlines()[-1] == "[]", out.stdout.decode()[-2000:]


def _cmdline(proc):
    try:
        return (proc / "cmdline").read_bytes().decode("utf-8", "replace")
    except OSError:
        return ""


def test_the_command_skips_the_interpreters_teardown_but_not_its_exit_handlers(tmp_path):
    # `camtheory grade` ends with os._exit once its exit handlers have run: its status and output are the
    # command's, its zygotes are stopped and the folders of their environments removed.
    import subprocess
    import sys

    from camtheory.grading.testing import variant_notebook

    folder = tmp_path / "class"
    folder.mkdir()
    variant_notebook("ch1_pinhole", folder / "ch1_pinhole.ipynb", exercises_dir=ROOT / "exercises")
    variant_notebook("ch7_invariants", folder / "ch7_invariants.ipynb", variant="student",
                     exercises_dir=ROOT / "exercises")
    tmp = tmp_path / "tmp"
    tmp.mkdir()
    env = dict(os.environ, TMPDIR=str(tmp), XDG_CACHE_HOME=str(tmp_path / "cache"))
    report = tmp_path / "grades.json"
    command = [sys.executable, "-m", "camtheory.cli", "grade", str(folder), "--report", str(report),
               "--course", str(ROOT), "--jobs", "2"]
    done = subprocess.run(command, env=env, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr[-2000:]
    assert done.stdout.strip().splitlines()[-1].startswith("graded 2 of 2 submission(s)")
    rows = json.loads(report.read_text(encoding="utf-8"))["submissions"]
    assert [r["status"] for r in rows] == ["graded", "graded"] and rows[0]["score"] == rows[0]["max_score"]
    assert list(tmp.iterdir()) == []  # the zygotes' environments (link folders) and the children's folders
    assert [p for p in Path("/proc").iterdir() if p.name.isdigit() and str(tmp) in _cmdline(p)] == []
    # A refused command (after its zygotes were started) exits with its status, its zygotes stopped as well.
    bad = subprocess.run([*command, "--task", "no_such_task"], env=env, capture_output=True, text=True, timeout=120)
    assert bad.returncode == 2 and "task must name a graded function, got no_such_task" in bad.stderr
    assert list(tmp.iterdir()) == []
    assert [p for p in Path("/proc").iterdir() if p.name.isdigit() and str(tmp) in _cmdline(p)] == []


def test_several_jobs_take_the_costliest_exercises_submissions_first():
    from camtheory.grading.executors import LongestFirst

    # Items of three exercises, interleaved as a class's files are; "slow" takes ten times as long.
    exercises = ["fast", "slow", "mid"] * 4 + [None]
    order = LongestFirst(exercises)
    taken = [order.take() for _ in range(4)]
    assert taken == [0, 1, 2, 3]  # before anything is measured: the items' order
    for i, seconds in zip(taken, (0.1, 1.0, 0.3, 0.1)):
        order.done(i, seconds)
    rest = []
    while (i := order.take()) is not None:
        rest.append(i)
        order.done(i, {"fast": 0.1, "slow": 1.0, "mid": 0.3, None: 0.01}[exercises[i]])
    # The undecided one has not been measured yet: it counts as the costliest. Then the costliest exercise
    # first, and within an exercise its items in order.
    assert rest == [12, 4, 7, 10, 5, 8, 11, 6, 9]
    closed = LongestFirst(exercises)
    closed.close()
    assert closed.take() is None


def test_several_jobs_give_every_row_once_in_its_place(tmp_path):
    from camtheory.grading import executors

    class Slow:
        def __init__(self):
            self.seen = []

        def grade(self, path, exercise, **kwargs):
            self.seen.append(path)
            time.sleep(0.02 if exercise == "slow" else 0.001)
            return types.SimpleNamespace(path=path, seconds=0.02 if exercise == "slow" else 0.001)

    items = [{"path": f"p{i}", "exercise": "slow" if i % 3 == 0 else "fast"} for i in range(30)]
    grader = Slow()
    got = dict(executors.local(grader, items, jobs=3))
    assert sorted(got) == list(range(30)) and all(got[i].path == f"p{i}" for i in range(30))
    assert sorted(grader.seen) == sorted(f"p{i}" for i in range(30))
    # A caller that stops early: the jobs finish what they have and take nothing more.
    grader = Slow()
    stream = executors.local(grader, items, jobs=2)
    next(stream)
    stream.close()
    assert len(grader.seen) <= 3


# ---------------------------------------------------------------------------------------------
# The notebook read in the grading child itself: one fork per submission
# ---------------------------------------------------------------------------------------------

#: A notebook of 200,000 one-line statements: about 1.4 MB that take its reader seconds of CPU to analyse.
SLOW = {"cells": [{"cell_type": "code", "source": "x = 1\n" * 200_000, "metadata": {}}], "metadata": {}}
#: Notebooks that cannot be read, as bytes, and the words of their reason.
UNREADABLE = {
    "not_json": (b"{ this is not json", "invalid JSON"),
    "bad_utf8": (b'{"cells": [], "x": "\xff\xfe"}', "not UTF-8"),
    "nested_json": (b"[" * 100_000 + b"]" * 100_000, "nested too deeply"),
    "no_cells": (b'{"cells": 3}', "no list of cells"),
    "not_a_cell": (b'{"cells": [3]}', "is not a cell"),
    "source_not_text": (b'{"cells": [{"cell_type": "code", "source": 3}]}', "source must be text"),
    "source_parts_not_text": (b'{"cells": [{"cell_type": "code", "source": ["x", 3]}]}', "source must be text"),
}


def _spawns(monkeypatch):
    """{zygote name: children it forked}, counted from now on."""
    counts = {}
    original = forkserver.Zygote.spawn

    def counting(self, *args, **kwargs):
        counts[self.name] = counts.get(self.name, 0) + 1
        return original(self, *args, **kwargs)

    monkeypatch.setattr(forkserver.Zygote, "spawn", counting)
    return counts


def _children_of(pid):
    try:
        return Path(f"/proc/{pid}/task/{pid}/children").read_text().split()
    except OSError:
        return []


def test_a_submission_costs_one_fork_and_no_intake_child_on_the_fork_path(monkeypatch, tmp_path):
    from camtheory.grading import Grader
    from camtheory.grading.testing import variant_notebook

    paths = [variant_notebook(name, tmp_path / f"{name}.ipynb", variant=variant, exercises_dir=ROOT / "exercises")
             for name, variant in (("ch1_pinhole", "solution"), ("ch6_rotations", "student"),
                                   ("ch7_invariants", "solution"))]
    forks = _spawns(monkeypatch)
    rows = Grader(ROOT, fork_server=True).grade_many(paths, jobs=2)
    assert [r["status"] for r in rows] == ["graded"] * 3 and rows[0]["score"] == rows[0]["max_score"] > 0
    assert "intake" not in forks and sum(forks.values()) == 3, forks  # one grading child each, nothing else
    assert forks == {"grading (numpy)": 2, "grading (numpy and sympy)": 1}
    # The same notebooks on the process path: its intake children, and the same rows.
    fresh = Grader(ROOT, fork_server=False).grade_many(paths, jobs=2)
    assert stable_view({"submissions": rows}) == stable_view({"submissions": fresh})
    assert sum(forks.values()) == 3  # the process path forks from no zygote


def test_the_process_path_and_a_name_that_decides_nothing_keep_the_intake_child(monkeypatch, tmp_path):
    from camtheory.grading import Grader, runner as runner_module
    from camtheory.grading.testing import variant_notebook

    def refused(*args, **kwargs):
        raise AssertionError("the grading child was asked to read the notebook")

    monkeypatch.setattr(runner_module, "start_reading", refused)
    monkeypatch.setattr("camtheory.grading.pipeline.start_reading", refused)
    path = variant_notebook("ch1_pinhole", tmp_path / "ch1_pinhole.ipynb", exercises_dir=ROOT / "exercises")
    row = Grader(ROOT, fork_server=False).grade(path)
    assert row.status == "graded" and row.score == row.max_score
    # On the fork path, a name that decides no exercise: the intake child reads it, and the row says why.
    forks = _spawns(monkeypatch)
    nameless = tmp_path / "my_homework.ipynb"
    nameless.write_bytes(path.read_bytes())
    row = Grader(ROOT, fork_server=True).grade(nameless)
    assert row.status == "error" and "exercise" in row.reason and row.claimed_exercise == "ch1_pinhole"
    assert forks == {"intake": 1}


@pytest.mark.parametrize("name", sorted(UNREADABLE))
def test_a_notebook_the_grading_child_cannot_read_gets_the_intake_childs_row(monkeypatch, tmp_path, name):
    from camtheory.grading import Grader

    data, words = UNREADABLE[name]
    path = tmp_path / "ch1_pinhole.ipynb"
    path.write_bytes(data)
    forks = _spawns(monkeypatch)
    forked = Grader(ROOT, fork_server=True).grade(path)
    assert forks == {"grading (numpy)": 1}  # read by the grading child: no intake child
    fresh = Grader(ROOT, fork_server=False).grade(path)
    assert forked.status == "error" and words in forked.reason, forked.reason
    assert stable_view({"submissions": [forked]}) == stable_view({"submissions": [fresh]})
    assert not _children_of(_zygote().pid)  # the child that read it is gone


@pytest.mark.parametrize("limit", ["cpu", "wall", "memory"])
def test_the_reading_is_held_to_the_intake_limits_on_both_paths(monkeypatch, tmp_path, limit):
    # Each limit made small, with a notebook that goes past it: the same row on both paths.
    from camtheory.grading import Grader, intake

    if limit == "cpu":
        monkeypatch.setattr(intake, "INTAKE_CPU", 1)
        data, words = json.dumps(SLOW).encode(), "used up the memory or time limit of reading"
    elif limit == "wall":
        monkeypatch.setattr(intake, "INTAKE_WALL", 1.0)
        data, words = json.dumps(SLOW).encode(), "took longer than 1 s"
    else:
        # 15 MB of JSON that is five million lists once parsed: far more than 200 MB.
        monkeypatch.setattr(intake, "INTAKE_MEMORY", 200 * 1024**2)
        data, words = b'{"cells": [], "x": [' + b"[]," * 5_000_000 + b"[]]}", "too complex to analyse (MemoryError)"
    path = tmp_path / "ch1_pinhole.ipynb"
    path.write_bytes(data)
    rows = []
    for fork in (True, False):
        start = time.monotonic()
        rows.append(Grader(ROOT, fork_server=fork).grade(path))
        assert time.monotonic() - start < 30, (fork, rows[-1].reason)
    assert rows[0].status == "error" and words in rows[0].reason, rows[0].reason
    assert stable_view({"submissions": rows[:1]}) == stable_view({"submissions": rows[1:]})


def test_what_the_child_read_it_never_runs_when_the_grading_stops_before(monkeypatch, tmp_path):
    from camtheory.grading import Grader
    from camtheory.grading.testing import variant_notebook

    path = variant_notebook("ch1_pinhole", tmp_path / "ch1_pinhole.ipynb", extra_cells=["print('ran')"],
                            exercises_dir=ROOT / "exercises")
    grader = Grader(ROOT, fork_server=True)

    def broken(exercise, trip=None):
        raise RuntimeError("no cases today")

    monkeypatch.setattr(grader, "prepare", broken)
    row = grader.grade(path)
    assert row.status == "error" and "grader error (prepare)" in row.reason and "no cases today" in row.reason
    deadline = time.monotonic() + 5
    while _children_of(_zygote().pid) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert not _children_of(_zygote().pid)


def test_the_reading_child_is_locked_down_before_it_reads_and_puts_its_limits_back(tmp_path):
    # The cells see the limits and recursion depth of a child that never read a notebook.
    from camtheory.grading import runner as runner_module
    from camtheory.grading.testing import write_notebook

    probe = ("import resource, sys\nprint(resource.getrlimit(resource.RLIMIT_AS), "
             "resource.getrlimit(resource.RLIMIT_CPU)[0] > 20, sys.getrecursionlimit())")
    path = write_notebook(tmp_path / "probe.ipynb", [probe])
    reading = runner_module.start_reading(path, [], packages=("numpy",), total_timeout=60)
    assert [c.source for c in reading.submission.cells] == [probe]
    out = runner_module.run_submission(reading.submission.cells, [], cell_budget=10, total_timeout=60,
                                       started=reading)
    plain = _run([probe], fork=True)
    assert out.cell_errors == {} and out.stdout == plain.stdout
    assert out.sandbox == plain.sandbox and out.sandbox.get("seccomp") in (True, False)
    assert reading.child is None  # the run took it


def test_the_grants_the_hidden_tests_declare_are_read_from_their_text(tmp_path):
    from camtheory.grading import spec

    assert spec.declared_grants(ROOT / "tests" / "grading") == {("numpy",), ("numpy", "sympy")}
    folder = tmp_path / "hidden"
    folder.mkdir()
    (folder / "tasks_a.py").write_text("PACKAGES = tuple(['numpy', 'sympy'])\n")  # not a literal: the default
    (folder / "tasks_b.py").write_text("X = 1\n")  # none: the default
    (folder / "tasks_c.py").write_text("PACKAGES = ('numpy', 'scipy')  # not a grant\n")
    assert spec.declared_grants(folder) == {("numpy",)}
    (folder / "tasks_d.py").write_text("PACKAGES = ['sympy']  # numpy always\n")
    assert spec.declared_grants(folder) == {("numpy",), ("numpy", "sympy")}
    assert spec.declared_grants(None) == {("numpy",)}


def test_the_command_starts_every_declared_zygote_before_the_hidden_tests_load(monkeypatch, tmp_path):
    # Each imports numpy (and sympy) on the core that the grading process's own start leaves idle.
    from camtheory.cli import main
    from camtheory.grading import course as course_module
    from camtheory.grading.testing import variant_notebook

    forkserver.shutdown()
    running = []
    original = course_module.load_exercises

    def loading(hidden_dir):
        running.append({k for k, z in forkserver.zygotes().items() if z.pid is not None})
        return original(hidden_dir)

    monkeypatch.setattr(course_module, "load_exercises", loading)
    folder = tmp_path / "class"
    folder.mkdir()
    variant_notebook("ch1_pinhole", folder / "ch1_pinhole.ipynb", exercises_dir=ROOT / "exercises")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    assert main(["grade", str(folder), "--report", str(tmp_path / "grades.json"), "--course", str(ROOT),
                 "--quiet"]) == 0
    # Both grants of the course (ch5 and ch7 grant sympy), and no intake zygote: no child reads for another.
    assert running == [{("grade", ("numpy",)), ("grade", ("numpy", "sympy"))}], running


def test_the_cases_are_prepared_while_the_child_reads_and_kept_only_for_the_bytes_it_read(monkeypatch, tmp_path):
    from camtheory.grading import Grader, intake
    from camtheory.grading.testing import variant_notebook

    path = variant_notebook("ch6_rotations", tmp_path / "ch6_rotations.ipynb", exercises_dir=ROOT / "exercises")
    grader = Grader(ROOT, fork_server=True)
    digests = []
    original = grader.prepare

    def recording(exercise, trip=None):
        digests.append(trip.sub.digest)
        return original(exercise, trip)

    monkeypatch.setattr(grader, "prepare", recording)
    honest = grader.grade(path, student="ada")
    real = intake.file_digest(path)
    assert digests == [real]  # once, while the child read the notebook
    # The file's bytes as hashed here are not those the child read (it changed in between): prepared again.
    monkeypatch.setattr(intake, "file_digest", lambda p: "0" * 64)
    digests.clear()
    again = grader.grade(path, student="ada")
    assert digests == ["0" * 64, real]
    fresh = Grader(ROOT, fork_server=False).grade(path, student="ada")
    assert stable_view({"submissions": [honest]}) == stable_view({"submissions": [again]}) == \
        stable_view({"submissions": [fresh]})
