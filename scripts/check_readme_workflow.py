"""Follow the README's "For students" and "For instructors" sections literally, from a fresh clone.

Run by ``.ci/run`` after ``make book`` (the links are checked against the built book):

1. **Instructor.** Clones the committed HEAD into a temporary folder (the clone uses this repository's ``.venv``:
   the quick start's ``make`` builds that same environment, and installing it again takes minutes). Puts a class
   in ``submissions/<student>/`` and a Canvas roster export in ``roster.csv`` as the section says, adds the
   section's TOML block to ``course.toml``'s ``[grading]``, and runs every line of its ``bash`` block, in order,
   checking what each one writes: the release, the report, the Canvas gradebook, the feedback; ``--task`` after a
   late hand-in arrives; ``--resume``; ``--cluster local:2`` (the same report).
2. **Student.** In the release the first command wrote, runs the students' section's install line as it stands
   (a fresh virtual environment, ``pip install -r requirements.txt``: only what the release ships, and PyPI),
   then executes a solved and an unsolved notebook through a Jupyter kernel of that environment (nbclient, with
   the notebook's name given to the kernel as a Jupyter server gives it, ``JPY_SESSION_NAME``), offline (in a
   network namespace of its own, where the machine allows one), and checks the grades check() gives; a notebook
   downloaded alone into an empty folder; ``.venv/bin/camtheory check``; that the environment holds nothing of
   camtheory's models.
3. **JupyterLab.** Starts the release's ``jupyter lab`` (the section's second command, with a port and a token),
   opens a notebook with one mistake in headless Chromium, runs it, and checks check()'s table as JupyterLab shows
   it (every cell left-aligned, the failing case in unwrapped monospace); the screenshot is written to
   ``_build/lab-screenshots/check-in-jupyterlab.png``.
4. **Links.** Every link of every notebook: in ``make lab`` (a Jupyter server started as the Makefile starts it,
   asked for each target, which must exist in the built book with its section's id; and one link clicked in
   JupyterLab), in a release made for a book served here, and in the book's own downloads.

Usage: ``.venv/bin/python scripts/check_readme_workflow.py [--keep DIR]``; exit status 0 when every check holds.
"""

import argparse
import contextlib
import csv
import functools
import http.server
import io
import json
import os
import posixpath
import re
import shutil
import socket
import subprocess
import sys
import tempfile
import threading
import time
import urllib.parse
import urllib.request
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BUILT = ROOT / "_build" / "html"
SCREENSHOTS = ROOT / "_build" / "lab-screenshots"
CHROMIUM = "/usr/bin/chromium"
CHROMIUM_FLAGS = ("--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                  "--disable-background-networking", "--disable-component-update", "--disable-sync")

CANVAS_ROSTER = """Student,ID,SIS User ID,SIS Login ID,Section
    Points Possible,,,,
"Lovelace, Ada",101,S101,alice,Camera Models
"Babbage, Charles",102,S102,bob,Camera Models
"Hopper, Grace",103,S103,carol,Camera Models
"Turing, Alan",104,S104,dave,Camera Models
"Noether, Emmy",105,S105,erin,Camera Models
"""


class Failed(Exception):
    pass


def say(text):
    print(text, flush=True)


def run(cmd, cwd, env=None, check=True, timeout=1800, shell=False):
    shown = cmd if shell else " ".join(str(c).strip().splitlines()[0] + (" ..." if "\n" in str(c).strip() else "")
                                       for c in cmd)
    say(f"+ ({Path(cwd).name}) {shown}")
    proc = subprocess.run(cmd if shell else [str(c) for c in cmd], cwd=cwd, env=env, capture_output=True,
                          text=True, timeout=timeout, shell=shell, executable="/bin/bash" if shell else None)
    if check and proc.returncode:
        raise Failed(f"{shown} exited with status {proc.returncode}:\n{proc.stdout[-3000:]}\n{proc.stderr[-3000:]}")
    return proc


def expect(condition, what):
    if not condition:
        raise Failed(what)
    say(f"  ok: {what}")


def section(readme, title):
    """The text of the README's ``## title`` section."""
    m = re.search(rf"^## {re.escape(title)}\n(.*?)(?=^## )", readme, flags=re.M | re.S)
    if not m:
        raise Failed(f"README.md has no section '## {title}'")
    return m.group(1)


def blocks(text, lang):
    return [b.strip("\n") for b in re.findall(rf"^```{lang}\n(.*?)^```", text, flags=re.M | re.S)]


def commands(block):
    """The commands of a bash block: comments dropped, continuation lines joined."""
    out, current = [], ""
    for line in block.splitlines():
        line = re.sub(r"\s+#.*$", "", line) if not line.lstrip().startswith("#") else ""
        if not line.strip():
            continue
        current += line.rstrip("\\").strip() + " "
        if not line.rstrip().endswith("\\"):
            out.append(current.strip())
            current = ""
    return out


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def env_for(folder):
    """An environment whose Jupyter looks at nothing of this machine's own configuration."""
    env = {k: v for k, v in os.environ.items() if not k.startswith(("JUPYTER", "JPY_", "PYTHON", "CAMTHEORY"))}
    env.update(JUPYTER_CONFIG_DIR=str(folder / "jupyter-config"), JUPYTER_DATA_DIR=str(folder / "jupyter-data"),
               JUPYTER_RUNTIME_DIR=str(folder / "jupyter-runtime"), HOME=str(folder / "home"),
               PIP_DISABLE_PIP_VERSION_CHECK="1")
    (folder / "home").mkdir(exist_ok=True)
    return env


# ---------------------------------------------------------------------------------------------
# 1. The instructor's section
# ---------------------------------------------------------------------------------------------


SOLUTION = """
import sys
from pathlib import Path
from camtheory.grading.testing import plant_notebook, variant_notebook
kind, exercise, target, exercises = sys.argv[1:5]
Path(target).parent.mkdir(parents=True, exist_ok=True)
if kind == "solution":
    variant_notebook(exercise, Path(target), exercises_dir=Path(exercises))
else:  # one mistake: matrix_to_quaternion forgets that q and -q are the same rotation
    from camtheory.grading.course import Course
    task = Course.find(Path(exercises).parent).exercises()[exercise].task(kind)
    plant_notebook(exercise, Path(target), kind, task.misconceptions[0].plant_source(kind),
                   exercises_dir=Path(exercises))
"""


def make_notebook(python, kind, exercise, target, clone):
    run([python, "-c", SOLUTION, kind, exercise, target, clone / "exercises"], cwd=clone)


def add_grading_keys(course_toml, toml_block):
    text = course_toml.read_text(encoding="utf-8")
    if "\n[grading]\n" not in text:
        raise Failed("course.toml has no [grading] table to add the README's keys to")
    course_toml.write_text(text.replace("\n[grading]\n", f"\n[grading]\n{toml_block}\n", 1), encoding="utf-8")


def read_csv(path):
    return list(csv.reader(io.StringIO(Path(path).read_text(encoding="utf-8"))))


def instructor(work, readme):
    clone = work / "clone"
    run(["git", "clone", "--quiet", "--no-hardlinks", ROOT, clone], cwd=work)
    (clone / ".venv").symlink_to(ROOT / ".venv")
    python = clone / ".venv" / "bin" / "python"
    text = section(readme, "For instructors")
    (toml_block,), (bash,) = blocks(text, "toml"), blocks(text, "bash")
    lines = commands(bash)
    expect(len(lines) == 5 and lines[0].startswith(".venv/bin/camtheory exercises release"),
           f"the instructor's section has its five commands, the release first: {lines}")

    # The class, as the section asks for it: submissions/<student>/, the roster as Canvas exports it.
    subs = clone / "submissions"
    make_notebook(python, "solution", "ch6_rotations", subs / "alice" / "ch6_rotations.ipynb", clone)
    make_notebook(python, "solution", "ch1_pinhole", subs / "alice" / "Ch1 Pinhole (1).ipynb", clone)
    (subs / "bob").mkdir(parents=True)
    shutil.copy(clone / "exercises" / "ch6_rotations.ipynb", subs / "bob" / "ch6_rotations.ipynb")  # untouched
    make_notebook(python, "matrix_to_quaternion", "ch6_rotations", subs / "carol" / "ch6_rotations.ipynb", clone)
    (clone / "roster.csv").write_text(CANVAS_ROSTER, encoding="utf-8")
    add_grading_keys(clone / "course.toml", toml_block)
    status = run(["git", "status", "--porcelain", "--ignored"], cwd=clone).stdout
    expect("course.toml" in status and not re.search(r"^\?\? (submissions|roster)", status, flags=re.M),
           "the class (submissions/, roster.csv) is ignored by git; only course.toml changed")
    env = env_for(work)
    release = run(lines[0], cwd=clone, env=env, shell=True)
    rel = clone / "student-release"
    notebooks = sorted(p.name for p in (clone / "exercises").glob("ch*.ipynb"))
    expect(sorted(p.suffix for p in rel.iterdir()) == [".ipynb"] * len(notebooks) + [".md", ".txt", ".whl"]
           and sorted(p.name for p in rel.glob("*.ipynb")) == notebooks and len(notebooks) >= 9,
           f"the release is the {len(notebooks)} notebooks of exercises/, a README, requirements.txt and the "
           f"checker's wheel")
    expect("warning: the course names no book_url" in release.stderr,
           "the release warns that the course names no book address")

    run(lines[1], cwd=clone, env=env, shell=True)
    out = clone / "grading"
    report = json.loads((out / "grades.json").read_text())
    rows = {(r["student"], r["exercise"]): r for r in report["submissions"]}
    expect(rows[("alice", "ch6_rotations")]["score"] == rows[("alice", "ch6_rotations")]["max_score"] == 17
           and rows[("alice", "ch1_pinhole")]["score"] == 9 and rows[("bob", "ch6_rotations")]["score"] == 0
           and 0 < rows[("carol", "ch6_rotations")]["score"] < 17,
           "grade: alice 17/17 and 9/9 (an LMS download name), bob's untouched notebook 0, carol's mistake partial")
    book = read_csv(out / "gradebook.csv")
    expect(book[0] == ["Student", "ID", "SIS User ID", "SIS Login ID", "Section", "ch1_pinhole", "ch6_rotations"]
           and book[1] == ["Points Possible", "", "", "", "", "9", "17"],
           "the gradebook is Canvas's import layout, with its Points Possible line")
    people = {r[3]: r[5:] for r in book[2:]}
    expect(people["alice"] == ["9", "17"] and people["bob"] == ["", "0"] and people["dave"] == ["", ""],
           "the gradebook: alice's two scores, bob's 0, dave (nothing handed in) left empty")
    expect((out / "feedback" / "carol" / "ch6_rotations.md").is_file() and (out / "grades.csv").is_file(),
           "grade wrote the CSV and a feedback file per submission")

    # A late hand-in arrives; the instructor regrades one task with the README's line.
    make_notebook(python, "solution", "ch6_rotations", subs / "erin" / "ch6_rotations.ipynb", clone)
    run(lines[2], cwd=clone, env=env, shell=True)
    report = json.loads((out / "grades.json").read_text())
    rows = {(r["student"], r["exercise"]): r for r in report["submissions"]}
    erin, alice6 = rows[("erin", "ch6_rotations")], rows[("alice", "ch6_rotations")]
    expect((erin["score"], erin["max_score"]) == (17, 17) and not erin.get("regraded_tasks"),
           "--task: the late hand-in is graded in full (17 of 17), not given the task's 2 points alone")
    expect(alice6.get("regraded_tasks") == ["euler_to_matrix"] and alice6["max_score"] == 17
           and "regraded_tasks" not in rows[("alice", "ch1_pinhole")],
           "--task: ch6's rows regrade the task and keep 17 as their maximum; ch1 (no such task) is not run")
    people = {r[3]: r[5:] for r in read_csv(out / "gradebook.csv")[2:]}
    expect(people["erin"] == ["", "17"], "--task refreshed the gradebook the course names (erin's 17)")

    resumed = run(lines[3], cwd=clone, env=env, shell=True)
    expect("resuming: 5 submission(s) kept" in resumed.stdout, "--resume keeps every unchanged row")
    before = stable(json.loads((out / "grades.json").read_text()))
    run(lines[4], cwd=clone, env=env, shell=True, timeout=900)
    expect(stable(json.loads((out / "grades.json").read_text())) == before,
           "--cluster local:2 writes the report --jobs 2 wrote")
    return clone


def stable(doc):
    doc.pop("generated", None)
    for row in doc["submissions"]:
        for key in ("seconds", "regraded_tasks"):
            row.pop(key, None)
    return doc


# ---------------------------------------------------------------------------------------------
# 2. The students' section, in the release
# ---------------------------------------------------------------------------------------------


EXECUTE = """
import json, os, sys
import nbformat
from nbclient import NotebookClient
path, named = sys.argv[1], sys.argv[2] == "named"
nb = nbformat.read(path, as_version=4)
env = dict(os.environ)
if named:
    env["JPY_SESSION_NAME"] = os.path.abspath(path)  # what a Jupyter server tells each kernel it starts
client = NotebookClient(nb, timeout=600, kernel_name="python3", allow_errors=True,
                        resources={"metadata": {"path": os.path.dirname(os.path.abspath(path))}})
client.execute(env=env)
last = nb.cells[-1]
texts = [o.get("data", {}).get("text/plain", "") or o.get("text", "") for o in last.get("outputs", [])]
print(json.dumps({"check": "\\n".join(texts), "html": any("text/html" in o.get("data", {}) for o in last.outputs)}))
"""


#: Runs a command in a network namespace of its own: no network but its loopback (which the kernel's sockets use).
OFFLINE = ("unshare", "-rn", "sh", "-c", 'ip link set lo up && exec "$@"', "offline")


def offline_prefix():
    """A command prefix that runs without a network, or () where this machine cannot make a network namespace."""
    try:
        if subprocess.run([*OFFLINE, "true"], capture_output=True, timeout=30).returncode == 0:
            return OFFLINE
    except (OSError, subprocess.TimeoutExpired):
        pass
    return ()


def execute(python, notebook, named, env, offline=()):
    proc = run([*offline, python, "-c", EXECUTE, notebook, "named" if named else "alone"], cwd=Path(notebook).parent,
               env=env, timeout=900)
    return json.loads(proc.stdout.strip().splitlines()[-1])


def student(work, readme, clone):
    rel = work / "release"
    shutil.copytree(clone / "student-release", rel)
    text = section(readme, "For students")
    (bash,) = blocks(text, "bash")
    install, lab = commands(bash)
    expect(install.startswith("python3 -m venv .venv") and "pip install -r requirements.txt" in install
           and lab == ".venv/bin/jupyter lab", "the students' section: the install line, then jupyter lab")
    env = env_for(work)
    start = time.monotonic()
    run(install, cwd=rel, env=env, shell=True, timeout=1800)
    say(f"  (installed in {time.monotonic() - start:.0f} s)")
    python = rel / ".venv" / "bin" / "python"
    core = run([python, "-c", "import camtheory.pinhole"], cwd=work, env=env, check=False)
    expect(core.returncode != 0 and "No module named 'camtheory.pinhole'" in core.stderr,
           "the student's environment holds nothing of camtheory's models")

    clone_python = clone / ".venv" / "bin" / "python"
    make_notebook(clone_python, "solution", "ch4_approximations", rel / "my ch4.ipynb", clone)
    offline = offline_prefix()
    say("  offline: in a network namespace of its own" if offline else
        "  offline: not checked (no network namespace on this machine)")
    solved = execute(python, rel / "my ch4.ipynb", True, env, offline)
    untouched = execute(python, rel / "ch4_approximations.ipynb", True, env, offline)
    examples = re.search(r"(\d+) of (\d+) public checks", solved["check"])
    expect(examples and examples.group(1) == examples.group(2) and solved["html"],
           f"a solved notebook run through a Jupyter kernel: check() gives {examples and examples.group(0)}")
    expect(re.search(r": 0 of \d+ public checks", untouched["check"]) and "not written yet" in untouched["check"],
           "the untouched notebook: 0 public checks, each task one line 'not written yet'")
    lone = work / "downloads"
    lone.mkdir()
    shutil.copy(rel / "ch6_rotations.ipynb", lone / "ch6_rotations (1).ipynb")
    alone = execute(python, lone / "ch6_rotations (1).ipynb", False, env, offline)
    expect("(ch6_rotations): 0 of 22 public checks" in alone["check"],
           "a notebook downloaded alone is checked by the installed checker's own course")
    cli = run([rel / ".venv" / "bin" / "camtheory", "check", "ch1_pinhole.ipynb"], cwd=rel, env=env, check=False)
    expect(cli.returncode == 1 and "public checks" in cli.stdout and "hidden checks" in cli.stdout,
           "`.venv/bin/camtheory check ch1_pinhole.ipynb` gives the same feedback in the terminal")
    return rel, env


# ---------------------------------------------------------------------------------------------
# 3. check() in JupyterLab, in headless Chromium
# ---------------------------------------------------------------------------------------------


@contextlib.contextmanager
def jupyter_lab(jupyter, cwd, env, extra=()):
    port, token = free_port(), "readme-workflow"
    cmd = [str(jupyter), "lab", "--no-browser", f"--port={port}", "--ip=127.0.0.1",
           f"--IdentityProvider.token={token}", *extra] + (["--allow-root"] if os.getuid() == 0 else [])
    say(f"+ ({Path(cwd).name}) {' '.join(cmd)}")
    proc = subprocess.Popen(cmd, cwd=cwd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    base = f"http://127.0.0.1:{port}"
    try:
        deadline = time.monotonic() + 120
        while True:
            try:
                urllib.request.urlopen(f"{base}/api/status?token={token}", timeout=2).read()
                break
            except OSError:
                if time.monotonic() > deadline or proc.poll() is not None:
                    raise Failed(f"JupyterLab did not start ({' '.join(cmd)})")
                time.sleep(0.5)
        yield base, token
    finally:
        proc.terminate()
        try:
            proc.wait(timeout=20)
        except subprocess.TimeoutExpired:
            proc.kill()


@contextlib.contextmanager
def chromium_page():
    from playwright.sync_api import sync_playwright

    profile = tempfile.mkdtemp(prefix="readme-workflow-chromium-")
    try:
        with sync_playwright() as pw:
            context = pw.chromium.launch_persistent_context(profile, executable_path=CHROMIUM, headless=True,
                                                            args=list(CHROMIUM_FLAGS),
                                                            viewport={"width": 1400, "height": 1000})
            try:
                yield context.pages[0] if context.pages else context.new_page()
            finally:
                context.close()
    finally:
        shutil.rmtree(profile, ignore_errors=True)


#: True once some cell ran and none waits or runs ("[*]" in its prompt).
IDLE = """() => {
  const prompts = [...document.querySelectorAll('.jp-Notebook .jp-InputArea-prompt')].map(p => p.innerText);
  return prompts.some(t => /\\[\\d+\\]/.test(t)) && !prompts.some(t => t.includes('*'));
}"""

LAYOUT = """() => {
  const out = document.querySelectorAll('.jp-OutputArea-output .camtheory-feedback');
  const box = out[out.length - 1];
  if (!box) return null;
  const cells = [...box.querySelectorAll('td, th')].map(c => getComputedStyle(c).textAlign);
  const pres = [...box.querySelectorAll('pre')].map(p => [getComputedStyle(p).whiteSpace,
                                                          getComputedStyle(p).fontFamily]);
  return {cells, pres, text: box.innerText};
}"""


def jupyterlab_check(rel, env, clone):
    if not Path(CHROMIUM).is_file():
        raise Failed(f"no Chromium at {CHROMIUM} (bash .ci/browser-deps installs it)")
    make_notebook(clone / ".venv" / "bin" / "python", "matrix_to_quaternion", "ch6_rotations",
                  rel / "mine.ipynb", clone)
    # Every cell drawn (JupyterLab draws only those in view by default), so that the last one can be clicked.
    settings = Path(env["JUPYTER_CONFIG_DIR"]) / "lab" / "user-settings" / "@jupyterlab" / "notebook-extension"
    settings.mkdir(parents=True, exist_ok=True)
    (settings / "tracker.jupyterlab-settings").write_text('{"windowingMode": "none"}', encoding="utf-8")
    news = settings.parent / "apputils-extension"  # and no "get notified of Jupyter news?" over the output
    news.mkdir(parents=True, exist_ok=True)
    (news / "notification.jupyterlab-settings").write_text('{"fetchNews": "false", "checkForUpdates": false}',
                                                           encoding="utf-8")
    with jupyter_lab(rel / ".venv" / "bin" / "jupyter", rel, env) as (base, token), chromium_page() as page:
        page.goto(f"{base}/lab/tree/mine.ipynb?token={token}", wait_until="domcontentloaded")
        page.wait_for_selector(".jp-Notebook .jp-Cell", timeout=120_000)
        page.click(".jp-Notebook .jp-Cell")
        # Run > Run All Cells, as a student does (cells wait in the kernel's queue while it starts).
        page.locator(".lm-MenuBar-itemLabel", has_text="Run").first.click()
        page.locator(".lm-Menu-itemLabel", has_text="Run All Cells").first.click()
        # The mistake fails an example cell, where JupyterLab stops; the student then runs the last cell, check().
        page.wait_for_function(IDLE, timeout=240_000)
        last = page.locator(".jp-Notebook .jp-Cell").last
        if "check()" not in last.inner_text():
            raise Failed(f"JupyterLab: the notebook's last cell is not the check() cell: {last.inner_text()[:200]}")
        last.locator(".jp-InputArea-editor").click()
        page.keyboard.press("Shift+Enter")
        page.wait_for_selector(".jp-OutputArea-output .camtheory-feedback", timeout=240_000)
        page.wait_for_timeout(1000)
        layout = page.evaluate(LAYOUT)
        feedback = page.locator(".jp-OutputArea-output .camtheory-feedback").last
        feedback.scroll_into_view_if_needed()
        SCREENSHOTS.mkdir(parents=True, exist_ok=True)
        shot = SCREENSHOTS / "check-in-jupyterlab.png"
        feedback.screenshot(path=str(shot))
        page.screenshot(path=str(SCREENSHOTS / "check-in-jupyterlab-window.png"))
    expect(layout and "matrix_to_quaternion" in layout["text"] and "likely misconception" in layout["text"],
           "JupyterLab shows check()'s feedback with the misconception")
    expect(layout["cells"] and all(a in ("left", "start") for a in layout["cells"]),
           f"every cell of check()'s tables is left-aligned in JupyterLab ({len(layout['cells'])} cells)")
    expect(layout["pres"] and all(ws == "pre" and "mono" in font.lower() for ws, font in layout["pres"]),
           "failing cases are in unwrapped monospace in JupyterLab")
    say(f"  screenshot: {shot}")


# ---------------------------------------------------------------------------------------------
# 4. Links in the three places
# ---------------------------------------------------------------------------------------------


def links_of(notebook):
    nb = json.loads(Path(notebook).read_text(encoding="utf-8"))
    out = []
    for cell in nb["cells"]:
        if cell["cell_type"] == "markdown":
            out += re.findall(r"\[[^\]]*\]\(([^)\s]+)\)", "".join(cell["source"]))
    return out


def anchor_in_build(rel_path, label):
    html = (BUILT / rel_path).read_text(encoding="utf-8")
    return f'id="{label}"' in html


def lab_links(env):
    """`make lab`: a Jupyter server started as the Makefile starts it must serve every link's target."""
    makefile = (ROOT / "Makefile").read_text(encoding="utf-8")
    root = re.search(r"^LAB_ROOT := (\S+)$", makefile, flags=re.M).group(1)
    recipe = makefile.split("\nlab:", 1)[1].split("\n\n", 1)[0]
    args = re.findall(r"--(?:ServerApp|LabApp)\.[\w.]+=\S+", recipe.replace("$(LAB_ROOT)", root))
    expect(any(a.startswith("--ServerApp.root_dir=") for a in args), f"make lab's server settings: {args}")
    count = 0
    with jupyter_lab(ROOT / ".venv" / "bin" / "jupyter", ROOT, env, args) as (base, token):
        for notebook in sorted((ROOT / "exercises").glob("*.ipynb")):
            for target in links_of(notebook):
                path, _, label = target.partition("#")
                served = posixpath.normpath(posixpath.join("exercises", path))
                url = f"{base}/api/contents/{urllib.parse.quote(served)}?content=0&token={token}"
                try:
                    urllib.request.urlopen(url, timeout=30).read()
                except OSError as exc:
                    raise Failed(f"make lab: {notebook.name} links {target}, which the server cannot find "
                                 f"({exc})") from None
                if not anchor_in_build(served[len("_build/html/"):], label):
                    raise Failed(f"make lab: {notebook.name} links {target}: no section {label} there")
                count += 1
        with chromium_page() as page:
            page.goto(f"{base}/lab/tree/exercises/ch6_rotations.ipynb?token={token}", wait_until="domcontentloaded")
            page.wait_for_selector(".jp-Notebook .jp-MarkdownCell", timeout=120_000)
            details = page.locator(".jp-MarkdownCell details").filter(has_text="Book:").first
            details.scroll_into_view_if_needed()
            details.locator("summary").click()
            details.locator("a").first.click()
            page.wait_for_timeout(3000)
            missing = page.get_by_text("Could not find path").count()
            tabs = page.locator(".lm-TabBar-tabLabel").all_inner_texts()
    expect(count > 40, f"make lab: the server finds all {count} links' targets, each with its section")
    expect(missing == 0 and any(t.endswith("06_rotations.html") for t in tabs),
           f"make lab: a Book: link clicked in JupyterLab opens the page (tabs: {tabs})")


class _Quiet(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args):
        pass


@contextlib.contextmanager
def serve_book():
    handler = functools.partial(_Quiet, directory=str(BUILT))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        yield f"http://127.0.0.1:{server.server_port}/"
    finally:
        server.shutdown()


def release_and_download_links(work, clone, env):
    with serve_book() as url:
        target = work / "served-release"
        run([clone / ".venv" / "bin" / "camtheory", "exercises", "release", target, "--book-url", url], cwd=clone,
            env=env)
        count = 0
        for notebook in sorted(target.glob("*.ipynb")):
            for link in links_of(notebook):
                if not link.startswith(url + "book/"):
                    raise Failed(f"release: {notebook.name} links {link}, not the book at {url}")
                page, _, label = link.partition("#")
                body = urllib.request.urlopen(page, timeout=30).read().decode("utf-8")
                if f'id="{label}"' not in body:
                    raise Failed(f"release: {notebook.name} links {link}: no section {label} there")
                count += 1
    expect(count > 40, f"a release for a book served at {url}: all {count} links open their section")
    downloads = sorted(BUILT.glob("_downloads/*/camtheory-exercises.zip"))
    expect(len(downloads) == 1, "the book offers the release (camtheory-exercises.zip)")
    fresh = clone / "student-release"
    with zipfile.ZipFile(downloads[0]) as zf:
        for notebook in sorted(fresh.glob("*.ipynb")):
            inside = zf.read(f"camtheory-exercises/{notebook.name}")
            alone = sorted(BUILT.glob(f"_downloads/*/{notebook.name}"))
            if inside != notebook.read_bytes() or len(alone) != 1 or alone[0].read_bytes() != inside:
                raise Failed(f"the book's download of {notebook.name} is not the release's notebook")
            if links_of(notebook):
                raise Failed(f"the book's {notebook.name} links {links_of(notebook)[0]} with no book_url to lead to")
    expect(True, "the book's downloads (the zip, and each notebook alone) are the release's notebooks, with no "
                 "link a course without a book_url could not honour")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--keep", type=Path, help="work in this folder and keep it (default: a temporary one)")
    args = parser.parse_args(argv)
    if not (BUILT / "index.html").is_file():
        print("check_readme_workflow: no _build/html (run make book first)", file=sys.stderr)
        return 2
    work = args.keep or Path(tempfile.mkdtemp(prefix="camtheory-readme-"))
    work.mkdir(parents=True, exist_ok=True)
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    start, failed = time.monotonic(), None
    try:
        say("== the instructor's section, in a fresh clone")
        clone = instructor(work, readme)
        say("== the students' section, in the release")
        rel, env = student(work, readme, clone)
        say("== check() in JupyterLab (headless Chromium)")
        jupyterlab_check(rel, env, clone)
        say("== the links: make lab, a release, the book's downloads")
        lab_links(env_for(work))
        release_and_download_links(work, clone, env_for(work))
    except Failed as exc:
        failed = str(exc)
    finally:
        if args.keep is None and failed is None:
            shutil.rmtree(work, ignore_errors=True)
    if failed:
        print(f"\nFAILED after {time.monotonic() - start:.0f} s (work folder kept: {work}):\n  {failed}")
        return 1
    print(f"\nOK: the README's sections hold from a fresh clone ({time.monotonic() - start:.0f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
