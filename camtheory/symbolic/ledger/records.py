r"""The claims ledger of the source notes, as data: one :class:`Record` per claim, in the order of the notes.

Each record names where the claim is in the notes (the locations of :mod:`.notes_index`), restates the claim
in the book's own words (or gives the equation, which is a fact), gives the verdict and the check that decides
it. The errata of :mod:`camtheory.symbolic.errata` are the records of verdict ``"erratum"``: their claim is
the erratum's paraphrase of the notes and their check is the erratum's proof.

Checks
    ``"camtheory.symbolic.<module>.<function>"``: a sympy proof that returns True;
    ``"tests/<file>.py::<test>"``: a test of the suite (run by ``make test``) that decides a numeric claim;
    ``"erratum:<id>"``: the proof of the erratum of that id.
    Records of verdict ``"definition"`` or ``"not checkable"`` may name no check; a definition that the code
    adopts names the test showing it does.
"""

from dataclasses import dataclass

__all__ = ["VERDICTS", "Record", "RECORDS", "ERRATUM_LOCATIONS"]

#: The verdicts a record can have.
VERDICTS = ("checked", "erratum", "definition", "not checkable")

S = "camtheory.symbolic."
PIN = "camtheory.symbolic.pinhole.check_pinhole"
LENS = "camtheory.symbolic.pinhole.check_thin_lens"
COL = "camtheory.symbolic.collinearity.check_collinearity"
HOM = "camtheory.symbolic.homogeneous.check_homogeneous"
WEAK = "camtheory.symbolic.approximations.check_weak_perspective"
ORTH = "camtheory.symbolic.approximations.check_orthographic"
SORTH = "camtheory.symbolic.approximations.check_scaled_orthographic"
PARA = "camtheory.symbolic.approximations.check_paraperspective"
ERR = "camtheory.symbolic.approximations.check_approximation_error"
TAY = "camtheory.symbolic.affine.check_taylor"
EQ17 = "camtheory.symbolic.affine.check_eq17"
NONP = "camtheory.symbolic.affine.check_non_perspective"
ROT = "camtheory.symbolic.rotations.check_rotations"
ROD = "camtheory.symbolic.rotations.check_rodrigues"
QUAT = "camtheory.symbolic.rotations.check_quaternion"
EUL = "camtheory.symbolic.rotations.check_euler_orthonormal"
PENCIL = "camtheory.symbolic.invariants.check_pencil"
LINE = "camtheory.symbolic.invariants.check_perspective_line"
CHASLES = "camtheory.symbolic.invariants.check_chasles"


@dataclass(frozen=True)
class Record:
    """One claim of the notes.

    Attributes
    ----------
    id : str
        Stable identifier (the erratum's id for an erratum; otherwise derived from the first location).
    locations : tuple of str
        Where the claim is: locations of :data:`camtheory.symbolic.ledger.notes_index.ENTRIES`.
    claim : str
        The claim, restated (markdown, math in ``$...$``).
    verdict : str
        One of :data:`VERDICTS`.
    check : str
        What decides it (see the module docstring); may be "" for a definition or a claim that cannot be checked.
    """

    id: str
    locations: tuple
    claim: str
    verdict: str
    check: str = ""

    def __post_init__(self):
        if self.verdict not in VERDICTS:
            raise ValueError(f"verdict must be one of {VERDICTS}, got {self.verdict!r}")
        if not self.locations or not all(isinstance(x, str) and x for x in self.locations):
            raise ValueError(f"record {self.id!r}: locations must be a non-empty tuple of strings, got {self.locations!r}")
        if self.verdict in ("checked", "erratum") and not self.check:
            raise ValueError(f"record {self.id!r}: a {self.verdict!r} record needs a check")


def _slug(location):
    out = "".join(ch.lower() if ch.isalnum() else "-" for ch in location)
    while "--" in out:
        out = out.replace("--", "-")
    return out.strip("-")


def _r(locations, claim, verdict, check="", suffix=""):
    locations = (locations,) if isinstance(locations, str) else tuple(locations)
    return Record(_slug(locations[0]) + suffix, locations, claim, verdict, check)


CV = "The Computer Vision Camera Model"
WPP = "Weak Perspective Projection"
OP = "Orthographic Projection"
BCO = "Between camera frame (C_c) and object frame (C_o)"
BIC = "Between image frame (C_i) and camera frame (C_c)"
BIR = "Between image frame (C_i) and row-col frame (C_p) (spatial quantization process)"
HFP = "Homogeneous system: full perspective"
FPP = "Full Perspective Projection Camera Model"
WPC = "Weak Perspective Camera Model"
OPC = "Orthographic Projection Camera Model"
AFF = "Affine Camera Model"
TAYH = r"First order Talyor expansion wrt to $\bar{\mathbf{X}}$"
NFP = "Non-full perspective Projection Camera Model"
EUL1 = "Rotation Matrix Representation: Euler angles"
EUL2 = EUL1 + " [2]"
GEN = "Rotation Matrix: Rotation by a general axis"
QR = r"Quaternion Representation of \mathbf{R}"
ORTHO = "R's Orthnormality"
PPI = "Perspective Projection Invariants"

#: Where each erratum of :data:`camtheory.symbolic.errata.ERRATA` sits in the notes.
ERRATUM_LOCATIONS = {
    "focal-length": (f"{CV} s3", f"{CV} s4", f"{BIC} s3"),
    "weak-perspective-rule": (f"{WPP} s1", f"{WPP} s2"),
    "orthographic-telephoto": (f"{OP} s1", f"{OP} s2"),
    "paraperspective-direction": (f"{OP} s6",),
    "two-lambdas": (f"{BIC} s3", "Homogeneous system: perspective projection s1",
                    "Homogeneous system: perspective projection s2"),
    "det-wr": (f"{HFP} s5",),
    "eq10-point-dependent": (f"{FPP} s1", "eq. 10"),
    "eq13-zbar": (f"{WPC} [2] s2",),
    "orthographic-f-over-zc": (f"{OPC} s2", f"{OPC} s3"),
    "eq17-coordinates": ("eq. 17",),
    "taylor-r3-transpose": (f"{TAYH} d1",),
    "affine-is-not-taylor": (f"{AFF} [2] s1", f"{AFF} [2]"),
    "M-parameter-count": (f"{NFP} s7", f"{NFP} s13"),
    "euler-frame-vs-point": (f"{EUL1} s2", f"{EUL2} d2", f"{EUL2} d3", f"{EUL2} d4"),
    "euler-order": (f"{EUL2} s1", f"{EUL2} d1"),
    "pan-tilt-swing": (f"{EUL2} s2",),
    "quaternion-sign": (f"{QR} s3", f"{QR} d2"),
    "orthonormal-det": (f"{ORTHO} s1", f"{ORTHO} d1"),
    "interior-parameters": ("Interior Camera Parameters s1", "Interior Camera Parameters s3"),
    "camera-position": ("Exterior Camera Parameters s2",),
    "lines-through-centre": (f"{PPI} s4",),
    "conic-type": (f"{PPI} s5",),
    "ground-plane-five-points": ("Cross ratios for pencil lines s1",),
    "cross-ratio-signed": (f"{PPI} s7", f"{PPI} d1"),
    "chasles-distinct": ("Cross ratios for conic points s1",),
}

#: Every claim of the notes that is not an erratum (the errata are added by :mod:`camtheory.symbolic.ledger`).
RECORDS = (
    # ---- opening and the pinhole camera (chapter 1)
    _r("Camera Projection Models", "Heading: the notes are about camera projection models.", "definition"),
    _r("Camera Projection Models s1", "Scope: a camera projection model relates an image point to the coordinates of "
       "the 3-D point it shows.", "definition"),
    _r("Camera Projection Models s2", "Scope: the models covered are full perspective, weak perspective, affine and "
       "orthographic projection (the notes mention scaled orthographic and para-perspective later; camtheory has all six).",
       "definition", "tests/test_camera.py::test_models_constant"),
    _r("The Pinhole Camera Model (cont'd)", "Heading of a figure slide on the pinhole camera.", "definition"),
    _r("The Pinhole Camera Model", "Heading: the physical pinhole camera, image plane behind the centre of projection.",
       "definition"),
    _r(("The Pinhole Camera Model s1", "The Pinhole Camera Model d1"),
       r"Similar triangles give the inverted image of the physical pinhole, $u = -f x_c/z_c$, $v = -f y_c/z_c$.",
       "checked", PIN),
    _r("The Computer Vision Camera Model", "Heading: the computer-vision model, image plane in front of the centre.",
       "definition"),
    _r(f"{CV} d1", r"With the image plane in front of the centre, $u = f x_c/z_c$, $v = f y_c/z_c$ (no sign flip).",
       "checked", PIN),
    _r(f"{CV} s1", r"Naming: the factor $f/z_c$ is called the isotropic scaling, one scale for both image axes.",
       "definition",
       "tests/test_pinhole.py::test_image_scales_with_f_and_inversely_with_depth"),
    _r(f"{CV} s2", "Full perspective projection is not linear in the 3-D coordinates (it divides by the depth).",
       "checked", "tests/test_pinhole.py::test_image_scales_with_f_and_inversely_with_depth"),
    _r(f"{CV} s4", "The image distance is close to the focal length for far objects (thin lens).", "checked", LENS),
    # ---- early sketch of the approximations (chapter 4)
    _r(WPP, "Heading: weak perspective projection.", "definition"),
    _r((f"{WPP} d1", f"{WPP} d2"), r"Weak perspective replaces each depth by the mean depth: "
       r"$u \approx f x_c/\bar z_c$, $v \approx f y_c/\bar z_c$.", "checked", WEAK),
    _r(f"{WPP} s3", "With one common scale factor for all points the projection becomes linear.", "checked",
       "tests/test_approximations.py::test_weak_perspective_is_one_common_scale_f_over_zbar"),
    _r(OP, "Heading: orthographic projection.", "definition"),
    _r(f"{OP} s1", r"Orthographic projection is $u = x_c$, $v = y_c$: rays parallel to the optical axis.", "checked",
       ORTH),
    _r(f"{OP} s3", "Naming: this model is called orthographic projection.", "definition"),
    _r(f"{OP} s4", "Orthographic projection is a special case of scaled orthographic projection: scale $s = 1$.",
       "checked", SORTH),
    _r(f"{OP} s4", "Orthographic projection is also a special case of para-perspective: with the centroid on the optical "
       "axis para-perspective is weak perspective, and weak perspective with $f/\\bar z_c = 1$ is orthographic.",
       "checked", PARA, suffix="-paraperspective"),
    _r(f"{OP} s5", "Scaled orthographic projection multiplies the orthographic image by one constant scale $s$.",
       "checked", SORTH),
    _r(f"{OP} s6", "Para-perspective projection projects along parallel lines (then scales).", "checked", PARA),
    # ---- frames and the collinearity equations (chapter 2)
    _r("Perspective projection geometry", "Heading of the figure of the projection geometry.", "definition"),
    _r("Figure 1: Perspective projection geometry", "Caption of the notes' figure of the four frames.", "definition"),
    _r("Notations", "Heading: notation.", "definition"),
    _r(("Notations s1", "Notations s2"), r"Notation: $P = (x, y, z)$ object point, $U = (u, v)$ image point, "
       r"$X_c = (x_c, y_c, z_c)$ camera coordinates, $p = (c, r)$ pixel (column, row).", "definition"),
    _r("Projection Process", "Heading: the chain of frames from a 3-D point to a pixel.", "definition"),
    _r("Projection Process s1", "A pixel $(c, r)$ is produced from $(x, y, z)$ by a chain of frame changes.",
       "checked", "tests/test_frames.py::test_collinearity_equals_the_chain_of_eqs_1_to_4"),
    _r("Relationships between different frames", "Heading: the maps between the frames.", "definition"),
    _r(BCO, "Heading: object frame to camera frame.", "definition"),
    _r("eq. 1", r"Eq. 1: $X_c = R X + T$.", "checked", "tests/test_frames.py::test_eq1_object_to_camera_is_R_X_plus_T_point_by_point"),
    _r((f"{BCO} s1", f"{BCO} s2"), r"$X$ holds the object-frame coordinates; $R$ is a rotation, $T$ a translation.",
       "definition"),
    _r((f"{BCO} s3", f"{BCO} s4"), r"$R$ and $T$ give the object frame's orientation and position in the camera frame "
       "(the pose of the object).", "checked", "tests/test_frames.py::test_object_origin_lands_on_T_and_single_point_shape"),
    _r((f"{BCO} s5", f"{BCO} d1", f"{BCO} s6", f"{BCO} d2"), r"$R$ written by entries $r_{ij}$ and by rows "
       r"$\mathbf{r}_i$, $T = (t_x, t_y, t_z)$.", "definition"),
    _r((f"{BCO} s7", "eq. 2"), "Eq. 2: eq. 1 written entry by entry.", "checked",
       "tests/test_frames.py::test_eq2_entries_written_out"),
    _r(BIC, "Heading: camera frame to image frame.", "definition"),
    _r((f"{BIC} d1", f"{BIC} d2"), r"Perspective projection $u = f x_c/z_c$, $v = f y_c/z_c$.", "checked", PIN),
    _r("eq. 3", r"Eq. 3: $X_c = \lambda (u, v, f)^T$ with $\lambda = z_c/f$.", "checked", HOM),
    _r("Relationships between different frames (cont'd)", "Heading (continued): the maps between the frames.",
       "definition"),
    _r(BIR, "Heading: image frame to pixel frame (quantisation).", "definition"),
    _r("eq. 4", r"Eq. 4: $(c, r) = \mathrm{diag}(s_x, s_y)(u, v) + (c_0, r_0)$.", "checked",
       "tests/test_frames.py::test_eq4_pixel_is_scaled_and_shifted"),
    _r((f"{BIR} s1", f"{BIR} s2"), r"$s_x$, $s_y$ are pixels per unit length; $(c_0, r_0)$ is the principal point in "
       "pixels.", "checked", "tests/test_frames.py::test_principal_point_is_the_image_of_the_optical_axis"),
    _r("Collinearity Equations", "Heading: the collinearity equations.", "definition"),
    _r(("Collinearity Equations s1", "Collinearity Equations d1", "Collinearity Equations d2"),
       "Combining eqs. 1-4 gives the collinearity equations for $c$ and $r$.", "checked", COL),
    # ---- homogeneous coordinates and P = W M (chapter 3)
    _r("Homogeneous Coordinate System", "Heading: homogeneous coordinates.", "definition"),
    _r(("Homogeneous Coordinate System d1", "Homogeneous Coordinate System d2"),
       "Homogeneous coordinates append a 1 to a pixel and to a 3-D point.", "definition"),
    _r("Homogeneous system: perspective projection", "Heading: perspective projection in homogeneous form.",
       "definition"),
    _r("eq. 5", r"Eq. 5: $\lambda (u, v, 1)^T = \mathrm{diag}(f, f, 1) X_c$ with $\lambda = z_c$.", "checked", HOM),
    _r("Homogeneous System: Spatial Quantization", "Heading: quantisation in homogeneous form.", "definition"),
    _r(("Homogeneous System: Spatial Quantization s1", "eq. 6"), "Eq. 6: eq. 4 as a $3\\times3$ matrix acting on "
       "$(u, v, 1)$.", "checked", "tests/test_camera.py::test_eq6_homogeneous_quantisation_matrix"),
    _r("Homogeneous system: quantization + projection", "Heading: quantisation and projection together.",
       "definition"),
    _r(("Homogeneous system: quantization + projection s1", "eq. 7", "Homogeneous system: quantization + projection s2"),
       r"Eq. 7: eq. 5 into eq. 6 gives $\lambda (c, r, 1)^T = W X_c$, $\lambda = z_c$.", "checked", HOM),
    _r("Homogeneous system: Affine Transformation", "Heading: the pose as a $3\\times4$ matrix.", "definition"),
    _r(("Homogeneous system: Affine Transformation s1", "eq. 8"), r"Eq. 8: $X_c = (R\;\;T)(X, 1)^T$.", "checked",
       "tests/test_camera.py::test_eq8_exterior_matrix_acts_like_eq1"),
    _r(HFP, "Heading: the full perspective projection matrix.", "definition"),
    _r((f"{HFP} s1", "eq. 9"), "Eq. 9: eq. 8 into eq. 7 gives $P$ in block form.", "checked", HOM),
    _r(f"{HFP} s2", r"$\mathbf{r}_i$ are the rows of $R$, $\lambda = z_c$, and $P$ is called the projection matrix.",
       "checked", "tests/test_camera.py::test_eq9_lambda_is_the_depth"),
    _r((f"{HFP} d1", f"{HFP} d2", f"{HFP} d3"), r"$P = W M$ with $W$ the intrinsic matrix and $M = (R\;\;T)$.",
       "checked", HOM),
    _r(f"{HFP} s4", r"Naming: $W$ is the intrinsic matrix, $M$ the exterior (extrinsic) matrix.", "definition"),
    _r(FPP, "Heading: the full perspective camera.", "definition"),
    _r((f"{FPP} d1", f"{FPP} d2", f"{FPP} s2", "eq. 10"), r"Eq. 10: eq. 9 rewritten with $z_c = \mathbf{r}_3 X + t_z$ "
       "in the last column; multiplying out gives eq. 9 back.", "checked", HOM),
    _r("Interior Camera Parameters", "Heading: interior (intrinsic) parameters.", "definition"),
    _r("Interior Camera Parameters s2", "The interior parameters do not change when the camera moves: that is what "
       "sets them apart from the exterior ones ($W$ holds no entry of $R$ or $T$).", "definition"),
    _r("Exterior Camera Parameters", "Heading: exterior (extrinsic) parameters.", "definition"),
    _r("Exterior Camera Parameters s1", r"Naming: the Euler angles and $t_x, t_y, t_z$ are the exterior parameters.",
       "definition", "tests/test_camera.py::test_from_euler_uses_the_notes_frame_rotations"),
    # ---- weak perspective and orthographic matrices (chapter 4)
    _r(WPC, "Heading: the weak-perspective camera.", "definition"),
    _r((f"{WPC} s1", "eq. 11"), r"Eq. 11: weak perspective uses $\bar z_c \approx z_c = \mathbf{r}_3 X + t_z$.",
       "checked", "tests/test_approximations.py::test_eq11_default_reference_depth_is_the_centroid_depth"),
    _r((f"{WPC} s2", "eq. 12"), r"Eq. 12: eq. 10 with $z_c$ frozen at $\bar z_c$.", "checked", WEAK),
    _r(f"{WPC} [2]", "Heading: the weak-perspective projection matrix.", "definition"),
    _r((f"{WPC} [2] s1", "eq. 13"), r"Eq. 13: $P_{\mathrm{weak}}$, last row $(\mathbf{0}\;\;\bar z_c)$.", "checked",
       WEAK),
    _r(OPC, "Heading: the orthographic camera.", "definition"),
    _r((f"{OPC} s1", f"{OPC} d1", f"{OPC} d2"), r"Orthographic projection: rays parallel to the optical axis, "
       r"$u = x_c$, $v = y_c$.", "checked", ORTH),
    _r("eq. 14", r"Eq. 14: $(c, r, 1)^T = P_{\mathrm{orth}} (X, 1)^T$ with no scale factor.", "checked", ORTH),
    _r((f"{OPC} s4", "eq. 15"), r"Eq. 15: $P_{\mathrm{orth}}$, last row $(\mathbf{0}\;\;1)$.", "checked",
       "tests/test_approximations.py::test_eq15_entries_and_u_equals_xc"),
    # ---- the affine camera (chapter 5)
    _r(AFF, "Heading: the affine camera.", "definition"),
    _r((f"{AFF} s1", f"{AFF} s2"), "The notes' affine camera is weak perspective with the object frame at the "
       "centroid; eq. 17 checks out as exactly that (it adds no approximation of its own).", "checked", EQ17),
    _r(f"{AFF} s1", "The affine camera is often used by researchers because it is simple.", "not checkable",
       suffix="-practice"),
    _r(f"{AFF} d1", r"Centroid-relative coordinates: $X' = X - \bar X = \Delta X$.", "definition"),
    _r((f"{AFF} s3", f"{AFF} s4"), r"With the object frame at the centroid, $T = (\bar x_c, \bar y_c, \bar z_c)$; "
       r"weak perspective means $z_c \approx \bar z_c$.", "checked",
       "tests/test_affine.py::test_eq16_is_weak_perspective_with_the_object_frame_at_the_centroid"),
    _r((f"{AFF} s5", "eq. 16"), r"Eq. 16: eq. 10 with $T$ the centroid and $z_c = \bar z_c$.", "checked", EQ17),
    _r("eq. 17", r"Eq. 17: $P_{\mathrm{affine}}$ read off eq. 16.", "checked", EQ17),
    _r(f"{AFF} [2] d1", r"Perspective as a function: $(c, r) = f(X)$, the quotient of $W R X + W T$ by its third row.",
       "checked", TAY),
    _r(TAYH, "Heading: the first-order Taylor expansion about the centroid (the notes spell it “Talyor”).", "checked",
       TAY),
    _r(f"{TAYH} d1", "The expansion's final closed form $[I_2, -(\\bar c, \\bar r)^T][[\\mathbf{w}_1; \\mathbf{w}_2]R; "
       "\\mathbf{r}_3]/(\\mathbf{r}_3\\bar X + \\mathbf{w}_3 T)$ is the Jacobian of perspective at the centroid.",
       "checked", TAY),
    _r(f"{TAYH} s1", r"$(\bar c, \bar r)$ is the image of the centroid; $\Delta X$ are centroid-relative coordinates.",
       "checked", "tests/test_approximations.py::test_paraperspective_is_exact_at_the_reference_point"),
    _r((f"{TAYH} s2", f"{TAYH} s3"), "The linear cameras are accurate for far objects and fail for near objects or a "
       "wide field of view.", "checked", "tests/test_approximations.py::test_every_linear_model_converges_to_perspective"),
    _r(NFP, "Heading: cameras that are not full perspective.", "definition"),
    _r(f"{NFP} s1", "Weak perspective, affine and orthographic cameras are grouped as non-perspective cameras.",
       "definition"),
    _r((f"{NFP} s2", f"{NFP} d1"), r"A non-perspective camera has last row $(0, 0, 0, p_{34})$: the same scale "
       "for every point.", "checked", NONP),
    _r((f"{NFP} s3", f"{NFP} d2", f"{NFP} s4"), r"Dividing by $p_{34}$ gives $(c, r) = M X + \mathbf{v}$ with "
       r"$m_{ij} = p_{ij}/p_{34}$, $\mathbf{v} = (p_{14}, p_{24})/p_{34}$.", "checked", NONP),
    _r((f"{NFP} s5", f"{NFP} d3", f"{NFP} s6", f"{NFP} d4"), r"In coordinates relative to a reference point and its "
       r"image, $(c', r') = M (x', y', z')$.", "checked", "tests/test_affine.py::test_relative_coordinates_drop_the_translation"),
    _r(f"{NFP} s8", "The centroid is preserved by affine and weak-perspective cameras (the image of the centroid is the "
       "centroid of the images).", "checked", "tests/test_approximations.py::test_centroid_is_preserved_by_every_linear_model"),
    _r((f"{NFP} d5", f"{NFP} s10", f"{NFP} d6"), r"For weak perspective, $M = (f/\bar z_c)\,\mathrm{diag}(s_x, s_y)\,"
       r"[\mathbf{r}_1; \mathbf{r}_2]$.", "checked", NONP),
    _r(f"{NFP} s11", r"For the affine camera $\bar z_c = t_z$ (object frame at the centroid); for orthographic "
       r"projection $f/\bar z_c$ is set to 1.", "checked", EQ17),
    _r((f"{NFP} s12", f"{NFP} d7"), r"With $s_x = s_y$, $M = (f s_x/\bar z_c)[\mathbf{r}_1; \mathbf{r}_2]$.", "checked",
       NONP),
    # ---- rotations (chapter 6)
    _r(EUL1, "Heading: Euler angles.", "definition"),
    _r(f"{EUL1} s1", r"A rotation matrix has 9 entries but 3 degrees of freedom.", "checked", ROT),
    _r(EUL2, "Heading (repeated): Euler angles.", "definition"),
    _r((f"{EUL2} d2", f"{EUL2} d3", f"{EUL2} d4"), r"The factors $R_x(\omega)$, $R_y(\phi)$, $R_z(\kappa)$ as printed "
       "are rotations (orthonormal, determinant 1).", "checked", EUL),
    _r(GEN, "Heading: rotation about a general axis.", "definition"),
    _r(f"{GEN} s1", r"Notation: axis $\omega = (\omega_x, \omega_y, \omega_z)$, angle $\theta$.", "definition"),
    _r((f"{GEN} s2", f"{GEN} d1"), "Rodrigues' matrix as printed is the rotation by $\\theta$ about the unit axis "
       "$\\omega$.", "checked", ROD),
    _r(f"{GEN} s3", "Rodrigues' formula is an efficient way to compute the matrix.", "not checkable"),
    _r(f"{GEN} s4", r"Axis and angle have 3 degrees of freedom because $\|\omega\| = 1$.", "checked", ROD),
    _r(QR, "Heading: quaternions.", "definition"),
    _r((f"{QR} s1", f"{QR} d1"), "The quaternion matrix as printed is a rotation for a unit quaternion.", "checked",
       QUAT),
    _r(f"{QR} s2", r"A unit quaternion ($\|q\| = 1$) leaves 3 degrees of freedom.", "checked", QUAT),
    _r(f"{QR} s3", r"$q = (\cos\frac\theta2, \omega\sin\frac\theta2)$ gives the same matrix as Rodrigues.", "checked",
       "camtheory.symbolic.rotations.check_quaternion_equals_rodrigues"),
    _r(f"{QR} s4", "Euler angles are minimal (3 numbers) but depend on the order of the rotations; they lose a degree "
       "of freedom at gimbal lock.", "checked", ROT),
    _r(f"{QR} s4", "Euler angles are the least preferred representation and give jerky motion.", "not checkable",
       suffix="-practice"),
    _r(f"{QR} s5", "Axis/angle is complicated and highly non-linear.", "not checkable"),
    _r(f"{QR} s6", "Quaternions are widely used and interpolate smoothly (slerp).", "checked",
       "tests/test_rotations.py::test_slerp_shortest_path_constant_speed"),
    _r(ORTHO, "Heading: orthonormality of $R$.", "definition"),
    _r((f"{ORTHO} s2", f"{ORTHO} d1"), r"For a rotation, $R^T = R^{-1}$.", "checked", EUL),
    # ---- invariants (chapter 7)
    _r(PPI, "Heading: perspective invariants.", "definition"),
    _r((f"{PPI} s1", f"{PPI} s2"), "Perspective projection does not preserve distances and angles.", "checked",
       "tests/test_invariants.py::test_circle_is_not_a_circle_after_a_projective_map"),
    _r(f"{PPI} s3", "Some properties survive perspective projection (collinearity, incidence, cross ratio).", "checked",
       LINE),
    _r(f"{PPI} s6", "Naming: the cross ratio, the main projective invariant.", "definition"),
    _r(f"{PPI} s8", "The cross ratio of four collinear points equals that of their images.", "checked", LINE),
    _r("Cross ratios for pencil lines", "Heading: cross ratio of a pencil of lines.", "definition"),
    _r("Cross ratios for pencil lines s1", "A transversal meets four concurrent lines in a cross ratio that depends "
       "only on the angles between the lines.", "checked", PENCIL),
    _r("Cross ratios for conic points", "Heading: cross ratio of points on a conic.", "definition"),
    _r(("Cross ratios for conic points s2",), "For fixed $A, B, C, D$ on an ellipse, every other point $P$ of it gives "
       "the same pencil cross ratio.", "checked", CHASLES),
    _r("Cross ratios for conic points s3", "Chasles' theorem can be used to detect ellipses (a point off the ellipse "
       "gives a different value).", "checked", "tests/test_invariants.py::test_off_the_conic_the_value_depends_on_P"),
    _r("References", "Heading: the notes' references (Davies; Szeliski).", "definition"),
)
