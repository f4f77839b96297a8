"""A planted class for the similarity report: copies with every evasion, honest independent work, the handout.

Chapter 1 (the pinhole camera and the thin lens), in the layout
``{student}/{exercise}.ipynb``:

* ``alice``: her own solution;
* ``copy_*``: alice's code handed in by classmates, each with one evasion
  (renamed identifiers, functions reordered and commented, dead code, dead
  decorators, the whole code in ``exec``, in a ``match`` block, in an ``if
  True:`` block, and all of them at once): every one must pair with alice;
* ``bob``, ``carol``, ``dave``: honest solutions written independently, in
  styles of their own: none may pair with anyone;
* ``eve``: camtheory's own ``pinhole`` functions pasted verbatim (the release
  installs camtheory): flagged as close to camtheory;
* ``ulla``, ``vic``: the untouched handout: not similar to each other.

Used by ``tests/test_grading_similarity.py`` and ``scripts/measure_similarity.py``.
"""

import inspect
import textwrap
from pathlib import Path

EXERCISE = "ch1_pinhole"

ALICE = '''
def physical_projection(Xc, f):
    pts = np.atleast_2d(np.asarray(Xc, dtype=float))
    if pts.shape[-1] != 3:
        raise ValueError("Xc must hold 3-D points")
    if f <= 0:
        raise ValueError("f must be positive")
    depth = pts[:, 2]
    if (depth == 0).any():
        raise ValueError("a point lies on the camera plane")
    scale = -f / depth
    return np.stack([scale * pts[:, 0], scale * pts[:, 1]], axis=1)


def virtual_projection(Xc, f):
    flipped = physical_projection(Xc, f)
    return -1.0 * flipped


def thin_lens_image_distance(f, zo):
    if f <= 0:
        raise ValueError("f must be positive")
    objects = np.asarray(zo, dtype=float)
    if (objects <= 0).any() or (objects == f).any():
        raise ValueError("zo must be positive and differ from f")
    result = 1.0 / (1.0 / f - 1.0 / objects)
    return result.item() if result.ndim == 0 else result


def thin_lens_object_distance(f, zi):
    if f <= 0:
        raise ValueError("f must be positive")
    images = np.asarray(zi, dtype=float)
    if (images == f).any() or ((images >= 0) & (images < f)).any():
        raise ValueError("no real object for this zi")
    result = 1.0 / (1.0 / f - 1.0 / images)
    return result.item() if result.ndim == 0 else result


def image_distance_excess(f, zo):
    zi = thin_lens_image_distance(f, zo)
    ratio = (np.asarray(zi) - f) / f
    return ratio.item() if np.ndim(ratio) == 0 else ratio
'''

BOB = '''
def physical_projection(Xc, f):
    if not (f > 0):
        raise ValueError(f"need f > 0, not {f}")
    arr = np.array(Xc, dtype=np.float64)
    if arr.ndim == 1:
        arr = arr[None, :]
    u, v, w = arr.T
    if np.count_nonzero(w == 0.0):
        raise ValueError("zero depth")
    return np.column_stack((-f * u / w, -f * v / w))


def virtual_projection(Xc, f):
    out = physical_projection(Xc, f)
    out *= -1
    return out


def thin_lens_image_distance(f, zo):
    z = np.array(zo, dtype=np.float64)
    bad = (f <= 0) or np.any(z <= 0) or np.any(np.isclose(z, f, rtol=0, atol=0))
    if bad:
        raise ValueError("bad input for the thin lens")
    zi = (f * z) / (z - f)
    if np.ndim(zi) == 0:
        return float(zi)
    return zi


def thin_lens_object_distance(f, zi):
    z = np.array(zi, dtype=np.float64)
    if f <= 0 or np.any(z == f) or np.any(np.logical_and(0 <= z, z < f)):
        raise ValueError("bad input for the thin lens")
    zo = (f * z) / (z - f)
    if np.ndim(zo) == 0:
        return float(zo)
    return zo


def image_distance_excess(f, zo):
    thin_lens_image_distance(f, zo)
    z = np.array(zo, dtype=np.float64)
    e = f / (z - f)
    if np.ndim(e) == 0:
        return float(e)
    return e
'''

CAROL = '''
def _check_focal(f):
    if not np.isfinite(f) or f <= 0:
        raise ValueError("the focal length must be a positive number")


def _as_output(values):
    values = np.asarray(values, dtype=float)
    return float(values) if values.shape == () else values


def physical_projection(Xc, f):
    _check_focal(f)
    points = np.asarray(Xc, dtype=float).reshape((-1, 3))
    zs = points[:, [2]]
    if np.min(np.abs(zs)) == 0:
        raise ValueError("points with zc = 0 have no image")
    return -(f / zs) * points[:, :2]


def virtual_projection(Xc, f):
    return np.negative(physical_projection(Xc, f))


def thin_lens_image_distance(f, zo):
    _check_focal(f)
    zo = np.asarray(zo, dtype=float)
    for condition, message in ((zo <= 0, "zo <= 0"), (zo == f, "zo == f")):
        if np.any(condition):
            raise ValueError(message)
    return _as_output(zo * f / (zo - f))


def thin_lens_object_distance(f, zi):
    _check_focal(f)
    zi = np.asarray(zi, dtype=float)
    for condition, message in ((zi == f, "zi == f"), ((zi >= 0) & (zi < f), "0 <= zi < f")):
        if np.any(condition):
            raise ValueError(message)
    return _as_output(zi * f / (zi - f))


def image_distance_excess(f, zo):
    return _as_output(thin_lens_image_distance(f, zo) / f - 1)
'''

DAVE = '''
def physical_projection(Xc, f):
    import math
    if isinstance(f, bool) or f <= 0 or math.isnan(f):
        raise ValueError("f")
    data = np.asarray(Xc, float)
    single = data.ndim == 1
    data = data.reshape(-1, 3)
    rows = []
    for x, y, z in data:
        if z == 0:
            raise ValueError("zc = 0")
        rows.append((-f * x / z, -f * y / z))
    return np.array(rows, dtype=float).reshape(-1, 2)


def virtual_projection(Xc, f):
    image = physical_projection(Xc, f)
    return image * (-1)


def thin_lens_image_distance(f, zo):
    if f <= 0:
        raise ValueError("f")
    zo_arr = np.asarray(zo, float)
    with np.errstate(divide="raise"):
        if np.any(zo_arr <= 0):
            raise ValueError("zo")
        denominator = zo_arr - f
        if np.any(denominator == 0):
            raise ValueError("zo = f")
        answer = f * zo_arr / denominator
    return answer if answer.ndim else float(answer)


def thin_lens_object_distance(f, zi):
    if f <= 0:
        raise ValueError("f")
    zi_arr = np.asarray(zi, float)
    inside = (zi_arr >= 0) & (zi_arr < f)
    if np.any(inside) or np.any(zi_arr == f):
        raise ValueError("zi")
    answer = f * zi_arr / (zi_arr - f)
    return answer if answer.ndim else float(answer)


def image_distance_excess(f, zo):
    image = thin_lens_image_distance(f, zo)
    difference = np.subtract(image, f)
    answer = np.divide(difference, f)
    return answer if np.ndim(answer) else float(answer)
'''


def _functions(source):
    """[(name, source)] of the top-level functions of `source`, in order."""
    import ast

    tree = ast.parse(source)
    lines = source.splitlines()
    return [(n.name, "\n".join(lines[n.lineno - 1:n.end_lineno])) for n in tree.body if isinstance(n, ast.FunctionDef)]


def _renamed(source):
    import re

    out = source
    for old, new in (("pts", "q"), ("depth", "zz"), ("scale", "k"), ("flipped", "mirror"), ("objects", "dist"),
                     ("images", "imgs"), ("result", "res"), ("ratio", "excess")):
        out = re.sub(rf"\b{old}\b", new, out)
    return out


def _reordered(source):
    parts = _functions(source)
    return "\n\n".join(f"# task {i}: my own work\n{text}" for i, (_, text) in enumerate(reversed(parts)))


def _padded(source):
    out = []
    for name, text in _functions(source):
        head, _, body = text.partition("\n")
        padding = ("    unused = 1.5 * 2\n    if False:\n        raise RuntimeError('never')\n"
                   "    'a note to the grader'\n    pass\n")
        body = body.replace("\n    return ", "\n    waste = (3, 4)\n    return ")
        out.append(f"{head}\n{padding}{body}\n    print('unreachable')")
    return "\n\n".join(out)


def _decorated(source):
    deco = "def keep(fn):\n    return fn\n\n\n"
    return deco + "\n\n".join(f"@keep\n@keep\n{text}" for _, text in _functions(source))


def _in_exec(source):
    return f"exec({source!r})\n"


def _in_match(source):
    return "match 'copy':\n    case _:\n" + textwrap.indent(source.strip(), "        ") + "\n"


def _in_if(source):
    return "if True:\n" + textwrap.indent(source.strip(), "    ") + "\n"


EVASIONS = {
    "copy_verbatim": lambda s: s,
    "copy_renamed": _renamed,
    "copy_reordered": _reordered,
    "copy_padded": _padded,
    "copy_decorated": _decorated,
    "copy_in_exec": _in_exec,
    "copy_in_match": _in_match,
    "copy_in_if": _in_if,
    "copy_everything": lambda s: _in_exec(_in_match(_decorated(_padded(_reordered(_renamed(s)))))),
}
HONEST = {"bob": BOB, "carol": CAROL, "dave": DAVE}


def camtheory_paste():
    """camtheory's own pinhole code, pasted as a student would from the book's source (with its helpers)."""
    from camtheory import _validate, pinhole

    own = [inspect.getsource(obj) for obj in vars(pinhole).values()
           if inspect.isfunction(obj) and obj.__module__ == pinhole.__name__]
    helpers = [inspect.getsource(obj) for obj in vars(_validate).values()
               if inspect.isfunction(obj) and obj.__module__ == _validate.__name__]
    graded = ("def physical_projection(Xc, f):\n    return image_plane_point(Xc, f, model='physical')\n\n\n"
              "def virtual_projection(Xc, f):\n    return image_plane_point(Xc, f)\n")
    return "\n\n".join(helpers + own) + "\n\n" + graded


def planted_class(folder, root):
    """Write the class under `folder`; return ``{student: (path, kind)}``, kind one of
    ``original``, ``copy``, ``honest``, ``camtheory``, ``untouched``."""
    from camtheory.grading.notebook import build_notebook, notebook_text
    import nbformat

    def hand_in(student, extra, variant="student"):
        nb = build_notebook(Path(root) / "exercises" / "src" / f"{EXERCISE}.md", variant)
        if extra is not None:
            # The student's code replaces the cells that define the tasks (as a student edits the notebook).
            keep = [c for c in nb.cells if not (c.cell_type == "code" and "raise NotImplementedError" in c.source)]
            at = next(i for i, c in enumerate(nb.cells) if "raise NotImplementedError" in c.source)
            cell = nbformat.v4.new_code_cell(extra)
            cell["id"] = "student-code"
            nb.cells = keep[:at] + [cell] + keep[at:]
        path = Path(folder) / student / f"{EXERCISE}.ipynb"
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(notebook_text(nb), encoding="utf-8")
        return path

    out = {"alice": (hand_in("alice", ALICE), "original")}
    for name, evade in EVASIONS.items():
        out[name] = (hand_in(name, evade(ALICE)), "copy")
    for name, source in HONEST.items():
        out[name] = (hand_in(name, source), "honest")
    out["eve"] = (hand_in("eve", camtheory_paste()), "camtheory")
    out["ulla"] = (hand_in("ulla", None), "untouched")
    out["vic"] = (hand_in("vic", None), "untouched")
    return out


def score(sim, klass):
    """What the similarity report found on the planted class: counts and the misses, for tests and the script."""
    students = {str(path): name for name, (path, _) in klass.items()}
    kind = {name: k for name, (_, k) in klass.items()}
    pairs = {frozenset((students.get(p["a"]), students.get(p["b"]))) for p in sim["pairs"]}
    copies = [n for n, k in kind.items() if k == "copy"]
    found = [n for n in copies if frozenset(("alice", n)) in pairs]
    honest_pairs = sorted(tuple(sorted(p)) for p in pairs if any(kind.get(n) in ("honest", "untouched") for n in p))
    flagged_refs = {students.get(r["submission"]) for r in sim["references"] if r["close_to"].startswith("camtheory.")}
    solution_refs = {students.get(r["submission"]) for r in sim["references"] if "instructor" in r["close_to"]}
    return {"copies": len(copies), "copies_found": len(found), "copies_missed": sorted(set(copies) - set(found)),
            "honest_pairs": honest_pairs, "camtheory_flagged": "eve" in flagged_refs,
            "camtheory_false": sorted(n for n in flagged_refs if n != "eve"),
            "solution_false": sorted(n for n in solution_refs if kind.get(n) != "camtheory")}


def margins(rows, klass):
    """(lowest similarity of a copy to the original, highest between two honest or original solutions, that pair).

    Jaccard of the graded code's fingerprints with the handout's (an untouched notebook's) taken out, as the
    report computes it: how far from the threshold each side is.
    """
    by = {r["student"]: set((r.get("similarity") or {}).get("fingerprints", ())) for r in rows}
    handout = by.get("ulla", set())
    own = {n: p - handout for n, p in by.items()}

    def jaccard(a, b):
        return len(own[a] & own[b]) / len(own[a] | own[b]) if own[a] | own[b] else 0.0

    kind = {name: k for name, (_, k) in klass.items()}
    copies = [jaccard("alice", n) for n, k in kind.items() if k == "copy"]
    solo = [n for n, k in kind.items() if k in ("honest", "original")]
    honest = max(((jaccard(a, b), a, b) for i, a in enumerate(solo) for b in solo[i + 1:]), default=(0.0, "", ""))
    return min(copies), honest[0], honest[1:]
