"""The errata of the source notes, as data: one :class:`Erratum` record each, in the order of the notes."""

from dataclasses import dataclass
from typing import Callable

from .. import affine, invariants, rotations
from .proofs import (
    check_affine_is_not_taylor,
    check_camera_position,
    check_conic_type_changes,
    check_det_wr,
    check_eq10_depends_on_point,
    check_eq13_zbar,
    check_eq17_zero_row,
    check_focal_length,
    check_ground_plane_needs_five_points,
    check_interior_parameters,
    check_lines_through_centre,
    check_orthographic_f_over_zc,
    check_orthonormal_needs_det,
    check_pan_tilt_swing,
    check_paraperspective_direction,
    check_quaternion_sign,
    check_signed_cross_ratio,
    check_telephoto,
    check_two_lambdas,
    check_weak_rule,
)

__all__ = ["KINDS", "Erratum", "ERRATA", "WRONG_PHRASES"]

KINDS = ("error", "inconsistency", "ambiguity")


@dataclass(frozen=True)
class Erratum:
    """One mistake, inconsistency or ambiguity of the source notes.

    Attributes
    ----------
    id : str
        Short stable identifier, usable as a cross-reference label.
    title : str
        One-line summary.
    section : str
        Section (heading) of the notes where the statement appears.
    equation : str
        Equation number(s) concerned, or "" when the statement is in the prose.
    notes : str
        What the notes say, paraphrased or as the equation (markdown, math in $...$).
    correct : str
        The correct statement.
    explanation : str
        Why, in a few sentences.
    check : callable
        Takes no argument; proves the correction and returns True, or raises AssertionError.
    kind : str
        "error", "inconsistency" or "ambiguity".
    """

    id: str
    title: str
    section: str
    equation: str
    notes: str
    correct: str
    explanation: str
    check: Callable[[], bool]
    kind: str = "error"

    def __post_init__(self):
        if self.kind not in KINDS:
            raise ValueError(f"kind must be one of {KINDS}, got {self.kind!r}")
        if not callable(self.check):
            raise ValueError(f"check must be callable, got {self.check!r}")


ERRATA = (
    Erratum(
        id="focal-length",
        title="f is the image distance, not the focal length",
        section="The Computer Vision Camera Model; Relationships between different frames",
        equation="eq. 3",
        notes=r"First: $f$ is the image distance and “NOT the focus length”. Later, under eq. 3: $f$ “is the camera "
              r"focal length”.",
        correct=r"In the pinhole model $f$ is the image distance $z_i$ (centre of projection to image plane). For a thin "
                r"lens of focal length $f_L$ focused at distance $z_o$, $z_i = f_L z_o/(z_o - f_L)$, which exceeds $f_L$ "
                r"by the fraction $f_L/(z_o - f_L)$. “Focus length” should read “focal length”.",
        explanation=r"The two sentences contradict each other. The thin-lens equation $1/f_L = 1/z_o + 1/z_i$ shows that "
                    r"$z_i = f_L$ only for an object at infinity; at $z_o = 101 f_L$ the two differ by 1 % (a 50 mm lens "
                    r"focused at 5 m has $z_i \approx 50.5$ mm).",
        check=check_focal_length,
        kind="inconsistency",
    ),
    Erratum(
        id="weak-perspective-rule",
        title="What the rule $\\delta z < \\bar z/20$ guarantees",
        section="Weak Perspective Projection",
        equation="",
        notes=r"If the depth spread is small, $\delta z_c < \bar z_c/20$, then $z_c \approx \bar z_c$ and weak "
              r"perspective may be used.",
        correct=r"With $\epsilon = \delta z_c/\bar z_c$ the column error of weak perspective is exactly "
                r"$c - c_{\mathrm{weak}} = -(c - c_0)\,\epsilon$, i.e. $-(c_{\mathrm{weak}} - c_0)(\epsilon - "
                r"\epsilon^2 + \dots)$. The rule bounds the error *relative to the distance from the principal point* "
                r"(5 %), not in pixels: 16 px at the edge of a 640-px-wide image, 48 px for a 1920-px image. A 1 px "
                r"error at 320 px from the principal point needs $\epsilon < 1/320$.",
        explanation=r"Weak perspective divides by $\bar z_c$ instead of $z_c = \bar z_c(1 + \epsilon)$, so the weak "
                    r"image is $(1 + \epsilon)$ times further from the principal point than the true one. (Also, "
                    r"$\delta z_c$ is the depth offset of the point from the centroid, not its distance from it.)",
        check=check_weak_rule,
        kind="ambiguity",
    ),
    Erratum(
        id="orthographic-telephoto",
        title="Orthographic projection is the far-camera limit, and “long f” alone does not give it",
        section="Orthographic Projection (pinhole chapter)",
        equation="",
        notes=r"Orthographic projection is weak perspective with $f/z_c = 1$; the rays become parallel (“long f or "
              r"telephoto”) and image and object have the same size.",
        correct=r"Parallel rays are the limit of a camera moved away from the object ($\bar z_c \to \infty$) while $f$ "
                r"grows in proportion, so that the magnification $m = f/\bar z_c$ stays fixed: the limit is scaled "
                r"orthographic projection $u = m x_c$. Equal sizes ($m = 1$) is a further special case (telecentric "
                r"optics). A longer $f$ at a fixed distance only raises the magnification; the perspective distortion, "
                r"$u/u_{\mathrm{weak}} = \bar z_c/z_c$, does not depend on $f$.",
        explanation=r"It is the distance that makes the rays nearly parallel; the telephoto lens only keeps the distant "
                    r"object large in the image.",
        check=check_telephoto,
        kind="ambiguity",
    ),
    Erratum(
        id="paraperspective-direction",
        title="Para-perspective rays are parallel to the centroid's ray",
        section="Orthographic Projection (pinhole chapter)",
        equation="",
        notes=r"Para-perspective projection has the projection lines parallel to each other.",
        correct=r"True, but they are parallel to the line from the centre of projection to the centroid, direction "
                r"$(\bar x_c, \bar y_c, \bar z_c)$, not to the optical axis as in orthographic and weak perspective "
                r"projection. The two coincide only when the centroid lies on the optical axis.",
        explanation=r"The linear part of para-perspective, $(f/\bar z_c)[\,I_2\;\; -(\bar x_c, \bar y_c)^T/\bar z_c\,]$ "
                    r"in camera coordinates, has the null vector $(\bar x_c, \bar y_c, \bar z_c)$: moving a point along "
                    r"that direction does not move its image.",
        check=check_paraperspective_direction,
        kind="ambiguity",
    ),
    Erratum(
        id="two-lambdas",
        title="Two different scalars are both called $\\lambda$",
        section="Relationships between different frames; Homogeneous system: perspective projection",
        equation="eqs. 3, 5, 7, 9",
        notes=r"Eq. 3 has $X_c = \lambda (u, v, f)^T$ with $\lambda = z_c/f$; eq. 5, presented as a rewriting of eq. 3, "
              r"has $\lambda = z_c$.",
        correct=r"Both are right for their own equation, but they are different numbers: $\lambda_5 = z_c = f\,\lambda_3$. "
                r"The $\lambda$ of eqs. 5, 7, 9 and 10 is the depth $z_c$.",
        explanation=r"Eq. 3 scales $(u, v, f)$, whose third entry is $f$; eq. 5 scales $(u, v, 1)$, whose third entry is 1.",
        check=check_two_lambdas,
        kind="inconsistency",
    ),
    Erratum(
        id="det-wr",
        title="$\\det(WR) \\neq 0$ characterises perspective cameras, not all projection matrices",
        section="Homogeneous system: full perspective",
        equation="P = WM",
        notes=r"For $P$ to be a projection matrix, $\det(WR) \neq 0$, i.e. $\det(W) \neq 0$.",
        correct=r"$\det(WR) = \det(W)\det(R) = f^2 s_x s_y$ for a rotation, so the two conditions are equivalent, and "
                r"both mean $f s_x s_y \neq 0$. The condition makes $P$ a finite (perspective) camera, with centre "
                r"$C = -R^T T$. It is not needed for a matrix to be a projection: the non-perspective matrices of eqs. "
                r"13, 15 and 17 have $\det$ of their left $3\times3$ block equal to 0 and still have rank 3.",
        explanation=r"$\det(R) = 1 \neq 0$ makes the “i.e.” correct; the restriction to perspective cameras is what is missing.",
        check=check_det_wr,
        kind="ambiguity",
    ),
    Erratum(
        id="eq10-point-dependent",
        title="Eq. 10 is a rewriting for one point, not a projection matrix",
        section="Full Perspective Projection Camera Model",
        equation="eq. 10",
        notes=r"Eq. 9 is rewritten as a $3\times 4$ matrix whose last column contains $c_0 z_c$, $r_0 z_c$ and $z_c$.",
        correct=r"Because $z_c = \mathbf{r}_3 \mathbf{X} + t_z$ changes from point to point, the matrix of eq. 10 is "
                r"different for every point: it reproduces $P (\mathbf{X}, 1)^T$ only at the point it was written "
                r"for. The projection matrix is still the constant $P$ of eq. 9; eq. 10 is the stepping stone to the "
                r"weak-perspective approximation, where $z_c$ is frozen at $\bar z_c$.",
        explanation=r"Multiplying eq. 10 out gives eq. 9 back, but its entries contain $x, y, z$; frozen at one point "
                    r"$\mathbf{X}_0$ it projects every other point wrongly, which is exactly the error of weak "
                    r"perspective with $\bar z_c$ taken at $\mathbf{X}_0$.",
        check=check_eq10_depends_on_point,
        kind="ambiguity",
    ),
    Erratum(
        id="eq13-zbar",
        title="$\\bar z_c$ is the depth of the centroid, $\\mathbf{r}_3 \\bar{\\mathbf{X}} + t_z$",
        section="Weak Perspective Camera Model",
        equation="eq. 13",
        notes=r"$\bar z_c = \mathbf{r}_3 \mathbf{X} + t_z$.",
        correct=r"$\bar z_c = \mathbf{r}_3 \bar{\mathbf{X}} + t_z$, the depth of the centroid $\bar{\mathbf{X}}$ (which is "
                r"also the mean depth of the points, depth being affine in $\mathbf{X}$). It is one constant for all points.",
        explanation=r"With the point's own depth $\mathbf{r}_3\mathbf{X} + t_z$ in its place, eq. 13 is full perspective "
                    r"again: the approximation consists precisely in using one depth for every point.",
        check=check_eq13_zbar,
        kind="ambiguity",
    ),
    Erratum(
        id="orthographic-f-over-zc",
        title="Orthographic projection sets the constant $f/\\bar z_c$, not $f/z_c$, to 1",
        section="Orthographic Projection Camera Model",
        equation="eq. 14",
        notes=r"$u = x_c$, $v = y_c$ “can be approximated by” $f/z_c \approx 1$; eq. 14 follows by dividing eq. 10 by "
              r"$z_c$ and applying $f/z_c = 1$.",
        correct=r"$f/z_c = 1$ for every point would put every point on the plane $z_c = f$. Orthographic projection "
                r"is weak perspective with its one constant factor $f/\bar z_c$ replaced by 1: "
                r"$P_{\mathrm{orth}} = P_{\mathrm{weak}}/\bar z_c$ at $f = \bar z_c$, i.e. scaled orthographic projection "
                r"with unit scale. Eq. 14 itself is right.",
        explanation=r"The factor $f/z_c$ varies from point to point; only after weak perspective has made it a constant "
                    r"can it be set to a chosen value. Orthographic projection is then a model in its own right, exact "
                    r"for $u = x_c$, not an approximation of perspective with $f \approx z_c$.",
        check=check_orthographic_f_over_zc,
        kind="inconsistency",
    ),
    Erratum(
        id="eq17-coordinates",
        title="Eq. 17 acts on centroid-relative coordinates",
        section="Affine Camera Model",
        equation="eqs. 16, 17",
        notes=r"After introducing $\mathbf{X}' = \mathbf{X} - \bar{\mathbf{X}}$, eqs. 16-17 multiply $(x, y, z, 1)^T$; "
              r"the third row of eq. 17 is written $(0 \;\; \bar z_c)$.",
        correct=r"$P_{\mathrm{affine}}$ must multiply $(\mathbf{X} - \bar{\mathbf{X}}, 1)$, with "
                r"$(\bar x_c, \bar y_c, \bar z_c) = R\bar{\mathbf{X}} + T$; it then equals weak perspective about the "
                r"centroid's depth. Applied to $\mathbf{X}$ itself it shifts every image by "
                r"$(s_x f\,\mathbf{r}_1\bar{\mathbf{X}}, s_y f\,\mathbf{r}_2\bar{\mathbf{X}})/\bar z_c$, which vanishes "
                r"only when the object frame's origin is the centroid ($\bar{\mathbf{X}} = 0$). The third row is "
                r"$(\mathbf{0}^{1\times3} \;\; \bar z_c)$.",
        explanation=r"The notes place the object frame at the centroid, where $\mathbf{X} = \mathbf{X}'$; for any other "
                    r"object frame the distinction matters.",
        check=check_eq17_zero_row,
        kind="ambiguity",
    ),
    Erratum(
        id="taylor-r3-transpose",
        title="$\\mathbf{r}_3$, not $\\mathbf{r}_3^T$, in the Taylor expansion",
        section="Affine Camera Model (Taylor expansion)",
        equation="third line of the expansion",
        notes=r"$\dots - \left(\frac{[\mathbf{w}_1; \mathbf{w}_2] R\bar{\mathbf{X}}\,\mathbf{r}_3^T}{(\mathbf{r}_3"
              r"\bar{\mathbf{X}} + \mathbf{w}_3 T)^2} + \frac{[\mathbf{w}_1; \mathbf{w}_2] T\,\mathbf{r}_3^T}{(\dots)^2}"
              r"\right)\Delta\mathbf{X}$",
        correct=r"The factor is the row vector $\mathbf{r}_3$ (as in the line before): "
                r"$([\mathbf{w}_1; \mathbf{w}_2](R\bar{\mathbf{X}} + T))\,\mathbf{r}_3$ is a $2\times1$ column times a "
                r"$1\times3$ row, a $2\times3$ matrix.",
        explanation=r"$\partial(\mathbf{r}_3\mathbf{X})/\partial\mathbf{X} = \mathbf{r}_3$. With $\mathbf{r}_3^T$ "
                    r"($3\times1$) the product is undefined. The final closed form "
                    r"$[I_2, -(\bar c, \bar r)^T][[\mathbf{w}_1; \mathbf{w}_2]R; \mathbf{r}_3]/(\mathbf{r}_3\bar{\mathbf{X}}"
                    r" + \mathbf{w}_3 T)$ is correct (sympy's Jacobian agrees).",
        check=affine.check_taylor,
        kind="error",
    ),
    Erratum(
        id="affine-is-not-taylor",
        title="The first-order Taylor expansion is para-perspective, not eq. 17",
        section="Affine Camera Model",
        equation="eq. 17 and the Taylor expansion",
        notes=r"The affine camera model assumes the object frame at the centroid and weak perspective (eq. 17); the "
              r"next page says the affine camera model is the first-order approximation of full perspective about the "
              r"centroid.",
        correct=r"The first-order Taylor expansion is para-perspective. Its Jacobian differs from the linear part of eq. "
                r"17 by $-(\bar c - c_0, \bar r - r_0)^T\mathbf{r}_3/\bar z_c$, which vanishes only when the centroid "
                r"projects onto the principal point ($\bar x_c = \bar y_c = 0$). Both are affine cameras; eq. 17 is "
                r"weak perspective, a cruder one whose error is first order in the depth offsets.",
        explanation=r"The Taylor expansion keeps the first-order effect of a point's depth on its image position "
                    r"(the $-\bar{\mathbf{p}}\,\mathbf{r}_3$ term); weak perspective drops it.",
        check=check_affine_is_not_taylor,
        kind="error",
    ),
    Erratum(
        id="M-parameter-count",
        title="The weak-perspective $M$ has 5 independent parameters (4 if $s_x = s_y$), not 3",
        section="Non-full perspective Projection Camera Model",
        equation="",
        notes=r"A non-perspective camera $M_{2\times3}$ has 3 independent parameters; later, with $s_x = s_y$, “only "
              r"four parameters: three rotation angles and a scale factor”.",
        correct=r"For weak perspective $M = (f/\bar z_c)\,\mathrm{diag}(s_x, s_y)\,[\mathbf{r}_1; \mathbf{r}_2]$ has 5 "
                r"independent parameters (three angles and the two scales $f s_x/\bar z_c$, $f s_y/\bar z_c$), and 4 "
                r"when $s_x = s_y$ (the second claim is right). A general affine $M$ has 6, and with $\mathbf{v}$ the "
                r"non-perspective camera has 8.",
        explanation=r"The number of independent parameters is the rank of the Jacobian of the parameterisation: two "
                    r"directions in the 7 physical parameters leave $M$ unchanged, and the rank is 5 at a generic point.",
        check=affine.check_parameter_count,
        kind="error",
    ),
    Erratum(
        id="euler-frame-vs-point",
        title="Euler factors turn the frame; Rodrigues and the quaternion turn the point",
        section="Rotation Matrix Representation",
        equation="$R_x$, $R_y$, $R_z$; Rodrigues; quaternion",
        notes=r"The three representations (Euler angles, axis/angle, quaternion) are given as interchangeable formulas "
              r"for $R$.",
        correct=r"They use opposite conventions. $R_x(\omega)$, $R_y(\phi)$, $R_z(\kappa)$ are passive (coordinates in a "
                r"turned frame); Rodrigues' matrix and the quaternion matrix are active (they turn points). Hence "
                r"$R_x(\omega) = \mathrm{Rod}(\mathbf{e}_x, -\omega)$, and likewise for $y$ and $z$; combining the "
                r"formulas without the sign change gives $R^T$ instead of $R$.",
        explanation=r"Rodrigues' matrix about $z$ sends $\mathbf{e}_x$ to $(\cos\theta, \sin\theta, 0)$; the notes' "
                    r"$R_z(\kappa)$ sends it to $(\cos\kappa, -\sin\kappa, 0)$.",
        check=rotations.check_euler_factors_are_frame_rotations,
        kind="ambiguity",
    ),
    Erratum(
        id="euler-order",
        title="Rotations about X, then the rotated Y, then the rotated Z give $R_z R_y R_x$",
        section="Rotation Matrix Representation: Euler angles",
        equation="$R(\\omega, \\phi, \\kappa) = R_X(\\omega)R_Y(\\phi)R_Z(\\kappa)$",
        notes=r"$R$ results from turning the camera frame about its X axis by $\omega$, then about its once-rotated Y "
              r"axis by $\phi$, then about its twice-rotated Z axis by $\kappa$, i.e. "
              r"$R = R_X(\omega)R_Y(\phi)R_Z(\kappa)$.",
        correct=r"That sequence gives $R = R_Z(\kappa)R_Y(\phi)R_X(\omega)$ (the photogrammetric convention). The "
                r"notes' product $R_X(\omega)R_Y(\phi)R_Z(\kappa)$ describes turning the frame about the *fixed* axes "
                r"X, then Y, then Z (equivalently about the moving axes in the order Z, Y', X''). The book keeps the "
                r"notes' product as the definition of $R(\omega, \phi, \kappa)$.",
        explanation=r"With passive factors, each new rotation about a moving axis multiplies on the left, so the first "
                    r"rotation ends up rightmost. Checked by turning the frame step by step with Rodrigues' formula, in "
                    r"exact arithmetic.",
        check=rotations.check_euler_order,
        kind="error",
    ),
    Erratum(
        id="pan-tilt-swing",
        title="About X is tilt, about Y is pan",
        section="Rotation Matrix Representation: Euler angles",
        equation="",
        notes=r"$\omega$, $\phi$ and $\kappa$ (about X, Y, Z) are the pan, tilt and swing angles.",
        correct=r"With $x_c$ along the image columns (horizontal) and $y_c$ along the rows (vertical), as in eq. 4, a "
                r"rotation about X moves the optical axis up and down (tilt), about Y left and right (pan). In the "
                r"composed $R = R_x(\omega) R_y(\phi) R_z(\kappa)$, $\omega$ always turns the camera about its own "
                r"$x_c$ axis (tilt), but $\kappa$ turns it about the object's $z$ axis, which is the optical axis only "
                r"when $\omega = \phi = 0$: $\omega$, $\phi$, $\kappa$ are tilt, pan and swing near that pose only.",
        explanation=r"The optical axis in object coordinates is the third row of $R$: $(0, -\sin\omega, \cos\omega)$ for "
                    r"$R_x$, in the vertical plane; $(\sin\phi, 0, \cos\phi)$ for $R_y$, in the horizontal plane. "
                    r"For the product, $\partial_\omega R\, R^T = -[e_x]_\times$ (a turn in the camera frame) and "
                    r"$R^T \partial_\kappa R = -[e_z]_\times$ (a turn in the object frame); at "
                    r"$(\omega, \phi, \kappa) = (0.4, 0.6, 1.0)$, $\partial \mathbf{r}_3 / \partial\kappa = "
                    r"(-0.227, 0.609, 0)$. In the moving-axes product $R_z R_y R_x$ it is 0 everywhere.",
        check=check_pan_tilt_swing,
        kind="error",
    ),
    Erratum(
        id="quaternion-sign",
        title="Two quaternions, $q$ and $-q$, for every rotation",
        section="Quaternion Representation of R",
        equation="",
        notes=r"The quaternion of axis $\omega$ and angle $\theta$ is "
              r"$(\cos(\theta/2), \omega \sin(\theta/2))$; a unit quaternion has 3 degrees of freedom.",
        correct=r"$q$ and $-q$ give the same matrix, since every entry is quadratic in $q$; $(\theta, \omega)$ and "
                r"$(2\pi - \theta, -\omega)$ give $q$ and $-q$. To make the quaternion of a matrix unique one picks "
                r"$q_0 \ge 0$ (as `camtheory.rotations.matrix_to_quaternion` does), and the axis must be a unit vector.",
        explanation=r"Interpolation must take the sign into account: slerp between $q_a$ and $q_b$ with "
                    r"$q_a \cdot q_b < 0$ takes the long way round unless one of them is negated.",
        check=check_quaternion_sign,
        kind="ambiguity",
    ),
    Erratum(
        id="orthonormal-det",
        title="Orthonormal is not enough: a rotation also has det R = +1",
        section="R's Orthnormality",
        equation="",
        notes=r"The rotation matrix is orthonormal, hence $R^T = R^{-1}$.",
        correct=r"A rotation matrix is orthonormal **and** has $\det R = +1$. Orthonormal matrices with "
                r"$\det R = -1$, such as $\mathrm{diag}(1, 1, -1)$, are reflections: they satisfy $R^T = R^{-1}$ but "
                r"no Euler angles, axis/angle or unit quaternion produce them.",
        explanation=r"The determinant of the quaternion matrix is $(q \cdot q)^3 > 0$, and the Euler and Rodrigues "
                    r"matrices have determinant 1; a matrix estimated from data can be orthonormal with determinant "
                    r"$-1$, and must then be rejected, not converted (`camtheory` raises a `ValueError`).",
        check=check_orthonormal_needs_det,
        kind="ambiguity",
    ),
    Erratum(
        id="interior-parameters",
        title="Only four interior parameters can be recovered from images",
        section="Interior Camera Parameters",
        equation="W",
        notes=r"$(c_0, r_0)$, $s_x$, $s_y$ and $f$ are the interior parameters; they allow metric measurements.",
        correct=r"$W$ depends on $f$, $s_x$, $s_y$ only through $f s_x$ and $f s_y$: scaling $f$ by $k$ and $s_x, s_y$ by "
                r"$1/k$ changes nothing, so images determine 4 of the 5 numbers. Metric image-plane measurements need "
                r"the pixel pitch $1/s_x$, $1/s_y$ from the sensor's specification.",
        explanation=r"The Jacobian of the entries of $W$ with respect to $(f, s_x, s_y, c_0, r_0)$ has rank 4, with null "
                    r"vector $(f, -s_x, -s_y, 0, 0)$.",
        check=check_interior_parameters,
        kind="ambiguity",
    ),
    Erratum(
        id="camera-position",
        title="T is not the camera's position",
        section="Exterior Camera Parameters",
        equation="eq. 1",
        notes=r"The Euler angles and $t_x, t_y, t_z$ determine the position and orientation of the camera.",
        correct=r"They determine the pose of the *object frame relative to the camera* (as eq. 1 says): $T$ is the "
                r"object origin in camera coordinates. The camera's position in the object frame is $C = -R^T T$, "
                r"the point with $P\,(C, 1)^T = 0$, and its orientation is $R^T$.",
        explanation=r"Setting $X_c = 0$ in $X_c = RX + T$ gives $X = -R^T T$.",
        check=check_camera_position,
        kind="ambiguity",
    ),
    Erratum(
        id="lines-through-centre",
        title="Lines through the centre of projection project to a point",
        section="Perspective Projection Invariants",
        equation="",
        notes=r"Perspective projections of 3D lines remain 2D lines.",
        correct=r"Except the lines through the centre of projection, which project to a single point (and a planar "
                r"curve whose plane contains the centre projects onto a line).",
        explanation=r"For $X(t) = t\,\mathbf{d}$, $u = f\,t d_x/(t d_z) = f d_x/d_z$ for every $t$.",
        check=check_lines_through_centre,
        kind="ambiguity",
    ),
    Erratum(
        id="conic-type",
        title="Conics stay conics, but not the same kind of conic",
        section="Perspective Projection Invariants",
        equation="",
        notes=r"3-D conics project to 2-D conics, though a circle may no longer be a circle.",
        correct=r"The image of a conic is a conic, but its type can change. An ellipse (or circle) images as an "
                r"ellipse when the whole curve lies in front of the camera's focal plane (the plane through the centre "
                r"of projection parallel to the image plane), as a parabola when the curve touches that plane, and as a "
                r"hyperbola when the curve crosses it, part of it lying behind the camera. It is the curve that must "
                r"meet the focal plane, not the plane the curve lies in: a circle on a tilted floor, whose plane meets "
                r"the focal plane, still images as an ellipse. If the conic's plane passes through the centre of "
                r"projection, the image degenerates to a line segment.",
        explanation=r"A homography $H$ maps a conic $C$ to $H^{-T} C H^{-1}$; the sign of the determinant of its "
                    r"$2\times 2$ block decides ellipse ($+$), parabola (0) or hyperbola ($-$). For the unit circle "
                    r"centred at $(0, 1, d)$ in the plane $y_c = 1$, which meets the focal plane $z_c = 0$ for every "
                    r"$d$, that determinant is $d^2 - 1$, and the circle's nearest depth is $d - 1$: the two have the "
                    r"same sign.",
        check=check_conic_type_changes,
        kind="ambiguity",
    ),
    Erratum(
        id="ground-plane-five-points",
        title="Ground-plane detection needs five coplanar points, not four collinear ones",
        section="Cross ratios for pencil lines",
        equation="",
        notes=r"The cross ratio may be used to detect the ground plane from several image frames.",
        correct=r"The cross ratio of four collinear points is the same in every view whether or not the points lie on "
                r"the ground, so it cannot tell the ground from anything else. A plane test needs five points, no three "
                r"collinear: the two pencil cross ratios they define (from the first point and from the second) stay "
                r"constant over the frames when the five points are coplanar, and change when one leaves the plane, "
                r"provided the camera translates between the frames. Under a pure rotation of the camera about its "
                r"centre every point moves by one and the same homography, so the values stay constant for any five "
                r"points and the test says nothing.",
        explanation=r"Four collinear points in space and their images are related by a 1-D projective map in every "
                    r"view, which preserves the cross ratio. Five coplanar points and their images are related by a "
                    r"homography of the plane, which preserves both pencil cross ratios; a point off the plane breaks "
                    r"that homography when the centre of projection moves (parallax). A camera turned about its centre, "
                    r"$X_c' = Q X_c$, maps the whole image by $W Q W^{-1}$, plane or no plane.",
        check=check_ground_plane_needs_five_points,
        kind="ambiguity",
    ),
    Erratum(
        id="cross-ratio-signed",
        title="The cross ratio uses signed lengths",
        section="Perspective Projection Invariants",
        equation="$\\tau(A, B, C, D) = (AC/BC)/(AD/BD)$",
        notes=r"$\tau(A, B, C, D) = \frac{AC}{BC} / \frac{AD}{BD}$, with no word on signs.",
        correct=r"The lengths are signed (ratios of collinear vectors): $\tau = \frac{(c - a)(d - b)}{(c - b)(d - a)}$ "
                r"for coordinates $a, b, c, d$ along the line. The signed value is the projective invariant that "
                r"characterises four points; with unsigned lengths $(0, 1, 2, 3)$ and $(0, 1, 2, 3/5)$ both give 4/3, "
                r"although their signed values $4/3$ and $-4/3$ show no projective map links them.",
        explanation=r"$\tau < 0$ exactly when the pair $A, B$ separates the pair $C, D$; the absolute value forgets this.",
        check=check_signed_cross_ratio,
        kind="ambiguity",
    ),
    Erratum(
        id="chasles-distinct",
        title="Chasles' theorem needs P distinct from A, B, C, D",
        section="Cross ratios for conic points",
        equation="",
        notes=r"$P$ is another point on the conic; the cross ratio of the pencil $PA, PB, PC, PD$ does not depend on $P$.",
        correct=r"$P$ must differ from each of $A, B, C, D$: at $P = A$ the line $PA$ is undefined. The theorem extends "
                r"to $P = A$ if $PA$ is replaced by the tangent to the conic at $A$, which gives the same value.",
        explanation=r"On the ellipse parameterised by $t$, the pencil from $P$ has the cross ratio of the parameters "
                    r"$t_A, \dots, t_D$; the chord direction from $P$ to $A$ vanishes at $t_P = t_A$ and its limit is "
                    r"the tangent.",
        check=invariants.check_chasles,
        kind="ambiguity",
    ),
)

#: For each erratum, regular expressions (case-insensitive, matched on text with its line breaks joined) of the
#: wrong statement it corrects. No page of the book, exercise source or docstring may state one as the book's own
#: claim: tests/test_no_contradiction.py fails on a hit, except in a sentence that reports what "the notes" say.
WRONG_PHRASES = {
    "focal-length": (r"\bf\$? is the (camera'?s? |lens'?s? )?focal length", r"(?<![“\"'])\bfocus length",
                     r"\$f\$,? the (lens'?s? |camera'?s? )?focal length"),
    "weak-perspective-rule": (r"distance between the point and the (centre|center|centroid)",
                              r"/ ?20[^.]{0,80}\b(guarantees?|ensures?)\b[^.]{0,40}\bpixels?\b"),
    "orthographic-telephoto": (r"(long|large) (f|focal length)[^.]{0,30}\b(gives|means|yields|is) orthographic",
                               r"telephoto (lens )?(gives|makes|is) (an )?orthographic"),
    "paraperspective-direction": (r"para-?perspective (projection )?(projects|rays|lines|is)[^.]{0,60}parallel to "
                                  r"the optical axis",),
    "two-lambdas": (r"(eq\.|equation) 5 is (just |simply )?(a |the )?rewrit\w* of (eq\.|equation) 3",
                    r"same \$?\\lambda\$? (as|in) (eq\.|equation) 3"),
    "det-wr": (r"for \$?P\$? to be a projection matrix,? \$?\\det",
               r"every projection matrix has[^.]{0,30}(invertible|nonzero determinant)"),
    "eq10-point-dependent": (r"(eq\.|equation) 10 is (a|the) (constant )?projection matrix",
                             r"matrix of (eq\.|equation) 10 is the same for (all|every) points?"),
    "eq13-zbar": (r"\\bar\{?z\}?_c\s*=\s*\\mathbf\{r\}_3\s*\\mathbf\{X\}\s*\+\s*t_z",),
    "orthographic-f-over-zc": (r"\b(set|sets|setting|apply|applying|approximated by)\s+\$?(\\frac\{f\}\{z_c\}|f\s*/\s*z_c)"
                               r"\$?\s*(=|\\approx|equal to)\s*1",),
    "eq17-coordinates": (r"P_\{?\\mathrm\{affine\}\}?\$? (multiplies|acts on|is applied to) \$?\(x, y, z, 1\)",),
    "taylor-r3-transpose": (r"\\mathbf\{X\}\}?\s*\\mathbf\{r\}_3\^(\\top|T|\{T\}|\{\\top\})",
                            r"\bT\s*\\mathbf\{r\}_3\^(\\top|T|\{T\}|\{\\top\})"),
    "affine-is-not-taylor": (r"affine camera\b[^.]{0,40}\b(is|as) (the |a )?first[- ]order (taylor )?(expansion|approximation)",
                             r"(eq\.|equation) 17 is the first[- ]order",
                             r"\bits (matrix )?\$?M\$? is the jacobian",
                             r"first[- ]order (taylor )?(expansion|approximation)[^.]{0,30}\bis (eq\.|equation) 17"),
    "M-parameter-count": (r"M_\{?2\s*\\times\s*3\}?\$? has (3|three) (independent )?parameters",
                          r"weak[- ]perspective \$?M\$? has (3|three) (independent )?parameters"),
    "euler-frame-vs-point": (r"R_x\(\\omega\)\s*=\s*\\mathrm\{Rod\}\(\s*\\mathbf\{e\}_x\s*,\s*\\omega",
                             r"representations[^.]{0,40}\binterchangeabl"),
    "euler-order": (r"once[- ]rotated y[^.]*R_X\(\\omega\)\s*R_Y\(\\phi\)\s*R_Z",
                    r"about (its|the) moving axes x, (then )?y, (then )?z[^.]{0,40}R_x\(\\omega\)\s*R_y"),
    "pan-tilt-swing": (r"pan, tilt,? and swing", r"\\omega\$? (is|as) (the )?pan\b",
                       r"only swing,? about the optical axis,? fits",
                       r"\\kappa\$?,? (is|as) (a |the )?swing\b(?![^.]*(only|when|unless|near))",
                       r"turn about z swings the image"),
    "quaternion-sign": (r"\b(a|one) unique (unit )?quaternion\b", r"each rotation has (exactly )?one (unit )?quaternion"),
    "orthonormal-det": (r"(every|any) orthonormal matrix is a rotation", r"orthonormal,? (hence|so|therefore) a rotation"),
    "interior-parameters": (r"(five|5) interior parameters (can be|are) (recovered|estimated|determined)",
                            r"images determine all (five|5) interior"),
    "camera-position": (r"\$?T\$? is the (position|location) of the camera",
                        r"\$?T\$? is the camera'?s? (position|location|centre|center)",
                        r"t_z\$? (determine|give) the (position|location) of the camera"),
    "lines-through-centre": (r"(every|all|any) (3-?d )?lines? (projects?|are projected|images?) (on)?to "
                             r"(a )?(2-?d )?lines?\b(?![^.]*(except|unless|centre|center))",),
    "conic-type": (r"when its plane meets the (camera'?s? )?focal plane",
                   r"(image|projection) of an? (circle|ellipse) is always an ellipse",
                   r"conics? keeps? (its|their) (type|kind)"),
    "ground-plane-five-points": (r"four (collinear )?points[^.]{0,60}\b(detect|tell|identify|find)\w*\b[^.]{0,30}"
                                 r"\b(ground|floor)\b",
                                 r"(not on|off) the (plane|floor)(?![^.]*translat)[^.]{0,120}\bdrift"),
    "cross-ratio-signed": (r"unsigned (lengths|distances)[^.]{0,40}\b(invariant|preserved)",
                           r"cross[- ]ratio[^.]{0,30}absolute values? of (the )?(lengths|distances)"),
    "chasles-distinct": (r"(any|every) (other )?point \$?P\$? (on|of) the (conic|ellipse)"
                         r"(?![^.]*(distinct|differ|other than|except))",),
}
