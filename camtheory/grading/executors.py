"""Where submissions are graded: local threads (``--jobs``) or a Dask cluster (``--scheduler``, ``--cluster``).

The unit of work is the same everywhere: one submission, graded by
:meth:`Grader.grade` (intake child, sandboxed child, judging), one report
row back. An executor only decides where that runs and yields ``(index,
row)`` as submissions finish, so the report, the journal and ``--resume``
work the same on one machine and on a cluster.

On Dask the grader (the hidden tests, with the answers of every case that
all submissions share already computed) travels to the workers once,
scattered to all of them; each task then carries only one submission's
bytes and its instructor-decided exercise, and the worker draws that
submission's random cases and computes their answers. Workers need
camtheory, numpy and sympy installed, not the course folder.

Faults are charged to the submission that caused them, and to no other. A
task tells the scheduler that it has started (:func:`grade_bytes` sets the
task's metadata) before any of its submission runs. When a worker dies,
every submission that had started there uses one of its ``MAX_ATTEMPTS``
attempts and is sent again; one that ends workers ``MAX_ATTEMPTS`` times
gets an error row of its own. A submission that was only waiting on the
dead worker (the scheduler hands a worker more than it runs at once) is
sent again without using an attempt, at most ``MAX_RESENDS`` times. When
every worker that held the grader has died (a restarted worker starts
empty), the grader is scattered again. Dask is imported only here, and only
when a cluster is asked for.
"""

import collections
import math
import queue
import sys
import tempfile
import threading
from pathlib import Path

from camtheory.grading.intake import IntakeError, open_regular

#: Deaths of a worker while it graded the submission, before its row says it keeps ending workers.
MAX_ATTEMPTS = 3
#: Times a submission is sent again because it was lost before it started (its worker died, its grader copy
#: was lost), before its row says it could not be graded.
MAX_RESENDS = 20
#: Times the grader is scattered again when every worker holding it has died.
MAX_RESCATTERS = 20
#: What a task sets as its metadata on the scheduler when it starts.
STARTED = "started"
#: Dask settings of every run. Our own retries count each submission's attempts (the scheduler's
#: allowed-failures 0: it gives up on a task at the first death and tells us), and a worker is handed about one
#: submission per thread at a time (worker-saturation), so few wait behind the one that runs.
RUN_CONFIG = {
    "distributed.scheduler.allowed-failures": 0,
    "distributed.scheduler.worker-saturation": 1.0,
    "logging.distributed": "error",
}
#: Settings of the workers that ``--cluster local:N`` starts, which share the machine with the sandboxes they
#: run: no statistical profiler (it samples every thread of a worker every 10 ms; nobody reads it here), and the
#: system and memory monitors and the event loops' health check (every 20 ms) run less often. On a cluster of
#: your own, the same keys go in the workers' Dask configuration (exercises/README.md).
LOCAL_CLUSTER_CONFIG = {
    "distributed.worker.profile.enabled": False,
    "distributed.admin.system-monitor.interval": "2s",
    "distributed.admin.system-monitor.disk": False,
    "distributed.worker.memory.monitor-interval": "1s",
    "distributed.admin.tick.interval": "200ms",
}


def local(grader, items, jobs=1):
    """Grade ``items`` (dicts with path, exercise, student) in `jobs` threads; yield (index, row) as they finish.

    With more than one job, each job takes next the submission expected to take longest (see
    :class:`LongestFirst`): a long one left for the end would keep the other jobs idle. One job grades
    the items in their order. The rows are the same whatever the order.
    """
    jobs = int(jobs)
    if jobs < 1:
        raise ValueError(f"jobs must be a positive integer, got {jobs}")
    if jobs == 1 or len(items) <= 1:
        for i, item in enumerate(items):
            yield i, _grade(grader, item)
        return
    order = LongestFirst([item["exercise"] for item in items])
    finished = queue.Queue()

    def work():
        while (i := order.take()) is not None:
            try:
                row = _grade(grader, items[i])
            except BaseException as exc:  # handed to the caller, as a future's result would be
                finished.put((i, None, exc))
                return
            order.done(i, getattr(row, "seconds", 0.0))
            finished.put((i, row, None))

    threads = [threading.Thread(target=work, name=f"camtheory-grade-{k}", daemon=True)
               for k in range(min(jobs, len(items)))]
    for t in threads:
        t.start()
    try:
        for _ in items:
            i, row, exc = finished.get()
            if exc is not None:
                raise exc
            yield i, row
    finally:
        order.close()  # a caller that stops early: the jobs finish the submission they have, and take no other
        for t in threads:
            t.join()


class LongestFirst:
    """The order a class is graded in by several jobs: the exercise whose submissions take longest first.

    Each exercise's cost is the mean time of its submissions graded so far; an
    exercise none of whose submissions has finished counts as the costliest, so
    that each is measured early. Between exercises of equal cost, and within an
    exercise, the items keep their order. A take costs one look at each exercise.

    Parameters
    ----------
    exercises : list
        The exercise of each item (None where none was decided).
    """

    def __init__(self, exercises):
        self._exercises = list(exercises)
        self._pending = {}
        for i, ex in enumerate(self._exercises):
            self._pending.setdefault(ex, collections.deque()).append(i)
        self._seconds = {}  # exercise -> [seconds, submissions] of those finished
        self._lock = threading.Lock()
        self._closed = False

    def _cost(self, ex):
        seconds, n = self._seconds.get(ex, (0.0, 0))
        return seconds / n if n else math.inf

    def take(self):
        """The index of the item to grade next, or None when none is left (or the order was closed)."""
        with self._lock:
            waiting = [ex for ex, q in self._pending.items() if q]
            if self._closed or not waiting:
                return None
            ex = max(waiting, key=lambda e: (self._cost(e), -self._pending[e][0]))
            return self._pending[ex].popleft()

    def done(self, i, seconds):
        """Item `i` was graded in `seconds`."""
        with self._lock:
            total = self._seconds.setdefault(self._exercises[i], [0.0, 0])
            total[0] += float(seconds)
            total[1] += 1

    def close(self):
        with self._lock:
            self._closed = True


def _grade(grader, item):
    return grader.grade(item["path"], item["exercise"], student=item.get("student"),
                        decided_by=item.get("decided_by"))


def grade_bytes(grader, data, name, exercise, student, decided_by, key=None):
    """On a worker: grade one submission sent as bytes, as if it were the file `name`.

    With `key` (the task's key), the task first tells the scheduler that it has started, and waits for the
    answer, so that a worker's death during the grading is charged to this submission (and only then).
    """
    if key is not None:
        from distributed import get_client

        get_client().set_metadata(key, STARTED)  # cleaned up by the scheduler when the task is forgotten
    grader.start_fork_servers()  # this worker's zygotes, one per import grant: started by its first submission
    with tempfile.TemporaryDirectory(prefix="camtheory-worker-") as tmp:
        path = Path(tmp) / Path(name).name
        path.write_bytes(data)
        return grader.grade(path, exercise, student=student, submission_name=name, decided_by=decided_by)


def _read(path):
    """The bytes of a regular file (checked as intake checks it), or the IntakeError."""
    fd, _ = open_regular(path)
    with open(fd, "rb", closefd=True) as fh:
        return fh.read()


def _register_hidden_tests(grader):
    # The hidden-test modules are loaded from files, not importable on a worker: send them by value.
    import cloudpickle

    from camtheory.grading.spec import HIDDEN_PACKAGE

    # Every module of the hidden tests' package: the tasks and the course's helpers they import.
    for name, module in list(sys.modules.items()):
        if name.startswith(HIDDEN_PACKAGE + "."):
            cloudpickle.register_pickle_by_value(module)


def _times(n):
    return "once" if n == 1 else f"{n} times"


def _started(client, key):
    """Whether the task `key` told the scheduler it had started (False when the scheduler cannot say)."""
    try:
        return client.get_metadata(key, default=None) == STARTED
    except Exception:  # the scheduler itself is gone: the run ends with the client anyway
        return False


def parse_cluster(text):
    """Workers of ``--cluster local:N``."""
    kind, _, n = str(text).partition(":")
    if kind != "local" or not n.isdigit() or int(n) < 1:
        raise ValueError(f"cluster must be local:N with N >= 1 workers, got {text!r}")
    return int(n)


def dask(grader, items, scheduler=None, cluster=None, on_client=None):
    """Grade ``items`` on a Dask cluster; yield (index, row) as submissions finish.

    Parameters
    ----------
    grader : Grader
    items : list of dict
        ``{"path", "exercise", "student"}`` with the exercise decided by the instructor.
    scheduler : str, optional
        Address of a running scheduler (``tcp://host:8786``).
    cluster : str, optional
        ``local:N``: start a LocalCluster of N single-threaded worker processes for the run.
    on_client : callable, optional
        Called with the Client once connected (tests use it to kill a worker).
    """
    import dask
    from distributed import Client, LocalCluster
    from distributed.client import as_completed as dask_completed

    if (scheduler is None) == (cluster is None):
        raise ValueError("give exactly one of scheduler (an address) and cluster (local:N)")
    for ex in grader.exercises.values():
        grader.plans(ex)  # the cases every submission shares, with their answers: computed here, once
    _register_hidden_tests(grader)
    own = None
    with dask.config.set({**RUN_CONFIG, **(LOCAL_CLUSTER_CONFIG if cluster is not None else {})}):
        if cluster is not None:
            own = LocalCluster(n_workers=parse_cluster(cluster), threads_per_worker=1, processes=True,
                               dashboard_address=None, silence_logs=40)
            client = Client(own)
        else:
            client = Client(scheduler)
        try:
            if on_client is not None:
                on_client(client)
            shared = client.scatter(grader, broadcast=True, hash=False)
            futures = {}
            attempts, resends = {}, {}  # per submission: deaths charged to it; times sent again free

            def submit(i):
                item = items[i]
                key = f"grade-{i}-{1 + attempts.get(i, 0) + resends.get(i, 0)}"  # its n-th task
                future = client.submit(grade_bytes, shared, item["data"], item["name"], item["exercise"],
                                       item.get("student"), item.get("decided_by"), key, pure=False, key=key)
                futures[future] = i
                return future

            window = 4 * max(1, len(client.scheduler_info().get("workers", {})) or 1)
            order = iter(range(len(items)))
            queue = dask_completed()

            def feed(n):
                # Read and send at most `n` more submissions: memory stays bounded for any class size.
                rows = []
                while n > 0:
                    i = next(order, None)
                    if i is None:
                        break
                    item = items[i]
                    try:
                        item["data"], item["name"] = _read(item["path"]), str(item["path"])
                    except IntakeError:
                        # Not a regular file: its row is written here, without a worker.
                        rows.append((i, _grade(grader, item)))
                        continue
                    queue.add(submit(i))
                    n -= 1
                return rows

            yield from feed(window)
            rescattered = 0
            for future in queue:
                i = futures.pop(future)
                try:
                    row = future.result()
                except Exception as exc:  # the worker died, or the task could not run there
                    if shared.status != "finished" and rescattered < MAX_RESCATTERS:
                        # Every worker that held the grader died (restarted workers start empty): send it again.
                        rescattered += 1
                        shared = client.scatter(grader, broadcast=True, hash=False)
                    if _started(client, future.key):
                        attempts[i] = attempts.get(i, 0) + 1
                    else:  # lost while it waited: not its fault
                        resends[i] = resends.get(i, 0) + 1
                    if attempts.get(i, 0) < MAX_ATTEMPTS and resends.get(i, 0) <= MAX_RESENDS:
                        queue.add(submit(i))
                        continue
                    if attempts.get(i, 0) >= MAX_ATTEMPTS:
                        reason = (f"grading this submission ended the worker {_times(attempts[i])} "
                                  f"({type(exc).__name__}); it was not graded")
                    else:
                        reason = (f"this submission was lost {_times(resends[i])} before it started "
                                  f"({type(exc).__name__}: its workers died or left); it was not graded")
                    row = grader.error_row(items[i]["path"], items[i]["exercise"], reason)
                items[i].pop("data", None)
                yield i, row
                yield from feed(1)
        finally:
            client.close()
            if own is not None:
                own.close()
