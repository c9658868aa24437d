"""The command line, run as a user runs it: ``python -m braitenberg ...`` in a subprocess."""

from __future__ import annotations

import csv
import io
import subprocess
import sys
import types
from pathlib import Path

import numpy as np
import pytest

from braitenberg import cli, sim
from braitenberg.fuzzy import FuzzySystem, thesis

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"
REPO = SCENARIOS.parent


def bt(
    *args: str, cwd: Path | None = None, stdin: str | None = None
) -> subprocess.CompletedProcess[str]:
    """Runs ``python -m braitenberg ARGS``."""
    return subprocess.run([sys.executable, "-m", "braitenberg", *args], capture_output=True,
                          text=True, cwd=cwd, input=stdin, timeout=300)


def assert_clean_error(p: subprocess.CompletedProcess[str], *needles: str) -> None:
    """Exit status 2, one line on stderr naming each needle, no traceback."""
    assert p.returncode == 2, (p.returncode, p.stdout, p.stderr)
    assert "Traceback" not in p.stderr
    lines = [ln for ln in p.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 or lines[0].startswith("usage:"), p.stderr
    for n in needles:
        assert n in p.stderr, (n, p.stderr)


def summary_value(stdout: str, key: str) -> str:
    for line in stdout.splitlines():
        if line.startswith(key + " "):
            return line[len(key):].strip()
    raise AssertionError(f"no {key!r} line in {stdout!r}")


# --- general ---------------------------------------------------------------------------------


def test_version_and_usage() -> None:
    from braitenberg import __version__

    p = bt("--version")
    assert p.returncode == 0 and p.stdout.strip() == f"braitenberg {__version__}"
    p = bt()
    assert p.returncode == 2 and "usage: braitenberg" in p.stderr and "Traceback" not in p.stderr
    p = bt("teleport")
    assert p.returncode == 2 and "invalid choice: 'teleport'" in p.stderr
    p = bt("run", "--help")
    assert p.returncode == 0 and "--export FILE" in p.stdout and "--set PATH=VALUE" in p.stdout


def test_parse_value() -> None:
    assert cli.parse_value("2") == 2
    assert cli.parse_value("0.625") == 0.625
    assert cli.parse_value("true") is True
    assert cli.parse_value("clear_ahead") == "clear_ahead"
    assert cli.parse_value('"3"') == "3"
    assert cli.parse_value("[10, 10.5]") == [10, 10.5]
    for bad in ("nan", "inf", "-Infinity", "NaN"):
        with pytest.raises(ValueError, match="not a finite number"):
            cli.parse_value(bad)


# --- fuzzy ------------------------------------------------------------------------------------


def test_fuzzy_eval_gives_the_thesis_value() -> None:
    p = bt("fuzzy", "eval", "thesis:two_sensor_example", "--input", "left=8", "--input",
           "right=20")
    assert p.returncode == 0, p.stderr
    name, _, value = p.stdout.strip().partition(" = ")
    assert name == "steer"
    assert float(value) == pytest.approx(-0.8686, abs=5e-5)
    assert float(value) == thesis.two_sensor_example().evaluate(left=8, right=20)["steer"]


def test_fuzzy_eval_reads_the_thesis_fis_file() -> None:
    fis = Path(__file__).resolve().parents[2] / "crates/fuzzy/data/thesis/two_sensor_example.fis"
    p = bt("fuzzy", "eval", str(fis), "--input", "left=8", "--input", "right=20")
    assert p.returncode == 0, p.stderr
    name, _, value = p.stdout.strip().partition(" = ")
    assert name == "steer" and float(value) == pytest.approx(-0.8686, abs=5e-4)
    assert float(value) == pytest.approx(
        thesis.two_sensor_example().evaluate(left=8, right=20)["steer"], abs=1e-9)


def test_fuzzy_eval_csv_file_and_stdin(tmp_path: Path) -> None:
    path = tmp_path / "sys.json"
    system = thesis.move_to_goal()
    path.write_text(system.to_json())
    rows = [(0.2, 0.0), (5.0, 0.5), (12.0, -1.0)]
    src = tmp_path / "in.csv"
    src.write_text("id,del_theta,del_xy\n" + "".join(f"r{i},{t},{d}\n" for i, (d, t) in
                                                      enumerate(rows)) + "\n")
    p = bt("fuzzy", "eval", str(path), "--csv", str(src))
    assert p.returncode == 0, p.stderr
    got = list(csv.DictReader(io.StringIO(p.stdout)))
    assert [r["id"] for r in got] == ["r0", "r1", "r2"]
    for r, (d, t) in zip(got, rows):
        want = system.evaluate(del_xy=d, del_theta=t)
        assert float(r["speed"]) == want["speed"]
        assert float(r["steer"]) == want["steer"]
    out = tmp_path / "out.csv"
    p = bt("fuzzy", "eval", str(path), "--csv", "-", "--out", str(out),
           stdin="del_xy,del_theta\n3,0.1\n")
    assert p.returncode == 0, p.stderr
    got = list(csv.DictReader(io.StringIO(out.read_text())))
    assert float(got[0]["speed"]) == system.evaluate(del_xy=3, del_theta=0.1)["speed"]


def test_fuzzy_eval_errors(tmp_path: Path) -> None:
    assert_clean_error(bt("fuzzy", "eval", str(tmp_path / "missing.fis")), "missing.fis",
                       "does not exist")
    assert_clean_error(bt("fuzzy", "eval", "thesis:two_sensor_example", "--input", "left=8"),
                       "missing --input for right")
    assert_clean_error(bt("fuzzy", "eval", "thesis:two_sensor_example", "--input", "up=8"),
                       "no input 'up'")
    assert_clean_error(bt("fuzzy", "eval", "thesis:two_sensor_example", "--input", "left=x",
                          "--input", "right=1"), "'x' is not a number")
    assert_clean_error(bt("fuzzy", "eval", "thesis:tipper"), "unknown thesis system 'tipper'")
    bad = tmp_path / "bad.csv"
    bad.write_text("left\n1\n")
    assert_clean_error(bt("fuzzy", "eval", "thesis:two_sensor_example", "--csv", str(bad)),
                       "no column for input(s) right")
    bad.write_text("left,right\n1,2\n3,oops\n")
    assert_clean_error(bt("fuzzy", "eval", "thesis:two_sensor_example", "--csv", str(bad)),
                       "line 3", "'oops' is not a number")
    other = tmp_path / "sys.xml"
    other.write_text("<x/>")
    assert_clean_error(bt("fuzzy", "eval", str(other)), "unknown fuzzy file format '.xml'")


def test_fuzzy_convert(tmp_path: Path) -> None:
    p = bt("fuzzy", "convert", "thesis:wall_following", str(tmp_path / "wall.json"))
    assert p.returncode == 0, p.stderr
    assert "12 rules" in p.stdout
    back = FuzzySystem.from_json((tmp_path / "wall.json").read_text())
    assert back == thesis.wall_following()
    fis = tmp_path / "wall.fis"
    p = bt("fuzzy", "convert", str(tmp_path / "wall.json"), str(fis))
    assert p.returncode == 0, p.stderr
    assert fis.read_text().startswith("[System]\nName='wall_following'")
    p = bt("fuzzy", "eval", str(fis), "--input", "front=3", "--input", "left=0.8",
           "--input", "right=10")
    assert p.returncode == 0, p.stderr
    want = thesis.wall_following().evaluate(front=3, left=0.8, right=10)["wallsteer"]
    assert float(p.stdout.split(" = ")[1]) == pytest.approx(want, abs=1e-9)
    # .fis -> .fll -> .fis, and .fis -> .fcl -> .fll: the same system all the way round.
    for src, dst in (("wall.fis", "wall.fll"), ("wall.fll", "back.fis"),
                     ("wall.fis", "wall.fcl"), ("wall.fcl", "back.fll")):
        p = bt("fuzzy", "convert", str(tmp_path / src), str(tmp_path / dst))
        assert p.returncode == 0, (src, dst, p.stderr)
    x = np.array([[3.0, 0.8, 10.0], [0.5, 2.0, 0.3], [9.0, 9.0, 9.0]])
    want = thesis.wall_following().evaluate_array(x)
    for name in ("back.fis", "back.fll"):
        back = FuzzySystem.load(tmp_path / name)
        np.testing.assert_allclose(back.evaluate_array(x), want, rtol=0, atol=1e-9)
    # FCL's point-list terms have no MATLAB shape: a clean error naming the term.
    assert_clean_error(bt("fuzzy", "convert", str(tmp_path / "wall.fcl"),
                          str(tmp_path / "x.fis")), "x.fis", "cannot be mapped exactly")
    assert not (tmp_path / "x.fis").exists()
    bad = tmp_path / "bad.fll"
    bad.write_text("Engine: x\nInputVariable: a\n  range: 0 zero\n")
    assert_clean_error(bt("fuzzy", "convert", str(bad), str(tmp_path / "x.fis")),
                       "bad.fll", "line 3")
    assert_clean_error(bt("fuzzy", "convert", "thesis:wall_following",
                          str(tmp_path / "no" / "x.json")), "does not exist")


# --- runs -------------------------------------------------------------------------------------


def test_run_prints_summary_exports_and_plots(tmp_path: Path) -> None:
    npz = tmp_path / "goal.npz"
    p = bt("run", str(SCENARIOS / "goal_around_obstacle.toml"), "--export", str(npz),
           "--plot", str(tmp_path / "plots"))
    assert p.returncode == 0, p.stderr
    assert summary_value(p.stdout, "end") == "goals_reached"
    rec = sim.Recording.load(str(npz))
    s = rec.summary
    assert summary_value(p.stdout, "collisions").startswith(f"{s['collisions']} ")
    assert f"{s['first_goal_s']:.2f} s" in summary_value(p.stdout, "goals reached")
    assert f"{s['min_obstacle_clearance_m']:.3f} m" in summary_value(p.stdout, "min clearance")
    assert summary_value(p.stdout, "peak wheel torque") == f"{s['peak_wheel_torque_nm']:.2f} N m"
    assert s["peak_wheel_torque_nm"] < 10.0  # the physical drive's motors
    assert summary_value(p.stdout, "reversals") == (
        f"steer {s['steer_reversals_per_s']:.2f} /s, wheels {s['wheel_reversals_per_s']:.2f} /s")
    assert f"{s['distance_m']:.2f} m" == summary_value(p.stdout, "distance")
    pngs = sorted((tmp_path / "plots").glob("*.png"))
    assert {q.name for q in pngs} >= {"goal_around_obstacle_world.png",
                                      "goal_around_obstacle_kinematics.png",
                                      "goal_around_obstacle_sensors.png"}
    assert all(q.stat().st_size > 2000 for q in pngs)


def test_run_set_and_csv_export(tmp_path: Path) -> None:
    out = tmp_path / "hit.csv"
    p = bt("run", str(SCENARIOS / "avoid_gain.toml"), "--set", "gains.avoid_obstacle=0",
           "--set", "duration_s=30", "--export", str(out))
    assert p.returncode == 0, p.stderr
    assert summary_value(p.stdout, "end") == "collision"
    header = out.read_text().splitlines()[0].split(",")
    assert header[0] == "t_s" and "x_m" in header and "gain.avoid_obstacle" in header
    gains = np.loadtxt(out, delimiter=",", skiprows=1,
                       usecols=header.index("gain.avoid_obstacle"))
    assert np.all(gains == 0.0)


def test_run_errors(tmp_path: Path) -> None:
    scn = str(SCENARIOS / "avoid_gain.toml")
    assert_clean_error(bt("run", str(tmp_path / "nope.toml")), "nope.toml", "does not exist")
    p = bt("run", scn, "--set", "world.obstacles[7].at_m=[1, 2]")
    assert_clean_error(p, "world.obstacles")
    p = bt("run", scn, "--set", "gains.wall_folowing=1")
    assert_clean_error(p, "wall_folowing")
    assert_clean_error(bt("run", scn, "--set", "gains.avoid_obstacle"), "expected PATH=VALUE")
    assert_clean_error(bt("run", scn, "--set", "dt_s=nan"), "not a finite number")
    assert_clean_error(bt("run", scn, "--export", str(tmp_path / "x.xlsx")),
                       "unknown format '.xlsx'")
    broken = tmp_path / "broken.toml"
    broken.write_text("name = 'b'\n[world\n")
    assert_clean_error(bt("run", str(broken)), "broken.toml")


def test_built_in_scenario_names_run_anywhere(tmp_path: Path) -> None:
    """A bare built-in name (what a pip user has) runs the shipped scenario, the same run as
    its file; a file of that name in the working folder wins; --export makes its folder."""
    by_name = bt("run", "avoid_gain", "--set", "duration_s=5", "--export", "out/a/r.npz",
                 cwd=tmp_path)
    assert by_name.returncode == 0, by_name.stderr
    by_file = bt("run", str(SCENARIOS / "avoid_gain.toml"), "--set", "duration_s=5",
                 "--export", str(tmp_path / "f.npz"))
    named = sim.Recording.load(str(tmp_path / "out" / "a" / "r.npz"))
    filed = sim.Recording.load(str(tmp_path / "f.npz"))
    assert np.array_equal(named["x_m"], filed["x_m"]) and len(named["x_m"]) == 500
    assert summary_value(by_name.stdout, "distance") == summary_value(by_file.stdout, "distance")
    assert bt("run", "avoid_gain.toml", "--set", "duration_s=1", cwd=tmp_path).returncode == 0
    # A file called like a built-in is the file.
    (tmp_path / "avoid_gain.toml").write_text("name = 'mine'\n[world\n")
    assert_clean_error(bt("run", "avoid_gain.toml", cwd=tmp_path), "avoid_gain.toml")
    p = bt("run", "avoid_gian", cwd=tmp_path)
    assert_clean_error(p, "'avoid_gian' does not exist", "built-in scenarios: avoid_gain,",
                       "wall_gain")
    (tmp_path / "blocker").write_text("a file\n")
    assert_clean_error(bt("run", "avoid_gain", "--export", "blocker/r.npz", cwd=tmp_path),
                       "'blocker' is a file, not a folder")


def test_sweep_table_and_overlay(tmp_path: Path) -> None:
    p = bt("sweep", str(SCENARIOS / "avoid_gain.toml"), "--grid", "gains.avoid_obstacle=0,3.5",
           "--threads", "2", "--out", str(tmp_path))
    assert p.returncode == 0, p.stderr
    assert "2 runs in" in p.stdout
    rows = list(csv.DictReader(io.StringIO((tmp_path / "avoid_gain_sweep.csv").read_text())))
    assert [float(r["gains.avoid_obstacle"]) for r in rows] == [0.0, 3.5]
    assert [r["end"] for r in rows] == ["collision", "goals_reached"]
    base = sim.Scenario.load(str(SCENARIOS / "avoid_gain.toml"))
    want = sim.run(base.with_overrides({"gains.avoid_obstacle": 3.5})).summary
    assert float(rows[1]["min_obstacle_clearance_m"]) == pytest.approx(
        want["min_obstacle_clearance_m"], abs=0)
    assert (tmp_path / "avoid_gain_sweep.png").stat().st_size > 2000
    assert_clean_error(bt("sweep", str(SCENARIOS / "avoid_gain.toml"), "--grid",
                          "gains.avoid_obstacle="), "no values")
    for bad in ("0", "-3", "100000", "99999999999999999999"):
        assert_clean_error(bt("sweep", str(SCENARIOS / "avoid_gain.toml"), "--grid",
                              "gains.avoid_obstacle=1", "--threads", bad),
                           "--threads", f"{bad} must be from 1 to 1024")
    assert_clean_error(bt("thesis", "--out", str(tmp_path / "t"), "--threads", "2.5"),
                       "'2.5' is not a whole number")


def test_fuzzy_convert_refuses_to_overwrite_its_input(tmp_path: Path) -> None:
    src = tmp_path / "two.fis"
    src.write_bytes((REPO / "crates/fuzzy/data/thesis/two_sensor_example.fis").read_bytes())
    before = src.read_bytes()
    for out in (str(src), str(tmp_path / "." / "two.fis")):
        assert_clean_error(bt("fuzzy", "convert", str(src), out), "the output is the input")
    assert src.read_bytes() == before


# --- thesis and view --------------------------------------------------------------------------


def test_thesis_needs_out() -> None:
    p = bt("thesis")
    assert p.returncode == 2 and "--out" in p.stderr and "Traceback" not in p.stderr


def test_thesis_missing_scenarios(tmp_path: Path) -> None:
    assert_clean_error(bt("thesis", "--out", str(tmp_path / "o"), "--scenarios",
                          str(tmp_path)), "cannot find the thesis scenario files")


def test_view_calls_the_viewer(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    import braitenberg

    calls: list[dict] = []
    fake = types.ModuleType("braitenberg.viewer")
    fake.serve = lambda **kw: calls.append(kw)  # type: ignore[attr-defined]
    monkeypatch.setitem(sys.modules, "braitenberg.viewer", fake)
    monkeypatch.setattr(braitenberg, "viewer", fake, raising=False)
    scn = str(SCENARIOS / "goal_loop.toml")
    assert cli.main(["view", scn, "--port", "8123", "--no-browser"]) == 0
    assert calls == [dict(scenario=scn, replay=None, host="127.0.0.1", port=8123,
                          allow_remote=False, open_browser=False)]
    monkeypatch.chdir(tmp_path)
    assert cli.main(["view", "goal_loop", "--no-browser"]) == 0
    assert isinstance(calls[-1]["scenario"], sim.Scenario)
    assert calls[-1]["scenario"].name == sim.Scenario.load(scn).name
    rec = tmp_path / "r.npz"
    rec.write_bytes(b"x")
    assert cli.main(["view", "--replay", str(rec), "--host", "0.0.0.0", "--allow-remote"]) == 0
    assert calls[-1] == dict(scenario=None, replay=str(rec), host="0.0.0.0", port=0,
                             allow_remote=True, open_browser=True)


def test_view_errors(tmp_path: Path) -> None:
    assert_clean_error(bt("view", str(tmp_path / "none.toml"), "--no-browser"),
                       "none.toml", "does not exist")
    assert_clean_error(bt("view", "--replay", str(tmp_path / "none.npz"), "--no-browser"),
                       "none.npz")
    p = bt("view", "--port", "eighty")
    assert p.returncode == 2 and "invalid int value" in p.stderr


def test_out_folders_are_not_overwritten_without_overwrite(tmp_path: Path) -> None:
    t = tmp_path / "t"
    t.mkdir()
    (t / "report.md").write_text("an earlier report\n")
    assert_clean_error(bt("thesis", "--out", str(t)), "report.md exist already", "--overwrite")
    assert (t / "report.md").read_text() == "an earlier report\n"
    o = tmp_path / "o"
    o.mkdir()
    (o / "avoid_gain_sweep.csv").write_text("kept\n")
    assert_clean_error(bt("sweep", str(SCENARIOS / "avoid_gain.toml"), "--grid", "seed=1",
                          "--out", str(o)), "avoid_gain_sweep.csv exist already", "--overwrite")
    assert (o / "avoid_gain_sweep.csv").read_text() == "kept\n"
    p = bt("sweep", str(SCENARIOS / "avoid_gain.toml"), "--grid", "seed=1", "--out", str(o),
           "--overwrite", "--set", "duration_s=1")
    assert p.returncode == 0, p.stderr
    assert (o / "avoid_gain_sweep.csv").read_text().startswith("seed,")


def test_csv_with_a_bom_and_duplicate_columns(tmp_path: Path) -> None:
    fis = str(REPO / "crates/fuzzy/data/thesis/two_sensor_example.fis")
    bom = tmp_path / "excel.csv"
    bom.write_bytes(b"\xef\xbb\xbfleft,right\n8,20\n")  # Excel's "CSV UTF-8"
    p = bt("fuzzy", "eval", fis, "--csv", str(bom))
    assert p.returncode == 0, p.stderr
    assert p.stdout.splitlines()[1].startswith("8,20,-0.8686")
    dup = tmp_path / "dup.csv"
    dup.write_text("left,right,left\n8,20,3\n")
    assert_clean_error(bt("fuzzy", "eval", fis, "--csv", str(dup)),
                       "input 'left' has 2 columns (1, 3)")


def test_a_damaged_replay_file_is_a_clean_error(tmp_path: Path) -> None:
    bad = tmp_path / "bad.npz"
    bad.write_text("garbage")
    assert_clean_error(bt("view", "--replay", str(bad)), "not an .npz archive")
