"""braitenberg.plot: every function returns a figure, writes a non-empty image, and the
pictures depend on what is drawn."""

from __future__ import annotations

import io
import sys
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("matplotlib")

from matplotlib.figure import Figure  # noqa: E402

from braitenberg import plot, sim  # noqa: E402
from braitenberg.fuzzy import thesis  # noqa: E402

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def pixels(path: Path) -> np.ndarray:
    """The RGBA pixels of a PNG file."""
    import matplotlib.image as mpimg

    return np.asarray(mpimg.imread(str(path)))


def legend_texts(ax) -> list[str]:
    """The texts of an axes' legend (which must exist)."""
    legend = ax.get_legend()
    assert legend is not None
    return [t.get_text() for t in legend.get_texts()]


def assert_png(path: Path) -> np.ndarray:
    """The file is a PNG with more than one colour in it; returns its pixels."""
    data = path.read_bytes()
    assert data[:8] == PNG_MAGIC, f"{path} is not a PNG"
    assert len(data) > 2000, f"{path}: only {len(data)} bytes"
    px = pixels(path)
    assert px.ndim == 3 and px.shape[0] > 100 and px.shape[1] > 100
    assert float(px[..., :3].std()) > 0.01, f"{path} is blank"
    return px


@pytest.fixture(scope="module")
def avoid_runs() -> dict[float, sim.Recording]:
    base = sim.Scenario.load(str(SCENARIOS / "avoid_gain.toml"))
    gains = [0.0, 3.5]
    recs = sim.run_batch([base.with_overrides({"gains.avoid_obstacle": g}) for g in gains])
    return dict(zip(gains, recs))


@pytest.fixture(scope="module")
def emotion_run() -> sim.Recording:
    base = sim.Scenario.load(str(SCENARIOS / "emotions.toml"))
    return sim.run(base.with_overrides({"duration_s": 40.0}))


@pytest.fixture(scope="module")
def wall_run() -> sim.Recording:
    base = sim.Scenario.load(str(SCENARIOS / "wall_following.toml"))
    return sim.run(base.with_overrides({"duration_s": 20.0}))


# --- fuzzy systems ----------------------------------------------------------------------------


def test_membership_degrees_are_the_engines() -> None:
    s = thesis.two_sensor_example()
    mu = plot.membership_degrees(s, "left", [0.0, 8.0, 20.0])
    assert set(mu) == {"close", "far"}
    np.testing.assert_allclose(mu["close"], [1.0, 0.6, 0.0], atol=1e-12)
    np.testing.assert_allclose(mu["far"], [0.0, 0.4, 1.0], atol=1e-12)
    out = plot.membership_degrees(s, "steer", [-np.pi / 2, 0.0, 0.075])
    np.testing.assert_allclose(out["right"], [1.0, 0.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(out["straight"], [0.0, 1.0, 0.5], atol=1e-12)


@pytest.mark.parametrize(
    ("make", "variable"),
    [
        (thesis.two_sensor_example, "left"),  # figure 3-6
        (thesis.obstacle_avoidance, "front_left"),  # figure 3-9
        (thesis.obstacle_avoidance, "steer"),  # figure 3-10
        (thesis.move_to_goal, "del_theta"),  # figure 3-12
        (thesis.wall_following, "left"),  # figure 3-17
    ],
)
def test_membership_figure(tmp_path: Path, make, variable: str) -> None:
    s = make()
    fig = plot.membership(s, variable, save=tmp_path / "m.png", mark=1.0)
    assert isinstance(fig, Figure)
    assert_png(tmp_path / "m.png")
    lines = fig.axes[0].get_lines()
    assert len(lines) >= len(s.to_dict()["inputs"][0]["terms"]) - 1


def test_memberships_draws_every_variable(tmp_path: Path) -> None:
    s = thesis.move_to_goal()
    fig = plot.memberships(s, save=tmp_path / "all.svg")
    assert len(fig.axes) == len(s.inputs) + len(s.outputs) == 4
    text = (tmp_path / "all.svg").read_text()
    assert text.lstrip().startswith("<?xml") and "<svg" in text


def test_control_surface_3d_and_contour(tmp_path: Path) -> None:
    s = thesis.two_sensor_example()
    fig = plot.control_surface(s, points=15, save=tmp_path / "s.png")
    assert fig.axes[0].name == "3d"
    assert_png(tmp_path / "s.png")
    flat = plot._new_figure((4, 3))
    ax = flat.add_subplot()
    assert plot.control_surface(s, "left", "right", ax=ax, points=11) is flat
    assert len(ax.collections) > 0


def test_rule_firing_shows_the_crisp_output(tmp_path: Path) -> None:
    s = thesis.two_sensor_example()
    fig = plot.rule_firing(s, {"left": 8.0, "right": 20.0}, save=tmp_path / "r.png")
    assert_png(tmp_path / "r.png")
    rules_ax, out_ax = fig.axes
    from matplotlib.patches import Rectangle

    widths = [p.get_width() for p in rules_ax.patches if isinstance(p, Rectangle)]
    np.testing.assert_allclose(sorted(widths), [0.0, 0.4, 0.6], atol=1e-12)
    labels = legend_texts(out_ax)
    assert any(lbl.startswith("steer = -0.8686") for lbl in labels), labels


def test_plot_errors_are_clear(tmp_path: Path) -> None:
    s = thesis.two_sensor_example()
    with pytest.raises(ValueError, match="no variable 'middle'.*left, right, steer"):
        plot.membership(s, "middle")
    with pytest.raises(ValueError, match="unknown image format '.jpg2'"):
        plot.membership(s, "left", save=tmp_path / "x.jpg2")
    with pytest.raises(FileNotFoundError, match="does not exist"):
        plot.membership(s, "left", save=tmp_path / "nope" / "x.png")
    with pytest.raises(ValueError, match="no input 'centre'"):
        plot.rule_firing(s, {"centre": 1.0})
    with pytest.raises(ValueError, match="no output 'nope'.*steer"):
        plot.control_surface(s, output="nope")


# --- simulation runs --------------------------------------------------------------------------


def test_world_of_a_scenario_a_recording_and_a_simulation(tmp_path: Path, avoid_runs) -> None:
    rec = avoid_runs[3.5]
    fig = plot.world(rec.scenario, save=tmp_path / "scn.png")
    assert isinstance(fig, Figure)
    assert_png(tmp_path / "scn.png")
    fig = plot.world(rec, save=tmp_path / "rec.png")
    ax = fig.axes[0]
    trail = [ln for ln in ax.get_lines() if ln.get_label() == "trail"]
    assert len(trail) == 1
    np.testing.assert_array_equal(trail[0].get_xdata(), rec["x_m"])
    # six sonar cones and three wall sensors around the robot
    from matplotlib.patches import Wedge

    assert sum(isinstance(p, Wedge) for p in ax.patches) == 9
    s = sim.Simulation(rec.scenario)
    s.run_for(2.0)
    fig = plot.world(s, save=tmp_path / "live.png")
    assert sum(isinstance(p, Wedge) for p in fig.axes[0].patches) == 9
    assert_png(tmp_path / "live.png")


def test_world_pictures_differ_between_runs(tmp_path: Path, avoid_runs) -> None:
    a, b = tmp_path / "g0.png", tmp_path / "g35.png"
    plot.world(avoid_runs[0.0], save=a, title="run")
    plot.world(avoid_runs[3.5], save=b, title="run")
    pa, pb = assert_png(a), assert_png(b)
    assert a.read_bytes() != b.read_bytes()
    if pa.shape == pb.shape:
        assert float(np.abs(pa - pb).mean()) > 1e-4
    # the same run draws the same picture
    c = tmp_path / "g0_again.png"
    plot.world(avoid_runs[0.0], save=c, title="run")
    assert np.array_equal(pixels(a), pixels(c))


def test_collision_is_marked(avoid_runs) -> None:
    rec = avoid_runs[0.0]
    assert rec.summary["collisions"] >= 1
    fig = plot.world(rec)
    labels = [str(ln.get_label()) for ln in fig.axes[0].get_lines()]
    assert any(lbl.startswith("collision") for lbl in labels)


def test_overlay_labels_by_parameter(tmp_path: Path, avoid_runs) -> None:
    runs = [avoid_runs[0.0], avoid_runs[3.5]]
    fig = plot.overlay(runs, param="gains.avoid_obstacle", save=tmp_path / "o.png")
    assert_png(tmp_path / "o.png")
    texts = legend_texts(fig.axes[0])
    assert texts[0] == "goal"
    texts = texts[1:]
    assert texts[0].startswith("gains.avoid_obstacle = 0") and "collision" in texts[0]
    assert texts[1].startswith("gains.avoid_obstacle = 3.5")
    with pytest.raises(ValueError, match="2 labels for 1 runs"):
        plot.overlay(runs[:1], labels=["a", "b"])
    with pytest.raises(ValueError, match="no runs"):
        plot.overlay([])


def test_timeseries_sensor_outputs(tmp_path: Path, avoid_runs, wall_run) -> None:
    rec = avoid_runs[3.5]
    fig = plot.sensor_outputs(rec, ["front_right", "mid_right", "right"], "avoid_obstacle",
                              save=tmp_path / "f311.png")
    assert len(fig.axes) == 4
    np.testing.assert_array_equal(fig.axes[0].get_lines()[0].get_ydata(),
                                  rec["sonar.front_right_m"])
    assert_png(tmp_path / "f311.png")
    fig = plot.sensor_outputs(wall_run, ["wall_sonar.front_m", "left"], "wall_following",
                              save=tmp_path / "f318.png")
    assert len(fig.axes) == 3
    assert_png(tmp_path / "f318.png")
    with pytest.raises(ValueError, match="no sensor 'nose'"):
        plot.sensor_outputs(rec, ["nose"])
    with pytest.raises(ValueError, match="no signal 'speed'"):
        plot.timeseries(rec, ["speed"])


def test_emotions_and_kinematics(tmp_path: Path, emotion_run, avoid_runs) -> None:
    fig = plot.emotions(emotion_run, gains=True, save=tmp_path / "e.png")
    assert len(fig.axes) == 2
    names = [str(ln.get_label()) for ln in fig.axes[0].get_lines()
             if str(ln.get_label()).startswith("emotion.")]
    assert names == [f"emotion.{n}" for n in emotion_run.emotion_names]
    assert_png(tmp_path / "e.png")
    with pytest.raises(ValueError, match="no emotions"):
        plot.emotions(avoid_runs[3.5])
    fig = plot.kinematics(avoid_runs[3.5], save=tmp_path / "k.png")
    assert len(fig.axes) == 5
    assert [str(ln.get_label()) for ln in fig.axes[2].get_lines()
            if not str(ln.get_label()).startswith("_")] == [
        f"wheel_torque_{i}_nm" for i in range(1, 5)]
    assert_png(tmp_path / "k.png")


def test_animate_gif(tmp_path: Path, avoid_runs) -> None:
    out = plot.animate(avoid_runs[0.0], tmp_path / "run.gif", max_frames=6, trail=2.0, dpi=40)
    data = out.read_bytes()
    assert data[:6] in (b"GIF87a", b"GIF89a")
    from PIL import Image

    with Image.open(io.BytesIO(data)) as im:
        assert getattr(im, "n_frames", 1) == 6


def test_animate_mp4_with_the_bundled_ffmpeg(tmp_path: Path, avoid_runs, monkeypatch) -> None:
    import imageio_ffmpeg
    import matplotlib as mpl

    configured = mpl.rcParams["animation.ffmpeg_path"]
    # No ffmpeg on PATH: the binary shipped with imageio-ffmpeg writes the file.
    monkeypatch.setattr(plot.shutil, "which", lambda *a, **k: None)
    files = []
    for gain in (0.0, 3.5):
        out = plot.animate(avoid_runs[gain], tmp_path / f"run_{gain}.mp4", fps=10,
                           max_frames=8, trail=2.0, dpi=50)
        assert out == tmp_path / f"run_{gain}.mp4" and out.is_file()
        data = out.read_bytes()
        assert data[4:8] == b"ftyp", f"{out} is not an MP4: {data[:12]!r}"
        assert len(data) > 5000, f"{out}: only {len(data)} bytes"
        frames, secs = imageio_ffmpeg.count_frames_and_secs(str(out))
        assert frames == 8 and secs == pytest.approx(0.8, abs=0.05)
        files.append(data)
    assert files[0] != files[1]
    assert mpl.rcParams["animation.ffmpeg_path"] == configured


def test_animate_errors(tmp_path: Path, avoid_runs, monkeypatch) -> None:
    with pytest.raises(ValueError, match="use .gif or .mp4"):
        plot.animate(avoid_runs[0.0], tmp_path / "run.avi")
    with pytest.raises(FileNotFoundError):
        plot.animate(avoid_runs[0.0], tmp_path / "no" / "run.gif")
    # Neither an ffmpeg on PATH nor imageio-ffmpeg: the error names the fix.
    monkeypatch.setattr(plot.shutil, "which", lambda *a, **k: None)
    monkeypatch.setitem(sys.modules, "imageio_ffmpeg", None)  # import raises ImportError
    with pytest.raises(RuntimeError, match=r"needs ffmpeg.*braitenberg\[plot\].*imageio-ffmpeg"):
        plot.animate(avoid_runs[0.0], tmp_path / "run.mp4")
    assert not (tmp_path / "run.mp4").exists()


def test_draws_into_a_given_axes(avoid_runs) -> None:
    fig = plot._new_figure((8, 4))
    a1, a2 = fig.add_subplot(1, 2, 1), fig.add_subplot(1, 2, 2)
    assert plot.world(avoid_runs[0.0], ax=a1) is fig
    assert plot.membership(thesis.two_sensor_example(), "right", ax=a2) is fig
    assert len(fig.axes) == 2
    big = plot._new_figure((8, 10))
    axs = [big.add_subplot(5, 1, i + 1) for i in range(5)]
    assert plot.kinematics(avoid_runs[0.0], axes=axs) is big
    assert len(big.axes) == 5 and all(a.get_lines() for a in axs)
    with pytest.raises(ValueError, match="2 axes for 5 panels"):
        plot.kinematics(avoid_runs[0.0], axes=axs[:2])
