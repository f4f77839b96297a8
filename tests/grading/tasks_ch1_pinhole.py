"""Hidden tests of exercise 1: the pinhole camera and the thin lens."""

import numpy as np

from camtheory import pinhole
from camtheory.grading.spec import Case, Group, Misconception, Section, Task, close

EXERCISE = "ch1_pinhole"
TITLE = "The pinhole camera and the thin lens"

PHYSICAL = Section("01_pinhole", "sec-physical-pinhole", "The physical pinhole and its inverted image")
VIRTUAL = Section("01_pinhole", "sec-virtual-pinhole", "The computer-vision model: the image plane in front")
LENS = Section("01_pinhole", "sec-image-distance", "f is an image distance, not the focal length")


def _camera_points(rng, n):
    return np.column_stack([rng.uniform(-1, 1, n), rng.uniform(-1, 1, n), rng.uniform(0.5, 10, n)])


# ---------------------------------------------------------------------------------------------
# Tasks 1 and 2: the physical and the virtual image plane
# ---------------------------------------------------------------------------------------------


def front_cases(rng):
    for n in (1, 5, 40):
        yield Case(args=(_camera_points(rng, n), float(rng.uniform(0.01, 0.1))))
    yield Case(args=(_camera_points(rng, 1)[0], 0.035), note="a single point of shape (3,)")


def front_simple():
    yield Case(args=(np.array([[1.0, 2.0, 1.0]]), 1.0), note="f = 1, zc = 1")
    yield Case(args=(np.array([[2.0, 4.0, 2.0]]), 1.0), note="f = 1, zc = 2")
    yield Case(args=(np.array([[1.0, 2.0, 2.0], [3.0, 0.0, 1.0]]), 2.0), note="f = 2, two points")


def behind_cases(rng):
    behind = _camera_points(rng, 6)
    behind[::2, 2] *= -1
    yield Case(args=(behind, 0.05), note="some points behind the camera (zc < 0)")
    yield Case(args=(-_camera_points(rng, 1)[0], 0.05), note="a single point behind the camera")


def behind_simple():
    yield Case(args=(np.array([[1.0, 2.0, -1.0]]), 1.0), note="f = 1, zc = -1")
    yield Case(args=(np.array([[1.0, 2.0, 1.0], [2.0, 4.0, -2.0]]), 1.0), note="one point in front, one behind")


def projection_bad_cases(rng):
    on_plane = _camera_points(rng, 4)
    on_plane[2, 2] = 0.0
    yield Case(args=(on_plane, 0.05), note="a point with zc = 0")
    yield Case(args=(_camera_points(rng, 3), 0.0), note="f = 0")
    yield Case(args=(_camera_points(rng, 3), -0.05), note="f < 0")


def projection_bad_simple():
    yield Case(args=(np.array([[1.0, 2.0, 0.0]]), 1.0), note="zc = 0")
    yield Case(args=(np.array([[1.0, 2.0, 1.0]]), 0.0), note="f = 0")
    yield Case(args=(np.array([[1.0, 2.0, 1.0]]), -1.0), note="f = -1")


def physical_examples():
    yield Case(args=(np.array([0.2, -0.1, 2.0]), 0.05), note="2 m in front, f = 50 mm")
    yield Case(args=(np.array([[0.2, -0.1, 0.0]]), 0.05), note="zc = 0 raises ValueError")


def virtual_examples():
    yield Case(args=(np.array([[0.2, -0.1, 2.0], [0.0, 0.3, 1.5]]), 0.05))
    yield Case(args=(np.array([[0.2, -0.1, 0.0]]), 0.05), note="zc = 0 raises ValueError")


def _physical(Xc, f):
    return pinhole.image_plane_point(Xc, f, model="physical")


def _virtual(Xc, f):
    return pinhole.image_plane_point(Xc, f, model="virtual")


def physical_virtual_sign(correct):
    def physical_projection(Xc, f):
        return -np.asarray(correct(Xc, f))
    return physical_projection


def physical_no_division(correct):
    def physical_projection(Xc, f):
        U = np.asarray(correct(Xc, f))
        return U * np.asarray(Xc, dtype=float).reshape(-1, 3)[:, 2:]
    return physical_projection


def physical_no_zero_check(correct):
    def physical_projection(Xc, f):
        X = np.asarray(Xc, dtype=float).reshape(-1, 3)
        if not f > 0 or np.all(X[:, 2] != 0):
            return correct(Xc, f)
        with np.errstate(divide="ignore", invalid="ignore"):
            return -f * X[:, :2] / X[:, 2:]
    return physical_projection


def physical_behind_refused(correct):
    def physical_projection(Xc, f):
        if np.any(np.asarray(Xc, dtype=float).reshape(-1, 3)[:, 2] < 0):
            raise ValueError("Xc must not contain points behind the camera")
        return correct(Xc, f)
    return physical_projection


def physical_no_checks(correct):
    def physical_projection(Xc, f):
        X = np.asarray(Xc, dtype=float).reshape(-1, 3)
        with np.errstate(divide="ignore", invalid="ignore"):
            return -f * X[:, :2] / X[:, 2:]
    return physical_projection


def virtual_physical_sign(correct):
    def virtual_projection(Xc, f):
        return -np.asarray(correct(Xc, f))
    return virtual_projection


def virtual_no_division(correct):
    def virtual_projection(Xc, f):
        U = np.asarray(correct(Xc, f))
        return U * np.asarray(Xc, dtype=float).reshape(-1, 3)[:, 2:]
    return virtual_projection


def virtual_no_zero_check(correct):
    def virtual_projection(Xc, f):
        X = np.asarray(Xc, dtype=float).reshape(-1, 3)
        if not f > 0 or np.all(X[:, 2] != 0):
            return correct(Xc, f)
        with np.errstate(divide="ignore", invalid="ignore"):
            return f * X[:, :2] / X[:, 2:]
    return virtual_projection


def virtual_behind_refused(correct):
    def virtual_projection(Xc, f):
        if np.any(np.asarray(Xc, dtype=float).reshape(-1, 3)[:, 2] < 0):
            raise ValueError("Xc must not contain points behind the camera")
        return correct(Xc, f)
    return virtual_projection


def virtual_no_checks(correct):
    def virtual_projection(Xc, f):
        X = np.asarray(Xc, dtype=float).reshape(-1, 3)
        with np.errstate(divide="ignore", invalid="ignore"):
            return f * X[:, :2] / X[:, 2:]
    return virtual_projection


# ---------------------------------------------------------------------------------------------
# Task 3: the thin lens, image distance
# ---------------------------------------------------------------------------------------------


def beyond_focus_cases(rng):
    f = float(rng.uniform(10, 100))
    yield Case(args=(f, float(rng.uniform(1.5 * f, 100 * f))), note="a single distance")
    yield Case(args=(f, rng.uniform(1.1 * f, 1e4 * f, size=7)))
    yield Case(args=(f, rng.uniform(1.1 * f, 50 * f, size=(2, 3))), note="a 2-D array of distances")


def beyond_focus_simple():
    yield Case(args=(1.0, 2.0), note="f = 1, zo = 2")
    yield Case(args=(1.0, 3.0), note="f = 1, zo = 3")
    yield Case(args=(2.0, np.array([4.0, 6.0])), note="f = 2, two distances")


def inside_focus_cases(rng):
    f = float(rng.uniform(10, 100))
    yield Case(args=(f, float(rng.uniform(0.1 * f, 0.9 * f))), note="object inside the focal length")
    yield Case(args=(f, rng.uniform(0.1 * f, 0.9 * f, size=3)), note="objects inside the focal length")


def inside_focus_simple():
    yield Case(args=(1.0, 0.5), note="f = 1, zo = 0.5")
    yield Case(args=(2.0, 1.0), note="f = 2, zo = 1")


def image_distance_bad_cases(rng):
    f = float(rng.uniform(10, 100))
    yield Case(args=(f, np.array([2 * f, f, 3 * f])), note="an object at zo = f")
    yield Case(args=(f, np.array([2 * f, -f])), note="a negative object distance")
    yield Case(args=(f, 0.0), note="zo = 0")
    yield Case(args=(0.0, 100.0), note="f = 0")
    yield Case(args=(-f, 2 * f), note="f < 0")


def image_distance_bad_simple():
    yield Case(args=(1.0, 1.0), note="zo = f = 1")
    yield Case(args=(1.0, 0.0), note="zo = 0")
    yield Case(args=(1.0, -2.0), note="zo = -2")
    yield Case(args=(0.0, 2.0), note="f = 0")


def image_distance_examples():
    yield Case(args=(50.0, 2000.0), note="a 50 mm lens, an object 2 m away")
    yield Case(args=(50.0, 25.0), note="an object inside the focal length: a virtual image")
    yield Case(args=(50.0, 50.0), note="zo = f raises ValueError")


def image_sign_slip(correct):
    def thin_lens_image_distance(f, zo):
        correct(f, zo)  # the same input checks
        zo = np.asarray(zo, dtype=float)
        zi = f * zo / (zo + f)
        return float(zi) if zi.ndim == 0 else zi
    return thin_lens_image_distance


def image_sign_flipped(correct):
    def thin_lens_image_distance(f, zo):
        return -correct(f, zo)
    return thin_lens_image_distance


def image_virtual_refused(correct):
    def thin_lens_image_distance(f, zo):
        zi = correct(f, zo)
        if np.any(np.asarray(zo, dtype=float) < f):
            raise ValueError("zo must be larger than f")
        return zi
    return thin_lens_image_distance


def image_no_focus_check(correct):
    def thin_lens_image_distance(f, zo):
        z = np.asarray(zo, dtype=float)
        if not (f > 0 and np.all(z > 0) and np.any(z == f)):
            return correct(f, zo)
        with np.errstate(divide="ignore", invalid="ignore"):
            zi = f * z / (z - f)
        return float(zi) if zi.ndim == 0 else zi
    return thin_lens_image_distance


def image_no_checks(correct):
    def thin_lens_image_distance(f, zo):
        z = np.asarray(zo, dtype=float)
        with np.errstate(divide="ignore", invalid="ignore"):
            zi = f * z / (z - f)
        return float(zi) if zi.ndim == 0 else zi
    return thin_lens_image_distance


# ---------------------------------------------------------------------------------------------
# Task 4: the thin lens, object distance
# ---------------------------------------------------------------------------------------------


def real_image_cases(rng):
    f = float(rng.uniform(10, 100))
    yield Case(args=(f, float(rng.uniform(1.01 * f, 3 * f))), note="a real image")
    yield Case(args=(f, rng.uniform(1.001 * f, 5 * f, size=6)))


def real_image_simple():
    yield Case(args=(1.0, 2.0), note="f = 1, zi = 2")
    yield Case(args=(1.0, 3.0), note="f = 1, zi = 3")
    yield Case(args=(2.0, np.array([4.0, 6.0])), note="f = 2, two distances")


def virtual_image_cases(rng):
    f = float(rng.uniform(10, 100))
    yield Case(args=(f, -float(rng.uniform(0.5 * f, 5 * f))), note="a virtual image (zi < 0)")
    yield Case(args=(f, -rng.uniform(0.5 * f, 5 * f, size=3)), note="virtual images (zi < 0)")


def virtual_image_simple():
    yield Case(args=(1.0, -1.0), note="f = 1, zi = -1")
    yield Case(args=(2.0, -2.0), note="f = 2, zi = -2")


def object_distance_bad_cases(rng):
    f = float(rng.uniform(10, 100))
    yield Case(args=(f, f), note="zi = f")
    yield Case(args=(f, 0.5 * f), note="0 <= zi < f")
    yield Case(args=(f, np.array([2 * f, 0.0])), note="zi = 0")
    yield Case(args=(-f, 2 * f), note="f < 0")


def object_distance_bad_simple():
    yield Case(args=(1.0, 1.0), note="zi = f = 1")
    yield Case(args=(1.0, 0.5), note="f = 1, zi = 0.5")
    yield Case(args=(1.0, 0.0), note="zi = 0")
    yield Case(args=(-1.0, 2.0), note="f = -1")


def object_distance_examples():
    yield Case(args=(50.0, 2000 * 50 / 1950), note="the image of task 3's example")
    yield Case(args=(50.0, -50.0), note="a virtual image (zi < 0)")
    yield Case(args=(50.0, 25.0), note="0 <= zi < f raises ValueError")


def object_sign_slip(correct):
    def thin_lens_object_distance(f, zi):
        correct(f, zi)  # the same input checks
        zi = np.asarray(zi, dtype=float)
        zo = f * zi / (zi + f)
        return float(zo) if zo.ndim == 0 else zo
    return thin_lens_object_distance


def object_virtual_refused(correct):
    def thin_lens_object_distance(f, zi):
        zo = correct(f, zi)
        if np.any(np.asarray(zi, dtype=float) < 0):
            raise ValueError("zi must be larger than f")
        return zo
    return thin_lens_object_distance


def object_no_range_check(correct):
    def thin_lens_object_distance(f, zi):
        z = np.asarray(zi, dtype=float)
        if not (f > 0 and np.all(z != f) and np.any((z >= 0) & (z < f))):
            return correct(f, zi)
        zo = f * z / (z - f)
        return float(zo) if zo.ndim == 0 else zo
    return thin_lens_object_distance


def object_sign_flipped(correct):
    def thin_lens_object_distance(f, zi):
        return -correct(f, zi)
    return thin_lens_object_distance


def object_no_checks(correct):
    def thin_lens_object_distance(f, zi):
        z = np.asarray(zi, dtype=float)
        with np.errstate(divide="ignore", invalid="ignore"):
            zo = f * z / (z - f)
        return float(zo) if zo.ndim == 0 else zo
    return thin_lens_object_distance


# ---------------------------------------------------------------------------------------------
# Task 5: the relative excess (zi - f) / f
# ---------------------------------------------------------------------------------------------


def near_cases(rng):
    yield from beyond_focus_cases(rng)
    yield from inside_focus_cases(rng)


def near_simple():
    yield Case(args=(1.0, 2.0), note="f = 1, zo = 2")
    yield Case(args=(2.0, 4.0), note="f = 2, zo = 4")
    yield Case(args=(2.0, np.array([3.0, 6.0])), note="f = 2, two distances")
    yield Case(args=(1.0, 0.5), note="f = 1, zo = 0.5")


def far_cases(rng):
    f = float(rng.uniform(10, 100))
    far = f * np.array([1e6, 1e9, 1e12, 1e14])
    yield Case(args=(f, far), note="far objects: avoid cancellation")
    yield Case(args=(f, float(f * 3e13)), note="a very far object")


def far_simple():
    yield Case(args=(1.0, 1e9), note="f = 1, zo = 1e9")
    yield Case(args=(1.0, 1e12), note="f = 1, zo = 1e12")


def excess_examples():
    yield Case(args=(50.0, np.array([2000.0, 5e13])), note="a near and a far object")
    yield Case(args=(50.0, 50.0), note="zo = f raises ValueError")


def excess_cancellation(correct):
    def image_distance_excess(f, zo):
        correct(f, zo)  # the same input checks
        z = np.asarray(zo, dtype=float)
        zi = f * z / (z - f)
        e = (zi - f) / f
        return float(e) if e.ndim == 0 else e
    return image_distance_excess


def excess_not_relative(correct):
    def image_distance_excess(f, zo):
        return correct(f, zo) * f
    return image_distance_excess


def excess_f_over_zo(correct):
    def image_distance_excess(f, zo):
        correct(f, zo)  # the same input checks
        e = f / np.asarray(zo, dtype=float)
        return float(e) if e.ndim == 0 else e
    return image_distance_excess


def excess_sign_slip(correct):
    def image_distance_excess(f, zo):
        correct(f, zo)  # the same input checks
        e = -f / (np.asarray(zo, dtype=float) + f)
        return float(e) if e.ndim == 0 else e
    return image_distance_excess


def excess_no_checks(correct):
    def image_distance_excess(f, zo):
        with np.errstate(divide="ignore", invalid="ignore"):
            e = f / (np.asarray(zo, dtype=float) - f)
        return float(e) if e.ndim == 0 else e
    return image_distance_excess


TASKS = [
    Task("physical_projection", _physical, [
        Group("points in front of the camera", 1, front_cases, front_simple),
        Group("points behind the camera are projected", 0.5, behind_cases, behind_simple),
        Group("zc = 0 or f <= 0 raises ValueError", 0.5, projection_bad_cases, projection_bad_simple),
    ], examples=physical_examples, misconceptions=[
        Misconception("the virtual plane's sign", "Your image is upright, u = f xc / zc: that is the virtual "
                      "plane in front of the hole; on the physical plane behind it u = -f xc / zc.", PHYSICAL,
                      physical_virtual_sign),
        Misconception("no division by zc", "Your image is -f (xc, yc), the same for every depth: similar "
                      "triangles divide by the point's depth, u = -f xc / zc.", PHYSICAL, physical_no_division),
        Misconception("no check of zc = 0", "A point with zc = 0 lies on the plane of the hole and has its "
                      "image at infinity: raise ValueError instead of returning inf or nan.", PHYSICAL,
                      physical_no_zero_check),
        Misconception("points behind the camera refused", "A point with zc < 0 has an image by the same "
                      "formula (no real camera sees it, but the formula holds): project it, do not raise.",
                      PHYSICAL, physical_behind_refused),
        Misconception("no input checks", "Your function returns numbers for f <= 0 and for a point with zc = 0: "
                      "raise ValueError for both (no image plane, or an image at infinity).", PHYSICAL,
                      physical_no_checks),
    ]),
    Task("virtual_projection", _virtual, [
        Group("points in front of the camera", 0.5, front_cases, front_simple),
        Group("points behind the camera are projected", 0.25, behind_cases, behind_simple),
        Group("zc = 0 or f <= 0 raises ValueError", 0.25, projection_bad_cases, projection_bad_simple),
    ], examples=virtual_examples, misconceptions=[
        Misconception("the physical plane's sign", "Your image is inverted, u = -f xc / zc: that is the "
                      "physical plane behind the hole; the virtual plane in front has u = f xc / zc.", VIRTUAL,
                      virtual_physical_sign),
        Misconception("no division by zc", "Your image is f (xc, yc), the same for every depth: the "
                      "projection divides by the point's own depth, u = f xc / zc.", VIRTUAL, virtual_no_division),
        Misconception("no check of zc = 0", "A point with zc = 0 lies on the camera plane and has its image at "
                      "infinity: raise ValueError instead of returning inf or nan.", VIRTUAL,
                      virtual_no_zero_check),
        Misconception("points behind the camera refused", "A point with zc < 0 has an image by the same "
                      "formula (no real camera sees it, but the formula holds): project it, do not raise.",
                      VIRTUAL, virtual_behind_refused),
        Misconception("no input checks", "Your function returns numbers for f <= 0 and for a point with zc = 0: "
                      "raise ValueError for both (no image plane, or an image at infinity).", VIRTUAL,
                      virtual_no_checks),
    ]),
    Task("thin_lens_image_distance", pinhole.thin_lens_image_distance, [
        Group("objects beyond the focal length", 1, beyond_focus_cases, beyond_focus_simple),
        Group("objects inside the focal length: virtual images", 0.5, inside_focus_cases, inside_focus_simple),
        Group("zo = f, zo <= 0 or f <= 0 raises ValueError", 0.5, image_distance_bad_cases,
              image_distance_bad_simple),
    ], examples=image_distance_examples, misconceptions=[
        Misconception("sign slip: 1/zi = 1/f + 1/zo", "Your zi is f zo / (zo + f), which solves 1/zi = 1/f + "
                      "1/zo; the thin lens says 1/f = 1/zo + 1/zi, so zi = f zo / (zo - f).", LENS, image_sign_slip),
        Misconception("sign slip: 1/zi = 1/zo - 1/f", "Your zi has the opposite sign of the right one: "
                      "1/zi = 1/f - 1/zo, so zi = f zo / (zo - f), positive for zo > f.", LENS,
                      image_sign_flipped),
        Misconception("virtual images refused", "An object inside the focal length (0 < zo < f) has a virtual "
                      "image with a negative zi, a valid answer: return it instead of raising.", LENS,
                      image_virtual_refused),
        Misconception("no check of zo = f", "An object at zo = f has its image at infinity: raise ValueError "
                      "instead of returning inf.", LENS, image_no_focus_check),
        Misconception("no input checks", "Your function returns numbers for every input: raise ValueError for "
                      "f <= 0, for zo <= 0 (no real object) and for zo = f (an image at infinity).", LENS,
                      image_no_checks),
    ]),
    Task("thin_lens_object_distance", pinhole.thin_lens_object_distance, [
        Group("real images (zi > f)", 1, real_image_cases, real_image_simple),
        Group("virtual images (zi < 0)", 0.5, virtual_image_cases, virtual_image_simple),
        Group("zi = f, 0 <= zi < f or f <= 0 raises ValueError", 0.5, object_distance_bad_cases,
              object_distance_bad_simple),
    ], examples=object_distance_examples, misconceptions=[
        Misconception("sign slip: 1/zo = 1/f + 1/zi", "Your zo is f zi / (zi + f), which solves 1/zo = 1/f + "
                      "1/zi; the thin lens says 1/f = 1/zo + 1/zi, so zo = f zi / (zi - f).", LENS,
                      object_sign_slip),
        Misconception("virtual images refused", "An image distance zi < 0 is a virtual image of a real object "
                      "inside the focal length: return its zo = f zi / (zi - f) instead of raising.", LENS,
                      object_virtual_refused),
        Misconception("no check of 0 <= zi < f", "For 0 <= zi < f the formula gives zo <= 0, which no real "
                      "object has: raise ValueError instead of returning it.", LENS, object_no_range_check),
        Misconception("sign slip: 1/zo = 1/zi - 1/f", "Your zo has the opposite sign of the right one: "
                      "1/zo = 1/f - 1/zi, so zo = f zi / (zi - f), positive for a real object.", LENS,
                      object_sign_flipped),
        Misconception("no input checks", "Your function returns numbers for every input: raise ValueError for "
                      "f <= 0, for zi = f (an object at infinity) and for 0 <= zi < f (no real object).", LENS,
                      object_no_checks),
    ]),
    Task("image_distance_excess", pinhole.image_distance_excess, [
        Group("near objects", 1, near_cases, near_simple),
        Group("far objects: no cancellation", 0.5, far_cases, far_simple),
        Group("zo = f, zo <= 0 or f <= 0 raises ValueError", 0.5, image_distance_bad_cases,
              image_distance_bad_simple),
    ], compare=close(rtol=1e-9, atol=0.0), examples=excess_examples, misconceptions=[
        Misconception("catastrophic cancellation", "Your excess loses its digits for far objects: zi - f "
                      "subtracts two nearly equal numbers; simplify by hand first, (zi - f) / f = f / (zo - f).",
                      LENS, excess_cancellation),
        Misconception("excess not divided by f", "Your answer is the absolute excess zi - f; the relative "
                      "excess divides it by f: (zi - f) / f = f / (zo - f).", LENS, excess_not_relative),
        Misconception("f / zo for f / (zo - f)", "Your excess is f / zo, which is (zi - f) / zi or the "
                      "far-object approximation; relative to f it is exactly f / (zo - f).", LENS,
                      excess_f_over_zo),
        Misconception("sign slip in the thin lens", "Your excess is -f / (zo + f), from zi = f zo / (zo + f); "
                      "the thin lens gives zi = f zo / (zo - f), so the excess is f / (zo - f).", LENS,
                      excess_sign_slip),
        Misconception("no input checks", "Your excess is right where it exists, but f <= 0, zo <= 0 and zo = f "
                      "must raise ValueError, as in task 3.", LENS, excess_no_checks),
    ]),
]
