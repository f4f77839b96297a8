"""The layout of the package: modules share through named layers, never through each other's private names.

A module may import a private *module* (``camtheory._validate``, ``camtheory.figures._scene``): that is
a shared layer, and what it offers has public-looking names. It may not import, or reach through an
attribute, a private *name* of another module (``from camtheory.frames import _exponent``,
``approximations._weak()``): that is a hidden shared layer, which belongs in a module of its own.
The book's pages, which readers copy from, name no private module at all.
"""

import ast
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "camtheory"


def _module_name(path, root):
    parts = list(path.relative_to(root.parent).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _is_module(name, root):
    """Whether the dotted camtheory name is a module or package of the tree under `root`."""
    rel = Path(*name.split(".")[1:]) if "." in name else Path()
    base = root / rel
    return base.with_suffix(".py").is_file() or (base / "__init__.py").is_file()


def _resolve(node, module, is_package):
    """The absolute module named by an ImportFrom node."""
    if not node.level:
        return node.module or ""
    base = module.split(".") if is_package else module.split(".")[:-1]
    base = base[: len(base) - node.level + 1]
    return ".".join(base + ([node.module] if node.module else []))


def private_imports(root):
    """``"module:line: what"`` for every private name one module takes from another, under `root`.

    `root` is a package folder (``camtheory``). Checked: ``from X import _name`` and
    ``import X as m`` / ``from P import m`` followed by ``m._name``, where X is a module of the
    package other than the importing one and ``_name`` is not itself a module (importing a private
    module, a shared layer, is allowed).
    """
    top = root.name
    found = []
    for path in sorted(root.rglob("*.py")):
        module = _module_name(path, root)
        tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
        aliases = {}  # local name -> camtheory module it is bound to
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom):
                source = _resolve(node, module, path.name == "__init__.py")
                if source.split(".")[0] != top:
                    continue
                for alias in node.names:
                    full = f"{source}.{alias.name}"
                    if _is_module(full, root):
                        aliases[alias.asname or alias.name] = full
                    elif alias.name.startswith("_") and source != module:
                        found.append(f"{module}:{node.lineno}: from {source} import {alias.name}")
            elif isinstance(node, ast.Import):
                for alias in node.names:
                    if alias.name.split(".")[0] == top and alias.asname:
                        aliases[alias.asname] = alias.name
        for node in ast.walk(tree):
            if (isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) and node.value.id in aliases
                    and node.attr.startswith("_") and not node.attr.startswith("__")):
                target = aliases[node.value.id]
                if target != module and not _is_module(f"{target}.{node.attr}", root):
                    found.append(f"{module}:{node.lineno}: {node.value.id}.{node.attr} ({target})")
    return found


def test_no_module_takes_a_private_name_from_another():
    assert private_imports(PACKAGE) == []


def _write(root, files):
    for name, text in files.items():
        path = root / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)


def test_the_check_finds_each_kind_of_private_import(tmp_path):
    pkg = tmp_path / "camtheory"
    _write(pkg, {
        "__init__.py": "",
        "_shared.py": "def helper():\n    pass\n",
        "frames.py": "def _exponent(m):\n    return m\n",
        "camera.py": "from camtheory.frames import _exponent\nfrom camtheory import _shared\n",
        "pinhole.py": "from . import frames as fr\nfrom camtheory import frames\nx = fr._exponent(1) + frames.__name__\n",
        "symbolic/__init__.py": "",
        "symbolic/_core.py": "",
        "symbolic/affine.py": "from ._core import x\nfrom .approximations import _weak\n",
        "symbolic/approximations.py": "def _weak():\n    pass\n",
        "figures/__init__.py": "",
        "figures/_scene.py": "",
        "figures/pinhole.py": "from camtheory.figures import _scene\n",
    })
    assert private_imports(pkg) == [
        "camtheory.camera:1: from camtheory.frames import _exponent",
        "camtheory.pinhole:3: fr._exponent (camtheory.frames)",
        "camtheory.symbolic.affine:2: from camtheory.symbolic.approximations import _weak",
    ]


#: A name in a book page that reaches into a private module or name of camtheory.
_PRIVATE_IN_BOOK = re.compile(r"camtheory(\.[A-Za-z_]\w*)*\._[A-Za-z]\w*|from camtheory[\w.]* import [^\n]*\b_[a-z]\w*"
                              r"|\b_(validate|scene|objects|style|core|depth|numeric|projective)\.")


@pytest.mark.parametrize("page", sorted((ROOT / "book").glob("*.md")), ids=lambda p: p.name)
def test_book_pages_name_no_private_module(page):
    hits = [line for line in page.read_text(encoding="utf-8").splitlines() if _PRIVATE_IN_BOOK.search(line)]
    assert hits == [], f"{page.name} names private parts of camtheory: {hits}"


def test_the_book_check_can_fail():
    for line in ("from camtheory.figures._objects import default_camera", "from camtheory.figures import _scene",
                 "checked by `_validate.as_rotation`", "x = camtheory.frames._exponent(2)"):
        assert _PRIVATE_IN_BOOK.search(line), line
    for line in ("from camtheory.figures import default_camera", "figures.scene_figure(pl)", "rows = im.IMAGE_SHAPE"):
        assert not _PRIVATE_IN_BOOK.search(line), line


#: Public names that moved to another module, and where they still import from.
MOVED = {
    "camtheory.frames.look_at": ["camtheory.images.look_at"],
    "camtheory.approximations.relative_depth_spread": ["camtheory.images.relative_depth_spread"],
    "camtheory.rotations.rotation_difference": ["camtheory.images.rotation_difference"],
    "camtheory.rotations.euler_angular_velocity_jacobian": ["camtheory.figures.rotations.euler_angular_velocity_jacobian"],
    "camtheory.invariants.inscribed_cross_ratio": ["camtheory.figures.images.inscribed_cross_ratio"],
    "camtheory.conics.fit_conic": ["camtheory.invariants.fit_conic"],
    "camtheory.conics.conic_from_ellipse": ["camtheory.invariants.conic_from_ellipse"],
    "camtheory.conics.ellipse_points": ["camtheory.invariants.ellipse_points"],
    "camtheory.conics.is_on_conic": ["camtheory.invariants.is_on_conic"],
    "camtheory.conics.conic_residual": ["camtheory.invariants.conic_residual"],
    "camtheory.conics.conic_length_scale": ["camtheory.invariants.conic_length_scale"],
    "camtheory.conics.ROUNDING_SLACK": ["camtheory.invariants.ROUNDING_SLACK"],
    "camtheory.conics.DEFAULT_RTOL": ["camtheory.invariants.DEFAULT_RTOL"],
    "camtheory.homographies.apply_homography": ["camtheory.invariants.apply_homography"],
    "camtheory.homographies.transform_conic": ["camtheory.invariants.transform_conic"],
    "camtheory.homographies.SINGULAR_RTOL": ["camtheory.invariants.SINGULAR_RTOL"],
    "camtheory.pinhole.IMAGE_PLANE_MODELS": ["camtheory.pinhole.MODELS"],
    "camtheory.images.experiments.calibration_experiment": ["camtheory.figures.images.calibration_experiment"],
    "camtheory.images.experiments.ground_experiment": ["camtheory.figures.images.ground_experiment"],
    **{f"camtheory.projective.{name}": [f"camtheory.camera.{name}"]
       for name in ("INFINITY_RTOL", "point_at_infinity", "vanishing_point", "to_pixels", "join", "meet", "is_on_line",
                    "camera_center", "back_project")},
}


def _get(dotted):
    import importlib

    module, _, name = dotted.rpartition(".")
    return getattr(importlib.import_module(module), name)


@pytest.mark.parametrize("new, old", [(n, o) for n, olds in MOVED.items() for o in olds], ids=lambda s: s)
def test_moved_names_still_import_from_where_they_were(new, old):
    if old.startswith("camtheory.images") or new.startswith("camtheory.images"):
        pytest.importorskip("skimage")
    if old.startswith("camtheory.figures"):
        pytest.importorskip("matplotlib")
    assert _get(old) is _get(new)


# -- the code the book shows is the code that runs ----------------------------------------------------

#: A literalinclude of a book page: its path, then its options, one a line.
_LITERALINCLUDE = re.compile(r"```\{literalinclude\}\s+(\S+)\s*\n((?:[ \t]*:[\w-]+:.*\n)*)")


def literal_includes(text):
    """``(path, pyobject)`` of every literalinclude in a page's text; pyobject None without that option."""
    found = []
    for match in _LITERALINCLUDE.finditer(text):
        options = dict(re.findall(r":([\w-]+):[ \t]*(.*)", match.group(2)))
        found.append((match.group(1), options.get("pyobject", "").strip() or None))
    return found


def include_problems(path, pyobject):
    """Why an included object is not a public function of the package that it runs, or None.

    The object must be a function, or a method of a class, that its module lists in ``__all__`` (the
    public API every caller goes through), named without an underscore or a ``_reference`` suffix.
    """
    import importlib
    import inspect

    rel = Path(path.replace("../", "", 1))
    if rel.parts[0] != "camtheory" or rel.suffix != ".py":
        return f"{path}: not a module of the package"
    if pyobject is None:
        return f"{path}: included without :pyobject: (a whole file, or lines that can drift)"
    module = ".".join(rel.with_suffix("").parts)
    parts = pyobject.split(".")
    if any(p.startswith("_") for p in parts + list(rel.with_suffix("").parts[1:])) or parts[-1].endswith("_reference"):
        return f"{path}:{pyobject}: a private name or a reference twin"
    mod = importlib.import_module(module)
    if parts[0] not in getattr(mod, "__all__", ()):
        return f"{path}:{pyobject}: {parts[0]} is not in {module}.__all__"
    obj = mod
    for p in parts:
        obj = getattr(obj, p, None)
    if not (inspect.isfunction(obj) or inspect.ismethod(obj)):
        return f"{path}:{pyobject}: not a function of {module}"
    return None


@pytest.mark.parametrize("page", sorted((ROOT / "book").glob("*.md")), ids=lambda p: p.name)
def test_the_book_includes_only_public_functions_the_package_runs(page):
    problems = [include_problems(path, obj) for path, obj in literal_includes(page.read_text(encoding="utf-8"))]
    assert [p for p in problems if p] == []


def test_the_book_shows_the_formulas_of_chapters_3_4_and_6():
    shown = {obj for page in (ROOT / "book").glob("*.md") for _, obj in literal_includes(page.read_text())}
    assert {"project_homogeneous", "weak_perspective_matrix", "euler_to_matrix", "axis_angle_to_matrix",
            "quaternion_to_matrix", "slerp"} <= shown


def test_the_include_check_can_fail():
    page = ("```{literalinclude} ../camtheory/rotations.py\n:language: python\n:pyobject: %s\n```\n")
    assert literal_includes(page % "slerp") == [("../camtheory/rotations.py", "slerp")]
    assert include_problems("../camtheory/rotations.py", "slerp") is None
    assert include_problems("../camtheory/camera.py", "Camera.project") is None
    for path, obj in [("../camtheory/rotations.py", "slerp_reference"), ("../camtheory/rotations.py", "_matrix"),
                      ("../camtheory/rotations.py", "np"), ("../camtheory/camera.py", "MODELS"),
                      ("../camtheory/_numeric.py", "blocks"), ("../camtheory/rotations.py", None),
                      ("../scripts/build_book.py", "main"), ("../camtheory/rotations.py", "no_such_function")]:
        assert include_problems(path, obj), (path, obj)


def test_no_formula_has_a_twin():
    # The numeric core once kept each formula two or three times: a *_reference for the book, a
    # blocked kernel and a single-rotation kernel. None of them may come back.
    assert sorted(p.name for p in PACKAGE.glob("_kernels*")) == []
    twins = [f"{p.name}: {m.group(1)}" for p in PACKAGE.glob("*.py")
             for m in re.finditer(r"^def (\w+_reference)\(", p.read_text(), re.M)]
    assert twins == []
