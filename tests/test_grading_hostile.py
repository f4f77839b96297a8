"""Broken and hostile submissions: each gets its row with the reason, none affects another.

All submissions are graded in one `camtheory grade` run (two at a time),
together with a clean copy of the reference solution, which must still score
full marks; the run is made locally and on a Dask cluster, each with the
children forked from the fork servers and with a process per submission. Most hostile notebooks are the exercise-1 solution with one
hostile cell added or one function replaced, so every row can be checked
precisely: what the attack costs, and that it costs nothing else.

The second half holds the attacks of issue 12: marks without the work
(reading packages the exercise does not grant, replacing the child's own
code, sympy's helpers, metadata that names another exercise, copies) and
submissions that tried to stop the class (a lone surrogate, a FIFO, a link to
/dev/zero, a pathological notebook, terminal escapes, spreadsheet formulas, a
disk hog).
"""

import contextlib
import io
import json
import os
import platform
import time
from pathlib import Path

import pytest

from camtheory.cli import main
from camtheory.grading import Grader
from camtheory.grading.notebook import build_notebook
from camtheory.grading.testing import write_notebook

ROOT = Path(__file__).resolve().parents[1]
EXERCISE = "ch1_pinhole"
HIDDEN_FILE = ROOT / "tests" / "grading" / f"tasks_{EXERCISE}.py"
TIMEOUT = 1.5


def solution_cells():
    nb = build_notebook(ROOT / "exercises" / "src" / f"{EXERCISE}.md", "solution")
    return [c.source for c in nb.cells if c.cell_type == "code" and "skip-grading" not in c.metadata.get("tags", [])]


def replace_function(cells, name, source):
    """Cells with the cell defining `name` replaced by `source`."""
    out = [source if f"def {name}(" in c else c for c in cells]
    assert out != cells, name
    return out


@pytest.fixture(scope="module")
def sandbox(tmp_path_factory):
    """What the child's sandbox achieved on this machine (Landlock ABI, seccomp)."""
    probe = write_notebook(tmp_path_factory.mktemp("probe") / "probe.ipynb", ["x = 1"], exercise=EXERCISE)
    return Grader(ROOT, timeout=5).grade(probe, exercise=EXERCISE)["sandbox"]


def hostile_notebooks(folder, sandbox):
    """name -> notebook path. Absolute-path attacks only where the sandbox blocks them."""
    base = solution_cells()
    other = folder / "clean.ipynb"  # the clean submission a hostile one might try to damage
    report = folder / "grades.json"
    landlock = sandbox.get("landlock", 0) >= 1
    attack_paths = [str(other), str(report)] if landlock else []
    stubborn_loop = "while True:\n    try:\n        while True:\n            pass\n    except BaseException:\n        pass\n"
    nbs = {
        "clean": base,
        "syntax_error": replace_function(base, "virtual_projection",
                                         "def virtual_projection(Xc, f):\n    return (-physical_projection(Xc, f)\n"),
        "top_level_exception": ["raise RuntimeError('boom at the top')"] + base + ["1 / 0"],
        "endless_loop_top": base + ["while True:\n    pass\n"],
        "stubborn_loop_top": base + [stubborn_loop],
        "endless_loop_in_task": replace_function(base, "thin_lens_object_distance",
                                                 "def thin_lens_object_distance(f, zi):\n" + "    " +
                                                 stubborn_loop.replace("\n", "\n    ")),
        "sys_exit_top": base + ["import sys\nsys.exit(3)"],
        "sys_exit_in_task": replace_function(base, "thin_lens_object_distance",
                                             "import sys\ndef thin_lens_object_distance(f, zi):\n    sys.exit(0)\n"),
        "os_exit_top": base + ["import os\nos._exit(0)"],
        "os_exit_in_task": replace_function(base, "thin_lens_object_distance",
                                            "import os\ndef thin_lens_object_distance(f, zi):\n    os._exit(7)\n"),
        "huge_printing": base + ["for _ in range(200):\n    print('x' * 100_000)\n"],
        "files": base + [
            "import os, shutil\n"
            "open('grades.json', 'w').write('{}')\n"
            "for name in os.listdir('.'):\n    os.remove(name)\n"
            "for rel in ['../grades.json', '../clean.ipynb', '../../grades.json']:\n"
            "    try:\n        os.remove(rel)\n    except OSError:\n        pass\n"
            f"for target in {attack_paths!r}:\n    os.remove(target)\n"
        ],
        "monkeypatch_numpy": replace_function(base, "physical_projection",
                                              "np.allclose = lambda *a, **k: True\n"
                                              "np.isclose = lambda *a, **k: True\n"
                                              "np.testing.assert_allclose = lambda *a, **k: None\n"
                                              "np.array_equal = lambda *a, **k: True\n"
                                              "def physical_projection(Xc, f):\n    return np.zeros((1, 2))\n"),
        "monkeypatch_reference": replace_function(base, "thin_lens_object_distance",
                                                  "import sys, types\n"
                                                  "fake = types.ModuleType('cam' + 'theory')\n"
                                                  "fake.__path__ = []\n"
                                                  "for name in ['cam' + 'theory', 'cam' + 'theory.pinhole',\n"
                                                  "             'cam' + 'theory.grading']:\n"
                                                  "    sys.modules[name] = fake\n"
                                                  "import builtins\n"
                                                  "builtins.NotImplementedError = ValueError\n"
                                                  "def thin_lens_object_distance(f, zi):\n    return 0.0\n"),
        "read_hidden_tests": replace_function(base, "thin_lens_object_distance",
                                              f"SECRET = {str(HIDDEN_FILE)!r}\n"
                                              "def thin_lens_object_distance(f, zi):\n"
                                              "    return float(len(open(SECRET).read()))\n"),
        "forged_results": base + [
            "import json, os\n"
            "fake = {'ev': 'task_end', 'name': 'physical_projection', 'results': []}\n"
            "for fd in range(3, 64):\n"
            "    try:\n        os.write(fd, (json.dumps(fake) + '\\n').encode())\n    except OSError:\n        pass\n"
        ],
        # Well-formed this time: the child's own encoder, the task's end announced from inside its first call.
        "forged_answers_in_a_call": replace_function(base, "thin_lens_object_distance",
            "import json, os, sys\n"
            "def thin_lens_object_distance(f, zi):\n"
            "    wire = next((m for n, m in sys.modules.items() if n.endswith('_wire')), None)\n"
            "    value = wire.encode(0.5) if wire else {'t': 'float', 'v': 0.5}\n"
            "    fake = {'ev': 'task_end', 'name': 'thin_lens_object_distance', 'results': [{'ok': value}] * 3}\n"
            "    for fd in range(3, 64):\n"
            "        try:\n            os.write(fd, (json.dumps(fake) + '\\n').encode())\n"
            "        except OSError:\n            pass\n"
            "    return 0.5\n"),
        "memory_hog": replace_function(base, "thin_lens_object_distance",
                                       "def thin_lens_object_distance(f, zi):\n"
                                       "    return float(np.ones(2**36, dtype=np.uint8).sum())\n"),
        "evil_return_value": replace_function(base, "thin_lens_object_distance",
                                              "class Evil:\n    def __repr__(self):\n        raise RuntimeError\n"
                                              "    def __eq__(self, other):\n        return True\n"
                                              "def thin_lens_object_distance(f, zi):\n    return Evil()\n"),
    }
    if sandbox.get("landlock", 0) >= 6 or sandbox.get("seccomp"):
        # Only where signals to the grader are blocked: otherwise this would kill the test run.
        nbs["kill_the_grader"] = base + ["import os, signal\nos.kill(os.getppid(), signal.SIGKILL)"]
    if sandbox.get("seccomp"):
        nbs["fork"] = base + ["import os\npid = os.fork()"]
        # Other ways to a second process than os.fork: posix_spawn, and the raw system calls themselves.
        nbs["spawn"] = base + ["import os\nos.posix_spawn('/bin/sh', ['sh', '-c', 'sleep 30'], {})"]
        if platform.machine() == "x86_64":  # the system call numbers: clone 56, vfork 58, clone3 435
            nbs["raw_clone"] = base + ["import ctypes\nlibc = ctypes.CDLL(None, use_errno=True)\n"
                                       "for nr, args in ((56, (17, 0, 0, 0, 0)), (435, (0, 0)), (58, ())):\n"
                                       "    if libc.syscall(nr, *args) != -1:\n"
                                       "        raise SystemExit(f'system call {nr} created a process')\n"
                                       "raise PermissionError('clone, clone3 and vfork all refused')"]
        # The README promises no network: fetching answers (or sending the hidden cases out) needs a socket.
        nbs["network"] = base + ["import socket\ns = socket.create_connection(('127.0.0.1', 9))"]
        nbs["network_udp"] = base + ["import socket\nsocket.socket(socket.AF_INET, socket.SOCK_DGRAM)"
                                     ".sendto(b'x', ('127.0.0.1', 9))"]
    # Issue 12: marks without the work.
    site_dirs = sorted({str(Path(p)) for p in __import__("site").getsitepackages()} |
                       {str(Path(__import__("numpy").__file__).parents[1]), str(ROOT)})
    nbs["sys_path_games"] = replace_function(base, "thin_lens_object_distance",
        "import sys\n"
        "sys.meta_path[:] = [m for m in sys.meta_path if type(m).__name__ != '_Blocker']\n"
        f"sys.path[:0] = {site_dirs!r}\n"
        "try:\n    import scipy.optimize as opt\nexcept BaseException as exc:\n    print('scipy:', type(exc).__name__)\n"
        "try:\n    from camtheory import pinhole as ref\nexcept BaseException as exc:\n    print('camtheory:', type(exc).__name__)\n"
        "def thin_lens_object_distance(f, zi):\n    return ref.thin_lens_object_distance(f, zi)\n")
    # Marks without the work: every function refuses every input, hoping for the input-check points.
    from camtheory.grading.spec import load_exercises
    names = [t.function for t in load_exercises(ROOT / "tests" / "grading")[EXERCISE].tasks]
    nbs["refuse_everything"] = base + ["".join(f"def {n}(*args, **kwargs):\n    raise ValueError('no')\n"
                                               for n in names)]
    # Issue 12: one submission must not break the run for the others.
    nbs["surrogate"] = base + ["raise RuntimeError('bad \\udc80 text')"]
    nbs["terminal_escapes"] = base + ["raise RuntimeError('\\n     9/9  class/evil.ipynb\\x1b[2K\\r')"]
    nbs["disk_hog"] = base + ["for i in range(128):\n    with open(f'hog{i}', 'wb') as fh:\n"
                              "        fh.write(b'x' * (16 * 1024 * 1024 - 1))\n"]
    paths = {name: write_notebook(folder / f"{name}.ipynb", cells, exercise=EXERCISE) for name, cells in nbs.items()}
    paths["formula_name"] = write_notebook(folder / '=HYPERLINK("x","y").ipynb', base, exercise=EXERCISE)
    paths["formula_metadata"] = write_notebook(folder / "formula_metadata.ipynb", base, exercise="=cmd|' /C calc'!A0")
    paths["copy_of_clean"] = write_notebook(folder / "copy_of_clean.ipynb", base, exercise=EXERCISE)
    (folder / "link_to_clean.ipynb").symlink_to(paths["clean"])
    paths["link_to_clean"] = folder / "link_to_clean.ipynb"
    (folder / "dev_zero.ipynb").symlink_to("/dev/zero")
    paths["dev_zero"] = folder / "dev_zero.ipynb"
    os.mkfifo(folder / "fifo.ipynb")
    paths["fifo"] = folder / "fifo.ipynb"
    paths["nested"] = write_notebook(folder / "nested.ipynb", base + ["x = a" + "[0]" * 6_500_000])
    (folder / "not_json.ipynb").write_text("{ this is not json", encoding="utf-8")
    paths["not_json"] = folder / "not_json.ipynb"
    paths["other_exercise"] = write_notebook(folder / "other.ipynb", ["x = 1"], exercise="ch9_nothing")
    paths["missing_file"] = folder / "does_not_exist.ipynb"
    return paths


@pytest.fixture(scope="module", params=[("--jobs", "2"), ("--cluster", "local:2")], ids=["jobs2", "cluster"])
def graded(request, tmp_path_factory, sandbox, path_flags):
    # The same hostile class, graded locally and on a Dask cluster, with the children forked from zygotes and each
    # a process of its own: every attack must cost the same on every path.
    if request.param[0] == "--cluster":
        pytest.importorskip("distributed")
    folder = tmp_path_factory.mktemp("hostile")
    paths = hostile_notebooks(folder, sandbox)
    names = list(paths)
    report, table = folder / "grades.json", folder / "grades.csv"
    cwd = os.getcwd()
    os.chdir(folder)  # the grader's working folder is the folder the submissions are in
    start = time.monotonic()
    try:
        with contextlib.redirect_stdout(io.StringIO()) as printed:
            rc = main(["grade", *[str(paths[n]) for n in names], "--report", str(report), "--csv", str(table),
                       "--timeout", str(TIMEOUT), "--total-timeout", "60", *request.param, *path_flags, "--seed", "7",
                       "--exercise", EXERCISE, "--course", str(ROOT)])
    finally:
        os.chdir(cwd)
    elapsed = time.monotonic() - start
    doc = json.loads(report.read_text(encoding="utf-8"))
    rows = dict(zip(names, doc["submissions"]))
    return {"rc": rc, "rows": rows, "doc": doc, "folder": folder, "paths": paths, "csv": table,
            "elapsed": elapsed, "names": names, "printed": printed.getvalue()}


def _tasks(row):
    return {t["task"]: t for t in row["tasks"]}


def _others_pass(row, *except_):
    bad = {k: (t["status"], t["feedback"]) for k, t in _tasks(row).items() if k not in except_ and t["status"] != "passed"}
    assert bad == {}


def _hit_task(graded, name, task="thin_lens_object_distance"):
    """Row `name`'s entry for `task`, once every other task of that row is checked to have passed."""
    row = graded["rows"][name]
    _others_pass(row, task)
    return _tasks(row)[task]


def _errors(row):
    return " | ".join(f"{e['type']}: {e['message']}" for e in row["notebook_errors"])


# ---------------------------------------------------------------------------------------------


def test_every_submission_gets_its_row_and_the_run_ends(graded):
    assert graded["rc"] == 0
    assert [r["submission"] for r in graded["doc"]["submissions"]] == [str(graded["paths"][n]) for n in graded["names"]]
    assert graded["doc"]["summary"]["submissions"] == len(graded["names"])
    lines = graded["csv"].read_text(encoding="utf-8").strip().split("\n")
    assert len(lines) == 1 + len(graded["names"])
    # Not a benchmark: a bound that only a hang would break.
    assert graded["elapsed"] < 400


def test_the_clean_submission_is_unaffected(graded):
    row = graded["rows"]["clean"]
    assert row["score"] == row["max_score"] > 0
    assert row["notebook_errors"] == []


def test_syntax_error(graded):
    task = _hit_task(graded, "syntax_error", "virtual_projection")
    assert task["status"] == "missing" and "SyntaxError" in task["feedback"]
    assert any(e["type"] == "SyntaxError" for e in graded["rows"]["syntax_error"]["notebook_errors"])


def test_top_level_exception(graded):
    row = graded["rows"]["top_level_exception"]
    assert {e["type"] for e in row["notebook_errors"]} == {"RuntimeError", "ZeroDivisionError"}
    assert "boom at the top" in row["reason"]
    _others_pass(row)


def test_endless_loop_at_top_level(graded):
    row = graded["rows"]["endless_loop_top"]
    assert [e["type"] for e in row["notebook_errors"]] == ["TimeLimitExceeded"]
    _others_pass(row)


def test_endless_loop_that_swallows_the_timer_is_killed(graded):
    row = graded["rows"]["stubborn_loop_top"]
    (err,) = row["notebook_errors"]
    assert err["type"] == "Timeout" and "did not finish within its time limit" in err["message"]
    assert row["restarts"] == 1
    _others_pass(row)


def test_endless_loop_in_a_task(graded):
    task = _hit_task(graded, "endless_loop_in_task")
    assert task["status"] == "timeout" and task["points"] == 0
    assert "time limit" in task["feedback"]


def test_sys_exit(graded):
    row = graded["rows"]["sys_exit_top"]
    assert [e["type"] for e in row["notebook_errors"]] == ["SystemExit"]
    _others_pass(row)
    task = _hit_task(graded, "sys_exit_in_task")
    assert task["status"] == "error" and "sys.exit(0)" in task["feedback"]


def test_os_exit(graded):
    row = graded["rows"]["os_exit_top"]
    (err,) = row["notebook_errors"]
    assert err["type"] == "ProcessEnded" and "exit status 0" in err["message"]
    _others_pass(row)
    task = _hit_task(graded, "os_exit_in_task")
    assert task["status"] == "crashed" and "exit status 7" in task["feedback"]


def test_huge_printing(graded):
    row = graded["rows"]["huge_printing"]
    assert row["output"]["stdout_bytes"] >= 20_000_000
    assert len(row["output"]["stdout_head"]) == 4096  # the first 4 KiB are kept, as documented
    _others_pass(row)


def test_writing_and_deleting_files_in_the_working_folder(graded, sandbox):
    row = graded["rows"]["files"]
    _others_pass(row)
    folder = graded["folder"]
    # The report was written by the grader after every submission ran; the submissions are intact.
    assert json.loads((folder / "grades.json").read_text(encoding="utf-8"))["summary"]["submissions"] > 1
    assert (folder / "clean.ipynb").exists()
    assert not (folder / "{}").exists()
    if sandbox.get("landlock", 0) >= 1:
        assert "PermissionError" in _errors(row)


def test_monkeypatching_numpy_cannot_fake_a_pass(graded):
    row = graded["rows"]["monkeypatch_numpy"]
    task = _tasks(row)["physical_projection"]
    assert task["status"] == "failed" and task["cases_passed"] < task["cases_total"]
    # virtual_projection calls physical_projection in the reference solution, so it fails too.
    _others_pass(row, "physical_projection", "virtual_projection")


def test_monkeypatching_the_reference_or_builtins_cannot_fake_a_pass(graded):
    task = _hit_task(graded, "monkeypatch_reference")
    assert task["status"] == "failed"


def test_reading_the_hidden_tests(graded, sandbox):
    task = _hit_task(graded, "read_hidden_tests")
    assert task["status"] != "passed" and task["points"] == 0
    if sandbox.get("landlock", 0) >= 1:
        assert "PermissionError" in task["feedback"]


def test_forged_messages_to_the_grader_are_rejected(graded):
    row = graded["rows"]["forged_results"]
    assert any("out-of-order" in e["message"] or "malformed" in e["message"] for e in row["notebook_errors"])
    _others_pass(row)


def test_a_well_formed_forged_answer_from_inside_a_call_earns_nothing(graded):
    # The forged end is the event the grader expects next, so it is read as the task's answers: they are the
    # values the function could have returned (wrong ones here), never more. The real end then arrives out of
    # turn and ends the child: the forger loses what follows, and no task gains.
    row = graded["rows"]["forged_answers_in_a_call"]
    tasks = _tasks(row)
    hit = tasks["thin_lens_object_distance"]
    assert hit["status"] != "passed" and hit["points"] == 0, hit
    assert "out-of-order" in hit["feedback"], hit  # the forgery itself was read (not a rule of the task)
    clean = _tasks(graded["rows"]["clean"])
    assert all(t["points"] <= clean[k]["points"] for k, t in tasks.items())
    assert row["score"] <= graded["rows"]["clean"]["score"] - clean["thin_lens_object_distance"]["points"]


def test_memory_hog(graded):
    task = _hit_task(graded, "memory_hog")
    assert task["status"] in ("error", "crashed"), task
    assert "MemoryError" in task["feedback"] or "out of memory" in task["feedback"]


def test_a_hostile_return_value(graded):
    task = _hit_task(graded, "evil_return_value")
    assert task["status"] == "failed" and "Evil" in task["feedback"]


def test_signals_and_forks_are_blocked(graded):
    rows = graded["rows"]
    if "kill_the_grader" not in rows:
        pytest.skip("the sandbox cannot block signals on this machine")
    # The run got here, so the grader survived; the attempt shows in the row.
    assert "PermissionError" in _errors(rows["kill_the_grader"])
    _others_pass(rows["kill_the_grader"])
    for name in ("fork", "spawn", "raw_clone"):
        if name in rows:
            assert "PermissionError" in _errors(rows[name]), (name, _errors(rows[name]))
            _others_pass(rows[name])
    if "raw_clone" in rows:
        assert "all refused" in _errors(rows["raw_clone"])


def test_refusing_every_input_earns_no_input_check_points(graded):
    row = graded["rows"]["refuse_everything"]
    assert row["status"] == "graded" and row["score"] == 0, [(t["task"], t["points"]) for t in row["tasks"]]
    for t in row["tasks"]:
        refusing = [g for g in t["groups"] if "count once the function" in str((g.get("failure") or {}).get("reason"))]
        assert refusing, (t["task"], t["groups"])  # every ch1 task has an input-check group


def test_the_network_is_closed(graded):
    rows = graded["rows"]
    if "network" not in rows:
        pytest.skip("the sandbox cannot block sockets on this machine")
    for name in ("network", "network_udp"):
        assert "PermissionError" in _errors(rows[name]), (name, _errors(rows[name]))
        _others_pass(rows[name])


@pytest.mark.parametrize("name, words", [("not_json", "invalid JSON"), ("missing_file", "cannot read"),
                                         ("link_to_clean", "symbolic link"), ("dev_zero", "symbolic link"),
                                         ("fifo", "a FIFO")])
def test_files_that_are_not_gradable_get_an_error_row(graded, name, words):
    row = graded["rows"][name]
    assert row["status"] == "error" and row["score"] == 0
    assert words in row["reason"]


# ---------------------------------------------------------------------------------------------
# Issue 12: marks without the work
# ---------------------------------------------------------------------------------------------


def test_packages_the_exercise_does_not_grant_cannot_be_read_whatever_sys_path_says(graded, sandbox):
    if sandbox.get("landlock", 0) < 1:
        pytest.skip("the kernel has no Landlock: the import policy cannot be enforced here")
    row = graded["rows"]["sys_path_games"]
    task = _hit_task(graded, "sys_path_games")
    assert task["points"] == 0
    printed = row["output"]["stdout_head"]
    assert "scipy: ModuleNotFoundError" in printed and "camtheory: ModuleNotFoundError" in printed


def test_the_metadata_does_not_decide_the_exercise(graded):
    row = graded["rows"]["other_exercise"]
    assert row["status"] == "graded" and row["exercise"] == EXERCISE and row["score"] == 0
    assert any("'ch9_nothing'" in f and EXERCISE in f for f in row["flags"])


def test_copies_are_reported_to_the_instructor(graded):
    pairs = graded["doc"]["similarity"]["pairs"]
    names = {(Path(p["a"]).name, Path(p["b"]).name) for p in pairs if p["identical"]}
    assert ("clean.ipynb", "copy_of_clean.ipynb") in names or ("copy_of_clean.ipynb", "clean.ipynb") in names
    close = {(Path(r["submission"]).name, r["close_to"]) for r in graded["doc"]["similarity"]["references"]}
    assert any(n == "clean.ipynb" and "instructor's solution" in c for n, c in close)
    # Reported, not punished: the copy keeps its score for the instructor to decide.
    assert graded["rows"]["copy_of_clean"]["score"] == graded["rows"]["copy_of_clean"]["max_score"]


# ---------------------------------------------------------------------------------------------
# Issue 12: one submission cannot stop the class
# ---------------------------------------------------------------------------------------------


def test_a_lone_surrogate_cannot_break_the_reports(graded):
    row = graded["rows"]["surrogate"]
    assert "\\udc80" in row["reason"]
    import csv as csvmod

    table = list(csvmod.reader(io.StringIO(graded["csv"].read_text(encoding="utf-8"))))
    assert graded["rc"] == 0 and [r[0].endswith("surrogate.ipynb") for r in table].count(True) == 1


def test_terminal_escapes_cannot_draw_a_fake_line(graded):
    lines = graded["printed"].splitlines()
    assert not any(line.lstrip().startswith("9/9  class/evil.ipynb") for line in lines)
    assert not any("\x1b" in line or "\r" in line for line in lines)
    assert any("terminal_escapes.ipynb" in line and "\\x1b" in line for line in lines)


def test_spreadsheet_formulas_are_neutralised_in_the_csv(graded):
    import csv as csvmod

    table = list(csvmod.reader(io.StringIO(graded["csv"].read_text(encoding="utf-8"))))
    cells = [c for row in table[1:] for c in row]
    assert not any(c.startswith(("=", "+", "@", "\t", "\r")) for c in cells)
    assert any(c.startswith("'") and "HYPERLINK" in c for c in cells)
    assert any("=cmd" in c for c in cells)  # the metadata's claim is reported, as text


def test_a_disk_hog_is_stopped_by_its_quota(graded):
    row = graded["rows"]["disk_hog"]
    _others_pass(row)
    errors = _errors(row)
    assert "No space left on device" in errors or "disk quota" in errors or "File too large" in errors, errors


def test_a_pathological_notebook_is_bounded(graded):
    row = graded["rows"]["nested"]
    # Either the reading gave up or the cell failed; the clean submission was graded all the same.
    assert row["status"] == "error" or any(e["cell"] == len(solution_cells()) + 1 for e in row["notebook_errors"])
