"""The student checker: the part of the grader that ``check()`` needs, as a wheel the student release ships.

A student installs it from the release (``pip install -r requirements.txt``
in the release's folder): it is the distribution ``camtheory`` at the local
version ``<version>+student``, and holds

* ``camtheory/__init__.py``: a stub that says what this installation is (no
  model, no reference implementation);
* ``camtheory/cli.py``: the ``camtheory`` command, of which ``check`` works
  (the other commands say they belong to the instructor's installation);
* every module of :mod:`camtheory.grading` that ``check()`` imports, found by
  following the imports of the engine's own source (:func:`checker_modules`),
  so that a module the grader adds or drops is shipped or left out without a
  list to keep up to date;
* the course the release was made from (in ``camtheory/grading/_student_course/``): its
  ``course.toml`` (role ``student``) and the public checks, so that a notebook
  downloaded alone from the book is checked the same way.

The wheel is written here byte for byte (a zip with fixed times and a
``RECORD``), so releasing needs no build tool and the same course gives the
same wheel.
"""

import ast
import base64
import hashlib
import io
import zipfile
from importlib import metadata
from pathlib import Path

from camtheory.grading._inspect import parse_python
from camtheory.grading.course import BUNDLED_COURSE

#: The package folder that holds the checker's modules (this package's parent).
PACKAGE_ROOT = Path(__file__).resolve().parents[1]
#: Where ``check()`` starts: everything it runs is imported from here.
ROOTS = ("camtheory.grading",)
#: Shipped as they are, without following their imports: their other commands are the instructor's.
SHELLS = ("camtheory.cli",)
#: Third-party packages the checker imports (the sandbox grants numpy and, for two exercises, sympy).
REQUIRES = ("numpy>=1.26", "sympy>=1.12")
LOCAL_VERSION = "student"

STUB = '''"""camtheory's exercise checker, as the student release installs it.

This installation holds only what ``check()`` needs to run a notebook's public
checks: no camera model, no reference implementation and no solution. The
book and the full package are the instructor's.
"""

__version__ = {version!r}
'''


def _module_file(name):
    """The source file of module `name` under :data:`PACKAGE_ROOT`, or None if it is not one of camtheory's."""
    parts = name.split(".")
    if parts[0] != "camtheory":
        return None
    base = PACKAGE_ROOT.joinpath(*parts[1:])
    if (base / "__init__.py").is_file():
        return base / "__init__.py"
    if base.with_suffix(".py").is_file():
        return base.with_suffix(".py")
    return None


def _imported(name, tree):
    """camtheory modules that the module `name` (parsed as `tree`) imports anywhere, functions included."""
    is_package = _module_file(name).name == "__init__.py"
    package = name if is_package else name.rpartition(".")[0]
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - node.level + 1]
                module = ".".join(base + ([node.module] if node.module else []))
            else:
                module = node.module or ""
            found.add(module)
            found.update(f"{module}.{alias.name}" for alias in node.names)  # `from pkg import submodule`
    return {m for m in found if _module_file(m) is not None}


def _with_parents(name):
    parts = name.split(".")
    return {".".join(parts[:i]) for i in range(1, len(parts) + 1)}


def checker_modules(roots=ROOTS, shells=SHELLS):
    """Sorted names of the camtheory modules the checker ships: what `roots` import, transitively, and `shells`.

    Every import is followed, at module level and inside functions, since any
    of them may run in a check. ``camtheory`` itself is not followed: the wheel
    has a stub in its place.
    """
    todo = list(roots)
    seen = set(shells) | {"camtheory"}
    for shell in shells:
        seen |= _with_parents(shell)
    while todo:
        name = todo.pop()
        for module in sorted(_with_parents(name)):
            if module in seen and module != name:
                continue
            seen.add(module)
            if module == "camtheory":
                continue
            tree = parse_python(_module_file(module).read_text(encoding="utf-8"))
            todo += sorted(m for m in _imported(module, tree) if m not in seen)
    return sorted(seen)


def version():
    """The checker's version: camtheory's own, with the local label ``+student``."""
    try:
        base = metadata.version("camtheory")
    except metadata.PackageNotFoundError:
        base = "0"
    return f"{base.split('+')[0]}+{LOCAL_VERSION}"


def _record_line(name, data):
    digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode("ascii")
    return f"{name},sha256={digest},{len(data)}"


def wheel_files(course_toml, checks):
    """``{path in the wheel: bytes}`` of the checker, without its dist-info.

    Parameters
    ----------
    course_toml : str
        The release's course.toml (role ``student``).
    checks : dict
        ``{exercise name: JSON text of its public checks}``.
    """
    v = version()
    files = {"camtheory/__init__.py": STUB.format(version=v).encode("utf-8")}
    for module in checker_modules():
        if module == "camtheory":
            continue
        source = _module_file(module)
        files[source.relative_to(PACKAGE_ROOT.parent).as_posix()] = source.read_bytes()
    course = f"camtheory/grading/{BUNDLED_COURSE}"
    files[f"{course}/course.toml"] = course_toml.encode("utf-8")
    for name, text in sorted(checks.items()):
        files[f"{course}/checks/{name}.json"] = text.encode("utf-8")
    return files


def write_wheel(folder, course_toml, checks):
    """Write the checker's wheel into `folder`; return its path.

    The file name is ``camtheory-<version>+student-py3-none-any.whl``; its
    entry point is the ``camtheory`` command.
    """
    v = version()
    dist_info = f"camtheory-{v}.dist-info"
    files = wheel_files(course_toml, checks)
    meta = "\n".join([
        "Metadata-Version: 2.1",
        "Name: camtheory",
        f"Version: {v}",
        "Summary: The exercise checker of a camtheory course (student release): public checks, no reference "
        "implementation.",
        "Requires-Python: >=3.11",
        *[f"Requires-Dist: {r}" for r in REQUIRES],
        "",
    ])
    files[f"{dist_info}/METADATA"] = meta.encode("utf-8")
    files[f"{dist_info}/WHEEL"] = (b"Wheel-Version: 1.0\nGenerator: camtheory exercises release\n"
                                   b"Root-Is-Purelib: true\nTag: py3-none-any\n")
    files[f"{dist_info}/entry_points.txt"] = b"[console_scripts]\ncamtheory = camtheory.cli:main\n"
    files[f"{dist_info}/top_level.txt"] = b"camtheory\n"
    record = [_record_line(name, data) for name, data in files.items()] + [f"{dist_info}/RECORD,,"]
    files[f"{dist_info}/RECORD"] = ("\n".join(record) + "\n").encode("utf-8")
    path = Path(folder) / f"camtheory-{v}-py3-none-any.whl"
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", zipfile.ZIP_DEFLATED) as zf:
        for name, data in files.items():
            info = zipfile.ZipInfo(name, date_time=(1980, 1, 1, 0, 0, 0))
            info.external_attr = 0o644 << 16
            info.compress_type = zipfile.ZIP_DEFLATED
            zf.writestr(info, data)
    path.write_bytes(buf.getvalue())
    return path
