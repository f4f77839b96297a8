r"""The claims ledger of the book's own text: one :class:`BookClaim` per audited claim of the chapters.

The notes' claims are audited in :mod:`.records`; these are the claims the book makes in its own words, above all
its quantifiers (always, never, exactly, to first order), its signs and its counts. Each names the page and an
exact phrase of it (so a changed sentence makes its record stale: tests/test_book_claims.py fails), the kind of
claim, the verdict and the check that decides it, in the format of :mod:`.records` (a sympy proof, a test of the
suite or an erratum). A claim the audit changed has the verdict ``"corrected"`` and keeps the old wording in
``was``, which no page may contain any more.
"""

from dataclasses import dataclass

__all__ = ["BOOK_VERDICTS", "BOOK_KINDS", "BookClaim", "BOOK_CLAIMS"]

#: The verdicts a book claim can have: it held as written, or the audit rewrote it.
BOOK_VERDICTS = ("checked", "corrected")
#: What kind of claim it is (the audit took quantifiers, signs and counts first).
BOOK_KINDS = ("quantifier", "sign", "count", "identity", "statement")

T = "tests/test_book_claims.py::"
S = "camtheory.symbolic."


@dataclass(frozen=True)
class BookClaim:
    """One claim of the book's text.

    Attributes
    ----------
    id : str
        Stable identifier.
    page : str
        The page, e.g. ``"book/03_projection_matrix.md"``.
    quote : str
        A phrase of the page, word for word (whitespace is normalised before comparing).
    kind : str
        One of :data:`BOOK_KINDS`.
    verdict : str
        One of :data:`BOOK_VERDICTS`.
    check : str
        What decides it: ``camtheory.symbolic.<module>.<function>``, ``tests/<file>.py::<test>`` or
        ``erratum:<id>``.
    was : str
        For a corrected claim, the second edition's wording (a phrase that must no longer appear).
    """

    id: str
    page: str
    quote: str
    kind: str
    verdict: str
    check: str
    was: str = ""

    def __post_init__(self):
        if self.kind not in BOOK_KINDS:
            raise ValueError(f"claim {self.id!r}: kind must be one of {BOOK_KINDS}, got {self.kind!r}")
        if self.verdict not in BOOK_VERDICTS:
            raise ValueError(f"claim {self.id!r}: verdict must be one of {BOOK_VERDICTS}, got {self.verdict!r}")
        if not self.check:
            raise ValueError(f"claim {self.id!r}: every book claim names its check")
        if (self.verdict == "corrected") != bool(self.was):
            raise ValueError(f"claim {self.id!r}: a corrected claim, and only one, keeps its old wording in `was`")


P1, P2, P3, P4 = "book/01_pinhole.md", "book/02_frames.md", "book/03_projection_matrix.md", "book/04_approximations.md"
P3G = "book/03_projection_matrix_geometry.md"
P5, P6, P7, P8 = "book/05_affine.md", "book/06_rotations.md", "book/07_invariants.md", "book/08_images.md"
P9, P9P = "book/09_finite_camera.md", "book/09_finite_camera_poses.md"
P10, P10C = "book/10_lenses.md", "book/10_lenses_calibration.md"

BOOK_CLAIMS = (
    # --- chapter 1 -------------------------------------------------------------------------------------------
    BookClaim("pinhole-half-turn", P1, "the physical image is the virtual one turned by half a turn: both coordinates "
              "change sign", "sign", "checked", S + "pinhole.check_pinhole"),
    BookClaim("thin-lens-excess", P1, "the image distance always exceeds the focal length, by the fraction",
              "quantifier", "corrected", T + "test_image_distance_exceeds_focal_length_only_beyond_it",
              was="The image distance always exceeds the focal length, by the fraction"),
    BookClaim("thin-lens-percent", P1, "it is 5 % at 21 focal lengths and 1 % at 101", "count", "checked",
              T + "test_image_distance_exceeds_focal_length_only_beyond_it"),
    # --- chapter 2 -------------------------------------------------------------------------------------------
    BookClaim("ray-not-depth", P2, "Knowing the image point fixes the ray, never the depth.", "quantifier", "checked",
              S + "collinearity.check_collinearity"),
    BookClaim("rotation-three-dof", P2, "$R$ has nine entries but only three degrees of freedom", "count", "checked",
              S + "rotations.check_euler_orthonormal"),
    # --- chapter 3 -------------------------------------------------------------------------------------------
    BookClaim("det-wr", P3, "The left block is therefore invertible exactly when $f$, $s_x$ and $s_y$ are nonzero.",
              "quantifier", "checked", S + "homogeneous.check_homogeneous"),
    BookClaim("columns-vanishing", P3G, "the first three columns of\n$P$ are the vanishing points of the object's $x$, $y$ "
              "and $z$ axes", "identity", "checked", S + "homogeneous.check_projective_geometry"),
    BookClaim("interior-affine-map", P3, "moves every pixel\nby one and the same affine map of the image plane, "
              "$W' W^{-1}$", "quantifier", "corrected", T + "test_changing_interior_parameters_is_one_affine_map",
              was="never changes its shape as a perspective drawing"),
    BookClaim("hierarchy-affine-8", P3G, "the general non-perspective camera {eq}`eq-affine-map`: a $2 \\times 3$ block and "
              "a translation over\n  the last row $(0, 0, 0, 1)$, eight free numbers, **8**", "count", "corrected",
              S + "homogeneous.check_camera_hierarchy", was="- **affine** (eq. 17 of {doc}`05_affine`)"),
    BookClaim("hierarchy-eq17-7", P3G, "weak perspective is {eq}`eq-13` (the affine matrix\n{eq}`eq-17` of "
              "{doc}`05_affine` is the same camera written about the centroid, so it has the same count)", "count",
              "corrected", T + "test_eq17_has_the_degrees_of_freedom_of_weak_perspective",
              was="its centre is at infinity.\n- **weak perspective** (eq. 13)"),
    BookClaim("hierarchy-para", P3G, "**para-perspective** ({doc}`04_approximations`): the eleven parameters of "
              "perspective, three null directions,\n  **8**", "count", "corrected",
              S + "homogeneous.check_camera_hierarchy", was="- **orthographic** (eq. 15): **7** while"),
    BookClaim("hierarchy-null-weak", P3G, "three null directions ($f$ against $s_x, s_y$; $c_0$ against $t_x$; $r_0$\n  "
              "against $t_y$", "count", "corrected", S + "homogeneous.check_camera_hierarchy",
              was="the directions in parameter space\nthat leave $P$ unchanged: scaling $f$ up and $s_x$, $s_y$ down "
                  "together, and (for weak perspective) scaling\n$f$ and $\\bar z_c$ together"),
    BookClaim("hierarchy-calibrated-same", P3G, "Calibrated, weak perspective and scaled\northographic are still one and "
              "the same 6-parameter family", "count", "corrected", S + "homogeneous.check_camera_hierarchy",
              was="They differ once the interior parameters are known, which is the situation in which they are used."),
    BookClaim("hierarchy-hz", P3G, "orthographic 5 (a rotation and two offsets), scaled orthographic 6 (one scale more), "
              "weak perspective 7", "count", "checked", T + "test_hartley_zisserman_ladder_is_the_calibrated_counts"),
    # --- chapter 4 -------------------------------------------------------------------------------------------
    BookClaim("weak-error-exact", P4, "c - c_\\mathrm{weak} = -(c - c_0)\\,\\varepsilon \\qquad \\text{(exact)}",
              "quantifier", "corrected", S + "approximations.check_approximation_error",
              was='show("to first order, in terms of the pixel"'),
    BookClaim("weak-error-16px", P4, "$5\\,\\%$ of 320 pixels is 16 pixels", "count", "checked",
              S + "approximations.check_approximation_error"),
    BookClaim("para-second-order", P4, "the para-perspective error starts at $t^2$", "quantifier", "checked",
              S + "approximations.check_approximation_error"),
    BookClaim("para-on-axis", P4, "it coincides with weak perspective when the centroid is on the optical axis",
              "statement", "checked", S + "approximations.check_paraperspective"),
    BookClaim("weak-rule-sign", P4, "the\nweak image lies 8 pixels *farther* from the principal point", "sign",
              "checked", T + "test_weak_perspective_puts_a_deeper_point_farther_out"),
    BookClaim("para-matrix", P4, "P_\\mathrm{para} =", "identity", "checked",
              T + "test_paraperspective_matrix_of_the_text_is_the_package_one"),
    # --- chapter 5 -------------------------------------------------------------------------------------------
    BookClaim("taylor-not-eq17", P5, "So the first-order expansion is **not** {eq}`eq-17` in general.", "quantifier",
              "checked", S + "affine.check_taylor"),
    BookClaim("centroid-affine", P5, "an affine map sends the centroid of any set of points\nto the centroid of their "
              "images", "quantifier", "checked", T + "test_affine_maps_keep_centroids_perspective_does_not"),
    BookClaim("affine-fit-4", P5, "At least 4\npoints not on one plane are needed", "count", "checked",
              T + "test_affine_fit_needs_four_points_off_a_plane"),
    # --- chapter 6 -------------------------------------------------------------------------------------------
    BookClaim("six-conditions", P6, "$R^T R = I$ is six scalar equations (the matrix is symmetric), so nine entries "
              "minus six conditions leave\n**three degrees of freedom**", "count", "checked",
              S + "rotations.check_euler_orthonormal"),
    BookClaim("kappa-object-z", P6, "But $\\kappa$ turns about the object's $z$ axis, which is the optical\naxis only "
              "when $\\mathbf{r}_3 = (0, 0, 1)$", "statement", "corrected",
              T + "test_kappa_turns_about_the_object_z_axis_on_the_composed_R",
              was="and only swing, about the optical axis, fits"),
    BookClaim("omega-tilt", P6, "So $\\omega$ always turns the camera about its own $x_c$ axis", "quantifier",
              "checked", "erratum:pan-tilt-swing"),
    BookClaim("conventions-count", P6, "There are twelve\naxis sequences (six with three different axes, six such as "
              "$z, x, z$ that repeat one)", "count", "corrected", T + "test_twelve_axis_sequences",
              was="make 24 conventions, and 48"),
    BookClaim("gimbal-rank", P6, "The smallest falls to zero at phi = +-90 degrees", "count", "checked",
              S + "rotations.check_rotations"),
    BookClaim("gimbal-same-matrix", P6, "Two different triples\nwith the same $\\omega - \\kappa$ give the same matrix",
              "quantifier", "checked", T + "test_gimbal_lock_depends_on_the_difference_at_plus_90_and_the_sum_at_minus_90"),
    BookClaim("quaternion-exactly-unit", "book/06_rotations_axis_angle.md", "is a rotation exactly when $\\|q\\| = 1$", "quantifier", "checked",
              S + "rotations.check_quaternion"),
    BookClaim("half-angle-tangent", "book/06_rotations_axis_angle.md", "proves the four identities the code relies on",
              "identity", "checked", S + "rotations.check_half_angle_tangent"),
    # --- chapter 7 -------------------------------------------------------------------------------------------
    BookClaim("cross-ratio-value", P7, "For points at $0, 1, 2, 3$, $\\tau = (2 \\cdot 2)/(1 \\cdot 3) = 4/3$", "count",
              "checked", "erratum:cross-ratio-signed"),
    BookClaim("cross-ratio-sign", P7, "$\\tau$ is negative exactly when the pair $A, B$\nseparates the pair $C, D$",
              "sign", "checked", "erratum:cross-ratio-signed"),
    BookClaim("cross-ratio-six", P7, "It does not take 24 values, only six", "count", "checked", S + "invariants.check_cross_ratio_permutations"),
    BookClaim("pencil-sine", P7, "every transversal gives the sine formula", "identity", "checked",
              S + "invariants.check_pencil"),
    # --- chapter 8 -------------------------------------------------------------------------------------------
    BookClaim("dlt-six-points", "book/08_images_in_data.md", "need $\\lceil 11 / 2 \\rceil = 6$ points", "count",
              "checked", T + "test_the_dlt_needs_six_points_and_three_of_its_equations_are_two"),
    BookClaim("chasles", P7, "walking $P$ around the curve changes the four lines but never their cross ratio",
              "quantifier", "checked", S + "invariants.check_chasles"),
    # --- chapter 9 -------------------------------------------------------------------------------------------
    BookClaim("finite-camera-count", P9, "Eleven numbers ($P$ up to scale) are exactly five interior parameters, "
              "three angles and the three coordinates of $C$.", "count", "checked",
              "tests/test_finite.py::test_finite_camera_is_W_R_T_with_T_minus_R_C"),
    BookClaim("principal-axis-forward", P9, "$\\det(M)\\,\\mathbf m_3$ points forward for every multiple of $P$",
              "sign", "checked", "tests/test_finite.py::test_principal_axis_points_forward_whatever_the_sign_of_P"),
    BookClaim("depth-any-scale", P9, "so the depth is $z_c$ whatever $k$, and its sign says whether the point is in "
              "front", "sign", "checked", S + "real_cameras.check_depth_sign"),
    BookClaim("cone-vertex", P9, "The cone's vertex is the centre", "identity", "checked",
              S + "real_cameras.check_back_projection"),
    BookClaim("iac-no-real-point", P9, "it has no real point", "quantifier", "checked",
              "tests/test_finite.py::test_the_image_of_the_absolute_conic_depends_on_W_alone_and_gives_W_back"),
    BookClaim("pose-inverse-both-parts", P9P, "and both parts change: inverting the rotation alone gives a "
              "different, wrong pose", "statement", "checked",
              "tests/test_poses.py::test_the_inverse_pose_inverts_rotation_and_translation"),
    BookClaim("rpy-transpose", P9P, "the book's matrix with angles $(\\omega, \\phi, \\kappa)$ is the transpose of "
              "the roll-pitch-yaw matrix with roll $\\omega$, pitch $\\phi$ and yaw $\\kappa$", "identity", "checked",
              "tests/test_poses.py::test_roll_pitch_yaw_is_scipys_ZYX_and_the_books_R_transposed"),
    BookClaim("small-rotation-order", P9P, "It is not quite a rotation ($R^T R = I - [\\boldsymbol\\theta]_\\times^2$, "
              "off by $\\theta^2$)", "count", "checked", "tests/test_poses.py::test_a_small_rotation_is_first_order"),
    # --- chapter 10 ------------------------------------------------------------------------------------------
    BookClaim("barrel-sign", P10, "with $k_1 < 0$ it is less than one away from the centre and points move "
              "inwards", "sign", "checked",
              "tests/test_distortion.py::test_the_sign_of_k1_barrel_pulls_in_and_pincushion_pushes_out"),
    BookClaim("jacobian-symmetric", P10, "Its Jacobian is symmetric", "quantifier", "checked",
              S + "real_cameras.check_distortion_jacobian"),
    BookClaim("fold-radius", P10, "grows until $r^2 = -1/(3 k_1)$ and then shrinks", "count", "checked",
              S + "real_cameras.check_distortion_jacobian"),
    BookClaim("fixed-point-is-opencv", P10, "The fixed-point answer is what `cv2.undistortPoints` returns at its "
              "default criteria, to rounding", "statement", "checked",
              "tests/test_distortion.py::test_the_fixed_point_inverse_is_what_cv2_undistortPoints_runs_by_default"),
    BookClaim("calibration-matches-opencv", P10C, "the two agree to better than $10^{-8}$ relative in every interior "
              "parameter and coefficient", "count", "checked",
              "tests/test_pose_calibration.py::test_calibrate_lens_matches_cv2_calibrateCamera"),
    BookClaim("pnp-matches-opencv", P10C, "finds the same pose to $10^{-8}$", "count", "checked",
              "tests/test_pose_calibration.py::test_solve_pnp_finds_cv2_solvePnPs_pose"),
)


def book_claims_markdown(heading_level=2):
    """The ledger page's section on the book's own claims: one line per claim, by page, corrected ones first.

    Each line gives the claim's id, its kind, its verdict, the check that decides it and, for a corrected claim,
    the second edition's wording. The quotes are shown as code, word for word.
    """
    hashes = "#" * heading_level
    out = [f"{hashes} Claims of the book's own text", "",
           f"{len(BOOK_CLAIMS)} claims of the chapters, {sum(c.verdict == 'corrected' for c in BOOK_CLAIMS)} of them "
           "corrected by the audit of the third edition. Each quotes its page word for word "
           "(`tests/test_book_claims.py` fails when the sentence changes), and each corrected one keeps the "
           "wording it replaced, which no chapter may contain again.", ""]
    for page in sorted({c.page for c in BOOK_CLAIMS}):
        doc = page.removeprefix("book/").removesuffix(".md")
        out += [f"{hashes}# {{doc}}`{doc}`", ""]
        claims = sorted((c for c in BOOK_CLAIMS if c.page == page), key=lambda c: c.verdict != "corrected")
        for c in claims:
            quote = " ".join(c.quote.split())
            line = f"- `{c.id}` ({c.kind}, **{c.verdict}**): ``{quote}`` Check: `{c.check}`."
            if c.was:
                line += f" Was: ``{' '.join(c.was.split())}``."
            out.append(line)
        out.append("")
    return "\n".join(out)
