"""Smoke tests of the benchmark suite (benchmarks/): it runs on small inputs and computes the right ratios.

Nothing here asserts how fast anything is. The timing helper is checked with a fake clock, the ratios and
verdicts with made-up times, and the suite's functions on inputs small enough to run in a second or two,
including the cross-checks against OpenCV and scipy that guard every timed comparison.
"""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    # benchmarks/ is not installed; it is imported from the repository root.
    sys.path.insert(0, str(ROOT))

from benchmarks import _timing, book, grading, imports, projection, report, rotations, run  # noqa: E402

# -- timing -----------------------------------------------------------------------------------------------


class FakeClock:
    """perf_counter stand-in: each call to a timed function advances it by the next preset duration."""

    def __init__(self):
        self.now = 0.0

    def __call__(self):
        return self.now

    def tick(self, durations):
        it = iter(durations)

        def fn():
            self.now += next(it)

        return fn


def test_best_of_keeps_the_smallest_time_of_each_candidate(monkeypatch):
    clock = FakeClock()
    monkeypatch.setattr(_timing.time, "perf_counter", clock)
    got = _timing.best_of({"a": clock.tick([3.0, 1.0, 2.0]), "b": clock.tick([0.5, 4.0, 0.25])}, repeat=3)
    assert got == {"a": 1.0, "b": 0.25}


def test_best_of_interleaves_the_candidates():
    calls = []
    _timing.best_of({"a": lambda: calls.append("a"), "b": lambda: calls.append("b")}, repeat=3)
    assert calls == ["a", "b"] * 3


def test_best_of_restores_the_garbage_collector():
    import gc

    assert gc.isenabled()
    with pytest.raises(ZeroDivisionError):
        _timing.best_of({"boom": lambda: 1 / 0}, repeat=1)
    assert gc.isenabled()


@pytest.mark.parametrize("repeat", [0, -1, 1.5, "3"])
def test_best_of_rejects_bad_repeat(repeat):
    with pytest.raises(ValueError, match="repeat"):
        _timing.best_of({"a": lambda: None}, repeat)


def test_machine_info_names_the_libraries():
    info = _timing.machine_info()
    assert info["numpy"] == np.__version__
    assert info["cores"] >= 1
    lines = report.machine_lines(info)
    assert any(np.__version__ in line for line in lines)


# -- ratios and verdicts ----------------------------------------------------------------------------------


def test_speedup_is_reference_over_subject():
    assert report.speedup(0.01, 0.3) == pytest.approx(30.0)
    assert report.speedup(0.3, 0.01) == pytest.approx(1 / 30)


@pytest.mark.parametrize("bad", [0.0, -1.0, float("nan")])
def test_speedup_rejects_non_positive_times(bad):
    with pytest.raises(ValueError, match="subject_s"):
        report.speedup(bad, 1.0)
    with pytest.raises(ValueError, match="reference_s"):
        report.speedup(1.0, bad)


def test_opencv_target_met_and_missed():
    met = report.Row("s", "Camera.project", 0.010, "cv2.projectPoints", 0.300, report.VS_OPENCV)
    assert met.speedup == pytest.approx(30.0)
    assert met.met is True and met.shortfall == 1.0
    assert met.status() == "met"
    missed = report.Row("s", "Camera.project", 0.020, "cv2.projectPoints", 0.300, report.VS_OPENCV)
    assert missed.met is False
    # 15x instead of 20x: must get 20 / 15 times faster.
    assert missed.shortfall == pytest.approx(4 / 3)
    assert "missed" in missed.status() and "1.33x" in missed.status()


def test_copy_floor_target_is_eight_times_the_copy():
    # 7.9x the copy's time: met; 9.6x: missed, by 9.6 / 8.
    assert report.Row("s", "f", 0.0079, "X.copy()", 0.001, report.VS_COPY).met is True
    missed = report.Row("s", "f", 0.0096, "X.copy()", 0.001, report.VS_COPY)
    assert missed.met is False
    assert missed.shortfall == pytest.approx(1.2)


def test_scipy_and_import_targets():
    assert report.Row("s", "f", 2.0, "scipy", 1.0, report.VS_SCIPY).met is True  # twice scipy's time: at the target
    assert report.Row("s", "f", 2.02, "scipy", 1.0, report.VS_SCIPY).met is False
    assert report.Row("s", "f", 0.149, "numpy", 0.1, report.VS_NUMPY_IMPORT).met is True
    slow = report.Row("s", "f", 0.2, "numpy", 0.1, report.VS_NUMPY_IMPORT)
    assert slow.shortfall == pytest.approx(2 / 1.5)


def test_rows_without_target_or_figure():
    measured = report.Row("book", "clean build", 90.0, note="build ok")
    assert measured.met is None and measured.shortfall is None
    assert measured.status() == "measured; build ok"
    pending = report.Row("grading", "script", None, note="pending")
    assert pending.speedup is None and pending.status() == "pending"


def test_target_must_be_positive():
    with pytest.raises(ValueError, match="min_speedup"):
        report.Target(0.0, "nothing")


def test_markdown_table_has_one_line_per_row():
    rows = [
        report.Row("a|b", "Camera.project", 0.0123, "cv2.projectPoints", 0.5, report.VS_OPENCV),
        report.Row("grading", "script", None, note="pending"),
    ]
    lines = report.markdown_table(rows).splitlines()
    assert len(lines) == 2 + len(rows)
    assert all(line.startswith("| ") or line.startswith("|---") for line in lines)
    # A literal pipe in a cell is escaped, so every line has the same number of columns.
    assert lines[2].count(" | ") == lines[0].count(" | ")
    assert "12.3 ms" in lines[2] and "500 ms" in lines[2] and "40.7x faster" in lines[2]


@pytest.mark.parametrize(
    "seconds, text", [(None, "n/a"), (812e-6, "812 us"), (0.0413, "41.3 ms"), (2.414, "2.41 s"), (92.0, "1 min 32 s")]
)
def test_format_time(seconds, text):
    assert report.format_time(seconds) == text


# -- projection -------------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def scene():
    return projection.make_scene(300, seed=1)


@pytest.mark.parametrize("model", ["perspective", "weak_perspective"])
def test_projection_candidates_agree_with_opencv(scene, model):
    fns = projection.candidates(scene, model)
    assert projection.verify(fns, projection.AGREE[model]) <= projection.PIXEL_ATOL
    for name in projection.AGREE[model]:
        assert fns[name]().shape == (300, 2)


def test_projection_scene_is_in_front_and_matches_an_independent_formula(scene):
    # Independent of camtheory: c = f sx xc / zc + c0 with Xc = R X + T.
    cam, X = scene["cam"], scene["X"]
    Xc = X @ cam.R.T + cam.T
    assert np.all(Xc[:, 2] > 0)
    expected = np.column_stack([cam.f * cam.sx * Xc[:, 0] / Xc[:, 2] + cam.c0, cam.f * cam.sy * Xc[:, 1] / Xc[:, 2] + cam.r0])
    np.testing.assert_allclose(projection.candidates(scene, "perspective")["Camera.project"](), expected, rtol=1e-12)


def test_projection_verify_catches_a_wrong_candidate(scene):
    fns = projection.candidates(scene, "perspective")
    fns["cv2.projectPoints"] = lambda: fns["cv2.perspectiveTransform"]() + 1e-3
    with pytest.raises(RuntimeError, match="cv2.projectPoints differs"):
        projection.verify(fns, projection.AGREE["perspective"])


def test_projection_rows_use_the_measured_times():
    times = {"X.copy()": 0.002, "Camera.project": 0.02, "project_homogeneous": 0.01,
             "cv2.projectPoints": 0.5, "cv2.perspectiveTransform": 0.004}
    rows = projection.rows_from_times("perspective", 1000, times)
    assert len(rows) == 6
    by = {(r.subject, r.reference): r for r in rows}
    assert by["Camera.project", "cv2.projectPoints"].speedup == pytest.approx(25.0)
    assert by["Camera.project", "cv2.projectPoints"].met is True
    assert by["Camera.project", "X.copy()"].shortfall == pytest.approx(1.25)  # 10x the floor, target 8x
    assert by["project_homogeneous", "X.copy()"].met is True
    assert by["project_homogeneous", "cv2.perspectiveTransform"].target is None


def test_projection_run_small():
    rows, raw = projection.run(n=200, repeat=1)
    assert set(raw) == {"perspective", "weak_perspective"}
    assert len(rows) == 12
    for row in rows:
        model = "weak_perspective" if "weak" in row.section else "perspective"
        assert row.subject_s == raw[model][row.subject]
        assert row.speedup == pytest.approx(raw[model][row.reference] / raw[model][row.subject])
        assert callable(row.extra["fn"])


def test_projection_rejects_bad_sizes_and_models(scene):
    with pytest.raises(ValueError, match="n must be"):
        projection.make_scene(0)
    with pytest.raises(ValueError, match="model must be"):
        projection.candidates(scene, "orthographic")


# -- rotations --------------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def batch():
    return rotations.make_batch(64, seed=2)


@pytest.mark.parametrize("direction", rotations.DIRECTIONS)
def test_rotation_directions_agree_with_scipy(batch, direction):
    _, ours, _, theirs = rotations.candidates(batch, direction)
    assert rotations.verify(ours, theirs, direction) <= rotations.ATOL


def test_seed_euler_matrix_is_scipy_xyz_inverted(batch):
    # The comparison the Euler rows rest on, checked from the factors written out by hand.
    from scipy.spatial.transform import Rotation

    w, p, k = batch["omega"][0], batch["phi"][0], batch["kappa"][0]
    Rx = np.array([[1, 0, 0], [0, np.cos(w), np.sin(w)], [0, -np.sin(w), np.cos(w)]])
    Ry = np.array([[np.cos(p), 0, -np.sin(p)], [0, 1, 0], [np.sin(p), 0, np.cos(p)]])
    Rz = np.array([[np.cos(k), np.sin(k), 0], [-np.sin(k), np.cos(k), 0], [0, 0, 1]])
    np.testing.assert_allclose(Rotation.from_euler("xyz", [w, p, k]).inv().as_matrix(), Rx @ Ry @ Rz, atol=1e-14)


def test_rotation_verify_catches_a_wrong_direction(batch):
    _, ours, _, _ = rotations.candidates(batch, "Euler -> matrix")
    with pytest.raises(RuntimeError, match="differ"):
        rotations.verify(ours, lambda: np.swapaxes(ours(), -1, -2), "Euler -> matrix")
    with pytest.raises(RuntimeError, match="shape"):
        rotations.verify(ours, lambda: ours()[:, 0], "Euler -> matrix")


def test_rotations_run_small():
    rows, raw = rotations.run(n=32, repeat=1)
    assert [r.section.split(": ", 1)[1] for r in rows] == list(rotations.DIRECTIONS)
    for row in rows:
        times = raw[row.section.split(": ", 1)[1]]
        assert row.target is report.VS_SCIPY
        assert row.speedup == pytest.approx(times[row.reference.removeprefix("scipy ")] / times[row.subject])


def test_rotations_reject_unknown_direction(batch):
    with pytest.raises(ValueError, match="direction must be"):
        rotations.candidates(batch, "matrix -> matrix")


# -- imports ----------------------------------------------------------------------------------------------


def test_import_children_cache_byte_code_outside_the_tree(monkeypatch):
    monkeypatch.setenv("PYTHONDONTWRITEBYTECODE", "1")
    env = imports.child_env()
    assert "PYTHONDONTWRITEBYTECODE" not in env
    assert Path(env["PYTHONPYCACHEPREFIX"]) == imports.PYCACHE
    assert ROOT not in imports.PYCACHE.parents


def test_import_measure_small():
    times = imports.measure(["camtheory"], runs=1)
    total_s, numpy_s = times["camtheory"]
    # camtheory imports numpy, so its total includes numpy's time measured in the same process.
    assert 0 < numpy_s < total_s


def test_import_rows_from_times():
    rows = imports.rows_from_times({"camtheory": (0.12, 0.1), "camtheory.figures": (0.9, 0.11)})
    assert [r.subject for r in rows] == ["import camtheory", "import camtheory.figures"]
    assert rows[0].met is True and rows[0].speedup == pytest.approx(0.1 / 0.12)
    assert rows[1].target is None and rows[1].reference_s == 0.11
    assert imports.rows_from_times({"camtheory": (0.2, 0.1)})[0].shortfall == pytest.approx(2 / 1.5)


def test_import_measure_rejects_bad_arguments():
    with pytest.raises(ValueError, match="runs"):
        imports.measure(["camtheory"], runs=0)
    with pytest.raises(ValueError, match="modules"):
        imports.measure(["scipy"], runs=1)


def test_importtime_top_lists_camtheory_modules():
    names = [name for _, _, name in imports.importtime_top("import camtheory", count=200)]
    assert "camtheory" in names and "camtheory.camera" in names


# -- book (the copy only; the builds take minutes) --------------------------------------------------------


def test_book_copy_of_head_is_the_committed_tree(tmp_path):
    dest = book.copy_repo(tmp_path / "src", "head")
    tracked = subprocess.run(["git", "-C", str(ROOT), "ls-files"], capture_output=True, text=True, check=True)
    files = [f for f in tracked.stdout.splitlines() if (ROOT / f).is_file() and not (ROOT / f).is_symlink()]
    assert files and all((dest / f).is_file() for f in files)
    assert not (dest / ".git").exists() and not (dest / ".venv").exists()


def test_book_build_imports_the_copied_camtheory(tmp_path):
    dest = book.copy_repo(tmp_path / "src", "head")
    env = book.build_env(dest)
    assert env["PYTHONPATH"].split(":")[0] == str(dest)
    book._check_copy_is_imported(dest, env)  # raises if the editable install of the shared tree wins
    with pytest.raises(RuntimeError, match="not from the copy"):
        book._check_copy_is_imported(dest, dict(env, PYTHONPATH=""))


def test_book_copy_rejects_unknown_source(tmp_path):
    with pytest.raises(ValueError, match="source must be"):
        book.copy_repo(tmp_path / "x", "branch")


# -- grading ----------------------------------------------------------------------------------------------


def test_grading_pending_without_script(tmp_path):
    rows, raw = grading.run(tmp_path / "bench_grading.py")
    assert raw == {"pending": True}
    assert rows[0].status().startswith("pending")


def test_grading_reports_the_script_figure(tmp_path):
    script = tmp_path / "bench_grading.py"
    script.write_text('print("warming up")\nprint(\'{"notebooks_per_minute": 42.5}\')\n')
    rows, raw = grading.run(script)
    assert raw["returncode"] == 0
    assert rows[0].status() == "notebooks_per_minute=42.5"


def test_grading_reports_a_failing_script(tmp_path):
    script = tmp_path / "bench_grading.py"
    script.write_text('import sys\nsys.exit("no exercises found")\n')
    rows, _ = grading.run(script)
    assert rows[0].status() == "failed (exit 1): no exercises found"


@pytest.mark.parametrize("stdout, figure", [("", ""), ("a\n\n 12 per s \n\n", "12 per s"), ('{"x": 1, "y": "z"}', "x=1, y=z")])
def test_grading_summarize(stdout, figure):
    assert grading.summarize(stdout) == figure


# -- the command line -------------------------------------------------------------------------------------


def test_main_prints_and_writes_the_table(tmp_path, capsys):
    out = tmp_path / "results.md"
    assert run.main(["--only", "rotations", "--batch", "16", "--repeat", "1", "--output", str(out)]) == 0
    printed = capsys.readouterr().out
    written = out.read_text()
    assert "| Figure | camtheory |" in printed
    for direction in rotations.DIRECTIONS:
        assert direction in printed and direction in written
    assert "python -m benchmarks --only rotations" in written


def test_main_rejects_bad_sizes():
    with pytest.raises(SystemExit):
        run.main(["--points", "0", "--no-write"])


def test_profile_lists_only_missed_targets():
    fast = report.Row("s", "fast", 1.0, "ref", 2.0, report.VS_SCIPY, extra={"fn": lambda: None})
    slow = report.Row("s", "slow", 3.0, "ref", 1.0, report.VS_SCIPY, extra={"fn": lambda: sum(range(100))})
    text = run.profile_text([fast, slow])
    assert "s: slow" in text and "s: fast" not in text
    assert "function calls" in text


def test_camtheory_option_checks_the_folder(tmp_path):
    with pytest.raises(SystemExit):
        run.parse_args(["--camtheory", str(tmp_path), "--no-write"])
    # This process imported camtheory from the repository: switching to another copy must refuse.
    (tmp_path / "camtheory").mkdir()
    (tmp_path / "camtheory" / "__init__.py").write_text("")
    import camtheory  # noqa: F401

    with pytest.raises(RuntimeError, match="already imported"):
        run.use_camtheory_from(tmp_path)
    assert str(tmp_path.resolve()) not in sys.path


@pytest.mark.parametrize("entry", [["-m", "benchmarks"], ["benchmarks/run.py"]])
def test_one_command_runs_the_suite(entry):
    args = [sys.executable, *entry, "--only", "rotations", "--batch", "8", "--repeat", "1", "--no-write"]
    out = subprocess.run(args, cwd=ROOT, capture_output=True, text=True, check=False)
    assert out.returncode == 0, out.stderr
    assert out.stdout.count("| rotations, batch of 8:") == len(rotations.DIRECTIONS)


# -- issue 16: every model, per call, one rotation, the command line -------------------------------------


def test_every_model_run_small():
    from camtheory.camera import MODELS

    rows, raw = projection.run_models(n=300, repeat=1)
    assert len(rows) == 2 * len(MODELS)
    assert {r.subject for r in rows} == {f"Camera.project {m}" for m in MODELS}
    for row in rows:
        assert row.target is None  # the targets apply from 1,000,000 points
        assert row.speedup == pytest.approx(raw[row.reference] / raw[row.subject])


def test_every_model_targets_apply_from_a_million_points(monkeypatch):
    monkeypatch.setattr(projection, "MODEL_TARGET_POINTS", 300)
    rows, _ = projection.run_models(n=300, repeat=1)
    assert {r.target for r in rows} == {report.VS_OPENCV, report.VS_COPY}


def test_every_model_verify_catches_a_wrong_model(scene):
    fns = projection.model_candidates(scene)
    assert projection.verify_models(scene, fns) <= projection.PIXEL_ATOL
    right = fns["Camera.project affine"]
    fns["Camera.project affine"] = lambda: right() + 1e-3
    with pytest.raises(RuntimeError, match="affine differs from its reference"):
        projection.verify_models(scene, fns)


def test_per_call_rows_compare_with_the_plain_expression(monkeypatch):
    monkeypatch.setattr(projection, "CALLS", 3)
    rows, raw = projection.run_per_call(repeat=1)
    by = {r.subject: r for r in rows}
    # Measured without targets (issue 24 dropped the per-call targets of issue 16).
    assert all(r.target is None for r in rows)
    assert by["Camera(...)"].reference_s == projection.CAMERA_BUDGET_S
    assert by["Camera.project perspective"].speedup == pytest.approx(
        raw["Camera.project perspective"]["plain numpy"] / raw["Camera.project perspective"]["Camera.project perspective"])


def test_plain_expressions_are_the_models():
    scene = projection.make_scene(8, seed=3)
    from camtheory.camera import MODELS

    for model in MODELS:
        np.testing.assert_allclose(projection.plain_expression(scene["cam"], scene["X"], model)(),
                                   scene["cam"].project(scene["X"], model), rtol=1e-12)


def test_rotations_one_rotation_rows():
    rows, raw = rotations.run(n=1, repeat=1)
    assert all(r.section.startswith("rotations, one rotation: ") for r in rows)
    assert all(r.target is rotations.VS_SCIPY_ONE for r in rows)
    assert len(rows) == len(rotations.DIRECTIONS)


def test_cli_row_compares_whole_processes():
    rows, times = imports.run_cli(runs=1)
    assert rows[0].subject == "camtheory --help" and rows[0].target is imports.VS_IMPORT_CAMTHEORY
    assert rows[0].speedup == pytest.approx(times['python -c "import camtheory"'] / times["camtheory --help"])


# -- lenses (issue 26) ---------------------------------------------------------------------------------------


def test_lens_rows_small_measure_both_sides_and_state_the_accuracy():
    from benchmarks import lenses

    (undistort,) = lenses.undistort_rows(2000, repeat=1)
    assert undistort.reference.startswith("cv2.undistortPoints") and undistort.target is lenses.WITHIN_2X
    assert undistort.subject_s > 0 and undistort.reference_s > 0
    assert "at least as accurate: met" in undistort.note  # Newton's residual beats five fixed-point steps
    (distort,) = lenses.distort_rows(2000, repeat=1)
    assert distort.reference.startswith("cv2.projectPoints") and distort.target is lenses.WITHIN_2X
    (calibration,) = lenses.calibration_rows(n_views=4, repeat=1)
    assert calibration.target is None and "(target 1e-06: met)" in calibration.note
