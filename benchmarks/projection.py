"""Projecting many points: camtheory against OpenCV and against the memory floor.

Perspective
    ``camtheory.Camera.project(X)`` and ``camtheory.camera.project_homogeneous(P, X)``
    against ``cv2.projectPoints`` (the target's reference) and, for information,
    ``cv2.perspectiveTransform`` with the same 3x4 P (OpenCV's leanest path:
    ``cv2.projectPoints`` runs the distortion model and, called from Python,
    always fills its (2N, 15) Jacobian as well).
Weak perspective
    ``Camera.project(X, "weak_perspective", zbar=zbar)`` and
    ``project_homogeneous(P_weak, X)`` against ``cv2.projectPoints`` (OpenCV's
    point projector, which has no weak-perspective mode, so it runs its full
    perspective model on the same points) and, for information,
    ``cv2.transform`` with the 2x4 affine matrix ``P_weak[:2] / zbar`` (an
    affine camera in one OpenCV call).
Memory floor
    ``X.copy()`` of the (N, 3) float64 input: reading the points once and
    writing as many bytes is the least any projection must do.

The 20x target is measured against ``cv2.projectPoints`` for both models.
OpenCV's lean paths run at one to three times the copy floor, so 20 times
their throughput would be faster than copying the input: they are shown,
without target, to say where camtheory stands against the best OpenCV offers.

Before anything is timed the outputs are compared (camtheory against OpenCV,
to rounding), so a fast but wrong path cannot win.
"""

import numpy as np

from benchmarks import report
from benchmarks._timing import best_of, best_single_call


def make_scene(n, seed=0):
    """A camera and `n` object points all in front of it.

    Parameters
    ----------
    n : int
        Number of points, at least 1.
    seed : int
        Seed of numpy's default generator.

    Returns
    -------
    dict
        ``cam`` (camtheory.Camera), ``X`` (n, 3) float64 C-contiguous,
        ``P`` (3, 4) perspective matrix, ``zbar`` (depth of the centroid),
        ``P_weak`` (3, 4) weak-perspective matrix, and the OpenCV inputs
        ``rvec`` (3,), ``tvec`` (3,), ``K`` (3, 3), ``X_cv`` (n, 1, 3) view of X,
        ``A_weak`` (2, 4).
    """
    import cv2

    import camtheory
    from camtheory.rotations import euler_to_matrix

    if not (isinstance(n, int) and n >= 1):
        raise ValueError(f"n must be an integer >= 1, got {n!r}")
    rng = np.random.default_rng(seed)
    # A 2 x 2 x 2 box about the object origin, seen from about 10 units away.
    X = rng.uniform(-1.0, 1.0, size=(n, 3))
    R = euler_to_matrix(0.1, -0.2, 0.3)
    T = np.array([0.1, -0.2, 10.0])
    cam = camtheory.Camera(0.05, 20000.0, 20000.0, 320.0, 240.0, R, T)
    zbar = float(cam.R[2] @ X.mean(axis=0) + cam.T[2])
    P_weak = cam.projection_matrix("weak_perspective", zbar=zbar)
    rvec, _ = cv2.Rodrigues(np.ascontiguousarray(cam.R))
    return {
        "cam": cam,
        "X": X,
        "P": cam.P.copy(),
        "zbar": zbar,
        "P_weak": P_weak,
        "rvec": rvec.ravel(),
        "tvec": cam.T.copy(),
        "K": cam.W.copy(),
        "X_cv": X.reshape(-1, 1, 3),
        "A_weak": P_weak[:2] / P_weak[2, 3],
    }


def candidates(scene, model):
    """Zero-argument callables to time for one model ("perspective" or "weak_perspective").

    Returns
    -------
    dict of str to callable
        Keys are the names shown in the table; each callable returns its
        pixels with shape (N, 2) (OpenCV's (N, 1, 2) is reshaped, a view).
    """
    import cv2

    from camtheory.camera import project_homogeneous

    cam, X = scene["cam"], scene["X"]
    rvec, tvec, K, X_cv = scene["rvec"], scene["tvec"], scene["K"], scene["X_cv"]
    fns = {"X.copy()": X.copy}
    if model == "perspective":
        P = scene["P"]
        fns["Camera.project"] = lambda: cam.project(X)
        fns["project_homogeneous"] = lambda: project_homogeneous(P, X)
        fns["cv2.projectPoints"] = lambda: cv2.projectPoints(X, rvec, tvec, K, None)[0].reshape(-1, 2)
        fns["cv2.perspectiveTransform"] = lambda: cv2.perspectiveTransform(X_cv, P).reshape(-1, 2)
    elif model == "weak_perspective":
        zbar, P_weak, A_weak = scene["zbar"], scene["P_weak"], scene["A_weak"]
        fns["Camera.project"] = lambda: cam.project(X, "weak_perspective", zbar=zbar)
        fns["project_homogeneous"] = lambda: project_homogeneous(P_weak, X)
        fns["cv2.transform"] = lambda: cv2.transform(X_cv, A_weak).reshape(-1, 2)
        # Full perspective: OpenCV's point projector has no weak-perspective mode (not compared in verify).
        fns["cv2.projectPoints"] = lambda: cv2.projectPoints(X, rvec, tvec, K, None)[0].reshape(-1, 2)
    else:
        raise ValueError(f"model must be 'perspective' or 'weak_perspective', got {model!r}")
    return fns


#: Largest accepted pixel difference between camtheory and OpenCV: image
#: coordinates are O(1e3) pixels, rounding is O(1e-13) of that.
PIXEL_ATOL = 1e-7


#: The candidates of each model that must give the same pixels.
AGREE = {
    "perspective": ("Camera.project", "project_homogeneous", "cv2.projectPoints", "cv2.perspectiveTransform"),
    "weak_perspective": ("Camera.project", "project_homogeneous", "cv2.transform"),
}


def verify(fns, names):
    """Check that the projections `names` of `fns` all give the same pixels.

    Returns
    -------
    float
        The largest absolute pixel difference from the first camtheory result.

    Raises
    ------
    RuntimeError
        If some result differs by more than :data:`PIXEL_ATOL` or has the wrong shape.
    """
    results = {name: np.asarray(fns[name]()) for name in names}
    ref_name = next(iter(results))
    ref = results[ref_name]
    worst = 0.0
    for name, p in results.items():
        if p.shape != ref.shape or p.shape[-1] != 2:
            raise RuntimeError(f"{name} returned shape {p.shape}, {ref_name} returned {ref.shape}")
        diff = float(np.max(np.abs(p - ref))) if p.size else 0.0
        if not diff <= PIXEL_ATOL:
            raise RuntimeError(f"{name} differs from {ref_name} by {diff:.3g} px (> {PIXEL_ATOL:g})")
        worst = max(worst, diff)
    return worst


#: OpenCV's lean path for each model, shown for information. The 20x target is
#: measured against cv2.projectPoints for both models: the lean paths run at a
#: few times the copy floor, so 20x their throughput would be below the floor.
LEAN_REFERENCE = {"perspective": "cv2.perspectiveTransform", "weak_perspective": "cv2.transform"}


def rows_from_times(model, n, times):
    """Table rows of one model from the best times of its candidates (see :func:`candidates`).

    Parameters
    ----------
    model : str
        "perspective" or "weak_perspective".
    n : int
        Number of points (for the section label).
    times : dict of str to float
        Best time in seconds of every candidate of `model`.

    Returns
    -------
    list of benchmarks.report.Row
        For each camtheory function: against cv2.projectPoints (target 20x),
        against OpenCV's lean path (measured only) and against the copy
        floor (target at most 8x).
    """
    section = f"project {n:,} points, {model.replace('_', ' ')}"
    lean = LEAN_REFERENCE[model]
    rows = []
    for subject in ("Camera.project", "project_homogeneous"):
        t = times[subject]
        rows.append(report.Row(section, subject, t, "cv2.projectPoints", times["cv2.projectPoints"], report.VS_OPENCV))
        rows.append(report.Row(section, subject, t, lean, times[lean], None, "OpenCV's lean path"))
        rows.append(report.Row(section, subject, t, "X.copy()", times["X.copy()"], report.VS_COPY))
    return rows


def run(n=1_000_000, repeat=7, seed=0):
    """Time both models on `n` points; return (rows, raw) with raw[model][name] = seconds."""
    import warnings

    scene = make_scene(n, seed)
    rows, raw = [], {}
    with warnings.catch_warnings():
        # Every point is in front of the camera; a warning here would be a bug worth seeing.
        warnings.simplefilter("error")
        for model in ("perspective", "weak_perspective"):
            fns = candidates(scene, model)
            verify(fns, AGREE[model])
            times = best_of(fns, repeat)
            raw[model] = times
            for row in rows_from_times(model, n, times):
                row.extra["fn"] = fns[row.subject]  # for --profile
                rows.append(row)
    return rows, raw


# -- every model, its default references --------------------------------------------------------------


def model_candidates(scene):
    """``Camera.project(X, model)`` for every model with its default references, OpenCV and the copy floor.

    Returns
    -------
    dict of str to callable
        ``"Camera.project <model>"`` for each of camtheory.camera.MODELS,
        ``"cv2.projectPoints"`` and ``"X.copy()"``.
    """
    import cv2

    from camtheory.camera import MODELS

    cam, X = scene["cam"], scene["X"]
    rvec, tvec, K = scene["rvec"], scene["tvec"], scene["K"]
    fns = {"X.copy()": X.copy, "cv2.projectPoints": lambda: cv2.projectPoints(X, rvec, tvec, K, None)[0].reshape(-1, 2)}
    for model in MODELS:
        fns[f"Camera.project {model}"] = lambda model=model: cam.project(X, model)
    return fns


def reference_pixels(cam, X, model):
    """The model's pixels by plain numpy from its matrix: ``lambda (c, r, 1) = P (X, 1)``, X - Xbar for eq. 17.

    An independent check of :meth:`camtheory.Camera.project`, which applies
    the same matrices in blocks and adds the depth rules.
    """
    P = cam.projection_matrix(model, X)
    Xin = X - X.mean(axis=0) if model == "affine" else X
    h = np.column_stack([Xin, np.ones(len(Xin))]) @ P.T
    return h[:, :2] / h[:, 2:]


def verify_models(scene, fns):
    """Every model's pixels against :func:`reference_pixels` to :data:`PIXEL_ATOL`.

    Returns the largest difference; raises RuntimeError beyond it.
    """
    from camtheory.camera import MODELS

    worst = 0.0
    for model in MODELS:
        p, ref = fns[f"Camera.project {model}"](), reference_pixels(scene["cam"], scene["X"], model)
        diff = float(np.max(np.abs(p - ref)))
        if not diff <= PIXEL_ATOL:
            raise RuntimeError(f"Camera.project {model} differs from its reference formula by {diff:.3g} px")
        worst = max(worst, diff)
    return worst


#: The size from which the every-model figures are held to the targets.
MODEL_TARGET_POINTS = 1_000_000


def run_models(n=1_000_000, repeat=7, seed=0):
    """Time every model (default references) on `n` points; return (rows, raw)."""
    import warnings

    scene = make_scene(n, seed)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        fns = model_candidates(scene)
        verify_models(scene, fns)
        times = best_of(fns, repeat)
    section = f"project {n:,} points, every model (default references)"
    # The targets of issue 24 are stated at 1,000,000 points; smaller sizes are measured only.
    vs_opencv, vs_copy = (report.VS_OPENCV, report.VS_COPY) if n >= MODEL_TARGET_POINTS else (None, None)
    rows = []
    for name, t in times.items():
        if not name.startswith("Camera.project"):
            continue
        rows.append(report.Row(section, name, t, "cv2.projectPoints", times["cv2.projectPoints"], vs_opencv,
                               extra={"fn": fns[name]}))
        rows.append(report.Row(section, name, t, "X.copy()", times["X.copy()"], vs_copy, extra={"fn": fns[name]}))
    return rows, times


# -- per call, on a few points ----------------------------------------------------------------------


#: Points per call and calls per round of the per-call figures.
FEW_POINTS = 8
CALLS = 500

#: The per-call figures are measured without target (issue 24 dropped the targets of issue 16:
#: 3x the plain numpy expression, 30 us for a camera); the budget is the reference shown for a camera.
CAMERA_BUDGET_S = 30e-6


def plain_expression(cam, X, model):
    """The model as one numpy expression, its matrix (and reference point) computed beforehand."""
    P = cam.projection_matrix(model, X)
    if model == "perspective":
        A, t = P[:, :3].T.copy(), P[:, 3].copy()

        def plain():
            h = X @ A + t
            return h[:, :2] / h[:, 2:]

        return plain
    A, t, p34 = P[:2, :3].T.copy(), P[:2, 3].copy(), float(P[2, 3])
    if model == "affine":
        Xbar = X.mean(axis=0)
        return lambda: ((X - Xbar) @ A + t) / p34
    return lambda: (X @ A + t) / p34


def per_call_candidates(scene):
    """(camtheory name, callable, reference name, callable or None, target) of every per-call figure."""
    from camtheory import Camera
    from camtheory.camera import MODELS, project_homogeneous

    cam = scene["cam"]
    X = np.ascontiguousarray(scene["X"][:FEW_POINTS])
    out = []
    for model in MODELS:
        out.append((f"Camera.project {model}", lambda model=model: cam.project(X, model),
                    "plain numpy", plain_expression(cam, X, model), None))
    P = cam.P.copy()
    out.append(("project_homogeneous", lambda: project_homogeneous(P, X), "plain numpy",
                plain_expression(cam, X, "perspective"), None))
    args = (cam.f, cam.sx, cam.sy, cam.c0, cam.r0, cam.R.copy(), cam.T.copy())
    out.append(("Camera(...)", lambda: Camera(*args), "30 us", None, None))
    out.append(("Camera.from_euler(...)", lambda: Camera.from_euler(*args[:5], 0.1, -0.2, 0.3, args[6]), "30 us",
                None, None))
    return out


def run_per_call(repeat=7, seed=0):
    """Per-call times on :data:`FEW_POINTS` points (best single call of ``CALLS * repeat``); return (rows, raw)."""
    scene = make_scene(FEW_POINTS, seed)
    rows, raw = [], {}
    for name, ours, ref_name, ref, target in per_call_candidates(scene):
        fns = {name: ours}
        if ref is not None:
            np.testing.assert_allclose(ours(), ref(), rtol=1e-12)  # the same pixels, or the ratio means nothing
            fns[ref_name] = ref
        times = best_single_call(fns, CALLS * repeat)
        raw[name] = times
        ref_s = times.get(ref_name, CAMERA_BUDGET_S)
        rows.append(report.Row(f"per call, {FEW_POINTS} points", name, times[name], ref_name, ref_s, target,
                               extra={"fn": ours}))
    return rows, raw
