"""The ledger of the book's own claims (issue 25, item 1), and the tests that decide its numeric claims.

Each record of camtheory.symbolic.ledger.book_claims quotes its page word for word, so a rewritten sentence makes
its record stale; its check must exist, and a corrected claim's old wording must be gone from every page. The tests
below the ledger's are the checks it names: each is written so that the second edition's wrong claim fails it.
"""

import itertools
import re
from pathlib import Path

import numpy as np
import pytest

from camtheory import approximations, camera, rotations
from camtheory.symbolic import ledger as L
from camtheory.symbolic.ledger.book_claims import BOOK_CLAIMS, BookClaim

ROOT = Path(__file__).resolve().parent.parent


def _norm(text):
    return re.sub(r"\s+", " ", text).strip()


def _pages():
    return {f"book/{p.name}": _norm(p.read_text(encoding="utf-8")) for p in sorted((ROOT / "book").glob("*.md"))}


def test_every_book_claim_quotes_its_page_word_for_word():
    pages = _pages()
    stale = [(c.id, c.page) for c in BOOK_CLAIMS if _norm(c.quote) not in pages.get(c.page, "")]
    assert stale == [], f"claims whose quote is no longer on their page: {stale}"


def test_every_corrected_claim_is_gone_from_every_chapter():
    pages = _pages()
    back = [(c.id, page) for c in BOOK_CLAIMS if c.was for page, text in pages.items()
            if _norm(c.was) in text and not page.endswith(("errata.md", "ledger.md"))]
    assert back == [], f"the second edition's wording is back: {back}"


def test_every_book_claim_check_exists_and_every_proof_holds():
    assert len(BOOK_CLAIMS) >= 30 and len({c.id for c in BOOK_CLAIMS}) == len(BOOK_CLAIMS)
    for c in BOOK_CLAIMS:
        assert L.run_check(c.check) is True, c.id


def test_the_audit_took_quantifiers_signs_and_counts_and_lists_its_corrections():
    kinds = {c.kind for c in BOOK_CLAIMS}
    assert {"quantifier", "sign", "count"} <= kinds
    assert sum(c.verdict == "corrected" for c in BOOK_CLAIMS) >= 10
    assert {f"book/0{i}" for i in range(1, 8)} <= {c.page.split("_", 1)[0] for c in BOOK_CLAIMS}


def test_book_claim_validates_its_fields():
    with pytest.raises(ValueError, match="kind"):
        BookClaim("x", "book/x.md", "q", "vibe", "checked", "erratum:det-wr")
    with pytest.raises(ValueError, match="verdict"):
        BookClaim("x", "book/x.md", "q", "count", "plausible", "erratum:det-wr")
    with pytest.raises(ValueError, match="check"):
        BookClaim("x", "book/x.md", "q", "count", "checked", "")
    with pytest.raises(ValueError, match="was"):
        BookClaim("x", "book/x.md", "q", "count", "corrected", "erratum:det-wr")


def test_the_ledger_page_lists_every_book_claim():
    page = (ROOT / "book" / "ledger.md").read_text(encoding="utf-8")
    missing = [c.id for c in BOOK_CLAIMS if f"`{c.id}`" not in page]
    assert missing == [], f"run scripts/generate_errata_page.py: {missing}"


# --- the checks the ledger names -------------------------------------------------------------------------------


def test_kappa_turns_about_the_object_z_axis_on_the_composed_R():
    # The second edition called kappa a swing about the optical axis and tested single factors only; on the
    # composed R = Rx Ry Rz a change of kappa moves the optical axis r3 unless omega = phi = 0.
    def dr3_dkappa(build, w, p, k, h=1e-6):
        return (build(w, p, k + h)[2] - build(w, p, k - h)[2]) / (2 * h)

    book = rotations.euler_to_matrix
    assert np.allclose(dr3_dkappa(book, 0.4, 0.6, 1.0), [-0.2272, 0.6087, 0.0], atol=1e-4)
    assert np.allclose(dr3_dkappa(book, 0.0, 0.0, 1.0), 0.0, atol=1e-9)

    def moving(w, p, k):  # Rz(kappa) Ry(phi) Rx(omega): kappa is leftmost, about the camera's z_c
        return rotations.rotation_z(k) @ rotations.rotation_y(p) @ rotations.rotation_x(w)

    rng = np.random.default_rng(25)
    for w, p, k in rng.uniform(-1.5, 1.5, size=(20, 3)):
        assert np.allclose(dr3_dkappa(moving, w, p, k), 0.0, atol=1e-8)
        R = book(w, p, k)
        # kappa: R^T dR is a turn about the object's z; omega: dR R^T is a turn about the camera's x_c
        dR_k = (book(w, p, k + 1e-6) - book(w, p, k - 1e-6)) / 2e-6
        dR_w = (book(w + 1e-6, p, k) - book(w - 1e-6, p, k)) / 2e-6
        assert np.allclose(R.T @ dR_k, [[0, 1, 0], [-1, 0, 0], [0, 0, 0]], atol=1e-6)
        assert np.allclose(dR_w @ R.T, [[0, 0, 0], [0, 0, 1], [0, -1, 0]], atol=1e-6)


def test_image_distance_exceeds_focal_length_only_beyond_it():
    from camtheory import pinhole

    f = 25.0
    for zo in (25.1, 30.0, 101 * f, 1e6):
        assert pinhole.thin_lens_image_distance(f, zo) > f
    assert pinhole.image_distance_excess(f, 21 * f) == pytest.approx(0.05)
    assert pinhole.image_distance_excess(f, 101 * f) == pytest.approx(0.01)
    # Inside the focal length there is no real image: the lens equation gives a negative (virtual) z_i, so
    # "always exceeds" needs its condition z_o > f_lens.
    zi = 1.0 / (1.0 / f - 1.0 / 20.0)
    assert zi < 0


def test_changing_interior_parameters_is_one_affine_map():
    cam = camera.Camera.from_euler(1.0, 700.0, 650.0, 320.0, 240.0, 0.3, -0.2, 0.5, [0.2, -0.1, 6.0])
    other = camera.Camera.from_euler(1.4, 700.0, 500.0, 300.0, 260.0, 0.3, -0.2, 0.5, [0.2, -0.1, 6.0])
    X = np.random.default_rng(1).uniform(-1, 1, size=(50, 3))
    A = other.W @ np.linalg.inv(cam.W)  # the map W' W^-1 of the text
    assert np.allclose(A[2], [0, 0, 1])  # affine: last row (0, 0, 1)
    p, q = cam.project(X), other.project(X)
    assert np.allclose(q, p @ A[:2, :2].T + A[:2, 2])
    # An exterior change is not one map of the image: points at other depths move differently.
    moved = camera.Camera.from_euler(1.0, 700.0, 650.0, 320.0, 240.0, 0.3, -0.2, 0.5, [0.8, -0.1, 6.0]).project(X)
    fit = np.linalg.lstsq(np.column_stack([p, np.ones(len(p))]), moved, rcond=None)
    assert fit[1].max() > 1.0  # no affine map of the old pixels gives the new ones


def test_eq17_has_the_degrees_of_freedom_of_weak_perspective():
    # Section 3.9 gave eq. 17 eight degrees of freedom; eq. 17 is weak perspective about the centroid: 7.
    from camtheory.symbolic import affine as sym_affine
    from camtheory.symbolic import homogeneous as sym_h
    from camtheory.symbolic.rotations import euler_matrix, kappa, omega, phi

    Re = euler_matrix()
    P17 = sym_affine.eq17_matrix().subs({sym_affine.R[i, j]: Re[i, j] for i in range(3) for j in range(3)})
    free = sorted((P17.free_symbols - {omega, phi, kappa}), key=str) + [omega, phi, kappa]
    dof = sym_h._dof(P17, free)
    assert dof == 7, f"eq. 17 has {dof} degrees of freedom"
    assert sym_h.camera_hierarchy()["affine"]["dof"] == 8  # the 8 belong to the general affine camera


def test_hartley_zisserman_ladder_is_the_calibrated_counts():
    from camtheory.symbolic import homogeneous as sym_h

    h = sym_h.camera_hierarchy()
    ladder = [h["orthographic"]["dof_calibrated"], h["scaled_orthographic"]["dof_calibrated"],
              h["weak_perspective"]["dof"], h["affine"]["dof"]]
    assert ladder == [5, 6, 7, 8]


def test_weak_perspective_puts_a_deeper_point_farther_out():
    # Exercise ex-weak-rule: 200 px from the principal point, 4 % deeper than the mean: weak perspective at 208.
    cam = camera.Camera(1.0, 800.0, 800.0, 320.0, 240.0, np.eye(3), [0.0, 0.0, 10.0])
    zbar = 10.0
    zc = zbar * 1.04
    xc = 200.0 * zc / 800.0  # true offset 200 px
    true = cam.project([[xc, 0.0, zc - 10.0]])[0, 0] - 320.0
    weak = approximations.weak_perspective_matrix(cam.W, cam.R, cam.T, zbar)
    weak_c = camera.project_homogeneous(weak, [[xc, 0.0, zc - 10.0]])[0, 0] - 320.0
    assert true == pytest.approx(200.0) and weak_c == pytest.approx(208.0)


def test_paraperspective_matrix_of_the_text_is_the_package_one():
    rng = np.random.default_rng(7)
    for _ in range(10):
        w, p, k = rng.uniform(-1, 1, 3)
        cam = camera.Camera.from_euler(1.0, 600.0, 620.0, 300.0, 250.0, w, p, k, [*rng.uniform(-2, 2, 2), 8.0])
        Xbar = rng.uniform(-0.5, 0.5, 3)
        xb, yb, zb = cam.R @ Xbar + cam.T
        r1, r2, r3 = cam.R
        J = np.vstack([cam.sx * cam.f * (r1 - xb / zb * r3), cam.sy * cam.f * (r2 - yb / zb * r3)]) / zb
        P = approximations.paraperspective_matrix(cam.W, cam.R, cam.T, Xbar)
        assert np.allclose(P[:2, :3], J) and np.allclose(P[:2, 3], cam.project(Xbar)[0] - J @ Xbar)
        assert np.allclose(P[2], [0, 0, 0, 1])


def test_affine_maps_keep_centroids_perspective_does_not():
    rng = np.random.default_rng(3)
    X = rng.uniform(-1, 1, size=(30, 3))
    M, v = rng.normal(size=(2, 3)), rng.normal(size=2)
    assert np.allclose((X @ M.T + v).mean(axis=0), X.mean(axis=0) @ M.T + v)
    cam = camera.Camera.from_euler(1.0, 500.0, 500.0, 320.0, 240.0, 0.2, 0.3, 0.1, [0.5, 0.2, 2.5])
    assert not np.allclose(cam.project(X).mean(axis=0), cam.project(X.mean(axis=0))[0], atol=0.1)


def test_affine_fit_needs_four_points_off_a_plane():
    from camtheory.affine import AffineCamera

    cam = camera.Camera.from_euler(1.0, 500.0, 500.0, 320.0, 240.0, 0.2, 0.3, 0.1, [0.5, 0.2, 30.0])
    X4 = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
    fit = AffineCamera.fit(X4, cam.project(X4))
    assert fit.rms < 1e-9  # 4 points off a plane: 8 equations, 8 unknowns, an exact fit
    planar = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0], [0.5, 0.2, 0]], dtype=float)
    with pytest.raises(ValueError):
        AffineCamera.fit(planar, cam.project(planar))


def test_twelve_axis_sequences():
    sequences = [s for s in itertools.product("xyz", repeat=3) if s[0] != s[1] and s[1] != s[2]]
    assert len(sequences) == 12
    assert sum(len(set(s)) == 3 for s in sequences) == 6
    # Turns about the fixed x, y, z are turns about the moving z, y', x'': one formula, two descriptions.
    R = rotations.euler_to_matrix(0.3, -0.7, 1.1)
    assert np.allclose(R, rotations.rotation_x(0.3) @ rotations.rotation_y(-0.7) @ rotations.rotation_z(1.1))


def test_gimbal_lock_depends_on_the_difference_at_plus_90_and_the_sum_at_minus_90():
    e = rotations.euler_to_matrix
    assert np.allclose(e(0.5, np.pi / 2, 0.2), e(0.8, np.pi / 2, 0.5))  # same omega - kappa
    assert np.allclose(e(0.5, -np.pi / 2, 0.2), e(0.3, -np.pi / 2, 0.4))  # same omega + kappa
    assert not np.allclose(e(0.5, np.pi / 3, 0.2), e(0.8, np.pi / 3, 0.5))


def test_the_dlt_needs_six_points_and_three_of_its_equations_are_two():
    rng = np.random.default_rng(11)
    P = rng.normal(size=(3, 4))

    def dlt_rows(X):
        Xh = np.column_stack([X, np.ones(len(X))])
        x = Xh @ P.T
        rows = []
        for Xi, (c, r, w) in zip(Xh, x):
            c, r = c / w, r / w
            z = np.zeros(4)
            # the three components of x \times (P X), x = (c, r, 1), as rows acting on (p1, p2, p3)
            rows += [np.r_[z, -Xi, r * Xi], np.r_[Xi, z, -c * Xi], np.r_[-r * Xi, c * Xi, z]]
        return np.array(rows)

    X = rng.normal(size=(6, 3))
    A = dlt_rows(X)
    x = np.column_stack([X, np.ones(6)]) @ P.T
    c, r = x[:, 0] / x[:, 2], x[:, 1] / x[:, 2]
    # the third equation of each point is -(c e1 + r e2): a combination of its first two
    assert np.allclose(A[2::3], -(c[:, None] * A[0::3] + r[:, None] * A[1::3]))
    assert np.linalg.matrix_rank(A) == np.linalg.matrix_rank(np.vstack([A[0::3], A[1::3]])) == 11  # 6 points: unique
    assert np.linalg.matrix_rank(dlt_rows(X[:5])) == 10  # 5 points: a 2-dimensional family, not one P
