"""The benchmark's method: interleaved rounds, what a quick run may write, the plot, the chains.

Times are not asserted against a clock (the machine is shared): the window's frame breakdown
runs in --quick mode and its numbers must be printed.
"""

from __future__ import annotations

import re

import pytest

from pv112demo import bench
from pv112demo.gpu.programs import FeatureKey, feature_key
from pv112demo.timing import Timing, interleaved, paired_ratio

ROOT = bench.ROOT


def test_interleaved_rounds_alternate_and_take_self_timed_frames():
    order = []
    functions = {"a": lambda: order.append("a"),
                 "b": lambda: (order.append("b"), (0.25, 0.125))[1],
                 "c": lambda: order.append("c")}
    times = interleaved(functions, rounds=4, warmup=1)
    assert order == list("abc" "cba" "abc" "cba" "abc")
    assert times["b"].samples == (0.25,) * 4 and times["b"].cpu == (0.125,) * 4
    assert len(times["a"].samples) == len(times["a"].cpu) == 4
    a, b = Timing((1.0, 2.0, 4.0)), Timing((0.5, 1.0, 1.0))
    assert paired_ratio(a, b) == 2.0


def _features(key: FeatureKey, scene) -> set:
    out = {("lights", n) for n in range(len(key.lights))}
    for i, light in enumerate(key.lights):
        out |= {(i, attr) for attr in ("positional", "spot", "attenuated", "specular")
                if getattr(light, attr)}
    out |= {flag for flag in ("two_side", "local_viewer", "emission", "global_ambient",
                              "ambient", "diffuse") if getattr(key, flag)}
    normals = {"none": set(), "face": {"face"}, "vertex": {"vertex"},
               "both": {"face", "vertex"}}[scene.model.show_normals]
    return out | {("normals", kind) for kind in normals}


@pytest.mark.parametrize("chain", bench.feature_chains(), ids=lambda c: c.name)
def test_each_step_of_a_feature_chain_adds_one_feature(chain):
    scenes = chain.scenes[:-1] if chain.general_last else chain.scenes
    assert len(chain.steps) == len(chain.scenes)
    keys = [(feature_key(scene), scene) for scene in scenes]
    for (before, s0), (after, s1) in zip(keys, keys[1:]):
        assert _features(before, s0) < _features(after, s1)
        # One feature more: a term or flag (with whatever it needs of the lights), or one
        # attribute of a light, or one light more (with whatever it brings).
        added = _features(after, s1) - _features(before, s0)
        flags = {f for f in added if isinstance(f, str) or f[0] == "normals"}
        lights = {("lights", f[1]) if f[0] == "lights" else f for f in added - flags}
        lights = {("lights", f[0]) if isinstance(f[0], int) and f[0] >= len(before.lights)
                  else f for f in lights}
        assert len(flags) == 1 if flags else len(lights) == 1, added
    exact = {key.exact for key, _ in keys}
    assert len(exact) == 1, "a chain keeps its surface"


def test_a_quick_or_partial_run_never_writes_the_committed_results(capsys):
    committed = {name: (ROOT / name).read_bytes() for name in bench.RESULT_FILES}
    for argv in (["--quick", "--output", str(ROOT)], ["--only", "core", "--output", str(ROOT)]):
        assert bench.main(argv) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and "never rewrites the committed" in err
    assert {name: (ROOT / name).read_bytes() for name in bench.RESULT_FILES} == committed
    assert bench.QUICK_OUTPUT.name in (ROOT / ".gitignore").read_text()


def _rows(ms: list[float], errors: list[float], shape: str = "torus") -> list[bench.Measurement]:
    out = []
    for k, (t, e) in enumerate(zip(ms, errors)):
        for mode in bench.FRONT_MODES:
            out.append(bench.Measurement(shape, mode, "mesh", (8 * (k + 1), 8 * (k + 1)), 1,
                                         "blinn", "specialized", 100 * (k + 1), t, t / 2, 2.0,
                                         e / 4, e / 2, e, 0, 1000))
    out.append(bench.Measurement(shape, "phong", "exact", (28, 28), 1, "blinn", "specialized",
                                 60, ms[0] * 1.2, ms[0], 1.2, 0.38, 0.5, 0.5, 0, 1000))
    return out


@pytest.mark.parametrize("ms,errors", [
    ([2.0], [1.0]),                                          # a single point
    ([1.1, 1.3, 1.6, 2.0], [16.0, 9.0, 2.0, 0.9]),            # a quick run, a narrow range
    ([0.6 * 1.5 ** k for k in range(11)], [150.0 / 2 ** k for k in range(11)]),  # a full run
    ([0.05, 900.0], [0.3, 400.0]),                            # many decades
])
def test_the_plot_tick_labels_never_overlap(ms, errors):
    pytest.importorskip("matplotlib")
    import matplotlib.pyplot as plt

    fig = bench.figure(_rows(ms, errors) + _rows(ms, errors, "sphere"))
    try:
        assert bench.label_overlaps(fig) == 0
        labels = [t for ax in fig.axes for t in ax.get_xticklabels() if t.get_visible()]
        assert any(t.get_text() for t in labels), "the axes keep labels"
    finally:
        plt.close(fig)


@pytest.mark.gl
def test_the_window_frame_breakdown_runs_quick_and_prints_numbers(tmp_path, capsys):
    committed = (ROOT / "BENCHMARKS.md").read_bytes()
    assert bench.main(["--quick", "--only", "window", "--rounds", "3",
                       "--output", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    number = r"\d+\.\d\d"
    for demo in ("material", "position"):
        for size, scale in (("1280x720", "1"), ("1920x1080", "2")):
            row = re.search(rf"\| {demo} \| {size} \| {scale} \| ({number}) \| ({number}) \| "
                            rf"({number})x \| ({number}) \| ({number}) \| ({number})x \| "
                            rf"({number})x, ({number})x \|", out)
            assert row, f"no frame ratios for {demo} {size}"
            for frame in ("ui", "drag"):
                parts = re.search(rf"\| {demo} \| {size} @{scale} \| {frame} \|"
                                  rf"( {number} \|){{5}}", out)
                assert parts, f"no breakdown for {demo} {size} {frame}"
    assert (tmp_path / "BENCHMARKS.md").exists()
    assert (ROOT / "BENCHMARKS.md").read_bytes() == committed


@pytest.mark.gl
def test_the_labs_drag_frame_and_reload_are_measured(tmp_path, capsys):
    committed = (ROOT / "BENCHMARKS.md").read_bytes()
    assert bench.main(["--quick", "--only", "lab", "--rounds", "3",
                       "--output", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    number = r"\d+\.\d\d"
    for size, scale in (("1280x720", "1"), ("1920x1080", "2")):
        row = re.search(rf"\| {size} \| {scale} \| 3 x \d+x\d+ \| ({number}) \| ({number}) \| "
                        rf"({number})x \| ({number})x \| (\d\.\d+) \| (\d\.\d+) \|", out)
        assert row, f"no lab row for {size}"
        assert 0.0 < float(row.group(5)) < 10.0  # every reload was seen (the loop's own guard)
    assert (ROOT / "BENCHMARKS.md").read_bytes() == committed


# --- the real window against the 1997 tutors --------------------------------------------------


def test_a_ratio_is_the_median_of_the_rounds_ratios():
    from pv112demo.bench_real import Case, CaseTimes, ratio_spread

    row = CaseTimes(Case("material", (1280, 720), 1.0, "gouraud", "drag", "view.screen"))
    phases = {"views": 1.0, "build": 1.0, "draw": 1.0, "swap": 1.0, "total": 4.0}
    for app, tutor in ((10.0, 5.0), (6.0, 6.0), (9.0, 3.0), (8.0, 4.0)):
        row.app.append({"cpu_ms": app, "wall_ms": app, "x_ms": 0.0, "changes": 60,
                        "frames": 60, "idle_frames": 0, "phases_ms": phases})
        row.tutor.append({"cpu_ms": tutor, "wall_ms": tutor, "x_ms": 0.0, "view": "401x322"})
    s = row.summary()
    assert row.ratios("cpu_ms") == [2.0, 1.0, 3.0, 2.0]
    assert s["ratio_cpu_ms"] == 2.0  # per round, then the median: not 8.5 / 4.5
    assert s["spread_cpu_ms"] == pytest.approx(ratio_spread([2.0, 1.0, 3.0, 2.0]))
    assert s["scene_changes"] == 60 and s["idle_frames"] == 0
    assert ratio_spread([1.0, 1.2]) == pytest.approx(0.1 / 1.1)


def test_a_tutor_row_whose_gesture_missed_frames_gets_no_verdict():
    # A drag that changed nothing (its target off the window) costs an idle frame: its ratio
    # would read as met.
    row = {"scene_changes": 0, "frames": 60, "ratio_cpu_ms": 0.1}
    assert bench.row_verdict(row, 1.5).startswith("**invalid** (the scene changed in 0 of 60")
    assert bench.row_verdict({**row, "scene_changes": 60}, 1.5) == "met"
    assert bench.row_verdict({**row, "scene_changes": 60, "ratio_cpu_ms": 3.0}, 1.5) \
        == "**missed** (2.00x the target)"


def test_the_tutors_are_built_only_from_a_folder_that_has_them(tmp_path, capsys):
    from pv112demo.bench_real import HARNESS, build_tutors

    assert HARNESS.is_file() and "redisplay_all" in HARNESS.read_text()
    with pytest.raises(RuntimeError, match="lightmaterial.c"):
        build_tutors(tmp_path, tmp_path / "build")
    assert bench.main(["--quick", "--only", "tutors", "--tutors", str(tmp_path / "none"),
                       "--output", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "no such folder" in err


@pytest.mark.xvfb
def test_the_real_window_is_timed_without_the_tutors_and_says_so(tmp_path):
    import shutil

    if shutil.which("Xvfb") is None:
        pytest.skip("Xvfb not installed (apt-get install xvfb)")
    from pv112demo.bench_real import all_cases, measure

    cases = [c for c in all_cases(quick=True) if c.demo == "material" and c.mode == "gouraud"
             and c.gesture == "key" or (c.demo == "position" and c.target == "view.screen"
                                        and c.mode == "phong")]
    result = measure(cases, None, rounds=1, starts=1, frames=5, say=lambda _text: None)
    assert result["tutors"].startswith("not measured")
    assert len(result["rows"]) == 2
    for row in result["rows"]:
        assert row["app_cpu_ms"] > 0 and row["ratio_cpu_ms"] is None
        assert row["scene_changes"] == row["frames"] == 5  # every timed frame changed it
        assert row["idle_frames"] == 0
        # The synchronized breakdown: the views' pixels paid where they are drawn.
        assert row["phases_sync_ms"]["views"] > 0 and row["phases_sync_ms"]["total"] > 0
        assert row["app_view_pixels"] > 0 and row["tutor_view_pixels"] is None
    assert set(result["start"]) == {"material", "position"}
    assert all(0 < s["app_wall"] < 30 for s in result["start"].values())
    report = "\n".join(bench.tutors_report(result))
    assert "not measured" in report and "Start to the first frame" in report
    assert "GPU finished after each phase" in report


@pytest.mark.xvfb
def test_every_drag_target_is_pressed_where_it_can_be_seen_and_changes_the_scene():
    # At the projector's size and UI scale 2 the panel's Se slider lay below the page's
    # visible part: the press landed on nothing and its rows timed idle frames.
    import shutil

    if shutil.which("Xvfb") is None:
        pytest.skip("Xvfb not installed (apt-get install xvfb)")
    from pv112demo.bench_real import SIZES, Worker, XServer, tutor_cases
    from pv112demo.ui.layout import Rect

    server = XServer()
    try:
        for size, scale in SIZES:
            for demo in ("material", "position"):
                cases = [c for c in tutor_cases(size, scale) if c.demo == demo
                         and c.mode == "gouraud" and c.gesture == "drag"]
                worker = Worker((demo, size, scale), server.env())
                try:
                    for case in cases:
                        answer = worker.run(case, frames=3, warm=1)
                        target, seen = (Rect(**answer[k]) for k in ("target_rect",
                                                                     "visible_rect"))
                        assert target.inside(seen), (case.name, target, seen)
                        assert seen.inside(Rect(0, 0, *size)), (case.name, seen)
                        assert answer["changes"] == answer["frames"] == 3, case.name
                finally:
                    worker.close()
    finally:
        server.close()
