"""The calibration object of chapter 8: three checkerboards at right angles, and the camera that sees them."""

from typing import NamedTuple

import numpy as np

from camtheory._validate import as_array, as_positive_int, as_scalar
from camtheory.camera import Camera
from camtheory.frames import look_at
from camtheory.images.render import Face, checkerboard

__all__ = ["Rig", "calibration_rig", "rig_camera"]


class Rig(NamedTuple):
    """A calibration object: checkerboard faces and their known inner corners.

    Attributes
    ----------
    faces : list of Face
    X : ndarray, shape (N, 3)
        Inner corners (where four squares meet), object frame.
    face : ndarray of int, shape (N,)
        Index of the face each corner lies on.
    ab : ndarray, shape (N, 2)
        Plane coordinates of each corner on its face (integers times the square size).
    """

    faces: list
    X: np.ndarray
    face: np.ndarray
    ab: np.ndarray

    def subset(self, faces):
        """The rig restricted to the listed face indices (renumbered 0, 1, ...)."""
        keep = [int(i) for i in faces]
        mask = np.isin(self.face, keep)
        renumber = {old: new for new, old in enumerate(keep)}
        return Rig([self.faces[i] for i in keep], self.X[mask], np.array([renumber[i] for i in self.face[mask]]),
                   self.ab[mask])


def calibration_rig(n=6, square=1.0, texels=32, gains=(1.0, 0.85, 0.7)):
    """Three checkerboards at right angles: the floor z = 0 and the walls x = 0 and y = 0.

    The inside of a box corner. A camera inside the octant x, y, z > 0 sees
    all three faces without any face hiding another. Each face has
    ``n x n`` squares of side `square`; its ``(n - 1)^2`` inner corners are
    the calibration points (the corners on the border are not X-junctions).

    Parameters
    ----------
    n : int
        Squares per side of each face, at least 2.
    square : float
        Side of a square, object units.
    texels : int
        Texels per square side.
    gains : sequence of 3 floats
        Brightness of each face (floor, wall x = 0, wall y = 0), as under a
        light that strikes them differently.

    Returns
    -------
    Rig
    """
    n = as_positive_int(n, "n")
    if n < 2:
        raise ValueError(f"n must be at least 2 (a face needs inner corners), got {n}")
    square = as_scalar(square, "square", positive=True)
    gains = as_array(gains, "gains", (3,), allow_batch=False)
    L = n * square
    o = np.zeros(3)
    ex, ey, ez = np.eye(3)
    axes = [(ex, ey), (ey, ez), (ex, ez)]  # floor, wall x = 0, wall y = 0
    tex = checkerboard(n, n, texels)
    faces, X, face_index, AB = [], [], [], []
    g = np.arange(1, n) * square
    ab = np.stack(np.meshgrid(g, g), axis=-1).reshape(-1, 2)
    for i, ((e1, e2), gain) in enumerate(zip(axes, gains)):
        face = Face.make(gain * tex, o, e1, e2, (L, L))
        faces.append(face)
        X.append(face.point(ab))
        face_index.append(np.full(len(ab), i))
        AB.append(ab)
    return Rig(faces, np.vstack(X), np.concatenate(face_index), np.vstack(AB))


def rig_camera(dolly=1.0, *, fsx=700.0, fsy=680.0, c0=283.5, r0=206.2, direction=(1.0, 0.8, 0.75),
               distance=17.5, target=(2.4, 2.4, 2.0), roll=np.radians(6.0)):
    """The chapter's camera looking into the calibration rig's corner.

    ``dolly`` moves the camera back along its line of sight and zooms in by
    the same factor (a "dolly zoom"): the rig keeps its size in the image,
    while its relative depth spread shrinks as ``1 / dolly``.

    Parameters
    ----------
    dolly : float
        Distance and image distance multiplier, >= 1 keeps the camera outside the rig.
    fsx, fsy, c0, r0 : float
        Interior parameters at ``dolly = 1`` (f = 1, so sx = fsx, sy = fsy).
    direction : array_like, shape (3,)
        Direction from the target to the camera.
    distance : float
        Distance from the target at ``dolly = 1``.
    target : array_like, shape (3,)
        Point on the optical axis.
    roll : float
        Turn about the optical axis, radians (a small roll keeps the rig's
        planes from being tilted exactly about an image axis).

    Returns
    -------
    camtheory.camera.Camera
    """
    dolly = as_scalar(dolly, "dolly", positive=True)
    direction = as_array(direction, "direction", (3,), allow_batch=False)
    target = as_array(target, "target", (3,), allow_batch=False)
    eye = target + dolly * as_scalar(distance, "distance", positive=True) * direction / np.linalg.norm(direction)
    R, T = look_at(eye, target, roll=roll)
    return Camera(dolly, fsx, fsy, c0, r0, R, T)
