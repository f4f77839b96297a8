"""`make lab` serves the exercises in JupyterLab, and check() finds its notebook through the server.

A real Jupyter server is started on a free local port (no browser) on a copy of
the exercises; the test asks it for the Lab page and the notebook list, opens a
session for a renamed notebook, and asks camtheory's locator which notebook that
kernel belongs to. That `make lab` serves the repository, so that the notebooks'
links reach the built book, is checked by tests/test_exercise_links.py and, with
a real server and Chromium, by scripts/check_readme_workflow.py.
"""

import importlib.util
import json
import shutil
import sys
import urllib.request
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
JUPYTER = Path(sys.executable).parent / "jupyter"


def _workflow():
    spec = importlib.util.spec_from_file_location("check_readme_workflow", ROOT / "scripts" / "check_readme_workflow.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    if not JUPYTER.exists():
        pytest.skip("jupyter is not installed in this environment")
    folder = tmp_path_factory.mktemp("lab")
    work = folder / "exercises"
    shutil.copytree(ROOT / "exercises", work, ignore=shutil.ignore_patterns("src"))
    shutil.copy(work / "ch4_approximations.ipynb", work / "ch4_approximations (1).ipynb")
    env = _workflow().env_for(folder)
    # Started as scripts/check_readme_workflow.py starts JupyterLab (which also starts it as `make lab` does).
    with _workflow().jupyter_lab(JUPYTER, folder, env, [f"--ServerApp.root_dir={work}"]) as (base, token):
        yield {"base": base, "token": token, "env": env, "work": work}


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
