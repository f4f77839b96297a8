"""`make lab` serves the exercises in JupyterLab, and check() finds its notebook through the server.

A real Jupyter server is started on a free local port (no browser), as `make lab`
starts it; the test asks it for the Lab page and the notebook list, opens a
session for a renamed notebook, and asks camtheory's locator which notebook that
kernel belongs to.
"""

import json
import os
import shutil
import socket
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
JUPYTER = Path(sys.executable).parent / "jupyter"


def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    if not JUPYTER.exists():
        pytest.skip("jupyter is not installed in this environment")
    folder = tmp_path_factory.mktemp("lab")
    work = folder / "exercises"
    shutil.copytree(ROOT / "exercises", work, ignore=shutil.ignore_patterns("src"))
    shutil.copy(work / "ch4_approximations.ipynb", work / "ch4_approximations (1).ipynb")
    runtime = folder / "runtime"
    env = dict(os.environ, JUPYTER_RUNTIME_DIR=str(runtime), JUPYTER_CONFIG_DIR=str(folder / "config"),
               JUPYTER_DATA_DIR=str(folder / "data"))
    port, token = _free_port(), "camtheory-test"
    proc = subprocess.Popen([str(JUPYTER), "lab", "--no-browser", f"--port={port}", "--ip=127.0.0.1",
                             f"--IdentityProvider.token={token}", f"--notebook-dir={work}"] + (["--allow-root"] if os.getuid() == 0 else []),
                            env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    base = f"http://127.0.0.1:{port}"
    deadline = time.monotonic() + 90
    while True:
        try:
            urllib.request.urlopen(f"{base}/api/status?token={token}", timeout=2).read()
            break
        except OSError:
            if time.monotonic() > deadline or proc.poll() is not None:
                proc.kill()
                pytest.fail("JupyterLab did not start within 90 s")
            time.sleep(0.5)
    yield {"base": base, "token": token, "env": env, "work": work}
    proc.terminate()
    try:
        proc.wait(timeout=20)
    except subprocess.TimeoutExpired:
        proc.kill()


def _get(server, path):
    with urllib.request.urlopen(f"{server['base']}{path}?token={server['token']}", timeout=30) as resp:
        return resp.status, resp.read().decode("utf-8")


def test_jupyterlab_serves_the_exercise_notebooks(server):
    status, page = _get(server, "/lab")
    assert status == 200 and "JupyterLab" in page
    _, listing = _get(server, "/api/contents")
    names = {item["name"] for item in json.loads(listing)["content"]}
    assert {"ch1_pinhole.ipynb", "ch7_invariants.ipynb"} <= names


def test_check_finds_a_renamed_notebook_through_the_server(server, monkeypatch):
    from camtheory.grading import locate

    body = json.dumps({"path": "ch4_approximations (1).ipynb", "type": "notebook", "name": "",
                       "kernel": {"name": "python3"}}).encode()
    req = urllib.request.Request(f"{server['base']}/api/sessions?token={server['token']}", data=body,
                                 headers={"Content-Type": "application/json"}, method="POST")
    with urllib.request.urlopen(req, timeout=60) as resp:
        session = json.loads(resp.read().decode("utf-8"))
    monkeypatch.setenv("JUPYTER_RUNTIME_DIR", server["env"]["JUPYTER_RUNTIME_DIR"])
    found = locate._from_sessions(session["kernel"]["id"])
    assert found is not None and found.resolve() == (server["work"] / "ch4_approximations (1).ipynb").resolve()
