"""Which notebook is ``check()`` running in? Found from the front end, whatever the file is called.

Tried in order, the first answer that names an existing ``.ipynb`` wins:

1. VS Code puts the notebook's path in the kernel's namespace (``__vsc_ipynb_file__``);
2. a Jupyter server (JupyterLab, Notebook 7, classic Notebook) knows which
   session owns this kernel: its ``/api/sessions`` (on this machine only) gives
   the notebook's path, also after a rename;
3. the Jupyter server gives each kernel ``JPY_SESSION_NAME``, the notebook's
   path when the kernel started;
4. otherwise (a kernel started by a script, such as nbclient or papermill,
   which name no notebook), the one notebook of the working folder whose
   metadata names a camtheory exercise; with two or more there, check()
   refuses to guess and asks for the file name. The outputs nbconvert writes
   (``*.nbconvert.ipynb``) are never candidates.
"""

import json
import os
import re
import urllib.parse
import urllib.request
from pathlib import Path


class NotebookNotFound(ValueError):
    """check() could not tell which notebook it runs in."""


def _ipython_namespace():
    try:
        from IPython import get_ipython
    except ImportError:
        return {}
    ip = get_ipython()
    return getattr(ip, "user_ns", {}) if ip is not None else {}


def _kernel_id():
    try:
        from ipykernel.connect import get_connection_file
    except ImportError:
        return None
    try:
        m = re.search(r"kernel-([0-9a-f-]+)\.json$", get_connection_file())
    except Exception:
        return None
    return m.group(1) if m else None


def _from_sessions(kernel_id, timeout=1.0):
    try:
        from jupyter_server.serverapp import list_running_servers
    except ImportError:
        return None
    for server in list_running_servers():
        url = server.get("url", "")
        host = urllib.parse.urlparse(url).hostname
        if host not in ("localhost", "127.0.0.1", "::1", "0.0.0.0"):
            continue  # only ask a server on this machine
        query = f"?token={server['token']}" if server.get("token") else ""
        try:
            with urllib.request.urlopen(f"{url.rstrip('/')}/api/sessions{query}", timeout=timeout) as resp:
                sessions = json.loads(resp.read().decode("utf-8"))
        except (OSError, ValueError):
            continue
        for s in sessions if isinstance(sessions, list) else []:
            if (s.get("kernel") or {}).get("id") == kernel_id and s.get("path"):
                root = server.get("root_dir") or server.get("notebook_dir") or ""
                return Path(root) / s["path"]
    return None


#: Notebooks that tools write beside the one being run: never the student's own.
TOOL_OUTPUTS = (".nbconvert.ipynb",)


def _exercise_notebooks(folder):
    """The notebooks of `folder` whose metadata names a camtheory exercise, sorted by name."""
    found = []
    for path in sorted(Path(folder).glob("*.ipynb")):
        if path.name.endswith(TOOL_OUTPUTS):
            continue
        try:
            if path.stat().st_size > 20_000_000:
                continue
            meta = json.loads(path.read_text(encoding="utf-8")).get("metadata", {})
        except (OSError, ValueError):
            continue
        if isinstance(meta, dict) and isinstance(meta.get("camtheory"), dict):
            found.append(path)
    return found


def current_notebook():
    """(path, how it was found) of the notebook this code runs in.

    Raises
    ------
    NotebookNotFound
        With what to do instead (pass the file name to check()).
    """
    vsc = _ipython_namespace().get("__vsc_ipynb_file__")
    if isinstance(vsc, str) and vsc.endswith(".ipynb") and Path(vsc).is_file():
        return Path(vsc), "VS Code"
    kernel = _kernel_id()
    if kernel:
        found = _from_sessions(kernel)
        if found is not None and found.is_file():
            return found, "the Jupyter server"
    env = os.environ.get("JPY_SESSION_NAME")
    if env and env.endswith(".ipynb"):
        path = Path(env) if os.path.isabs(env) else Path.cwd() / Path(env).name
        if path.is_file():
            return path, "the Jupyter session"
    candidates = _exercise_notebooks(Path.cwd())
    if len(candidates) == 1:
        return candidates[0], "the only exercise notebook in this folder"
    if candidates:
        names = ", ".join(p.name for p in candidates[:5]) + (", ..." if len(candidates) > 5 else "")
        raise NotebookNotFound(f"cannot tell which notebook this is: nothing here names it, and this folder holds "
                               f"{len(candidates)} exercise notebooks ({names}); call check('your_notebook.ipynb') "
                               f"with its file name")
    raise NotebookNotFound("cannot tell which notebook this is: save it, then call check('your_notebook.ipynb') "
                           "with its file name")
