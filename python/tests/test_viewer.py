"""braitenberg.viewer: the server's protocol and safety, and the page in a real headless Chromium.

The browser tests drive Debian's chromium through chromedriver (Selenium); they are skipped
only when those are not installed (``make browser`` installs them). They wait for states, not
for times: every wait is an explicit condition with a generous limit.
"""

from __future__ import annotations

import io
import json
import math
import socket
import subprocess
import sys
import urllib.error
import urllib.request
from pathlib import Path
from typing import Any

import pytest

from braitenberg import sim
from braitenberg.viewer import COMMANDS, ProtocolError, ViewerServer
from braitenberg.viewer.protocol import MAX_BODY_BYTES, parse_command

CHROMIUM = Path("/usr/bin/chromium")
CHROMEDRIVER = Path("/usr/bin/chromedriver")

# Figure 3-13 with a short time limit: avoid obstacle + move to goal round a point obstacle.
SCENARIO_TOML = """\
name = "viewer_test"
dt_s = 0.01
duration_s = 40.0
stop_on_collision = true
after_goal = "stop"

[world]
arena = { width_m = 20.0, height_m = 20.0 }
obstacles = [{ kind = "point", at_m = [10.0, 10.1] }]
goals = [{ at_m = [17.0, 10.0], reach_radius_m = 0.5 }]

[robot]
start = { x_m = 3.0, y_m = 10.0, heading_deg = 0.0 }

[[behaviors]]
type = "avoid_obstacle"

[[behaviors]]
type = "move_to_goal"

[coordinator]
type = "adder"
"""

WAIT_S = 30.0


def scenario(**overrides: Any) -> Any:
    scn = sim.Scenario.from_str(SCENARIO_TOML, format="toml")
    return scn.with_overrides(overrides) if overrides else scn


# ---------------------------------------------------------------------- plain HTTP helpers


def post(url: str, body: bytes, content_type: str = "application/json") -> tuple[int, Any]:
    req = urllib.request.Request(
        url + "api/command", data=body, headers={"Content-Type": content_type}, method="POST"
    )
    try:
        with urllib.request.urlopen(req, timeout=WAIT_S) as r:
            return r.status, json.loads(r.read())
    except urllib.error.HTTPError as e:
        with e:
            return e.code, json.loads(e.read())


def http_error(req: Any) -> tuple[int, Any]:
    """Status and JSON body of a request that must fail."""
    with pytest.raises(urllib.error.HTTPError) as e:
        urllib.request.urlopen(req, timeout=WAIT_S).close()
    with e.value:
        return e.value.code, json.loads(e.value.read())


def command(url: str, **msg: Any) -> tuple[int, Any]:
    return post(url, json.dumps(msg).encode())


def get_json(url: str, path: str) -> Any:
    with urllib.request.urlopen(url + path, timeout=WAIT_S) as r:
        assert r.headers["Content-Type"].startswith("application/json")
        return json.loads(r.read())


@pytest.fixture
def viewer():
    with ViewerServer(scenario=scenario()) as v:
        yield v


# ---------------------------------------------------------------------- protocol


def test_parse_command_accepts_every_valid_command():
    ok = {
        "start": {},
        "stop": {},
        "pause": {},
        "step": {"n": 7},
        "speed": {"value": "x10"},
        "set_posture": {"x_m": 1.5, "y_m": 2, "heading_rad": -0.5},
        "move_obstacle": {"index": 0, "x_m": 3.0, "y_m": 4.0},
        "move_goal": {"index": 1, "x_m": 3.0, "y_m": 4.0},
        "set_gain": {"name": "avoid_obstacle", "value": 2.5},
        "clear_trail": {},
    }
    assert set(ok) == set(COMMANDS)
    for kind, fields in ok.items():
        cmd = parse_command(json.dumps({"type": kind, **fields}).encode())
        assert cmd.type == kind
        assert cmd.args == fields
    assert isinstance(parse_command(b'{"type":"set_posture","x_m":1,"y_m":2,"heading_rad":0}')
                      .args["x_m"], float)


@pytest.mark.parametrize(
    ("body", "fragment"),
    [
        (b"", "not valid JSON"),
        (b"{bad", "not valid JSON"),
        (b"\xff\xfe", "not UTF-8"),
        (b"[1, 2]", "must be a JSON object"),
        (b'{"type": "launch"}', "unknown command type"),
        (b'{"n": 1}', "unknown command type"),
        (b'{"type": "step"}', "missing field 'n'"),
        (b'{"type": "step", "n": 0}', "1 .. 100000"),
        (b'{"type": "step", "n": 1.5}', "must be an integer"),
        (b'{"type": "step", "n": true}', "must be an integer"),
        (b'{"type": "step", "n": 1, "m": 2}', "unknown field(s) 'm'"),
        (b'{"type": "speed", "value": "warp"}', "realtime, x10, max"),
        (b'{"type": "set_gain", "name": "a", "value": NaN}', "NaN"),
        (b'{"type": "set_gain", "name": "a", "value": Infinity}', "Infinity"),
        (b'{"type": "set_gain", "name": "a", "value": 1e400}', "finite"),
        (b'{"type": "set_gain", "name": "a", "value": -1}', "[0, 100]"),
        (b'{"type": "set_gain", "name": "", "value": 1}', "non-empty string"),
        (b'{"type": "set_posture", "x_m": "1", "y_m": 2, "heading_rad": 0}', "must be a number"),
        (b'{"type": "set_posture", "x_m": 1, "y_m": 2, "heading_rad": 1e9}', "heading_rad"),
        (b'{"type": "move_goal", "index": -1, "x_m": 1, "y_m": 2}', "'index' must be >= 0"),
        (b"[" * 8000 + b"]" * 8000, "nested too deeply"),
        (b"[" * 20000, "too large"),
    ],
)
def test_parse_command_rejects_with_a_clear_message(body, fragment):
    with pytest.raises(ProtocolError) as e:
        parse_command(body)
    assert fragment in str(e.value)


def test_parse_command_limits_the_size():
    body = json.dumps({"type": "start", "pad": "x" * MAX_BODY_BYTES}).encode()
    with pytest.raises(ProtocolError, match="too large"):
        parse_command(body)


# ---------------------------------------------------------------------- server


def test_non_loopback_host_is_refused_unless_allowed(capsys):
    with pytest.raises(ValueError, match="not a loopback address.*allow_remote=True"):
        ViewerServer(scenario=scenario(), host="0.0.0.0")
    with pytest.raises(ValueError, match="port must be"):
        ViewerServer(scenario=scenario(), port=70000)
    v = ViewerServer(scenario=scenario(), host="0.0.0.0", allow_remote=True)
    try:
        assert "warning" in capsys.readouterr().err
        assert v.token is not None and len(v.token) >= 24
        assert v.url == f"http://0.0.0.0:{v.port}/?token={v.token}"
    finally:
        v.stop()


def test_a_remote_viewer_answers_only_with_its_token():
    import http.cookiejar

    v = ViewerServer(scenario=scenario(), host="0.0.0.0", allow_remote=True).start()
    try:
        base = f"http://127.0.0.1:{v.port}/"
        for path in ("", "api/info", "events", "api/info?token=wrong"):
            code, body = http_error(urllib.request.Request(base + path))
            assert code == 403 and "needs its token" in body["error"], path
        # the printed URL works, and the page's cookie carries the token from then on
        jar = http.cookiejar.CookieJar()
        opener = urllib.request.build_opener(urllib.request.HTTPCookieProcessor(jar))
        with opener.open(base + f"?token={v.token}", timeout=WAIT_S) as r:
            assert r.status == 200 and b"<html" in r.read().lower()
        with opener.open(base + "api/info", timeout=WAIT_S) as r:
            assert json.loads(r.read())["mode"] == "live"
    finally:
        v.stop()


def test_connections_beyond_the_cap_get_503_without_a_thread():
    import socket
    import threading

    from braitenberg.viewer import server as srv

    with ViewerServer(scenario=scenario()) as v:
        idle = []
        base = threading.active_count()
        try:
            for _ in range(srv.MAX_CONNECTIONS):
                idle.append(socket.create_connection(("127.0.0.1", v.port), timeout=WAIT_S))
            replies = []
            for _ in range(20):
                extra = socket.create_connection(("127.0.0.1", v.port), timeout=WAIT_S)
                replies.append(extra.recv(4096))
                extra.close()
            assert all(r.startswith(b"HTTP/1.1 503") and b"too many connections" in r
                       for r in replies)
            # one thread per served connection, none for the refused ones
            assert threading.active_count() <= base + srv.MAX_CONNECTIONS
        finally:
            for c in idle:
                c.close()
        # once they are gone, the viewer serves again
        deadline = __import__("time").monotonic() + WAIT_S
        while True:
            try:
                assert get_json(v.url, "api/info")["mode"] == "live"
                break
            except urllib.error.HTTPError:
                assert __import__("time").monotonic() < deadline
                __import__("time").sleep(0.1)


def test_a_stream_that_is_not_read_is_dropped(monkeypatch):
    import socket
    import time

    from braitenberg.viewer import server as srv

    monkeypatch.setattr(srv, "STREAM_WRITE_TIMEOUT_S", 0.5)
    # a run that keeps going (frames keep coming) at real time
    with ViewerServer(scenario=scenario(duration_s=3600.0, after_goal="same")) as v:
        command(v.url, type="start")
        s = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
        s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)  # before connect: it sticks
        s.settimeout(WAIT_S)
        s.connect(("127.0.0.1", v.port))
        s.sendall(f"GET /events HTTP/1.1\r\nHost: 127.0.0.1:{v.port}\r\n\r\n".encode())
        deadline = time.monotonic() + 60
        while v.streams == 0:
            assert time.monotonic() < deadline
            time.sleep(0.05)
        # never read: the kernel buffers fill, the server's write times out, the slot frees
        while v.streams != 0:
            assert time.monotonic() < deadline, "the unread stream kept its slot"
            time.sleep(0.1)
        s.close()


def test_a_reset_connection_logs_no_traceback(capfd):
    import socket
    import struct

    with ViewerServer(scenario=scenario()) as v:
        for _ in range(5):
            c = socket.create_connection(("127.0.0.1", v.port), timeout=WAIT_S)
            c.sendall(b"GET /api/info HTTP/1.1\r\n")  # half a request, then a reset
            c.setsockopt(socket.SOL_SOCKET, socket.SO_LINGER, struct.pack("ii", 1, 0))
            c.close()
        assert get_json(v.url, "api/info")["mode"] == "live"
    assert "Traceback" not in capfd.readouterr().err


def test_foreign_host_header_and_origin_are_refused(viewer):
    req = urllib.request.Request(viewer.url + "api/info", headers={"Host": "evil.example"})
    code, body = http_error(req)
    assert code == 421
    assert viewer.url in body["error"]
    req = urllib.request.Request(
        viewer.url + "api/command",
        data=b'{"type": "start"}',
        headers={"Content-Type": "application/json", "Origin": "http://evil.example"},
    )
    code, body = http_error(req)
    assert code == 403
    assert "evil.example" in body["error"]
    assert viewer.inspect(lambda s: s.ticks) == 0  # nothing ran


def test_malformed_messages_get_json_errors_and_the_server_keeps_serving(viewer):
    url = viewer.url
    cases = [
        (post(url, b"{not json"), 400, "not valid JSON"),
        (post(url, b'{"type": "self_destruct"}'), 400, "unknown command type"),
        (post(url, b'{"type": "set_gain", "name": "avoid_obstacle", "value": NaN}'), 400, "NaN"),
        (post(url, b'{"type": "step", "n": "ten"}'), 400, "integer"),
        (command(url, type="set_gain", name="no_such_behaviour", value=1.0), 400, "unknown behaviour"),
        (command(url, type="move_obstacle", index=5, x_m=1.0, y_m=1.0), 400, "no obstacle 5"),
        (command(url, type="move_goal", index=0, x_m=99.0, y_m=1.0), 400, "outside the world"),
        (post(url, b'{"type": "start"}', content_type="text/plain"), 415, "application/json"),
        (post(url, b" " * (MAX_BODY_BYTES + 1)), 413, "too large"),
    ]
    for (status, body), want_status, fragment in cases:
        assert status == want_status, body
        assert body["ok"] is False
        assert fragment in body["error"]
    # a posture inside the obstacle: the core refuses it, the reply says why
    status, body = command(url, type="set_posture", x_m=10.0, y_m=10.1, heading_rad=0.0)
    assert status == 422
    assert body["error"].startswith("set_posture:")
    # a client that disconnects in the middle of the event stream
    s = socket.create_connection((viewer.host, viewer.port), timeout=WAIT_S)
    s.sendall(f"GET /events HTTP/1.1\r\nHost: 127.0.0.1:{viewer.port}\r\n\r\n".encode())
    assert s.recv(64).startswith(b"HTTP/1.1 200")
    s.close()
    # a half-sent request
    s = socket.create_connection((viewer.host, viewer.port), timeout=WAIT_S)
    s.sendall(
        f"POST /api/command HTTP/1.1\r\nHost: 127.0.0.1:{viewer.port}\r\n"
        "Content-Type: application/json\r\nContent-Length: 50\r\n\r\n{\"ty".encode()
    )
    s.close()
    # still serving, and still obeying
    assert get_json(url, "api/state")["run"] == "stopped"
    status, body = command(url, type="step", n=3)
    assert status == 200 and body["result"] == 3
    assert viewer.inspect(lambda s: s.ticks) == 3
    code, body = http_error(url + "static/../../etc/passwd")
    assert code == 404
    assert "no such page" in body["error"]


def test_commands_drive_the_core(viewer):
    url = viewer.url
    assert command(url, type="step", n=5)[1]["status"]["ticks"] == 5
    # The page is fed from state samples: the live core keeps no recording that would grow.
    assert viewer.inspect(lambda s: len(s.recording())) == 0
    status, body = command(url, type="start")
    assert status == 200
    assert command(url, type="step", n=1)[0] == 409  # running: pause first
    assert command(url, type="set_posture", x_m=5.0, y_m=5.0, heading_rad=0.0)[0] == 409
    assert command(url, type="pause")[1]["status"]["run"] == "paused"
    status, body = command(url, type="stop")
    assert body["status"]["run"] == "stopped"
    assert body["status"]["ticks"] == 0
    assert viewer.inspect(lambda s: (s.ticks, s.posture)) == (0, pytest.approx((3.0, 10.0, 0.0)))
    status, body = command(url, type="set_posture", x_m=4.0, y_m=6.0, heading_rad=7.0)
    assert status == 200
    want = (4.0, 6.0, 7.0 - 2 * math.pi)
    assert viewer.inspect(lambda s: s.posture) == pytest.approx(want)
    assert command(url, type="speed", value="max")[1]["status"]["speed"] == "max"
    status, body = command(url, type="move_obstacle", index=0, x_m=12.0, y_m=3.0)
    assert status == 200
    world = get_json(url, "api/world")
    assert world["obstacles"][0]["center"] == pytest.approx([12.0, 3.0])
    assert viewer.inspect(lambda s: s.world_geometry()["obstacles"][0]["center"]) == pytest.approx(
        [12.0, 3.0]
    )
    status, body = command(url, type="move_goal", index=0, x_m=15.0, y_m=15.0)
    assert status == 200
    assert viewer.inspect(lambda s: s.world_geometry()["goals"][0]["at"]) == pytest.approx(
        [15.0, 15.0]
    )
    assert command(url, type="set_gain", name="avoid_obstacle", value=2.25)[1]["result"] == 2.25
    assert viewer.inspect(lambda s: s.gains["avoid_obstacle"]) == 2.25


def test_emotion_scenarios_report_that_the_emotions_own_the_gains():
    scn = sim.Scenario.load(str(Path(__file__).resolve().parents[2] / "scenarios" / "emotions.toml"))
    with ViewerServer(scenario=scn) as v:
        info = get_json(v.url, "api/info")
        assert info["gains_settable"] is False
        assert info["emotions"] == ["hunger", "wander"]
        status, body = command(v.url, type="set_gain", name="wander", value=2.0)
        assert status == 422
        assert "motivation sets the gains" in body["error"]
        assert command(v.url, type="step", n=10)[0] == 200
        frame = get_json(v.url, "api/state")
        assert set(frame["emotions"]) == {"hunger", "wander"}
        assert frame["emotions"]["wander"] == pytest.approx(1.0)  # Wander for the first 15 s
    with ViewerServer(scenario=scenario()) as v:
        assert get_json(v.url, "api/info")["gains_settable"] is True
        before = get_json(v.url, "api/state")
        assert all(r is None for r in before["sonar"]["obstacle"])  # nothing sensed at t = 0
        command(v.url, type="step", n=1)
        after = get_json(v.url, "api/state")
        assert any(r is not None and 0 < r <= 10.0 for r in after["sonar"]["obstacle"])


def test_the_event_stream_sends_frames_and_the_trail(viewer):
    command(viewer.url, type="step", n=200)
    with urllib.request.urlopen(viewer.url + "events", timeout=WAIT_S) as r:
        assert r.headers["Content-Type"] == "text/event-stream"
        events: dict[str, Any] = {}
        while len(events) < 3:
            line = r.readline().decode()
            if line.startswith("event: "):
                kind = line[len("event: ") :].strip()
                events[kind] = json.loads(r.readline().decode()[len("data: ") :])
    frame, trail, samples = events["state"], events["trail"], events["samples"]
    assert frame["ticks"] == 200
    assert frame["t_s"] == pytest.approx(2.0)
    posture = viewer.inspect(lambda s: s.posture)
    assert frame["posture"] == pytest.approx(list(posture))
    assert len(frame["sonar"]["obstacle"]) == 6  # the thesis's front ring
    assert trail["reset"] is True
    points = [p for p in trail["items"] if p is not None]
    assert len(points) > 50  # one point per centimetre of a ~0.8 m path
    assert points[-1] == pytest.approx(list(posture[:2]), abs=0.011)
    # the plots get a sample every 0.1 s of simulated time: 20 in 2 s
    assert samples["reset"] is True
    assert [q["t_s"] for q in samples["items"]] == pytest.approx([0.1 * k for k in range(1, 21)])
    last = samples["items"][-1]
    assert last["gains"] == {"avoid_obstacle": 1.0, "move_to_goal": 1.0}
    assert set(last["steer_rad"]) == {"avoid_obstacle", "move_to_goal"}


def test_serve_prints_the_url_first_and_serves(tmp_path):
    scn_file = tmp_path / "scn.toml"
    scn_file.write_text(SCENARIO_TOML)
    code = (
        "import sys; from braitenberg.viewer import serve; "
        "serve(scenario=sys.argv[1], port=0)"
    )
    with subprocess.Popen(
        [sys.executable, "-c", code, str(scn_file)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    ) as proc:
        try:
            assert proc.stdout is not None
            url = proc.stdout.readline().strip()
            if not url:
                proc.wait(timeout=WAIT_S)
                pytest.fail(f"serve printed nothing; stderr: {proc.stderr.read() if proc.stderr else ''}")
            assert url.startswith("http://127.0.0.1:") and url.endswith("/")
            info = get_json(url, "api/info")
            assert info["name"] == "viewer_test"
            assert info["mode"] == "live"
            with urllib.request.urlopen(url, timeout=WAIT_S) as r:
                page = r.read().decode()
            assert "/static/viewer.js" in page and "http" not in page.replace("http-equiv", "")
        finally:
            proc.terminate()
            proc.wait(timeout=WAIT_S)


def test_static_files_ship_in_the_package():
    from importlib import resources

    static = resources.files("braitenberg.viewer").joinpath("static")
    names = {p.name for p in static.iterdir()}
    assert {"index.html", "viewer.js", "viewer.css"} <= names
    for name in ("index.html", "viewer.js", "viewer.css"):
        text = static.joinpath(name).read_text()
        assert "https://" not in text and "http://" not in text  # nothing from the network


# ---------------------------------------------------------------------- the browser


@pytest.fixture(scope="module")
def browser():
    if not (CHROMIUM.exists() and CHROMEDRIVER.exists()):
        pytest.skip(
            f"needs {CHROMIUM} and {CHROMEDRIVER} (Debian: apt-get install chromium "
            "chromium-driver, or `make browser`)"
        )
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    options = webdriver.ChromeOptions()
    options.binary_location = str(CHROMIUM)
    for arg in ("--headless=new", "--no-sandbox", "--disable-gpu", "--window-size=1280,860"):
        options.add_argument(arg)
    driver = webdriver.Chrome(options=options, service=Service(str(CHROMEDRIVER)))
    yield driver
    driver.quit()


def wait(driver, condition, message):
    from selenium.webdriver.support.ui import WebDriverWait

    return WebDriverWait(driver, WAIT_S, poll_frequency=0.05).until(
        lambda d: condition(d), message
    )


def js(driver, expr: str) -> Any:
    return driver.execute_script(f"return {expr};")


def open_page(driver, url: str) -> None:
    driver.get(url)
    wait(
        driver,
        lambda d: js(d, "!!(window.viewerState && window.viewerState.ready && window.viewerState.frame)"),
        "the page did not load its state",
    )


def page_frame(driver) -> dict[str, Any]:
    return js(driver, "window.viewerState.frame")


def click(driver, element_id: str) -> None:
    driver.find_element("id", element_id).click()


def test_page_start_moves_the_robot_and_grows_the_trail(browser, viewer):
    open_page(browser, viewer.url)
    start = page_frame(browser)["posture"]
    assert start == pytest.approx([3.0, 10.0, 0.0])
    trail_before = js(browser, "window.viewerState.trailPoints")
    click(browser, "btn-start")
    wait(
        browser,
        lambda d: js(d, "window.viewerState.frame.ticks") >= 100
        and js(d, "window.viewerState.trailPoints") >= trail_before + 20,
        "the robot did not run",
    )
    moved = page_frame(browser)["posture"]
    assert math.hypot(moved[0] - start[0], moved[1] - start[1]) > 0.2
    # The page never shows a tick the core has not run: read the page first, then the core
    # (which keeps running, so the other order races).
    page_ticks = js(browser, "window.viewerState.frame.ticks")
    core = viewer.inspect(lambda s: (s.ticks, s.posture))
    assert core[0] >= page_ticks
    assert math.hypot(core[1][0] - start[0], core[1][1] - start[1]) > 0.2
    assert js(browser, "window.viewerState.frame.run") == "running"
    # the speed selector reaches the server (which paces the core by it)
    from selenium.webdriver.support.ui import Select

    for speed in ("x10", "max", "realtime"):
        Select(browser.find_element("id", "speed")).select_by_value(speed)
        wait(browser, lambda d: get_json(viewer.url, "api/state")["speed"] == speed, speed)
    # clear trails: the page and the server start over from the current position
    click(browser, "btn-clear-trails")
    wait(browser, lambda d: js(d, "window.viewerState.trailPoints") < 20, "trail not cleared")


def test_page_pause_and_step(browser, viewer):
    open_page(browser, viewer.url)
    click(browser, "btn-start")
    wait(browser, lambda d: js(d, "window.viewerState.frame.ticks") >= 10, "did not start")
    click(browser, "btn-pause")
    wait(browser, lambda d: js(d, "window.viewerState.frame.run") == "paused", "did not pause")
    ticks = viewer.inspect(lambda s: s.ticks)
    assert js(browser, "window.viewerState.frame.ticks") == ticks
    click(browser, "btn-step")
    wait(browser, lambda d: js(d, "window.viewerState.frame.ticks") == ticks + 1, "no step")
    assert viewer.inspect(lambda s: s.ticks) == ticks + 1
    n = browser.find_element("id", "step-n")
    n.clear()
    n.send_keys("25")
    click(browser, "btn-step-n")
    wait(browser, lambda d: js(d, "window.viewerState.frame.ticks") == ticks + 26, "no step N")
    assert viewer.inspect(lambda s: (s.ticks, s.time_s)) == (ticks + 26, pytest.approx((ticks + 26) * 0.01))
    assert js(browser, "window.viewerState.frame.run") == "paused"


def canvas_offset(driver, x: float, y: float) -> tuple[float, float]:
    """Offset of world point (x, y) from the world canvas's centre, in CSS pixels."""
    px, py = js(driver, f"window.viewer.worldToCanvas({x}, {y})")
    w, h = js(driver, "[document.getElementById('world').clientWidth, document.getElementById('world').clientHeight]")
    return px - w / 2, py - h / 2


def test_page_drag_and_rotate_the_robot_sets_the_initial_posture(browser, viewer):
    from selenium.webdriver.common.action_chains import ActionChains

    open_page(browser, viewer.url)
    canvas = browser.find_element("id", "world")
    scale = js(browser, "window.viewer.worldToCanvas(1, 0)[0] - window.viewer.worldToCanvas(0, 0)[0]")
    assert scale > 10  # pixels per metre
    ox, oy = canvas_offset(browser, 3.0, 10.0)
    dx, dy = 90, -60  # right and up on the screen
    (
        ActionChains(browser)
        .move_to_element_with_offset(canvas, round(ox), round(oy))
        .click_and_hold()
        .move_by_offset(dx // 3, dy // 3)
        .move_by_offset(dx - dx // 3, dy - dy // 3)
        .release()
        .perform()
    )
    want = (3.0 + dx / scale, 10.0 - dy / scale)
    tol = 2.5 / scale
    wait(
        browser,
        lambda d: abs(viewer.inspect(lambda s: s.posture[0]) - want[0]) < tol,
        "the drag did not reach the core",
    )
    x, y, heading = viewer.inspect(lambda s: s.posture)
    assert (x, y) == pytest.approx(want, abs=tol)
    assert heading == pytest.approx(0.0, abs=1e-9)
    # the new posture is the initial posture: a reset goes back to it, at t = 0
    assert viewer.inspect(lambda s: (s.reset(), s.ticks, s.posture)[1:]) == (
        0,
        pytest.approx((x, y, 0.0)),
    )
    wait(browser, lambda d: page_frame(d)["posture"][0] == pytest.approx(x), "page not updated")
    # rotate with the handle: drag it straight up from the robot -> heading pi/2
    hx, hy = js(browser, "window.viewer.handlePoint(window.viewerState.frame.posture)")
    hox, hoy = canvas_offset(browser, hx, hy)
    rox, roy = canvas_offset(browser, x, y)
    (
        ActionChains(browser)
        .move_to_element_with_offset(canvas, round(hox), round(hoy))
        .click_and_hold()
        .move_by_offset(round(rox - hox), 0)
        .move_by_offset(0, -80)
        .release()
        .perform()
    )
    wait(
        browser,
        lambda d: abs(viewer.inspect(lambda s: s.posture[2]) - math.pi / 2) < 0.05,
        "the rotation did not reach the core",
    )
    x2, y2, h2 = viewer.inspect(lambda s: s.posture)
    assert (x2, y2) == pytest.approx((x, y))
    # shift-drag rotates too: point it left (heading pi)
    from selenium.webdriver.common.keys import Keys

    (
        ActionChains(browser)
        .move_to_element_with_offset(canvas, round(rox), round(roy))
        .key_down(Keys.SHIFT)
        .click_and_hold()
        .move_by_offset(-40, 0)
        .move_by_offset(-40, 0)
        .release()
        .key_up(Keys.SHIFT)
        .perform()
    )
    wait(
        browser,
        lambda d: abs(abs(viewer.inspect(lambda s: s.posture[2])) - math.pi) < 0.1,
        "shift-drag did not rotate the robot",
    )


def test_page_drag_the_goal_and_an_obstacle(browser, viewer):
    from selenium.webdriver.common.action_chains import ActionChains

    open_page(browser, viewer.url)
    canvas = browser.find_element("id", "world")
    scale = js(browser, "window.viewer.worldToCanvas(1, 0)[0] - window.viewer.worldToCanvas(0, 0)[0]")
    for kind, at, get in (
        ("goal", (17.0, 10.0), lambda s: s.world_geometry()["goals"][0]["at"]),
        ("obstacle", (10.0, 10.1), lambda s: s.world_geometry()["obstacles"][0]["center"]),
    ):
        ox, oy = canvas_offset(browser, *at)
        (
            ActionChains(browser)
            .move_to_element_with_offset(canvas, round(ox), round(oy))
            .click_and_hold()
            .move_by_offset(0, 30)
            .move_by_offset(0, 30)
            .release()
            .perform()
        )
        want = [at[0], at[1] - 60 / scale]
        wait(browser, lambda d: viewer.inspect(get)[1] < at[1] - 1.0, f"the {kind} did not move")
        assert viewer.inspect(get) == pytest.approx(want, abs=2.5 / scale)


def test_page_gain_slider_sets_the_gain_in_the_core(browser, viewer):
    from selenium.webdriver.common.keys import Keys

    open_page(browser, viewer.url)
    name = viewer.inspect(lambda s: list(s.gains))[0]
    before = viewer.inspect(lambda s: s.gains[name])
    slider = browser.find_element("id", f"gain-{name}")
    assert float(slider.get_attribute("value")) == pytest.approx(before)
    slider.send_keys(Keys.ARROW_RIGHT * 6)
    wait(
        browser,
        lambda d: viewer.inspect(lambda s: s.gains[name]) == pytest.approx(before + 0.3),
        "the gain did not change in the core",
    )
    assert float(slider.get_attribute("value")) == pytest.approx(before + 0.3)
    wait(browser, lambda d: page_frame(d)["gains"][name] == pytest.approx(before + 0.3), "page gain")


def colours_of(image: Any) -> set[tuple[int, int, int]]:
    """The distinct RGB colours of a PIL image."""
    counts = image.getcolors(maxcolors=image.size[0] * image.size[1])
    return {c for _, c in counts}


def test_page_screenshot_is_not_blank(browser, viewer):
    from PIL import Image

    open_page(browser, viewer.url)
    click(browser, "btn-start")
    wait(browser, lambda d: js(d, "window.viewerState.trailPoints") > 30, "no trail")
    click(browser, "btn-pause")
    wait(browser, lambda d: js(d, "window.viewerState.frame.run") == "paused", "did not pause")
    shot = Image.open(io.BytesIO(browser.get_screenshot_as_png())).convert("RGB")
    assert shot.size[0] >= 800 and shot.size[1] >= 600
    assert len(colours_of(shot)) > 200
    world = Image.open(io.BytesIO(browser.find_element("id", "world").screenshot_as_png))
    world = world.convert("RGB")
    colours = colours_of(world)
    assert len(colours) > 50
    # the robot's sonar cones (orange) and the trail (blue) are on the canvas
    assert any(r > 200 and 80 < g < 200 and b < 150 for r, g, b in colours)
    assert any(b > 180 and r < 150 for r, g, b in colours)


@pytest.fixture
def recording_file(tmp_path):
    rec = sim.run(scenario(duration_s=6.0))
    path = tmp_path / "run.npz"
    rec.save(str(path))
    return path, rec


def test_replay_slider_moves_the_robot(browser, recording_file):
    from selenium.webdriver.common.keys import Keys

    path, rec = recording_file
    with ViewerServer(replay=path) as v:
        assert v.mode == "replay"
        status, body = command(v.url, type="start")
        assert status == 409 and "replays a recording" in body["error"]
        open_page(browser, v.url)
        assert js(browser, "window.viewerState.mode") == "replay"
        first = page_frame(browser)["posture"]
        assert first == pytest.approx([rec["x_m"][0], rec["y_m"][0], rec["heading_rad"][0]], abs=1e-4)
        slider = browser.find_element("id", "replay-slider")
        slider.send_keys(Keys.END)
        wait(browser, lambda d: js(d, "window.viewerState.replayIndex") == len(rec) - 1, "slider")
        last = page_frame(browser)["posture"]
        assert last == pytest.approx([rec["x_m"][-1], rec["y_m"][-1], rec["heading_rad"][-1]], abs=1e-4)
        assert math.hypot(last[0] - first[0], last[1] - first[1]) > 1.0
        slider.send_keys(Keys.HOME)
        wait(browser, lambda d: js(d, "window.viewerState.replayIndex") == 0, "slider home")
        click(browser, "btn-play")
        wait(browser, lambda d: js(d, "window.viewerState.replayIndex") > 10, "play")
        click(browser, "btn-play")
        wait(browser, lambda d: js(d, "window.viewerState.playing") is False, "pause")
        i = js(browser, "window.viewerState.replayIndex")
        assert page_frame(browser)["t_s"] == pytest.approx(rec["t_s"][i], abs=1e-4)


def test_replay_needs_an_npz(tmp_path):
    with pytest.raises(ValueError, match=r"\.npz"):
        ViewerServer(replay=tmp_path / "run.csv")

