"""Recordings as MCAP: read back with the mcap package's own reader, channel by channel."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("mcap")
from mcap.reader import make_reader  # noqa: E402

from braitenberg import logs, sim  # noqa: E402


@pytest.fixture(scope="module")
def rec() -> sim.Recording:
    return sim.run(sim.Scenario.builtin("avoid_gain").with_overrides({"duration_s": 3.0}))


def test_mcap_round_trip(tmp_path: Path, rec: sim.Recording) -> None:
    path = tmp_path / "run.mcap"
    logs.to_mcap(rec, path)
    with open(path, "rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        topics = {c.topic: c for c in summary.channels.values()}
        schemas = {s.id: s.name for s in summary.schemas.values()}
        assert {"/tf", "/odom", "/world"} <= set(topics)
        assert schemas[topics["/tf"].schema_id] == "foxglove.FrameTransform"
        assert schemas[topics["/world"].schema_id] == "foxglove.SceneUpdate"
        assert {f"/signals/{n}" for n in rec.names if n != "t_s"} <= set(topics)
        counts = summary.statistics.channel_message_counts
        n = len(rec)
        assert counts[topics["/odom"].id] == n and counts[topics["/tf"].id] == n + 1
        assert counts[topics["/signals/x_m"].id] == n
        f.seek(0)
        odom = [json.loads(m.data) for _, _, m in make_reader(f).iter_messages(topics=["/odom"])]
        f.seek(0)
        front = [json.loads(m.data) for _, _, m in make_reader(f).iter_messages(
            topics=["/signals/wall_sonar.front_m"])]
        f.seek(0)
        (world,) = [json.loads(m.data) for _, _, m in make_reader(f).iter_messages(
            topics=["/world"])]
    xs = np.array([o["pose"]["position"]["x"] for o in odom])
    assert np.array_equal(xs, rec["x_m"])
    q = odom[-1]["pose"]["orientation"]
    assert 2 * math.atan2(q["z"], q["w"]) == pytest.approx(float(rec["heading_rad"][-1]),
                                                           abs=1e-12)
    assert odom[0]["frame_id"] == "odom"
    # REP 117: a sonar at its maximum range had no return
    ranges = np.asarray(rec["wall_sonar.front_m"])
    for msg, r in zip(front, ranges):
        if r >= 10.0:
            assert msg == {"value": None, "no_return": True}
        else:
            assert msg["value"] == r
    ids = {e["id"] for e in world["entities"]}
    assert {"walls", "obstacle_0", "goal_0"} <= ids


def test_mcap_refuses_a_recording_without_a_posture(tmp_path: Path) -> None:
    slim = sim.run_batch([sim.Scenario.builtin("avoid_gain").with_overrides(
        {"duration_s": 1.0})], signals=["x_m"])[0]
    with pytest.raises(ValueError, match="no 'y_m' signal"):
        logs.to_mcap(slim, tmp_path / "x.mcap")


def test_rerun_file_is_written_and_verifies(tmp_path: Path, rec: sim.Recording) -> None:
    pytest.importorskip("rerun")
    import shutil
    import subprocess

    path = tmp_path / "run.rrd"
    logs.to_rerun(rec, path)
    assert path.stat().st_size > 10_000
    import sys

    beside = Path(sys.executable).parent / "rerun"  # the SDK installs its CLI beside python
    exe = str(beside) if beside.exists() else (shutil.which("rerun") or "")
    if not exe:
        pytest.skip("no rerun command-line tool next to the SDK")
    p = subprocess.run([exe, "rrd", "stats", str(path)], capture_output=True, text=True,
                       timeout=120)
    assert p.returncode == 0, p.stderr
    printed = subprocess.run([exe, "rrd", "print", str(path)], capture_output=True,
                             text=True, timeout=120)
    assert printed.returncode == 0, printed.stderr
    for entity in ("/world/walls", "/world/robot", "/signals/x_m", "/signals/sonar.left_m"):
        assert entity in printed.stdout, entity
    with pytest.raises(ValueError, match="give a path"):
        logs.to_rerun(rec)


def test_the_command_line_writes_both_logs(tmp_path: Path) -> None:
    import subprocess
    import sys

    pytest.importorskip("rerun")
    scn = Path(__file__).resolve().parents[2] / "scenarios" / "avoid_gain.toml"
    p = subprocess.run([sys.executable, "-m", "braitenberg", "run", str(scn), "--set",
                        "duration_s=2", "--mcap", str(tmp_path / "r.mcap"), "--rerun-save",
                        str(tmp_path / "r.rrd")], capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    assert f"mcap -> {tmp_path / 'r.mcap'}" in p.stdout
    assert (tmp_path / "r.mcap").stat().st_size > 1000
    assert (tmp_path / "r.rrd").stat().st_size > 1000


def test_a_simulation_logs_live_to_rerun(tmp_path: Path) -> None:
    pytest.importorskip("rerun")
    import subprocess
    import sys

    path = tmp_path / "live.rrd"
    s = sim.Simulation(sim.Scenario.builtin("avoid_gain"), rerun=str(path))
    for _ in range(20):
        s.step(10)
    s._live.close()
    beside = Path(sys.executable).parent / "rerun"
    if beside.exists():
        p = subprocess.run([str(beside), "rrd", "print", str(path)], capture_output=True,
                           text=True, timeout=120)
        assert p.returncode == 0 and "/world/robot" in p.stdout, p.stderr
    assert path.stat().st_size > 1000
    with pytest.raises(TypeError, match="rerun must be True"):
        sim.Simulation(sim.Scenario.builtin("avoid_gain"), rerun=3)  # type: ignore[arg-type]
