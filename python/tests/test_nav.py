"""The navigation benchmark: worlds, scoring, the navigate preset against the thesis stack,
and ``braitenberg bench nav``."""

from __future__ import annotations

import csv
import json
import math
import subprocess
import sys
from pathlib import Path

import pytest

from braitenberg import ScenarioError, nav, sim

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"

#: The preset was tuned on world seed 1; tests judge it on seed 2.
TEST_SEED = 2


def test_worlds_are_reproducible_and_shaped_as_their_family() -> None:
    a = nav.worlds("barn", 5, seed=7)
    b = nav.worlds("barn", 5, seed=7)
    assert a == b
    assert nav.worlds("barn", 5, seed=8) != a
    for w in a:
        assert w["family"] == "barn"
        assert w["start"]["x_m"] == -2.25 and w["start"]["y_m"] == 3.0
        assert w["start"]["heading_rad"] == pytest.approx(math.pi / 2)
        assert w["goal_m"] == [-2.25, 13.0]
        # The shortest path is at least the straight 10 m and bends round the cylinders.
        assert 10.0 <= w["path_length_m"] < 14.0
        assert all(o["kind"] == "circle" and o["radius_m"] == 0.075
                   for o in w["world"]["obstacles"])
        d = w["difficulty"]
        assert d["closest_obstacle_m"] > 0.3 and d["tortuosity"] >= 1.0
    for family in ("clutter", "traps"):
        for w in nav.worlds(family, 4, seed=3):
            straight = math.dist([w["start"]["x_m"], w["start"]["y_m"]], w["goal_m"])
            assert w["path_length_m"] >= straight - 1e-9
            assert w["world"]["goals"][0]["reach_radius_m"] == 1.0


def test_traps_need_detours() -> None:
    ws = nav.worlds("traps", 12, seed=4)
    kinds = {w["layout"].split()[0] for w in ws}
    assert kinds >= {"u_trap", "doorway", "bent"}, kinds
    # A doorway or a bent corridor makes the shortest path longer than the straight line.
    detours = [w["difficulty"]["tortuosity"] for w in ws if w["layout"].startswith(("doorway",
                                                                                   "bent"))]
    assert detours and min(detours) > 1.05


def test_bad_requests_raise_clear_errors() -> None:
    with pytest.raises(ScenarioError, match="unknown family \"maze\""):
        nav.worlds("maze", 3)
    with pytest.raises(ScenarioError, match="worlds: must be in 1..=100000"):
        nav.worlds("barn", 0)
    with pytest.raises(ScenarioError, match="footprint_radius_m: must be in"):
        nav.worlds("barn", 2, footprint_radius_m=float("nan"))
    with pytest.raises(ScenarioError, match="not a list of worlds"):
        nav.run(nav.navigate_preset(), [{"seed": 1}])
    with pytest.raises(ValueError, match="drive 'tank'"):
        nav.variant(nav.navigate_preset(), drive="tank")
    with pytest.raises(ValueError, match="family 'maze'"):
        nav.bench(families=["maze"], count=1)


def test_barn_metric_as_barns_script() -> None:
    assert nav.DWA_REFERENCE["success"] == 0.88
    from braitenberg import _native

    assert _native.barn_metric(True, 10.0, 4.0) == 0.5
    assert _native.barn_metric(True, 10.0, 20.0) == 0.25
    assert _native.barn_metric(True, 10.0, 1e3) == 0.125
    assert _native.barn_metric(False, 10.0, 20.0) == 0.0


def test_the_navigate_preset_beats_the_thesis_stack_on_test_worlds() -> None:
    barn = nav.worlds("barn", 30, seed=TEST_SEED)
    traps = nav.worlds("traps", 20, seed=TEST_SEED)
    preset = nav.navigate_preset()
    thesis = sim.Scenario.load(SCENARIOS / "goal_around_obstacle.toml")
    t_barn = nav.table(nav.run(preset, barn))
    t_traps = nav.table(nav.run(preset, traps))
    assert t_barn["runs"] == 30
    assert t_barn["success"] >= 0.9 and t_barn["collision"] <= 0.07, t_barn
    assert t_barn["metric"] > 0.35, t_barn
    assert t_traps["success"] >= 0.85, t_traps
    # The thesis's avoid + move-to-goal on the same worlds: collisions, no escape from traps.
    s_barn = nav.table(nav.run(thesis, barn))
    s_traps = nav.table(nav.run(thesis, traps))
    assert s_barn["collision"] > 0.15 and s_barn["success"] < t_barn["success"] - 0.15
    assert s_traps["success"] < 0.2


def test_the_differential_drive_navigates_too_and_a_scenario_replays_a_run() -> None:
    ws = nav.worlds("clutter", 12, seed=TEST_SEED)
    diff = nav.variant(nav.navigate_preset(), drive="differential")
    assert diff.to_dict()["robot"]["drive"]["kind"] == "differential"
    runs = nav.run(diff, ws, threads=2)
    assert nav.table(runs)["success"] >= 0.8
    # nav.scenario places the preset as nav.run does: the recorded run ends the same way.
    i = next(k for k, r in enumerate(runs) if r["outcome"] == "success")
    rec = nav.scenario(diff, ws[i]).run()
    assert rec.summary["end"] == "goals_reached"
    assert rec["t_s"][-1] == pytest.approx(runs[i]["time_s"])


def test_difficulty_index_ranks_harder_worlds_higher() -> None:
    easy = {"closest_obstacle_m": 1.0, "visibility_m": 4.0, "dispersion": 1.0,
            "characteristic_dimension_m": 3.0, "tortuosity": 1.0}
    hard = {"closest_obstacle_m": 0.4, "visibility_m": 1.0, "dispersion": 9.0,
            "characteristic_dimension_m": 0.9, "tortuosity": 1.4}
    mid = {k: (easy[k] + hard[k]) / 2 for k in easy}
    idx = nav.difficulty_index([{"difficulty": d} for d in (easy, hard, mid)])
    assert idx == [0.0, 1.0, 0.5]


def test_bench_nav_cli_writes_table_runs_and_pictures(tmp_path: Path) -> None:
    out = tmp_path / "nav"
    args = [sys.executable, "-m", "braitenberg", "bench", "nav", "--family", "traps",
            "--worlds", "4", "--seed", str(TEST_SEED), "--samples", "2", "--out", str(out)]
    p = subprocess.run(args, capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    assert "| traps | 4 |" in p.stdout and "move_base + DWA" in p.stdout
    # The difficulty rows: 4 worlds over the quintiles, each world once.
    by_difficulty = p.stdout.split("By difficulty", 1)[1]
    quintile_rows = [ln for ln in by_difficulty.splitlines() if ln.startswith("| traps | ")]
    assert quintile_rows and sum(int(ln.split("|")[3]) for ln in quintile_rows) == 4
    with (out / "runs.csv").open(encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 4 and {r["outcome"] for r in rows} <= {"success", "collision",
                                                                "timeout"}
    summary = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    assert summary["tables"]["traps"]["runs"] == 4
    for png in ("difficulty.png", "samples.png"):
        assert (out / png).read_bytes()[:4] == b"\x89PNG"
    # A second run does not overwrite silently.
    p = subprocess.run(args, capture_output=True, text=True, timeout=300)
    assert p.returncode == 2 and "exist already" in p.stderr and "Traceback" not in p.stderr
    p = subprocess.run([*args[:-2], "--out", str(out), "--worlds", "0"], capture_output=True,
                       text=True, timeout=60)
    assert p.returncode == 2 and "must be >= 1" in p.stderr


def test_tune_searches_the_space_on_training_worlds_only() -> None:
    pytest.importorskip("cmaes")
    preset = nav.navigate_preset()
    space = {"behaviors[0].clear_m": (0.3, 1.5)}
    r = nav.tune(preset, space, families=["traps"], count=3, seed=1, generations=2,
                 population=4)
    # The start (the preset's own value) and 2 generations of 4.
    assert len(r.history) == 9
    assert r.history[0]["behaviors[0].clear_m"] == pytest.approx(0.7)
    assert all(0.3 <= h["behaviors[0].clear_m"] <= 1.5 for h in r.history)
    assert r.train_score == max(h["score"] for h in r.history)
    assert 0.0 <= r.train_score <= 2.0
    tuned = r.preset.to_dict()["behaviors"][0]["clear_m"]
    assert tuned == pytest.approx(r.best["behaviors[0].clear_m"])
    with pytest.raises(ValueError, match="low < high"):
        nav.tune(preset, {"behaviors[0].clear_m": (1.0, 0.5)}, count=1)
    with pytest.raises(ValueError, match="space is empty"):
        nav.tune(preset, {}, count=1)
    with pytest.raises(ValueError, match="population >= 4"):
        nav.tune(preset, space, count=1, population=2)


def test_tune_cli_writes_the_tuned_preset_and_its_test_table(tmp_path: Path) -> None:
    pytest.importorskip("cmaes")
    out = tmp_path / "tune"
    base = [sys.executable, "-m", "braitenberg", "tune", "--family", "traps", "--worlds", "2",
            "--generations", "1", "--population", "4",
            "--param", "behaviors[0].goal_weight=0.5:1.0"]
    p = subprocess.run([*base, "--out", str(out)], capture_output=True, text=True,
                       timeout=300)
    assert p.returncode == 0, p.stderr
    assert "judged on seed 2" in p.stdout and "| traps | tuned |" in p.stdout
    tuned = sim.Scenario.load(out / "tuned.toml")
    assert 0.5 <= tuned.to_dict()["behaviors"][0]["goal_weight"] <= 1.0
    with (out / "history.csv").open(encoding="utf-8") as fh:
        assert len(list(csv.DictReader(fh))) == 5
    p = subprocess.run([*base, "--seed", "2", "--out", str(tmp_path / "x")],
                       capture_output=True, text=True, timeout=60)
    assert p.returncode == 2 and "is the training --seed" in p.stderr
    p = subprocess.run([*base[:-2], "--param", "behaviors[0].goal_weight=high",
                        "--out", str(tmp_path / "y")], capture_output=True, text=True,
                       timeout=60)
    assert p.returncode == 2 and "expected PATH=LOW:HIGH" in p.stderr


def test_runs_on_an_executor_equal_the_local_runs() -> None:
    import concurrent.futures

    ws = nav.worlds("traps", 5, seed=TEST_SEED)
    preset = nav.navigate_preset()
    local = nav.run(preset, ws)
    with concurrent.futures.ProcessPoolExecutor(max_workers=2) as ex:
        remote = nav.run(preset, ws, executor=ex, chunk=2)
    assert remote == local
    with concurrent.futures.ThreadPoolExecutor(1) as ex, pytest.raises(ValueError,
                                                                       match="chunk must"):
        nav.run(preset, ws, executor=ex, chunk=0)


def test_run_reports_progress_and_keeps_order():
    from braitenberg import nav

    ws = nav.worlds("barn", 4, 5)
    seen: list[tuple[int, int]] = []
    a = nav.run(nav.navigate_preset(), ws, progress=lambda d, t: seen.append((d, t)))
    b = nav.run(nav.navigate_preset(), ws, progress=False)
    assert a == b and seen[-1] == (4, 4) and all(t == 4 for _, t in seen)


def test_an_exception_in_progress_stops_the_runs_with_the_partial_list():
    from braitenberg import nav

    ws = nav.worlds("barn", 3, 5)

    def stop(done: int, total: int) -> None:
        raise RuntimeError("enough")

    with pytest.raises(RuntimeError, match="enough") as e:
        nav.run(nav.navigate_preset(), ws, threads=1, progress=stop)
    partial = e.value.partial  # type: ignore[attr-defined]
    assert len(partial) == 3 and all(p is None or p["outcome"] for p in partial)
