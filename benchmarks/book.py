"""Building the book: a clean build, then a rebuild after a one-line change to one chapter.

The repository is copied to a temporary folder first (by default the committed
tree, ``git archive HEAD``; or the working tree as it is), so the one-line
change never touches the shared working tree, and the book is built into a
private ``--path-output`` folder next to the copy, the way ``make book`` builds it (jupyter-book's build with
the pages read and executed in parallel, ``scripts/build_book.py``)::

    python COPY/scripts/build_book.py COPY --path-output OUT -W -n --keep-going

with ``PYVISTA_OFF_SCREEN=true`` and ``PYTHONPATH=COPY``, so that the chapters
import the copied camtheory (and its figures write their interactive pages
into the copy), not the editable install of the shared tree.

The rebuild reuses OUT: Sphinx rereads, and myst-nb re-executes, only the
changed chapter, which is the author's everyday wait.
"""

import io
import os
import shutil
import subprocess
import sys
import tarfile
import tempfile
import time
from pathlib import Path

from benchmarks import report

REPO = Path(__file__).resolve().parents[1]

#: The chapter that gets the one-line change.
DEFAULT_CHAPTER = "book/03_projection_matrix.md"

#: Appended to the chapter: one line of Markdown prose.
EDIT_LINE = "\nThis sentence was added by the benchmark suite to time an incremental rebuild.\n"

_IGNORE = shutil.ignore_patterns(
    ".git", ".venv", "_build", ".hypothesis", ".pytest_cache", "__pycache__", "*.egg-info", "artifacts",
    ".ipynb_checkpoints",
)


def copy_repo(dest, source="head", repo=REPO):
    """Copy the repository to `dest` (created): the committed tree ("head") or the working tree ("worktree")."""
    dest = Path(dest)
    if source == "head":
        tar = subprocess.run(["git", "-C", str(repo), "archive", "--format=tar", "HEAD"], capture_output=True, check=True)
        dest.mkdir(parents=True)
        with tarfile.open(fileobj=io.BytesIO(tar.stdout)) as tf:
            tf.extractall(dest, filter="data")
    elif source == "worktree":
        shutil.copytree(repo, dest, ignore=_IGNORE, symlinks=True)
    else:
        raise ValueError(f"source must be 'head' or 'worktree', got {source!r}")
    return dest


def build_env(src):
    """Environment for building the copy at `src`: off-screen rendering, the copied camtheory first."""
    env = dict(os.environ)
    env.update(
        {
            "PYVISTA_OFF_SCREEN": "true",
            "MPLBACKEND": "Agg",
            "VTK_DEFAULT_OPENGL_WINDOW": "vtkEGLRenderWindow",
            "PYTHONPATH": os.pathsep.join([str(src)] + [p for p in [os.environ.get("PYTHONPATH")] if p]),
        }
    )
    return env


def _check_copy_is_imported(src, env):
    """Raise RuntimeError unless `import camtheory` under `env` loads the copy at `src`."""
    out = subprocess.run(
        [sys.executable, "-c", "import camtheory; print(camtheory.__file__)"],
        capture_output=True, text=True, cwd=Path(src) / "book", env=env, check=True,
    )
    loaded = Path(out.stdout.strip()).resolve()
    if Path(src).resolve() not in loaded.parents:
        raise RuntimeError(f"the book build would import camtheory from {loaded}, not from the copy {src}")


def _build(src, out, env, log):
    cmd = [sys.executable, str(Path(src) / "scripts" / "build_book.py"), str(src), "--path-output", str(out),
           "-W", "-n", "--keep-going"]
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, cwd=src, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    dt = time.perf_counter() - t0
    log.write(f"$ {' '.join(cmd)}\n{proc.stdout}\n[exit {proc.returncode} after {dt:.1f} s]\n\n")
    return dt, proc.returncode


def run(source="head", chapter=DEFAULT_CHAPTER, keep=False):
    """Clean build and one-line-change rebuild; return (rows, raw).

    Parameters
    ----------
    source : {"head", "worktree"}
        What is copied, see :func:`copy_repo`.
    chapter : str
        Path of the chapter to change, relative to the repository root.
    keep : bool
        Keep the temporary copy and output (their folder is in raw["tmp"]).

    Returns
    -------
    rows : list of benchmarks.report.Row
    raw : dict
        ``clean_s``, ``clean_rc``, ``rebuild_s``, ``rebuild_rc``, ``log``
        (path of the build log, kept outside the temporary folder), ``tmp``.
    """
    tmp = Path(tempfile.mkdtemp(prefix="camtheory-bench-book-"))
    src, out = tmp / "src", tmp / "out"
    log_path = Path(tempfile.gettempdir()) / f"{tmp.name}.log"
    try:
        copy_repo(src, source)
        target = src / chapter
        if not target.is_file():
            raise ValueError(f"chapter must be a file of the book, got {chapter!r} (not found in the copy)")
        env = build_env(src)
        _check_copy_is_imported(src, env)
        with open(log_path, "w", encoding="utf-8") as log:
            clean_s, clean_rc = _build(src, out, env, log)
            with open(target, "a", encoding="utf-8") as fh:
                fh.write(EDIT_LINE)
            rebuild_s, rebuild_rc = _build(src, out, env, log)
    finally:
        if not keep:
            shutil.rmtree(tmp, ignore_errors=True)
    raw = {"clean_s": clean_s, "clean_rc": clean_rc, "rebuild_s": rebuild_s, "rebuild_rc": rebuild_rc,
           "log": str(log_path), "tmp": str(tmp), "source": source, "chapter": chapter}

    def note(rc):
        return "build ok (-W -n)" if rc == 0 else f"build failed (exit {rc}), log {log_path}"

    section = f"book ({'committed tree' if source == 'head' else 'working tree'})"
    rows = [
        report.Row(section, "clean build", clean_s, note=note(clean_rc)),
        report.Row(section, f"rebuild after a one-line change to {Path(chapter).name}", rebuild_s,
                   "clean build", clean_s, note=note(rebuild_rc)),
    ]
    return rows, raw
