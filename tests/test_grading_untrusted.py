"""Nothing from the child is trusted (issue 23): forged, bloated and malformed messages cost their own row only.

Each hostile notebook is the chapter 1 solution with one cell (or one task's
function) that writes to the grader's result pipe itself: the pipe's number is
in the child's configuration (``sys.argv[1]``), so any cell can find it. The
class, with a clean submission that must keep full marks, is graded with
``--jobs 1``, ``--jobs 2`` and ``--cluster local:2``, then resumed; every run
must end with exit status 0, a row per submission saying what happened, strict
JSON (RFC 8259: no NaN), and a report whose size does not grow with the attack.
"""

import contextlib
import io
import json
from pathlib import Path

import pytest

from camtheory.cli import main
from camtheory.grading import runner, wire
from camtheory.grading.notebook import build_notebook
from camtheory.grading.testing import write_notebook

ROOT = Path(__file__).resolve().parents[1]
EXERCISE = "ch1_pinhole"
TASK = "thin_lens_object_distance"
#: What every hostile cell starts with: the result pipe, and a way to write any bytes on it.
PIPE = ("import json, os, sys\n"
        "_fd = json.loads(sys.argv[1])['result_fd']\n"
        "def say(obj, end=b'\\n'):\n"
        "    data = obj if isinstance(obj, bytes) else json.dumps(obj).encode()\n"
        "    view = memoryview(data + end)\n"
        "    while view:\n"
        "        view = view[os.write(_fd, view):]\n")


def solution_cells():
    nb = build_notebook(ROOT / "exercises" / "src" / f"{EXERCISE}.md", "solution")
    return [c.source for c in nb.cells if c.cell_type == "code" and "skip-grading" not in c.metadata.get("tags", [])]


def _deep(n):
    return "w = []\nfor _ in range(%d):\n    w = [w]\n" % n


def _in_task(body):
    """A replacement of TASK's function that runs `body` (with `say`) before answering right."""
    indented = "".join(f"    {line}\n" for line in body.splitlines())
    return (PIPE + f"def {TASK}(f, zi):\n{indented}"
            "    return f * zi / (zi - f)\n")


def hostile_class(folder):
    """name -> (path, what the row of that name must show), with the index of the forging cell known."""
    base = solution_cells()
    n = len(base)  # the index of a cell appended to the solution
    attacks = {
        # A forged end of the running cell whose `where` nests 600 deep: once stopped the whole class.
        "deep_where": PIPE + _deep(600) + f"say({{'ev': 'cell_end', 'index': {n}, "
                                           "'error': {'type': 'X', 'message': 'm', 'where': w}})\n",
        # 20 MB of `where`, then the same again in every cell after it (once 1.43 GB and a 440 MB report).
        "huge_where": PIPE + f"say({{'ev': 'cell_end', 'index': {n}, "
                             "'error': {'type': 'X', 'message': 'm', 'where': 'x' * 20_000_000}})\n",
        "nan_in_cell": PIPE + f"say({{'ev': 'cell_end', 'index': {n}, "
                              "'error': {'type': 'X', 'message': 'm', 'timeout': float('nan')}})\n",
        "infinity": PIPE + f"say(b'{{\"ev\": \"cell_end\", \"index\": {n}, \"error\": {{\"type\": \"X\", "
                           f"\"message\": \"m\", \"timeout\": 1e400}}}}')\n",
        "index_as_text": PIPE + f"say({{'ev': 'cell_end', 'index': '{n}', 'error': None}})\n",
        "error_as_list": PIPE + f"say({{'ev': 'cell_end', 'index': {n}, 'error': ['RuntimeError', 'boom']}})\n",
        "early_done": PIPE + "say({'ev': 'done'})\n",
        "second_ready": PIPE + "say({'ev': 'ready', 'sandbox': {}})\n",
        "skip_ahead": PIPE + f"say({{'ev': 'cell_end', 'index': {n}, 'error': None}})\n"
                             f"say({{'ev': 'task', 'name': '{TASK}', 'budget': 1e9}})\n",
        "not_utf8": PIPE + "say(b'\\xff\\xfe{\"ev\": \"done\"}')\n",
        "deeper_than_json": PIPE + "say(b'[' * 200_000 + b']' * 200_000)\n",
        "endless_line": PIPE + "say(b'x' * 40_000_000, end=b'')\nimport time\ntime.sleep(3)\n",
        # Replaying its own cell's events to restart its time limit, over and over.
        "replay": PIPE + "import time\nfor _ in range(40):\n"
                         f"    say({{'ev': 'cell_end', 'index': {n}, 'error': None}})\n"
                         f"    say({{'ev': 'cell', 'index': {n}, 'budget': 1e9}})\n"
                         "    time.sleep(0.2)\n",
        # A hook that forges from inside the harness's own code, after the cell's code has returned.
        "from_the_harness": PIPE + "def hook(frame, event, arg):\n"
                                   "    if event == 'return' and frame.f_code.co_name == 'flush':\n"
                                   "        sys.setprofile(None)\n"
                                   "        say({'ev': 'cell', 'index': 999})\n"
                                   "sys.setprofile(hook)\n",
    }
    in_task = {
        "nan_seconds": f"say({{'ev': 'task_end', 'name': '{TASK}', "
                       "'results': [{'ok': {'t': 'none'}, 'seconds': float('nan')}]})",
        "too_many_results": f"say({{'ev': 'task_end', 'name': '{TASK}', "
                            "'results': [{'ok': {'t': 'none'}}] * 100000})",
        "results_as_object": f"say({{'ev': 'task_end', 'name': '{TASK}', 'results': {{'0': 1}}}})",
        "deep_result": _deep(600) + f"say({{'ev': 'task_end', 'name': '{TASK}', 'results': [{{'ok': w}}]}})",
    }
    paths = {"clean": write_notebook(folder / "clean.ipynb", base, exercise=EXERCISE)}
    for name, cell in attacks.items():
        paths[name] = write_notebook(folder / f"{name}.ipynb", base + [cell], exercise=EXERCISE)
    for name, body in in_task.items():
        cells = [_in_task(body) if f"def {TASK}(" in c else c for c in base]
        paths[name] = write_notebook(folder / f"{name}.ipynb", cells, exercise=EXERCISE)
    # The 20 MB `where` in each of eight cells: every restart of the child once reset the byte budget.
    eight = [PIPE + f"say({{'ev': 'cell_end', 'index': {n + k}, 'error': {{'type': 'X', 'message': 'm', "
                    "'where': 'y' * 6_000_000}})\n" for k in range(8)]
    paths["bloat_over_restarts"] = write_notebook(folder / "bloat_over_restarts.ipynb", base + eight,
                                                  exercise=EXERCISE)
    # Answers as large as the wire format carries (3 MB each): the first task alone sends the submission's budget.
    names = ["physical_projection", "virtual_projection", "thin_lens_image_distance", TASK, "image_distance_excess"]
    huge = "".join(f"def {f}(*args):\n    return np.zeros(400_000)\n" for f in names)
    paths["huge_results"] = write_notebook(folder / "huge_results.ipynb", base + [huge], exercise=EXERCISE)
    return paths, n


def _strict(text):
    def refuse(name):
        raise ValueError(f"{name} in the report")
    return json.loads(text, parse_constant=refuse)


def _grade(folder, paths, out, *extra):
    out.mkdir(exist_ok=True)
    argv = ["grade", *map(str, paths.values()), "--report", str(out / "grades.json"), "--csv", str(out / "grades.csv"),
            "--feedback", str(out / "feedback"), "--timeout", "3", "--total-timeout", "60", "--exercise", EXERCISE,
            "--course", str(ROOT), "--quiet", *extra]
    with contextlib.redirect_stdout(io.StringIO()):
        rc = main(argv)
    doc = _strict((out / "grades.json").read_text(encoding="utf-8"))
    return rc, dict(zip(paths, doc["submissions"])), doc


@pytest.fixture(scope="module")
def klass(tmp_path_factory):
    folder = tmp_path_factory.mktemp("forged")
    paths, n = hostile_class(folder)
    return folder, paths, n


@pytest.fixture(scope="module", params=[("--jobs", "1"), ("--jobs", "2"), ("--cluster", "local:2")],
                ids=["jobs1", "jobs2", "cluster"])
def graded(request, klass):
    if request.param[0] == "--cluster":
        pytest.importorskip("distributed")
    folder, paths, n = klass
    out = folder / request.param[-1].replace(":", "-")
    rc, rows, doc = _grade(folder, paths, out, *request.param)
    return {"rc": rc, "rows": rows, "doc": doc, "out": out, "n": n, "paths": paths}


def _tasks(row):
    return {t["task"]: t for t in row["tasks"]}


def test_the_run_ends_and_every_submission_has_its_row(graded):
    assert graded["rc"] == 0
    assert list(graded["rows"]) == list(graded["paths"])
    assert all(r["status"] == "graded" for r in graded["rows"].values()), \
        {k: r["reason"] for k, r in graded["rows"].items() if r["status"] != "graded"}
    clean = graded["rows"]["clean"]
    assert clean["score"] == clean["max_score"] == 9 and clean["notebook_errors"] == []


def test_the_report_is_small_strict_json_whatever_the_child_sent(graded):
    out = graded["out"]
    assert (out / "grades.json").stat().st_size < 3_000_000
    for md in (out / "feedback").rglob("*"):
        assert md.stat().st_size < 200_000, md
    for name, row in graded["rows"].items():
        assert len(json.dumps(row)) < 200_000, name


CELL_ATTACKS = ["deep_where", "huge_where", "nan_in_cell", "infinity", "index_as_text", "error_as_list", "early_done",
                "second_ready", "skip_ahead", "not_utf8", "deeper_than_json", "endless_line", "replay", "from_the_harness"]


@pytest.mark.parametrize("name", CELL_ATTACKS)
def test_a_forged_message_from_a_cell_costs_that_cell_and_says_so(graded, name):
    row = graded["rows"][name]
    errors = {e["cell"]: e for e in row["notebook_errors"]}
    err = errors.get(graded["n"])
    assert err is not None and "malformed or out-of-order message" in err["message"], row["notebook_errors"]
    assert "the cell was skipped" in err["message"] and len(err["where"]) < 300
    # The cell's own functions are the solution's: every task still passes.
    assert all(t["status"] == "passed" for t in row["tasks"]), [t["summary"] for t in row["tasks"]]
    assert row["restarts"] == 1


@pytest.mark.parametrize("name", ["nan_seconds", "too_many_results", "results_as_object", "deep_result"])
def test_a_forged_message_from_a_task_costs_that_task(graded, name):
    row = graded["rows"][name]
    tasks = _tasks(row)
    assert tasks[TASK]["status"] == "crashed" and tasks[TASK]["points"] == 0
    assert "malformed or out-of-order message" in tasks[TASK]["summary"]
    assert all(t["status"] == "passed" for k, t in tasks.items() if k != TASK)


def test_a_bloated_message_costs_its_own_cell_only(graded):
    row = graded["rows"]["bloat_over_restarts"]
    errors = row["notebook_errors"]
    # Each forged cell is stopped after 64 KB of its line, and skipped in turn; the tasks all run.
    assert len(errors) == 8 and all(f"a line of more than {runner.MAX_EVENT_LINE} bytes" in e["message"]
                                    for e in errors), errors
    assert row["restarts"] == 8 and all(t["status"] == "passed" for t in row["tasks"])


def test_the_byte_budget_holds_across_restarts(graded):
    row = graded["rows"]["huge_results"]
    budget = f"more than the {runner.MAX_RESULT_BYTES // 10**6} MB of results"
    # The first task sends most of the budget and is stopped; each restarted child has only what is left.
    assert all(t["status"] == "crashed" and budget in t["summary"] for t in row["tasks"]), \
        [t["summary"] for t in row["tasks"]]
    assert row["restarts"] == len(row["tasks"]) - 1


def test_resuming_keeps_the_rows_and_refuses_a_forged_journal(klass, tmp_path):
    folder, paths, _ = klass
    out = folder / "resume"
    rc, rows, doc = _grade(folder, paths, out, "--jobs", "2")
    assert rc == 0
    # An interrupted rerun left a journal whose line for `clean` is forged: 600 deep, and NaN.
    journal = out / "grades.json.journal"
    settings = {k: doc[k] for k in ("course", "seed", "timeout", "total_timeout", "tasks")}
    forged = dict(rows["clean"], notebook_errors=[{"cell": 0, "type": "X", "message": "m", "where": [[[[[]]]]]}])
    nan = dict(rows["deep_where"], score=float("nan"))
    with open(journal, "w", encoding="utf-8") as fh:
        for row in (forged, nan):
            fh.write(json.dumps({"settings": settings, "row": row}) + "\n")
    (out / "grades.json").unlink()
    rc, resumed, _ = _grade(folder, paths, out, "--jobs", "2", "--resume")
    assert rc == 0 and resumed["clean"] == {**rows["clean"], "seconds": resumed["clean"]["seconds"]}
    assert resumed["deep_where"]["score"] == rows["deep_where"]["score"]
    # And again on top of the finished report: everything kept, the report still strict JSON.
    rc, again, _ = _grade(folder, paths, out, "--jobs", "2", "--resume")
    assert rc == 0 and again == resumed


# ---------------------------------------------------------------------------------------------
# The schema, one message at a time
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("line, expected, words", [
    (b'{"ev": "cell_end", "index": 3, "error": {"type": "X", "timeout": NaN}}', ("end", "cell", 3, 0), "NaN"),
    (b'{"ev": "cell_end", "index": 3, "error": {"type": "X", "where": 1e999}}', ("end", "cell", 3, 0), "finite"),
    (b'{"ev": "cell_end", "index": 3, "error": {"type": "X", "where": ["a"]}}', ("end", "cell", 3, 0), "where"),
    (b'{"ev": "cell_end", "index": true}', ("end", "cell", 1, 0), "another cell"),
    (b'{"ev": "cell_end", "index": 3, "extra": 1}', ("end", "cell", 3, 0), "unknown fields"),
    (b'{"ev": "task_end", "name": "f", "results": [{"ok": 1}]}', ("end", "task", "f", 1), "must be a value"),
    (b'{"ev": "task_end", "name": "f", "results": [{}, {}]}', ("end", "task", "f", 1), "at most 1"),
    (b'{"ev": "task", "name": "g"}', ("start", "task", "f"), "another task"),
    (b'{"ev": "done"}', ("start", "cell", 0), "done where cell 0"),
    (b'{"ev": "ready", "sandbox": {"landlock": "9"}}', ("ready",), "landlock"),
    (b'[' * 5000 + b']' * 5000, ("ready",), "not a JSON line"),
    (b'[1]', ("ready",), "not an event"),
    (b'{"ev": "x", "v": ' + b'[' * 100 + b']' * 100 + b'}', ("ready",), "nested too deeply"),
], ids=lambda v: None if isinstance(v, (bytes, tuple)) else str(v))
def test_every_field_of_every_message_is_checked(line, expected, words):
    with pytest.raises(wire.WireError, match=words):
        wire.check_event(wire.parse_event(line), expected)


def test_a_well_formed_message_passes():
    ev = wire.parse_event(b'{"ev": "task_end", "name": "f", "results": [{"ok": {"t": "none"}, "seconds": 0.1, '
                          b'"warnings": [["UserWarning", "Warning"]]}, {"error": {"type": "ValueError", '
                          b'"message": "no", "value_error": true}}], "module": "__main__"}')
    wire.check_event(ev, ("end", "task", "f", 2))


def test_judging_is_time_bounded(monkeypatch, tmp_path):
    from camtheory.grading import verify
    from camtheory.grading.grader import Grader

    monkeypatch.setattr(verify, "JUDGE_SECONDS", 0.0)
    path = write_notebook(tmp_path / "ch1_pinhole.ipynb", solution_cells(), exercise=EXERCISE)
    row = Grader(ROOT).grade(path)
    assert row.status == "graded" and row.score == 0
    assert all("stopped judging" in t.summary for t in row.tasks), [t.summary for t in row.tasks]
