"""camtheory: camera projection models, numeric core.

``import camtheory`` loads numpy only. The symbolic derivations
(:mod:`camtheory.symbolic`, sympy), the figures (:mod:`camtheory.figures`,
matplotlib and pyvista), the image tools (:mod:`camtheory.images`,
scikit-image) and the grader (:mod:`camtheory.grading`) are imported only
when asked for.

The numeric modules follow the chapters of the book:

===============================  ===============================================
:mod:`camtheory.pinhole`         the physical and the virtual pinhole, thin lens
:mod:`camtheory.frames`          object, camera, image and row-column frames
:mod:`camtheory.camera`          W, M, P = W M and the :class:`Camera`
:mod:`camtheory.projective`      points at infinity, vanishing points, the centre, rays
:mod:`camtheory.approximations`  weak perspective, orthographic, ...
:mod:`camtheory.affine`          the affine camera and :class:`AffineCamera`
:mod:`camtheory.rotations`       Euler angles, Rodrigues, quaternions
:mod:`camtheory.invariants`      cross ratio, pencils, Chasles' theorem
:mod:`camtheory.conics`          conics: build, fit, test points on them
:mod:`camtheory.homographies`    homographies applied to points and conics
:mod:`camtheory.distortion`      lens distortion: Brown-Conrady, fisheye, inverses
:mod:`camtheory.finite`          the finite camera; P on lines, conics, quadrics
:mod:`camtheory.poses`           poses in SE(3), other Euler angles, exp and log
===============================  ===============================================

Shared by them, private: ``_validate`` (input checks), ``_depth`` (the depth
rules of every projection), ``_numeric`` (float64 range, cache-sized blocks).
"""

from camtheory import (
    affine,
    approximations,
    camera,
    conics,
    distortion,
    finite,
    frames,
    homographies,
    invariants,
    pinhole,
    poses,
    projective,
    rotations,
)
from camtheory.affine import AffineCamera
from camtheory.camera import Camera
from camtheory.frames import BehindCameraWarning
from camtheory.rotations import GimbalLockWarning

__version__ = "0.1.0"

__all__ = [
    "AffineCamera",
    "BehindCameraWarning",
    "Camera",
    "GimbalLockWarning",
    "affine",
    "approximations",
    "camera",
    "conics",
    "distortion",
    "finite",
    "frames",
    "homographies",
    "invariants",
    "pinhole",
    "poses",
    "projective",
    "rotations",
]
