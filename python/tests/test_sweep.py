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
