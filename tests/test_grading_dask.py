"""Grading on Dask (issue 17): the same report as local processes, and no row lost when workers die.

A LocalCluster of two single-threaded worker processes grades 50 submissions
(solutions, untouched notebooks and planted mistakes of four exercises). The
report must equal the one of ``--jobs 2`` on the same machine (scores,
statuses, feedback; only times differ); killing a worker in the middle of the
run must still give all 50 rows; a submission whose worker is killed every time
it runs must get an error row of its own while every other row is graded.
"""

import contextlib
import os
import signal
import threading
import time
from pathlib import Path

import pytest

pytest.importorskip("distributed")

from camtheory.grading import executors  # noqa: E402
from camtheory.grading.course import Course  # noqa: E402
from camtheory.grading.grader import Grader  # noqa: E402
from camtheory.grading.report import stable_view  # noqa: E402
from camtheory.grading.testing import plant_notebook, variant_notebook  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
COURSE = Course.find(ROOT)
EXERCISES = ("ch1_pinhole", "ch2_frames", "ch4_approximations", "ch6_rotations")
N = 50


@pytest.fixture(scope="module")
def klass(tmp_path_factory):
    folder = tmp_path_factory.mktemp("dask-class")
    hidden = COURSE.exercises()
    paths = []
    for i in range(N):
        kind = i % 3
        name = EXERCISES[i % len(EXERCISES)] if kind < 2 else "ch4_approximations"
        path = folder / f"s{i:02d}_{name}.ipynb"
        # Submissions 3 and 10 take a few seconds, so that the tests can kill their worker while they run.
        slow = ["import time\ntime.sleep(4)"] if i in (3, 10) else []
        if kind == 0:
            variant_notebook(name, path, extra_cells=slow, exercises_dir=COURSE.exercises_dir)
        elif kind == 1:
            variant_notebook(name, path, variant="student", extra_cells=slow, exercises_dir=COURSE.exercises_dir)
        else:
            task = hidden[name].tasks[i % len(hidden[name].tasks)]
            m = task.misconceptions[i % len(task.misconceptions)]
            plant_notebook(name, path, task.function, m.plant_source(task.function),
                           exercises_dir=COURSE.exercises_dir)
        paths.append(path)
    return paths


@pytest.fixture(scope="module")
def grader():
    return Grader(COURSE)


def _doc(rows):
    return stable_view({"submissions": rows})


@pytest.fixture(scope="module")
def local_rows(grader, klass):
    return grader.grade_many(klass, jobs=2)


def test_a_local_cluster_gives_the_report_of_local_processes(grader, klass, local_rows):
    rows = grader.grade_many(klass, executor=lambda g, items: executors.dask(g, items, cluster="local:2"))
    assert len(rows) == N and all(r["status"] == "graded" for r in rows)
    assert _doc(rows) == _doc(local_rows)


def _kill_when(client, predicate, times, stop):
    """Kill the worker process (SIGKILL) that runs a task matching `predicate`, up to `times` times.

    A task runs once it has told the scheduler it started; a task merely handed to a worker waits there.
    """
    killed = []

    def running(key):
        return predicate(key) and client.get_metadata(key, default=None) == executors.STARTED

    def loop():
        while len(killed) < times and not stop.is_set():
            try:
                processing = client.processing()
                pids = client.run(os.getpid)
                targets = [worker for worker, keys in processing.items() if any(running(k) for k in keys)]
            except Exception:
                time.sleep(0.2)
                continue
            for worker in targets:
                if worker in pids:
                    try:
                        os.kill(pids[worker], signal.SIGKILL)
                        killed.append(worker)
                    except ProcessLookupError:
                        pass
                    time.sleep(0.5)
                    break
            time.sleep(0.1)

    thread = threading.Thread(target=loop, daemon=True)
    thread.start()
    return thread, killed


def _grade_while_killing(grader, paths, submission, times, cluster):
    """Grade `paths` on `cluster`, killing the worker that runs submission number `submission`, `times` times.

    Returns the rows and the workers killed.
    """
    stop, state = threading.Event(), {}

    def on_client(client):
        prefix = f"grade-{submission}-"
        state["thread"], state["killed"] = _kill_when(client, lambda k: str(k).startswith(prefix), times, stop)

    try:
        rows = grader.grade_many(paths, executor=lambda g, items: executors.dask(g, items, cluster=cluster,
                                                                                on_client=on_client))
    finally:
        stop.set()
    return rows, state["killed"]


def test_killing_a_worker_mid_run_loses_no_row(grader, klass, local_rows):
    # Kill whichever worker runs submission 10, once.
    rows, killed = _grade_while_killing(grader, klass, 10, 1, "local:2")
    assert len(killed) == 1
    assert len(rows) == N and all(r["status"] == "graded" for r in rows)
    assert _doc(rows) == _doc(local_rows)


def test_a_submission_that_keeps_ending_workers_gets_its_own_error_row(grader, klass):
    rows, killed = _grade_while_killing(grader, klass[:6], 3, executors.MAX_ATTEMPTS, "local:2")
    assert len(killed) == executors.MAX_ATTEMPTS
    assert rows[3]["status"] == "error" and "ended the worker 3 times" in rows[3]["reason"]
    assert all(r["status"] == "graded" for i, r in enumerate(rows) if i != 3), [
        (i, r["status"], r.get("reason")) for i, r in enumerate(rows) if i != 3 and r["status"] != "graded"]


@pytest.mark.parametrize("resends", [executors.MAX_RESENDS, 0])
def test_a_submission_waiting_on_a_dying_worker_is_not_charged_for_it(grader, klass, monkeypatch, resends):
    # One worker, two submissions: the scheduler hands both to it, so the second waits there while the first
    # (slow) runs and is killed. Only the first started: with one attempt allowed, it alone gets an error row;
    # the second is sent again for free and graded (unless no free resend is allowed).
    monkeypatch.setattr(executors, "MAX_ATTEMPTS", 1)
    monkeypatch.setattr(executors, "MAX_RESENDS", resends)
    rows, killed = _grade_while_killing(grader, [klass[3], klass[4]], 0, 1, "local:1")
    assert len(killed) == 1
    assert rows[0]["status"] == "error" and "ended the worker once" in rows[0]["reason"], rows[0].get("reason")
    if resends:
        assert rows[1]["status"] == "graded", rows[1].get("reason")
    else:
        assert rows[1]["status"] == "error" and "lost once before it started" in rows[1]["reason"], rows[1]


def test_a_task_says_it_started_before_the_submission_runs(grader, klass, monkeypatch):
    calls = []

    class Client:
        def set_metadata(self, key, value):
            calls.append((key, value))

    import distributed

    monkeypatch.setattr(distributed, "get_client", lambda: Client())
    monkeypatch.setattr(grader, "grade", lambda path, *a, **k: calls.append(("graded", path.name)) or {})
    executors.grade_bytes(grader, b"{}", "s.ipynb", "ch1_pinhole", None, None, "grade-7-1")
    assert calls == [("grade-7-1", executors.STARTED), ("graded", "s.ipynb")]


def test_the_workers_of_a_local_cluster_run_without_the_profiler(grader):
    seen = {}

    def on_client(client):
        import dask

        seen.update(client.run(lambda: {k: dask.config.get(k) for k in executors.LOCAL_CLUSTER_CONFIG}))

    assert list(executors.dask(grader, [], cluster="local:1", on_client=on_client)) == []
    assert len(seen) == 1 and list(seen.values()) == [executors.LOCAL_CLUSTER_CONFIG]
    assert executors.LOCAL_CLUSTER_CONFIG["distributed.worker.profile.enabled"] is False


def test_without_a_cluster_dask_is_not_imported():
    import subprocess
    import sys

    code = ("import sys\nfrom camtheory.grading.grader import Grader\n"
            f"g = Grader({str(ROOT)!r})\n"
            "print(any(m.split('.')[0] in ('dask', 'distributed') for m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "False"


def test_a_bad_cluster_is_refused_before_grading(tmp_path, capsys):
    from camtheory.cli import main

    assert main(["grade", str(tmp_path / "x.ipynb"), "--report", str(tmp_path / "r.json"), "--cluster", "remote:2",
                 "--course", str(ROOT)]) == 2
    assert "local:N" in capsys.readouterr().err


def test_losing_every_worker_at_once_loses_no_row(grader, klass):
    # Both workers die together while submission 10 runs: the scattered grader dies with them (a restarted
    # worker starts empty), so it must be sent again, and no submission may pay an attempt for it.
    few = klass[8:14]
    stop, killed = threading.Event(), []

    def on_client(client):
        def loop():
            while not killed and not stop.is_set():
                try:
                    processing, pids = client.processing(), client.run(os.getpid)
                except Exception:
                    time.sleep(0.2)
                    continue
                if any(str(k).startswith("grade-2-") for keys in processing.values() for k in keys):
                    for pid in pids.values():
                        with contextlib.suppress(ProcessLookupError):
                            os.kill(pid, signal.SIGKILL)
                    killed.extend(pids)
                time.sleep(0.1)
        threading.Thread(target=loop, daemon=True).start()

    rows = grader.grade_many(few, executor=lambda g, items: executors.dask(g, items, cluster="local:2",
                                                                          on_client=on_client))
    stop.set()
    assert len(killed) == 2
    assert [r["status"] for r in rows] == ["graded"] * len(few), [r.get("reason") for r in rows]
    assert _doc(rows) == _doc(grader.grade_many(few, jobs=2))
