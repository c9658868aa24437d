"""braitenberg.sim.sweep: parameter grids on Rust threads and on executors (threads, processes,
a Dask distributed LocalCluster on loopback), all bit-identical."""

from __future__ import annotations

import concurrent.futures
import math
import os
from pathlib import Path

import numpy as np
import pytest

from braitenberg import ScenarioError, sim

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"
GAINS = [0.0, 2.0, 3.5]
OFFSETS = [10.1, 9.8]
GRID = {"gains.avoid_obstacle": GAINS, "world.obstacles[0].at_m[1]": OFFSETS}


@pytest.fixture(scope="module")
def base() -> sim.Scenario:
    return sim.Scenario.load(SCENARIOS / "avoid_gain.toml")


@pytest.fixture(scope="module")
def local(base) -> sim.SweepResult:
    return sim.sweep(base, GRID)


def assert_same(a: sim.SweepResult, b: sim.SweepResult) -> None:
    assert a.params == b.params
    assert a.summaries == b.summaries
    assert a.ends == b.ends
    assert len(a.recordings) == len(b.recordings)
    for ra, rb in zip(a.recordings, b.recordings):
        assert ra == rb  # bit-identical signals, same events and summary
        for name in ra.names:
            assert ra[name].tobytes() == rb[name].tobytes()
        assert ra.scenario == rb.scenario


def test_grid_order_and_values(local):
    # The last axis varies fastest.
    assert local.params == [
        {"gains.avoid_obstacle": g, "world.obstacles[0].at_m[1]": y} for g in GAINS for y in OFFSETS
    ]
    assert len(local) == 6 and len(local.recordings) == 6
    # Figure 2-17 as tests/end_to_end.rs asserts it: gain 0 drives into the obstacle, gain 2
    # keeps more than 0.5 m, gain 3.5 more than gain 2; both reach the goal.
    for j, _ in enumerate(OFFSETS):
        s0, s2, s35 = (local.summaries[i * len(OFFSETS) + j] for i in range(3))
        assert s0["end"] == "collision" and s0["min_obstacle_clearance_m"] == 0.0
        assert s2["min_obstacle_clearance_m"] > 0.5
        assert s35["min_obstacle_clearance_m"] > s2["min_obstacle_clearance_m"]
        for s in (s2, s35):
            assert s["collisions"] == 0 and s["end"] == "goals_reached"
    for p, rec in zip(local.params, local.recordings):
        assert np.all(rec["gain.avoid_obstacle"] == p["gains.avoid_obstacle"])
        assert rec.scenario.to_dict()["world"]["obstacles"][0]["at_m"][1] == p["world.obstacles[0].at_m[1]"]
    assert "SweepResult(6 runs" in repr(local)


def test_sweep_equals_run_batch_of_overridden_scenarios(base, local):
    recs = sim.run_batch([base.with_overrides(p) for p in local.params])
    assert recs == local.recordings
    assert_same(local, sim.sweep(base, GRID, threads=1))


def test_table_and_pandas(local):
    t = local.table()
    assert t["gains.avoid_obstacle"] == [g for g in GAINS for _ in OFFSETS]
    assert t["world.obstacles[0].at_m[1]"] == OFFSETS * 3
    assert t["end"] == local.ends
    assert t["min_obstacle_clearance_m"] == [s["min_obstacle_clearance_m"] for s in local.summaries]
    assert t["final_x_m"] == [s["final_posture"]["x_m"] for s in local.summaries]
    # No collision: NaN, not None, so the column stays numeric.
    assert math.isnan(t["first_collision_s"][-1])
    assert t["first_collision_s"][0] == local.summaries[0]["first_collision_s"] > 0
    assert "final_posture" not in t and len({len(v) for v in t.values()}) == 1
    pd = pytest.importorskip("pandas")
    df = local.to_pandas()
    assert isinstance(df, pd.DataFrame) and len(df) == 6
    assert df["collisions"].tolist() == [s["collisions"] for s in local.summaries]
    assert df["first_goal_s"].dtype == np.float64


def test_summaries_only(base, local):
    lean = sim.sweep(base, GRID, keep_recordings=False)
    assert lean.recordings == []
    assert lean.summaries == local.summaries and lean.ends == local.ends


def test_emotion_activations_become_columns():
    base = sim.Scenario.load(SCENARIOS / "emotions.toml").with_overrides({"duration_s": 40.0})
    res = sim.sweep(base, {"seed": [0, 1]}, keep_recordings=False)
    t = res.table()
    names = list(res.summaries[0]["emotion_activations"])
    assert names
    for n in names:
        assert t[f"emotion_activations.{n}"] == [s["emotion_activations"][n] for s in res.summaries]


def test_bad_grids_fail_before_anything_runs(base):
    with pytest.raises(ScenarioError) as e:
        sim.sweep(base, {"gains.avoid_obstacle": [1.0], "gains.avoid": [1.0, 2.0]})
    assert e.value.field == "gains.avoid"
    with pytest.raises(ScenarioError) as e:
        sim.sweep(base, {"dt_s": [0.01, -1.0]})
    assert e.value.field == "dt_s"
    with pytest.raises(TypeError, match="list of values"):
        sim.sweep(base, {"seed": 3})  # type: ignore[dict-item]
    with pytest.raises(ValueError, match="no values"):
        sim.sweep(base, {"seed": []})
    with pytest.raises(TypeError):
        sim.sweep("avoid_gain.toml", GRID)  # type: ignore[arg-type]


def test_numpy_values(base, local):
    grid = {"gains.avoid_obstacle": np.array(GAINS), "world.obstacles[0].at_m[1]": np.array(OFFSETS)}
    res = sim.sweep(base, grid)
    assert res.params == local.params
    assert type(res.params[0]["gains.avoid_obstacle"]) is float
    assert_same(res, local)


def test_thread_pool_executor(base, local):
    with concurrent.futures.ThreadPoolExecutor(max_workers=2) as ex:
        assert_same(sim.sweep(base, GRID, executor=ex), local)


def test_process_pool_executor(base, local):
    with concurrent.futures.ProcessPoolExecutor(max_workers=2) as ex:
        res = sim.sweep(base, GRID, executor=ex)
        lean = sim.sweep(base, GRID, executor=ex, keep_recordings=False)
    assert_same(res, local)
    assert lean.recordings == [] and lean.summaries == local.summaries


def test_dask_local_cluster_equals_local_sweep(base, local):
    distributed = pytest.importorskip("dask.distributed")
    with distributed.LocalCluster(
        n_workers=2,
        threads_per_worker=1,
        processes=True,
        host="127.0.0.1",
        dashboard_address=None,
    ) as cluster, distributed.Client(cluster) as client:
        res = sim.sweep(base, GRID, executor=client.get_executor())
        # Two worker processes, not this one.
        workers = client.run(os.getpid)
        assert len(workers) == 2 and os.getpid() not in workers.values()
    assert_same(res, local)


# --- progress and Ctrl-C ----------------------------------------------------------------------


def test_progress_callback_counts_every_run_once(base, local):
    seen: list[tuple[int, int]] = []
    got = sim.sweep(base, GRID, progress=lambda d, t: seen.append((d, t)))
    assert_same(got, local)
    assert seen[-1] == (6, 6)
    assert all(t == 6 for _, t in seen)
    assert [d for d, _ in seen] == sorted({d for d, _ in seen})  # grows, never repeats


def test_progress_bar_modes(base, capsys):
    import io

    from braitenberg import progress as pg

    # not a terminal and progress=None: quiet; progress=True: lines at every tenth
    sim.run_batch([base, base], progress=None)
    assert capsys.readouterr().err == ""
    out = io.StringIO()
    r = pg.reporter(True, 20, "runs", stream=out)
    for k in range(1, 21):
        r(k, 20)
    r.close()
    lines = out.getvalue().splitlines()
    assert lines[-1].startswith("runs: 20/20 (100 %)") and 5 <= len(lines) <= 11
    with pytest.raises(TypeError, match="progress must be"):
        pg.reporter("yes", 3, "runs")  # type: ignore[arg-type]


def test_an_exception_in_the_progress_callback_stops_the_batch(base):
    long = base.with_overrides({"duration_s": 5000.0, "stop_on_collision": False,
                                "after_goal": "same"})

    def boom(done: int, total: int) -> None:
        raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here") as e:
        sim.run_batch([long] * 4, progress=boom)
    assert getattr(e.value, "partial", None) == [None] * 4


def test_ctrl_c_keeps_the_finished_runs(tmp_path):
    """SIGINT during a batch: runs not finished are dropped, those finished are returned on the
    exception, and `braitenberg sweep` writes them and exits 130."""
    import signal
    import subprocess
    import sys
    import time

    script = tmp_path / "batch.py"
    script.write_text(
        "import sys\n"
        "from braitenberg import sim\n"
        f"base = sim.Scenario.load({str(SCENARIOS / 'avoid_gain.toml')!r})\n"
        "short = base.with_overrides({'duration_s': 1.0})\n"
        "long = base.with_overrides({'duration_s': 20000.0, 'stop_on_collision': False,"
        " 'after_goal': 'same'})\n"
        "print('ready', flush=True)\n"
        "try:\n"
        "    sim.run_batch([short, long, long], threads=2)\n"
        "except sim.Interrupted as e:\n"
        "    print('done', e.done, 'total', e.total,"
        " [r is not None for r in e.recordings], flush=True)\n"
        "    sys.exit(130)\n", encoding="utf-8")
    p = subprocess.Popen([sys.executable, str(script)], stdout=subprocess.PIPE, text=True)
    assert p.stdout is not None
    assert p.stdout.readline().strip() == "ready"
    time.sleep(1.5)
    started = time.perf_counter()
    p.send_signal(signal.SIGINT)
    out, _ = p.communicate(timeout=60)
    assert time.perf_counter() - started < 20
    assert p.returncode == 130, out
    assert "done 1 total 3 [True, False, False]" in out

    # the command line: a sweep interrupted writes what finished and exits 130 (SIGINT as
    # soon as `--progress` reports the first run done)
    cli = subprocess.Popen(
        [sys.executable, "-m", "braitenberg", "sweep", str(SCENARIOS / "avoid_gain.toml"),
         "--set", "stop_on_collision=false", "--set", "after_goal=same", "--progress",
         "--grid", "duration_s=1,20000", "--threads", "1", "--out", str(tmp_path / "o")],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert cli.stderr is not None
    lines = [cli.stderr.readline()]
    while not lines[-1].startswith("runs: 1/2"):
        assert lines[-1].startswith("runs: 0/2"), lines
        lines.append(cli.stderr.readline())
    cli.send_signal(signal.SIGINT)
    out, err = cli.communicate(timeout=60)
    assert cli.returncode == 130, err
    assert "interrupted: 1 of 2 runs finished" in err
    table = (tmp_path / "o" / "avoid_gain_sweep.csv").read_text().splitlines()
    assert len(table) == 2 and table[1].startswith("1")


def test_signals_keeps_only_what_is_asked(base):
    whole = sim.run_batch([base])[0]
    slim = sim.run_batch([base], signals=["x_m", "y_m"])[0]
    assert slim.names == ["t_s", "x_m", "y_m"]
    assert slim.summary == whole.summary and slim.events == whole.events
    for n in slim.names:
        assert slim[n].tobytes() == whole[n].tobytes()
    with pytest.raises(ScenarioError, match=r"signals: \"x\" is not a signal of"):
        sim.run_batch([base], signals=["x"])
    with pytest.raises(TypeError, match="list of signal names"):
        sim.run_batch([base], signals="x_m")  # type: ignore[arg-type]
