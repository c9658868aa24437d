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
    assert texts[:4] == ["wall", "obstacle", "goal", "start"]
    runs_texts = [t for t in texts if t.startswith("gains.")]
    assert runs_texts[0].startswith("gains.avoid_obstacle=0 ") and "collision" in runs_texts[0]
    assert runs_texts[1].startswith("gains.avoid_obstacle=3.5 ")
    assert texts[-1] == "collision"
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
    assert len(fig.axes) == 6
    torque = fig.axes[2]
    assert [str(ln.get_label()) for ln in torque.get_lines()
            if not str(ln.get_label()).startswith("_")] == [
        "1 front left", "2 rear left", "3 rear right", "4 front right"]
    np.testing.assert_array_equal(torque.get_lines()[2].get_ydata(),
                                  avoid_runs[3.5]["wheel_torque_3_nm"])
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
    big = plot._new_figure((8, 12))
    axs = [big.add_subplot(6, 1, i + 1) for i in range(6)]
    assert plot.kinematics(avoid_runs[0.0], axes=axs) is big
    assert len(big.axes) == 6 and all(a.get_lines() for a in axs)
    with pytest.raises(ValueError, match="2 axes for 6 panels"):
        plot.kinematics(avoid_runs[0.0], axes=axs[:2])


# --- what a reader needs: units, legends off the data, titles ---------------------------------


def data_axes(fig: Figure) -> list:
    """The axes of a figure that hold data (colour bars left out)."""
    return [a for a in fig.axes if a.get_label() != "<colorbar>"]


def assert_units(ax, *, x: str = "[", y: str = "[") -> None:
    """Both axis labels are there and carry a unit (or μ)."""
    xl, yl = ax.get_xlabel(), ax.get_ylabel()
    assert xl and x in xl, f"x label {xl!r} of {ax.get_title()!r} has no {x!r}"
    assert yl and y in yl, f"y label {yl!r} of {ax.get_title()!r} has no {y!r}"


def assert_legends_off_the_data(fig: Figure) -> int:
    """Every legend lies outside its axes' data area and inside the figure (nothing is cut
    off even without bbox_inches="tight"); returns how many legends there are."""
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()  # type: ignore[attr-defined]
    fb = fig.bbox
    count = 0
    for ax in fig.axes:
        legend = ax.get_legend()
        if legend is None:
            continue
        count += 1
        lb, ab = legend.get_window_extent(renderer), ax.get_window_extent(renderer)
        apart = lb.x0 >= ab.x1 or lb.x1 <= ab.x0 or lb.y0 >= ab.y1 or lb.y1 <= ab.y0
        assert apart, f"the legend {lb} of {ax.get_title()!r} covers its data area {ab}"
        assert fb.x0 - 1 <= lb.x0 and lb.x1 <= fb.x1 + 1, f"legend {lb} cut off by {fb}"
        assert fb.y0 - 1 <= lb.y0 and lb.y1 <= fb.y1 + 1, f"legend {lb} cut off by {fb}"
    return count


def figure_title(fig: Figure) -> str:
    sup = fig._suptitle  # matplotlib keeps the suptitle here
    return sup.get_text() if sup is not None else ""


def test_membership_axes_are_the_variable_with_its_unit_and_mu() -> None:
    cases = [
        (thesis.two_sensor_example(), "left", "left [m] (input)"),
        (thesis.two_sensor_example(), "steer", "steer [rad] (output)"),
        (thesis.obstacle_avoidance(), "front_left", "front_left [m] (input)"),
        (thesis.move_to_goal(), "del_xy", "del_xy [m] (input)"),
        (thesis.move_to_goal(), "del_theta", "del_theta [rad] (input)"),
        (thesis.move_to_goal(), "speed", "speed [m/s] (output)"),
        (thesis.wall_following(), "wallsteer", "wallsteer [rad] (output)"),
    ]
    for system, variable, xlabel in cases:
        ax = plot.membership(system, variable).axes[0]
        assert ax.get_xlabel() == xlabel
        assert ax.get_ylabel() == "membership μ"
    # every panel of memberships(), for every thesis system
    for make in (thesis.two_sensor_example, thesis.obstacle_avoidance, thesis.move_to_goal,
                 thesis.move_to_goal_clear_ahead, thesis.wall_following):
        fig = plot.memberships(make())
        for ax in fig.axes:
            assert_units(ax, y="μ")
        assert assert_legends_off_the_data(fig) == len(fig.axes)
        assert figure_title(fig) == f"Membership functions of {make().name}"
    # a variable whose unit cannot be known is labelled by its name alone; unit= gives one
    custom = thesis.two_sensor_example().to_dict()
    custom["name"] = "custom"
    from braitenberg.fuzzy import FuzzySystem

    system = FuzzySystem.from_dict(custom)
    assert plot.membership(system, "left").axes[0].get_xlabel() == "left (input)"
    assert plot.membership(system, "left", unit="cm").axes[0].get_xlabel() == "left [cm] (input)"
    assert plot.membership(thesis.two_sensor_example(), "left",
                           unit="").axes[0].get_xlabel() == "left (input)"


def test_rule_firing_and_control_surface_have_units_and_mu() -> None:
    s = thesis.two_sensor_example()
    fig = plot.rule_firing(s, {"left": 8.0, "right": 20.0})
    rules_ax, out_ax = fig.axes
    assert rules_ax.get_xlabel() == "firing strength μ"
    assert_units(out_ax, y="μ")
    assert out_ax.get_xlabel().startswith("steer [rad]")
    assert "left = 8 m" in out_ax.get_title() and "right = 20 m" in out_ax.get_title()
    assert assert_legends_off_the_data(fig) == 1
    fig = plot.control_surface(s, points=9)
    ax3 = fig.axes[0]
    assert (ax3.get_xlabel(), ax3.get_ylabel(), ax3.get_zlabel()) == (
        "left [m]", "right [m]", "steer [rad]")
    flat = plot._new_figure((5, 4))
    ax = flat.add_subplot()
    plot.control_surface(s, ax=ax, points=9)
    assert_units(ax)
    bars = [a for a in flat.axes if a.get_label() == "<colorbar>"]
    assert len(bars) == 1 and bars[0].get_ylabel() == "steer [rad]"


def test_world_legend_names_each_kind_once_outside_the_data(avoid_runs) -> None:
    rec = avoid_runs[0.0]
    fig = plot.world(rec)
    ax = fig.axes[0]
    texts = legend_texts(ax)
    for kind in ("wall", "obstacle", "goal", "start", "trail"):
        assert texts.count(kind) == 1, texts
    assert any(t.startswith("collision") for t in texts)
    assert_units(ax)
    assert assert_legends_off_the_data(fig) == 1
    # a world of many obstacles still has one entry "obstacle"; a scenario shows its start
    scn = sim.Scenario.load(str(SCENARIOS / "navigate.toml"))
    assert len(scn.world_geometry()["obstacles"]) > 3
    fig = plot.world(scn)
    texts = legend_texts(fig.axes[0])
    assert texts.count("obstacle") == 1 and texts.count("goal") == 1 and "start" in texts
    assert assert_legends_off_the_data(fig) == 1
    assert plot.world(scn, legend=False).axes[0].get_legend() is None


def test_titles_say_what_is_shown(avoid_runs, emotion_run) -> None:
    rec = avoid_runs[3.5]
    title = plot.world(rec).axes[0].get_title()
    assert title.startswith("Trajectory: avoid_obstacle + move_to_goal, ")
    assert f"{rec.summary['duration_s']:.1f} s" in title and "goal reached" in title
    assert plot.world(rec.scenario).axes[0].get_title().startswith("World: 1 obstacle, 1 goal")
    assert plot.world(rec, title="mine").axes[0].get_title() == "mine"
    assert plot.overlay([avoid_runs[0.0], rec]).axes[0].get_title().startswith("Paths of 2 runs")
    assert figure_title(plot.kinematics(rec)).startswith("Wheel angles, speeds and torques")
    assert figure_title(plot.sensor_outputs(rec)).startswith("Sonar ranges and the "
                                                             "avoid_obstacle steer output")
    assert figure_title(plot.emotions(emotion_run)).startswith("Emotion levels over time")
    assert figure_title(plot.timeseries(rec, ["x_m"])).startswith("Signals over time: ")
    assert figure_title(plot.timeseries(rec, ["x_m"], title="")) == ""
    assert plot.membership(thesis.move_to_goal(), "speed").axes[0].get_title() == (
        "move_to_goal: membership functions of speed")


def test_time_series_have_units_and_legends_off_the_data(avoid_runs, emotion_run,
                                                         wall_run) -> None:
    rec = avoid_runs[3.5]
    fig = plot.sensor_outputs(rec, ["front_right", "mid_right", "right"], "avoid_obstacle")
    assert [a.get_ylabel() for a in fig.axes] == ["range [m]"] * 3 + ["steer [rad]"]
    for ax in fig.axes:
        assert_units(ax)
        assert ax.get_xlabel() == "time [s]"
    assert_legends_off_the_data(fig)
    fig = plot.sensor_outputs(wall_run, ["wall_sonar.front_m", "left"], "wall_following")
    for ax in fig.axes:
        assert_units(ax)
    fig = plot.timeseries(rec, [["sonar.left_m", "sonar.right_m"], "raw.avoid_obstacle.steer_rad",
                                "goal_distance_m", ["wheel_speed_1_radps", "power_w"]])
    assert [a.get_ylabel() for a in fig.axes] == [
        "range [m]", "steer [rad]", "goal distance [m]", "wheel speed [rad/s], power [W]"]
    assert assert_legends_off_the_data(fig) == 4
    fig = plot.emotions(emotion_run, gains=True)
    assert [a.get_ylabel() for a in fig.axes] == ["emotion level [-]", "gain [-]"]
    for ax in fig.axes:
        assert_units(ax)
    assert assert_legends_off_the_data(fig) == 2
    fig = plot.kinematics(rec)
    for ax in fig.axes:
        assert_units(ax)
    assert assert_legends_off_the_data(fig) >= 4


def test_timeseries_window(avoid_runs) -> None:
    rec = avoid_runs[3.5]
    fig = plot.timeseries(rec, ["x_m"], xlim=(2.0, 3.0))
    ax = fig.axes[0]
    assert ax.get_xlim() == (2.0, 3.0)
    t, x = rec.t, rec["x_m"]
    inside = x[(t >= 2.0) & (t <= 3.0)]
    lo, hi = ax.get_ylim()
    assert lo <= inside.min() and inside.max() <= hi
    assert hi - lo < 1.5 * (inside.max() - inside.min())  # fitted to the window, not the run


def test_kinematics_separates_m_per_s_from_rad_per_s(avoid_runs) -> None:
    rec = avoid_runs[3.5]
    fig = plot.kinematics(rec)
    units = [a.get_ylabel() for a in fig.axes]
    assert units == ["wheel angle [rad]", "wheel speed [rad/s]", "torque [N m]",
                     "velocity [m/s]", "yaw rate [rad/s]", "power [W]"]
    velocity, yaw = fig.axes[3], fig.axes[4]
    np.testing.assert_array_equal(velocity.get_lines()[0].get_ydata(), rec["vx_mps"])
    np.testing.assert_array_equal(velocity.get_lines()[1].get_ydata(), rec["vy_mps"])
    assert [str(ln.get_label()) for ln in yaw.get_lines() if len(ln.get_xdata()) > 2] == [
        "yaw_rate_radps"]
    for ax in fig.axes:  # no panel mixes the units
        assert not ("m/s" in ax.get_ylabel() and "rad/s" in ax.get_ylabel())


def test_identical_wheel_lines_stay_visible(avoid_runs) -> None:
    rec = synthetic_run(torque0=1.0)  # all four wheels alike
    fig = plot.kinematics(rec)
    for ax in fig.axes[:3]:
        lines = [ln for ln in ax.get_lines() if len(ln.get_xdata()) > 2 and
                 not str(ln.get_label()).startswith("_")][:4]
        assert len(lines) == 4
        widths = [ln.get_linewidth() for ln in lines]
        assert len(set(widths)) == 4 and widths == sorted(widths, reverse=True)
        assert len({ln.get_linestyle() for ln in lines}) >= 2  # solid under dashes
        legend = ax.get_legend()
        assert legend.get_title().get_text().startswith("wheels 1-4")
    assert fig.axes[1].get_legend().get_title().get_text() == "wheels 1-4 (all four equal)"
    # wheels that differ (the robot turns) are not called equal
    fig = plot.kinematics(avoid_runs[3.5])
    assert fig.axes[1].get_legend().get_title().get_text() == "wheels 1-4"


def synthetic_run(torque0: float, yaw_noise: float = 0.0) -> sim.Recording:
    """A 5 s run of 10 ms ticks: wheels ramping up over 1 s, a torque of ``torque0`` in the
    first tick and about 1 N m after, a yaw rate of rounding noise."""
    t = np.arange(1, 501) * 0.01
    speed = np.minimum(t, 1.0) * 4.0
    torque = np.where(t < 1.0, 1.0, 0.2 * np.sin(t))
    torque[0] = torque0
    power = torque * speed
    power[0] = 4.0 * torque0
    signals = {"t_s": t, "vx_mps": speed * 0.2, "vy_mps": np.zeros_like(t),
               "yaw_rate_radps": yaw_noise * np.sin(40 * t), "power_w": power}
    for i in range(1, 5):
        signals[f"steer_angle_{i}_rad"] = 0.1 * np.sin(t)
        signals[f"wheel_speed_{i}_radps"] = speed
        signals[f"wheel_torque_{i}_nm"] = torque
    return sim.Recording(signals, summary={"duration_s": 5.0, "end": "time_limit"},
                         behavior_names=["move_to_goal"], dt_s=0.01)


def texts_of(ax) -> list[str]:
    return [t.get_text() for t in ax.texts]


def test_kinematics_clips_a_start_up_spike_and_says_so() -> None:
    rec = synthetic_run(torque0=60.0, yaw_noise=1e-16)
    fig = plot.kinematics(rec)
    angles, speeds, torque, _, yaw, power = fig.axes
    lo, hi = torque.get_ylim()
    assert hi < 5.0 and lo < -0.2  # the limits of the run after its start
    assert texts_of(torque) == ["▲ start-up peak 60 N m at t = 0.01 s clipped"]
    assert any("start-up peak 240 W" in t for t in texts_of(power))
    # the clipped peak is marked on the axes' edge
    marks = [ln for ln in torque.get_lines() if str(ln.get_label()) == "_start-up peak"]
    assert len(marks) == 1 and marks[0].get_ydata()[0] == pytest.approx(hi)
    # the ramp of the wheel speeds from 0 is no spike: nothing clipped, 0 is shown
    assert texts_of(speeds) == [] and speeds.get_ylim()[0] <= 0.0
    assert texts_of(angles) == []
    # rounding noise is not blown up to full scale
    assert yaw.get_ylim() == pytest.approx((-0.055, 0.055))
    assert any("rounding" in t for t in texts_of(yaw))
    # skip_start_s=0 shows everything
    fig = plot.kinematics(rec, skip_start_s=0.0)
    assert fig.axes[2].get_ylim()[1] >= 60.0 and texts_of(fig.axes[2]) == []


def test_kinematics_of_an_idealised_drive_clips_its_first_tick() -> None:
    base = sim.Scenario.load(str(SCENARIOS / "goal_around_obstacle.toml"))
    rec = sim.run(base.with_overrides({
        "robot.drive": {"kind": "four_wheel_steer", "max_steer_rate_radps": 2.0,
                        "actuators": "ideal"},
        "command_filter": {"time_constant_s": 0.0}, "duration_s": 4.0}))
    t, torque = rec.t, np.abs(rec["wheel_torque_1_nm"])
    if torque.max() <= 3 * torque[t > 0.5].max():
        pytest.skip("this drive model has no start-up spike to clip")
    ax = plot.kinematics(rec).axes[2]
    assert ax.get_ylim()[1] < torque.max()
    assert any(s.startswith("▲ start-up peak") and "N m" in s for s in texts_of(ax))


def test_overlay_labels_lines_by_the_differing_overrides() -> None:
    base = sim.Scenario.load(str(SCENARIOS / "avoid_gain.toml")).with_overrides(
        {"duration_s": 3.0})
    recs = sim.run_batch([base.with_overrides({"gains.avoid_obstacle": g}) for g in (0.0, 3.5)])
    texts = legend_texts(plot.overlay(recs).axes[0])
    assert [t.split(" (")[0] for t in texts if t.startswith("gains.")] == [
        "gains.avoid_obstacle=0", "gains.avoid_obstacle=3.5"]
    assert not any(t.startswith("run ") for t in texts)
    # two parameters differ: both are named
    recs = sim.run_batch([base.with_overrides({"gains.avoid_obstacle": g, "seed": s})
                          for g, s in ((1.0, 1), (2.0, 2))])
    texts = legend_texts(plot.overlay(recs).axes[0])
    assert any(t.startswith("seed=1, gains.avoid_obstacle=1 ") for t in texts), texts
    # a gain the scenario leaves out has its default 1
    plain = base.with_overrides({"gains": {}})
    recs = sim.run_batch([plain, plain.with_overrides({"gains.avoid_obstacle": 2.0})])
    texts = legend_texts(plot.overlay(recs).axes[0])
    assert [t.split(" (")[0] for t in texts if t.startswith("gains.")] == [
        "gains.avoid_obstacle=1", "gains.avoid_obstacle=2"]
    # only the names differ: the names label the lines
    recs = sim.run_batch([base.with_overrides({"name": n}) for n in ("first", "second")])
    texts = legend_texts(plot.overlay(recs).axes[0])
    assert any(t.startswith("name=first") for t in texts), texts
    # a SweepResult labels by its grid
    res = sim.sweep(base, {"gains.avoid_obstacle": [0.0, 2.0]})
    texts = legend_texts(plot.overlay(res).axes[0])
    assert any(t.startswith("gains.avoid_obstacle=2 ") for t in texts), texts
    # explicit labels win
    texts = legend_texts(plot.overlay(res, labels=["a", "b"]).axes[0])
    assert any(t.startswith("a (") for t in texts) and any(t.startswith("b (") for t in texts)


def test_overlay_of_many_runs_keeps_a_small_legend_and_figure(tmp_path: Path) -> None:
    base = sim.Scenario.load(str(SCENARIOS / "avoid_gain.toml")).with_overrides(
        {"duration_s": 2.0})
    recs = sim.run_batch([base.with_overrides({"gains.avoid_obstacle": 0.05 * i})
                          for i in range(50)])
    fig = plot.overlay(recs, save=tmp_path / "many.png")
    ax = data_axes(fig)[0]
    texts = legend_texts(ax)
    assert len(texts) < 12, texts
    assert any(t.startswith("50 runs") for t in texts)
    for kind in ("obstacle", "goal", "start"):
        assert kind in texts
    bars = [a for a in fig.axes if a.get_label() == "<colorbar>"]
    assert len(bars) == 1 and bars[0].get_xlabel() == "gains.avoid_obstacle"
    assert_legends_off_the_data(fig)
    px = assert_png(tmp_path / "many.png")
    assert px.shape[0] < 2000 and px.shape[1] < 2000, px.shape
    # runs that differ in nothing numeric: one colour, still one entry
    same = [recs[0]] * 20
    fig = plot.overlay(same, labels=[f"r{i}" for i in range(20)], save=tmp_path / "same.png")
    texts = legend_texts(fig.axes[0])
    assert len(texts) < 12 and any(t.startswith("20 runs") for t in texts)
    px = assert_png(tmp_path / "same.png")
    assert px.shape[0] < 2000 and px.shape[1] < 2000, px.shape
    # max_legend raises the limit
    texts = legend_texts(plot.overlay(recs[:15], max_legend=20).axes[0])
    assert sum(t.startswith("gains.") for t in texts) == 15


def test_overlay_and_world_zoom(avoid_runs) -> None:
    runs = [avoid_runs[0.0], avoid_runs[3.5]]
    ax = plot.overlay(runs, limits=(7.0, 13.0, 9.0, 12.0), robot=False).axes[0]
    assert ax.get_xlim() == (7.0, 13.0) and ax.get_ylim() == (9.0, 12.0)
    ax = plot.world(runs[1], limits=(7.0, 13.0, 9.0, 12.0)).axes[0]
    assert ax.get_xlim() == (7.0, 13.0)
    with pytest.raises(ValueError, match="limits must be"):
        plot.world(runs[1], limits=(1.0, 2.0))
