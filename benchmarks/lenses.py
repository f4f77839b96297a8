"""Real lenses against OpenCV (issue 26): undistortion, distortion applied, and a calibration with distortion.

Undistorting
    ``camtheory.distortion.undistort_pixels(p, W, k)`` (Newton's method in cache-sized blocks) against
    ``cv2.undistortPoints(p, W, k, P=W)`` at its default criteria (five fixed-point steps), on the same
    observed pixels of a strong barrel lens all over the image. Target: at least as accurate (the residual
    ``|D(x) - x_d|`` of each, and the error against the true ideal pixels, are reported) and within 2x of
    OpenCV's time.
Distortion applied
    ``camtheory.distortion.project_distorted(X, W, R, T, k)`` against ``cv2.projectPoints(X, rvec, T, W, k)``
    on the same points, compared to rounding first. Target: within 2x of OpenCV's time.
Calibration
    Ten views of a checkerboard rendered through the lens (``camtheory.images.render_board_views``), the
    corners detected and rounded to float32 (the type OpenCV takes), then ``camtheory.images.calibrate_lens``
    and ``cv2.calibrateCamera`` (default flags and criteria) on the same corners. Target: the intrinsics and
    the five distortion coefficients agree to 1e-6 relative; the times are measured, without target.
"""

import numpy as np

from benchmarks import report
from benchmarks._timing import best_of

#: The lens of the benchmark (OpenCV's order) and its camera: strong barrel distortion on a 640 x 480 image.
LENS = np.array([-0.28, 0.07, 0.001, -0.0005, 0.01])
W = np.array([[800.0, 0.0, 320.0], [0.0, 780.0, 240.0], [0.0, 0.0, 1.0]])

WITHIN_2X = report.Target(1 / 2, "<= 2x OpenCV's time")
#: The calibration's agreement target (relative, every intrinsic and coefficient).
CALIBRATION_RTOL = 1e-6


def undistort_rows(n, repeat, seed=0):
    """Undistorting `n` pixels: the timing row, with both residuals and errors in its note."""
    import cv2

    from camtheory import distortion

    rng = np.random.default_rng(seed)
    xn = rng.uniform([-0.4, -0.3], [0.4, 0.3], (n, 2))  # the ideal normalised points: the whole 640 x 480 image
    truth = distortion.to_pixels(xn, W)
    p = distortion.to_pixels(distortion.distort(xn, LENS), W)
    p_cv = p.reshape(-1, 1, 2)
    fns = {
        "undistort_pixels": lambda: distortion.undistort_pixels(p, W, LENS),
        "cv2.undistortPoints": lambda: cv2.undistortPoints(p_cv, W, LENS, P=W).reshape(-1, 2),
    }
    ours, theirs = fns["undistort_pixels"](), fns["cv2.undistortPoints"]()

    def residual(ideal):  # |D(x) - x_d| in pixels: how far the answer's distorted image is from the observation
        back = distortion.to_pixels(distortion.distort(distortion.normalize_pixels(ideal, W), LENS), W)
        return float(np.abs(back - p).max())

    res_ours, res_cv = residual(ours), residual(theirs)
    err_ours, err_cv = float(np.abs(ours - truth).max()), float(np.abs(theirs - truth).max())
    times = best_of(fns, repeat)
    accurate = res_ours <= res_cv and err_ours <= err_cv
    note = (f"largest residual: camtheory {res_ours:.1e} px, OpenCV {res_cv:.1e} px; largest error: camtheory "
            f"{err_ours:.1e} px, OpenCV {err_cv:.1e} px; at least as accurate: {'met' if accurate else '**missed**'}")
    section = f"undistort {n:,} pixels (k1 = {LENS[0]:g}, 640 x 480)"
    return [report.Row(section, "undistort_pixels", times["undistort_pixels"], "cv2.undistortPoints (default criteria)",
                       times["cv2.undistortPoints"], WITHIN_2X, note, {"fn": fns["undistort_pixels"]})]


def distort_rows(n, repeat, seed=0):
    """Projecting `n` points through the lens: camtheory against cv2.projectPoints with the coefficients."""
    import cv2

    from camtheory import distortion
    from camtheory.rotations import euler_to_matrix

    rng = np.random.default_rng(seed)
    R, T = euler_to_matrix(0.1, -0.2, 0.05), np.array([0.1, 0.2, 1.0])
    X = np.column_stack([rng.uniform(-2, 2, (n, 2)), rng.uniform(4, 6, n)])
    rvec = cv2.Rodrigues(R)[0]
    fns = {
        "project_distorted": lambda: distortion.project_distorted(X, W, R, T, LENS),
        "cv2.projectPoints": lambda: cv2.projectPoints(X, rvec, T, W, LENS)[0].reshape(-1, 2),
    }
    diff = float(np.abs(fns["project_distorted"]() - fns["cv2.projectPoints"]()).max())
    if not diff < 1e-6:
        raise RuntimeError(f"project_distorted differs from cv2.projectPoints by {diff:.3g} px")
    times = best_of(fns, repeat)
    section = f"distort {n:,} points (project through the lens)"
    return [report.Row(section, "project_distorted", times["project_distorted"], "cv2.projectPoints (with coefficients)",
                       times["cv2.projectPoints"], WITHIN_2X, f"same pixels to {diff:.0e} px",
                       {"fn": fns["project_distorted"]})]


def calibration_rows(n_views=10, repeat=3, seed=0):
    """A synthetic calibration from rendered views: camtheory against cv2.calibrateCamera on the same corners."""
    import cv2

    from camtheory import images

    views = images.board_views(n_views, seed=seed)
    pictures = images.render_board_views(views, seed=seed)
    X32, p32 = [], []
    for i, picture in enumerate(pictures):
        index, p = images.detect_board(picture, views.pixels(i))
        X32.append(views.X[index].astype(np.float32))
        p32.append(p.astype(np.float32))
    X64, p64 = [x.astype(float) for x in X32], [p.astype(float) for p in p32]
    size = pictures[0].shape[::-1]
    fns = {
        "calibrate_lens": lambda: images.calibrate_lens(X64, p64),
        "cv2.calibrateCamera": lambda: cv2.calibrateCamera(X32, p32, size, None, None),
    }
    ours, theirs = fns["calibrate_lens"](), fns["cv2.calibrateCamera"]()
    a = np.array([ours.W[0, 0], ours.W[1, 1], ours.W[0, 2], ours.W[1, 2], *ours.coefficients])
    b = np.array([theirs[1][0, 0], theirs[1][1, 1], theirs[1][0, 2], theirs[1][1, 2], *np.ravel(theirs[2])])
    relative = float(np.max(np.abs(a - b) / np.abs(b)))
    times = best_of(fns, repeat)
    note = (f"intrinsics and coefficients agree to {relative:.1e} relative (target {CALIBRATION_RTOL:g}: "
            f"{'met' if relative <= CALIBRATION_RTOL else '**missed**'}); rms {ours.rms:.4f} px against "
            f"{theirs[0]:.4f} px; {sum(len(x) for x in X32)} corners")
    section = f"calibrate from {n_views} rendered views with distortion"
    return [report.Row(section, "calibrate_lens", times["calibrate_lens"], "cv2.calibrateCamera",
                       times["cv2.calibrateCamera"], None, note, {"fn": fns["calibrate_lens"]})]


def run(n=1_000_000, repeat=7, seed=0):
    """Every lens figure; returns (rows, None)."""
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")  # every point is in front and invertible: a warning would be a bug
        rows = undistort_rows(n, repeat, seed) + distort_rows(n, repeat, seed)
    rows += calibration_rows(seed=seed)
    return rows, None
