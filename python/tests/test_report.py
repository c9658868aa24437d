"""``braitenberg thesis``: the report's files exist, hold the measured numbers and embed the
images. The whole thesis runs once per test session (module fixture)."""

from __future__ import annotations

import base64
import io
import json
import re
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("matplotlib")

from braitenberg import report as rp  # noqa: E402
from braitenberg import sim  # noqa: E402
from braitenberg import thesis as th  # noqa: E402

REPO = Path(__file__).resolve().parents[2]
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def out(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Runs ``python -m braitenberg thesis`` once, from the repository root, without a TTY."""
    d = tmp_path_factory.mktemp("thesis") / "report"
    p = subprocess.run([sys.executable, "-m", "braitenberg", "thesis", "--out", str(d)],
                       capture_output=True, text=True, cwd=REPO, timeout=600)
    assert p.returncode == 0, p.stderr
    assert "Traceback" not in p.stderr
    # not a terminal: one progress line per step, "[k/N] ..."
    steps = [ln for ln in p.stderr.splitlines() if re.match(r"\[\d+/\d+\] ", ln)]
    assert len(steps) >= 10
    n = int(steps[-1].split("/")[1].split("]")[0])
    assert steps[-1].startswith(f"[{n}/{n}]")
    assert "report.md" in p.stdout and "report.html" in p.stdout
    return d


@pytest.fixture(scope="module")
def md(out: Path) -> str:
    return (out / "report.md").read_text(encoding="utf-8")


@pytest.fixture(scope="module")
def results(out: Path) -> dict:
    return json.loads((out / "results.json").read_text(encoding="utf-8"))


def load(out: Path, run_id: str) -> sim.Recording:
    return sim.Recording.load(str(out / "runs" / f"{run_id}.npz"))


def section(md: str, key: str) -> str:
    start = md.index(f'<a id="{key}"></a>')
    ends = [i for i in (md.find('<a id="', start + 1), md.find("\n---\n", start)) if i > 0]
    return md[start: min(ends, default=len(md))]


def test_files_exist(out: Path) -> None:
    for name in ("report.md", "report.html", "results.json"):
        assert (out / name).stat().st_size > 1000, name
    ids = [r.id for r in th._runs()]
    assert len(ids) == len(set(ids)) == 143
    for i in ids:
        assert (out / "runs" / f"{i}.npz").is_file(), i
    # The replays are compressed (and still load: see the tests below).
    with zipfile.ZipFile(out / "runs" / f"{ids[0]}.npz") as z:
        assert {m.compress_type for m in z.infolist()} == {zipfile.ZIP_DEFLATED}
    pngs = list((out / "figures").glob("*.png"))
    assert len(pngs) == sum(th._FIGURE_COUNT.values())
    for p in pngs:
        data = p.read_bytes()
        assert data[:8] == PNG_MAGIC and len(data) > 5000, p.name


def test_every_experiment_has_a_section_a_table_and_replay(out: Path, md: str) -> None:
    for key in th.EXPERIMENTS:
        sec = section(md, key)
        assert "| Quantity | Thesis says | We measured | Verdict |" in sec, key
        assert "**Thesis:**" in sec and "**Here:**" in sec and "**Verdict:**" in sec
        for m in re.finditer(r"braitenberg view --replay (\S+\.npz)", sec):
            assert Path(m.group(1)).is_file(), m.group(1)
        for m in re.finditer(r"!\[[^\]]*\]\((figures/[^)]+\.png)\)", sec):
            assert (out / m.group(1)).is_file(), m.group(1)
    assert "braitenberg view --replay" in section(md, "avoid_gain")


def test_verdicts(md: str, results: dict) -> None:
    v = results["verdicts"]
    assert v == {
        "fuzzy_systems": "shown",
        "fuzzy_sets": "shown",
        "vehicles": "partly reproduced",
        "avoid_gain": "reproduced",
        "head_on_coordination": "shown",
        "subsumption": "reproduced",
        "goal_around_obstacle": "reproduced",
        "goal_loop": "not reproduced",
        "wall_following": "reproduced",
        "wall_gain": "reproduced",
        "wander_gain": "reproduced with added settings",
        "blind_spot": "reproduced",
        "emotions": "partly reproduced",
        "kinematics": "shown",
        "physical_drive": "shown",
        "navigation": "shown",
    }
    # The headline counts every kind of verdict.
    counts = {k: list(v.values()).count(k) for k in rp.VERDICTS}
    assert (f"Of {len(v) - counts['shown']} results with a claim to check: "
            f"{counts['reproduced']} reproduced, {counts['reproduced with added settings']} "
            f"reproduced with added settings, {counts['partly reproduced']} partly, "
            f"{counts['not reproduced']} not reproduced; {counts['shown']} shown") in md
    # A result reproduced only with added settings lists them.
    assert "| Setting | Why it is needed | Without it |" in section(md, "wander_gain")


def test_fuzzy_numbers(md: str, results: dict) -> None:
    m = results["measured"]["fuzzy_systems"]
    steer = m["two_sensor_steer_rad"]
    assert steer == pytest.approx(-0.8686, abs=5e-5)
    sec = section(md, "fuzzy_systems")
    assert f"{steer:.4f} rad" in sec and "0.87 rad" in sec
    # 0.87 is a calibration of the lost figure 3-6: the width of "straight" moves it.
    by = {float(k): v for k, v in m["steer_by_straight_half_width"].items()}
    assert abs(by[0.05]) == pytest.approx(0.943, abs=1e-3)
    assert abs(by[0.3]) == pytest.approx(0.782, abs=1e-3)
    lo, hi = m["half_widths_giving_0.87"]
    assert lo <= m["straight_half_width_rad"] == 0.15 <= hi and hi - lo < 0.06
    assert "This is a calibration, not a check" in sec


def test_fuzzy_sets_are_calibrated_to_the_thesis_numbers(md: str, results: dict) -> None:
    m = results["measured"]["fuzzy_sets"]
    assert m["middle_aged_60"] == pytest.approx(0.5, abs=1e-9)
    assert m["middle_aged_61"] == pytest.approx(0.32, abs=1e-9)
    assert m["old_60"] == pytest.approx(0.32, abs=1e-9)
    assert m["crisp_A_contains_60"] is False
    assert "| 60 in the classical set A" in section(md, "fuzzy_sets")


def test_vehicles_show_braitenbergs_four_paths(out: Path, md: str, results: dict) -> None:
    m = results["measured"]["vehicles"]
    fear, aggression, love, explorer = (m[k] for k in ("2a", "2b", "3a", "3b"))
    assert fear["reached_s"] is None and fear["final_m"] > fear["start_m"] + 1.0
    assert aggression["reached_s"] is not None and aggression["final_speed_mps"] > 0.2
    assert love["reached_s"] is None and love["final_m"] < 1.0
    assert love["final_speed_mps"] < 0.05
    # the explorer approaches and keeps travelling, but with one source it leaves for good
    assert explorer["min_m"] < explorer["start_m"] - 1.0
    assert explorer["final_m"] > explorer["start_m"] + 10.0
    assert explorer["min_speed_after_1s_mps"] > 0.05
    # the same love vehicle on the 4WS robot (steer 0 and a yaw rate)
    assert m["3a_4ws"]["final_m"] < 1.0 and m["3a_4ws"]["final_speed_mps"] < 0.05
    assert load(out, "vehicle_2b").summary["goals_reached"] == 1
    sec = section(md, "vehicles")
    assert "| vehicle 3b |" in sec and "turns away and leaves" in sec
    assert "3b (explorer: partly reproduced) not fully" in sec
    # sensitivity: the love vehicle stops only if its sensors reach far enough
    half = m["sensitivity"]["3a_half_distance"]
    assert half["1"]["final_speed_mps"] < 0.05 and 1.0 < half["1"]["final_m"] < 1.5
    assert half["0.5"]["final_m"] > 10.0 and "does not stop" in sec


def test_avoid_gain_numbers_match_the_recordings(out: Path, md: str, results: dict) -> None:
    sec = section(md, "avoid_gain")
    r0, r2, r35 = (load(out, f"avoid_gain_{g}") for g in ("0", "2", "3.5"))
    assert r0.summary["end"] == "collision" and r0.scenario is not None
    assert f"end collision, {r0.summary['collisions']} collision(s)" in sec
    c2 = r2.summary["min_obstacle_clearance_m"]
    c35 = r35.summary["min_obstacle_clearance_m"]
    # "A larger gain, a stronger reaction" counts from 5 cm wider; measured 9.8 cm.
    assert c35 - c2 == pytest.approx(0.098, abs=0.02)
    assert c35 - c2 >= th.AVOID_WIDENING_COUNTS_M
    assert f"min clearance {c2:.3f} m (gain 2), {c35:.3f} m (gain 3.5)" in sec
    assert f"{r2.summary['first_goal_s']:.2f} s" in sec
    gap = results["measured"]["avoid_gain"]["largest_path_gap_2_to_3.5_m"]
    assert 0.05 < gap < 0.3
    clear = results["measured"]["avoid_gain"]["min_obstacle_clearance_m"]
    assert [clear[str(g)] for g in (1.0, 2.0, 3.5, 5.0)] == sorted(
        clear[str(g)] for g in (1.0, 2.0, 3.5, 5.0))


def test_subsumption_problem(out: Path, results: dict) -> None:
    m = results["measured"]["subsumption"]
    assert m["goal_on_top"]["end"] == "collision" and m["goal_on_top"]["hit"] == "obstacle"
    assert m["goal_below"]["end"] == "time_limit" and m["goal_below"]["goals_reached"] == 0
    assert m["goal_below"]["share_within_1.5_m_of_a_wall"] > 0.95
    for w in ("5", "15", "30"):
        assert m["emotions"][w]["end"] == "goals_reached", w
        assert m["emotions"][w]["collisions"] == 0, w


def test_goal_runs_numbers(out: Path, md: str, results: dict) -> None:
    g = load(out, "goal_around_obstacle").summary
    assert f"goal reached at {g['first_goal_s']:.2f} s" in section(md, "goal_around_obstacle")
    ga = results["measured"]["goal_around_obstacle"]
    assert ga["offsets_failing_m"] == [0.0] and 0.1 in ga["offsets_reaching_goal_m"]
    n, c = load(out, "goal_loop_narrow").summary, load(out, "goal_loop_clear").summary
    sec = section(md, "goal_loop")
    assert n["goals_reached"] == 0 and n["collisions"] == 0 and n["end"] == "time_limit"
    assert f"end {n['end']} at {n['duration_s']:.2f} s" in sec
    laps, near, far, switches = th._orbit(load(out, "goal_loop_narrow"))
    assert abs(laps) > 1 / 3 and 1.5 < near < far < 4.0 and switches > 10
    assert f"{abs(laps):.2f} of a lap round the obstacle, {near:.2f}..{far:.2f} m" in sec
    assert f"goal reached at {c['first_goal_s']:.2f} s" in sec
    loop = results["measured"]["goal_loop"]
    # The idealised loop is tick chatter: the steer reverses in ~95 % of the ticks at 10 ms
    # and at 5 ms, the wheels spin backwards in about half of them.
    for k in ("narrow", "dt_5ms"):
        assert loop[k]["steer_reversals_per_tick"] > 0.9, k
        assert 0.4 < loop[k]["wheels_backwards_share"] < 0.6, k
    assert loop["narrow"]["energy_j"] > 1000 * loop["clear"]["energy_j"]
    assert f"reverses {n['steer_reversals_per_s']:.0f} times a second at 100 ticks" in sec
    # On the physical drive there is no loop: both variants reach the goal.
    for k in ("physical", "physical_clear"):
        assert loop[k]["goals_reached"] == 1 and loop[k]["steer_reversals_per_tick"] < 0.02
    # Each added setting taken away ends the loop.
    assert loop["instant_steering"]["collisions"] > 0
    assert all(loop["avoid_gain"][f"{g:g}"]["end"] != "time_limit" for g in (1, 2, 3, 4, 5))
    assert loop["head_on_gain"]["2"]["goals_reached"] == 1
    assert "only as tick chatter" in sec


def test_wander_needs_the_widened_steer(results: dict, md: str) -> None:
    m = results["measured"]["wander_gain"]
    own = m["own_steer_mean"]
    assert abs(own["0.4"] - own["0.2"]) / own["0.2"] < 0.02
    assert (m["mean_0.4"] - m["mean_0.2"]) / m["mean_0.2"] > 0.5 and m["wins"] >= 9
    # widening wander's steer range is the same as doubling its gain
    assert own["0.4"] == pytest.approx(m["mean_0.2"], rel=1e-12)
    assert own["0.8"] == pytest.approx(m["mean_0.4"], rel=1e-12)
    assert "widening the range is the same as doubling the gain" in section(md, "wander_gain")


def test_blind_spot_and_the_directly_calculated_position(results: dict) -> None:
    m = results["measured"]["blind_spot"]
    assert m["thesis_ring_end"] == "collision" and abs(m["thesis_ring_contact_bearing_deg"]) > 46
    assert m["direct_end"] == "goals_reached" and m["sonar_fields_end"] == "collision"
    assert m["wide_ring_end"] == "goals_reached"
    assert m["placements_side_hit"] >= 4 and m["placements_direct_without_collision"] >= 8


def test_kinematics_run_shows_four_wheel_steering(results: dict) -> None:
    m = results["measured"]["kinematics"]
    assert m["run"] == "avoid_gain_2"
    assert m["largest_wheel_angle_difference_rad"] > 0.2
    assert m["largest_wheel_speed_difference_radps"] > 0.5
    assert m["max_abs_yaw_rate_radps"] > 0.3
    assert m["max_abs_wheel_torque_nm"] < 10.0


def test_physical_drive_table(out: Path, md: str, results: dict) -> None:
    """Every run of the table on the physical drive stays within the motors' 10 N m and
    reverses its steer far below the tick rate; the idealised loop is the contrast."""
    sec = section(md, "physical_drive")
    measured = results["measured"]["physical_drive"]
    for run_id in th._PHYSICAL_ROWS:
        s = load(out, run_id).summary
        assert measured[run_id]["peak_wheel_torque_nm"] == s["peak_wheel_torque_nm"]
        assert f"peak wheel torque {s['peak_wheel_torque_nm']:.2f} N m" in sec
        if run_id in th._IDEALISED_RUNS:
            assert s["peak_wheel_torque_nm"] > 100 and s["steer_reversals_per_s"] > 50
        else:
            assert s["peak_wheel_torque_nm"] < 10 and s["steer_reversals_per_s"] < 5, run_id


def test_wall_numbers_are_recomputed_from_the_recordings(out: Path, md: str) -> None:
    times = []
    for g in ("0", "0.625", "1.25", "1.875", "2.5"):
        rec = load(out, f"wall_gain_{g}")
        times.append(np.count_nonzero(rec["wall_clearance_m"] < 1.0) * rec.dt_s)
    # each step of the gain keeps the robot near the wall at least 10 % longer
    assert all(b >= 1.1 * a for a, b in zip(times, times[1:]))
    assert times[-1] > 3 * times[0]
    assert ", ".join(f"{t:.2f}" for t in times) + " s" in section(md, "wall_gain")
    bands = []
    for s in range(6):
        w = load(out, f"wall_following_seed{s}")["wall_clearance_m"]
        bands.append(np.mean((w >= 0.2) & (w <= 1.5)))
    assert min(bands) > 0.95
    assert ", ".join(f"{100 * b:.1f} %" for b in bands) in section(md, "wall_following")


def test_wander_and_emotion_numbers(out: Path, md: str, results: dict) -> None:
    lo = [load(out, f"wander_gain_0.2_seed{s}").summary["mean_wall_clearance_m"]
          for s in range(10)]
    hi = [load(out, f"wander_gain_0.4_seed{s}").summary["mean_wall_clearance_m"]
          for s in range(10)]
    assert f"{np.mean(lo):.3f} m vs {np.mean(hi):.3f} m" in section(md, "wander_gain")
    hunger = [load(out, f"emotions_seed{s}").summary["emotion_activations"]["hunger"]
              for s in range(6)]
    assert results["measured"]["emotions"]["hunger_activations"] == hunger == [6] * 6
    sec = section(md, "emotions")
    assert f"| 7 | {', '.join(map(str, hunger))} |" in sec
    # The thesis's robot hit the obstacle once; ours never does, and the row says so.
    assert results["measured"]["emotions"]["collisions"] == [0] * 6
    assert "| collisions with the obstacle | 1 | 0, 0, 0, 0, 0, 0 | not reproduced |" in sec
    assert "never hit the obstacle (the thesis's robot hit it once)" in sec


def test_results_json_holds_every_summary(out: Path, results: dict) -> None:
    assert set(results["runs"]) == {r.id for r in th._runs()}
    rec = load(out, "blind_spot_wide_ring")
    want = rec.summary
    got = results["runs"]["blind_spot_wide_ring"]["summary"]
    assert got["ticks"] == want["ticks"] == len(rec)
    assert got["min_obstacle_clearance_m"] == want["min_obstacle_clearance_m"]


def test_html_is_self_contained(out: Path, md: str) -> None:
    page = (out / "report.html").read_text(encoding="utf-8")
    assert page.startswith("<!DOCTYPE html>")
    images = re.findall(r'<img alt="[^"]*" src="([^"]+)"', page)
    assert len(images) == sum(th._FIGURE_COUNT.values())
    for src in images:
        assert src.startswith("data:image/png;base64,")
    first = base64.b64decode(images[0].split(",", 1)[1])
    assert first == (out / re.findall(r"\((figures/[^)]+\.png)\)", md)[0]).read_bytes()
    assert "http://" not in page and "https://" not in page
    assert not re.search(r'(src|href)="(?!data:|#)', page)
    # the numbers are in the page too
    steer = json.loads((out / "results.json").read_text())["measured"]["fuzzy_systems"][
        "two_sensor_steer_rad"]
    assert f"{steer:.4f} rad" in page


# --- the pieces -------------------------------------------------------------------------------


def test_progress_bar_modes() -> None:
    class Tty(io.StringIO):
        def isatty(self) -> bool:
            return True

    s = io.StringIO()
    p = th.Progress(3, stream=s)
    for k in ("a", "b", "c"):
        p.step(k)
    assert [ln.split(" ", 2)[0] for ln in s.getvalue().splitlines()] == ["[1/3]", "[2/3]",
                                                                          "[3/3]"]
    t = Tty()
    p = th.Progress(2, stream=t, width=10)
    p.step("x")
    p.step("y")
    text = t.getvalue()
    assert text.count("\r") == 2 and text.endswith("\n") and "[##########]   2/2" in text
    q = io.StringIO()
    p = th.Progress(2, stream=q, quiet=True)
    p.step("x")
    assert q.getvalue() == ""


def test_report_writer(tmp_path: Path) -> None:
    from braitenberg import plot
    from braitenberg.fuzzy import thesis as ft

    (tmp_path / "figures").mkdir()
    plot.membership(ft.two_sensor_example(), "left", save=tmp_path / "figures" / "a.png")
    e = rp.Experiment("x", "A <test>", "figure 9-9", "it works", "it does", "reproduced",
                      [rp.Row("q|1", "1", "1.000", "reproduced")],
                      [rp.Figure("figures/a.png", "a & b")], [("run", "braitenberg view")])
    r = rp.Report("T", ["intro"], [e])
    md = rp.write_markdown(r, tmp_path / "r.md").read_text()
    assert "| q\\|1 | 1 | 1.000 | reproduced |" in md and "![a & b](figures/a.png)" in md
    page = rp.write_html(r, tmp_path / "r.html").read_text()
    assert "A &lt;test&gt;" in page and "a &amp; b" in page
    data = (tmp_path / "figures" / "a.png").read_bytes()
    assert base64.b64encode(data).decode() in page
    assert r.counts()["reproduced"] == 1
    with pytest.raises(ValueError, match="verdict 'great'"):
        rp.Experiment("y", "t", "r", "a", "b", "great")
    with pytest.raises(ValueError, match="needs the added settings listed"):
        rp.Experiment("y", "t", "r", "a", "b", "reproduced with added settings")
    e2 = rp.Experiment("z", "Z", "fig", "a", "b", "reproduced with added settings",
                       added=[rp.Added("gain 7", "to override", "collides")],
                       sensitivity=["gain 6: loops"])
    md2 = rp.write_markdown(rp.Report("T", ["one", "two"], [e2]), tmp_path / "z.md").read_text()
    assert "| gain 7 | to override | collides |" in md2 and "- gain 6: loops" in md2
    assert "one\n\ntwo" in md2
    page2 = rp.write_html(rp.Report("T", ["i"], [e2]), tmp_path / "z.html").read_text()
    assert "<td>gain 7</td><td>to override</td><td>collides</td>" in page2
    assert "<li>gain 6: loops</li>" in page2


def test_builtin_scenarios_are_the_repository_files() -> None:
    from braitenberg import _native

    files = _native.builtin_scenarios()
    assert set(files) == {p.name for p in (REPO / "scenarios").glob("*.toml")}
    for name, text in files.items():
        assert text == (REPO / "scenarios" / name).read_text(encoding="utf-8"), (
            f"scenarios/{name} changed since the extension was built: make python-build")
        assert sim.Scenario.from_str(text, "toml") == sim.Scenario.load(REPO / "scenarios" / name)


def test_installed_package_falls_back_to_builtin_scenarios(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    # As installed: no ./scenarios and no checkout beside the package.
    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv("BRAITENBERG_SCENARIOS", raising=False)
    monkeypatch.setattr(th, "__file__", str(tmp_path / "site" / "braitenberg" / "thesis.py"))
    assert th.find_scenarios(builtin=True) is None
    with pytest.raises(FileNotFoundError, match="cannot find the thesis scenario files"):
        th.find_scenarios()
    # A folder the user names must exist: no silent fallback.
    with pytest.raises(FileNotFoundError, match="nowhere"):
        th.find_scenarios(tmp_path / "nowhere", builtin=True)
    monkeypatch.setenv("BRAITENBERG_SCENARIOS", str(tmp_path / "nowhere"))
    with pytest.raises(FileNotFoundError, match="nowhere"):
        th.find_scenarios(builtin=True)
    # The repository's folder is still preferred when it is there.
    monkeypatch.delenv("BRAITENBERG_SCENARIOS")
    monkeypatch.chdir(REPO)
    assert th.find_scenarios(builtin=True) == Path("scenarios")



def test_figure_3_17_draws_the_system_the_simulation_runs(out: Path) -> None:
    """The wall-following sets of figure 3-17 are the ones the simulation defuzzifies over
    (steer universe ±3π/4): evaluated on the recorded wall-sensor readings they give the
    recorded wall-following output exactly; the crate's system as written (±π/2) does not."""
    from braitenberg.fuzzy import thesis as ft

    rec = load(out, "wall_following_seed0")
    drawn, as_written = th._wall_following_as_simulated(), ft.wall_following()
    raw = np.asarray(rec["raw.wall_following.steer_rad"])
    ticks = range(100, len(raw), 997)

    def steer(system, k: int) -> float:
        return system.evaluate(front=float(rec["wall_sonar.front_m"][k]),
                               left=float(rec["wall_sonar.left_m"][k]),
                               right=float(rec["wall_sonar.right_m"][k]))["wallsteer"]

    assert max(abs(steer(drawn, k) - raw[k]) for k in ticks) < 1e-12
    assert max(abs(steer(as_written, k) - raw[k]) for k in ticks) > 0.1
