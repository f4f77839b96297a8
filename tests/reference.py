"""The reference scenes of the tests, declared once.

* The chapter tests (test_frames, test_camera, test_approximations, test_affine) photograph with
  the reference camera: interior parameters ``F, SX, SY, C0, ROW0`` (f in mm, sx and sy in
  pixels/mm, the principal point in pixels) and the rotation ``R0``, placed ``T_NEAR`` (6 units
  away) or ``T_FAR`` (20 units away, where the linear models are close to perspective).
* The input matrix of test_adversarial and the hostile-input sections of the chapter tests use
  the matrix scene: the same interior parameters, the rotation ``MATRIX_R``, the points
  ``MATRIX_X`` and a few conics, quaternions and homographies.

Test modules import these values (``from reference import F, SX``), because parametrize lists
need them when the module is imported; tests/conftest.py holds the fixtures. (They are not
declared in conftest.py itself: with tests/grading/conftest.py in the tree, ``from conftest
import ...`` finds whichever conftest pytest imported last.)
"""

import numpy as np
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from camtheory import invariants, rotations
from camtheory.camera import MODELS, Camera

#: Interior parameters of every reference camera: f (mm), sx, sy (pixels/mm), c0, r0 (pixels).
F, SX, SY, C0, ROW0 = 8.0, 110.0, 105.0, 320.0, 240.0

#: Rotation of the reference camera (scipy, an oracle independent of camtheory.rotations).
R0 = Rotation.from_rotvec([0.4, -0.3, 0.2]).as_matrix()
#: Translations: the object origin 6 and 20 units in front of the camera.
T_NEAR = np.array([0.2, -0.1, 6.0])
T_FAR = np.array([0.7, -0.4, 20.0])

#: The projection models other than perspective (all with a constant depth p34).
LINEAR_MODELS = MODELS[1:]

#: Hypothesis: a nonzero quaternion (normalised by the consumer), i.e. a random rotation.
quaternions = st.lists(st.floats(-1, 1), min_size=4, max_size=4).filter(lambda q: np.linalg.norm(q) > 0.1)


def reference_camera(T=T_NEAR, R=R0):
    """The reference camera at pose (R, T)."""
    return Camera(F, SX, SY, C0, ROW0, R, T)


def points_in_front(rng, n=20, R=R0, T=T_NEAR):
    """n random points of the cube [-1, 1]^3, all in front of the camera at (R, T) (checked)."""
    X = rng.uniform(-1, 1, size=(n, 3))
    assert np.all(X @ R[2] + T[2] > 0)
    return X


# -- the matrix scene ---------------------------------------------------------------------------

MATRIX_R = rotations.euler_to_matrix(0.3, -0.2, 0.1)
MATRIX_T = T_NEAR
MATRIX_CAMERA = Camera(F, SX, SY, C0, ROW0, MATRIX_R, MATRIX_T)
MATRIX_X = np.array([[0.1, 0.2, 0.3], [-0.4, 0.5, -0.6], [0.7, -0.8, 0.9], [0.3, 0.3, -0.2], [-0.5, -0.1, 0.4]])
P_AFFINE = MATRIX_CAMERA.projection_matrix("weak_perspective", MATRIX_X)
Q0 = np.array([0.9, 0.1, -0.3, 0.2])
ELLIPSE = invariants.conic_from_ellipse([0.5, -0.2], [2.0, 1.0], 0.3)
ON_ELLIPSE = invariants.ellipse_points([0.5, -0.2], [2.0, 1.0], 0.3, [0.1, 1.3, 2.2, 3.9, 5.1])
H0 = np.array([[1.0, 0.2, 0.1], [0.1, 0.9, -0.2], [0.05, 0.02, 1.0]])
#: A pencil: centre O and four points A..D, cross ratio 2.
FAN = [np.array(v) for v in ([0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [-1.0, 1.0])]
