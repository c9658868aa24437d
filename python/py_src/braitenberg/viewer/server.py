"""The viewer's HTTP server (standard library only).

Routes (all answers carry ``Cache-Control: no-store``; errors are JSON
``{"ok": false, "error": "..."}``):

=========================  ==================================================================
``GET /``                  the page (``static/index.html``)
``GET /static/NAME``       the page's script and style sheet
``GET /api/info``          scenario, robot drawing, sensor layout, world, behaviour names
``GET /api/world``         the current world geometry (after obstacles or goals were moved)
``GET /api/state``         the latest frame (live) or the replay's status
``GET /api/recording``     replay mode: the recorded signals, column by column
``GET /events``            live mode: Server-Sent Events: ``state`` (a frame, at most ~30/s),
                           ``trail`` (new trail points) and ``samples`` (new plot points,
                           one per 0.1 s simulated, whatever the speed)
``POST /api/command``      one command (:mod:`braitenberg.viewer.protocol`), JSON in and out
=========================  ==================================================================

Only loopback addresses are served unless ``allow_remote=True``; then the ``Host`` header
check is off too, and every request must carry the viewer's per-session token (in the printed
URL, ``?token=...``, then in a cookie the page sets). Requests with a foreign ``Host`` (DNS
rebinding) or ``Origin`` are refused; commands must be ``application/json`` (so a plain
cross-site form cannot post one). At most :data:`MAX_CONNECTIONS` connections are served at
once (the rest get HTTP 503), the listen backlog is :data:`LISTEN_BACKLOG`, an event stream
whose client stops reading is dropped after :data:`STREAM_WRITE_TIMEOUT_S`, and a reset
connection is one log line (with ``verbose``), not a traceback.
"""

from __future__ import annotations

import http.server
import ipaddress
import os
import secrets
import socket
import sys
import threading
import webbrowser
from importlib import resources
from typing import Any, Union
from urllib.parse import urlsplit

from braitenberg.viewer.protocol import MAX_BODY_BYTES, ProtocolError, parse_command
from braitenberg.viewer.session import (
    ConflictError,
    CoreRejected,
    LiveSession,
    ReplaySession,
    to_json,
)

#: Files of the page, by URL name, with their content types.
STATIC_FILES = {
    "index.html": "text/html; charset=utf-8",
    "viewer.js": "text/javascript; charset=utf-8",
    "viewer.css": "text/css; charset=utf-8",
}

#: Seconds between keep-alive comments on an idle event stream.
KEEPALIVE_S = 10.0
#: Most event streams served at once (each holds a thread); more get HTTP 503.
MAX_STREAMS = 16
#: Most connections served at once (one thread each); more get HTTP 503 and are closed.
MAX_CONNECTIONS = 64
#: Pending connections the listening socket queues (bursts of tabs and API calls).
LISTEN_BACKLOG = 128
#: Seconds an event stream may stay blocked writing to a client that does not read before it
#: is dropped (its slot and thread freed).
STREAM_WRITE_TIMEOUT_S = 5.0
#: Send buffer of an event stream's socket [bytes]: small, so that a client that stops
#: reading blocks the stream's writes within seconds (the kernel's default holds minutes of
#: frames).
STREAM_SEND_BUFFER_BYTES = 64 * 1024
#: Name of the cookie that carries a remote viewer's token after the first page load.
TOKEN_COOKIE = "braitenberg_viewer_token"

#: The scenario shown when none is given: thesis figure 3-13 (``scenarios/goal_around_obstacle.toml``,
#: compiled into the extension), fuzzy avoid obstacle and fuzzy move to goal round a point
#: obstacle almost on the straight line to the goal.
DEFAULT_SCENARIO = "goal_around_obstacle.toml"

_PathLike = Union[str, "os.PathLike[str]"]

_SECURITY_HEADERS = {
    "Cache-Control": "no-store",
    "X-Content-Type-Options": "nosniff",
    "X-Frame-Options": "DENY",
    "Referrer-Policy": "no-referrer",
    "Content-Security-Policy": (
        "default-src 'none'; script-src 'self'; style-src 'self'; img-src 'self' data:; "
        "connect-src 'self'; base-uri 'none'; form-action 'none'; frame-ancestors 'none'"
    ),
}


def is_loopback(host: str) -> bool:
    """Whether ``host`` (a name or an address) is the local machine's loopback."""
    if host.lower() == "localhost":
        return True
    try:
        return ipaddress.ip_address(host.strip("[]")).is_loopback
    except ValueError:
        return False


def _load_static(name: str) -> bytes:
    return resources.files("braitenberg.viewer").joinpath("static", name).read_bytes()


class _HTTPServer(http.server.ThreadingHTTPServer):
    daemon_threads = True
    allow_reuse_address = True
    request_queue_size = LISTEN_BACKLOG
    viewer: ViewerServer

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        self.slots = threading.BoundedSemaphore(MAX_CONNECTIONS)
        super().__init__(*args, **kwargs)

    def process_request(self, request: Any, client_address: Any) -> None:
        """One thread per connection, at most :data:`MAX_CONNECTIONS`: the rest get a short
        HTTP 503 and are closed at once (no thread)."""
        if not self.slots.acquire(blocking=False):
            try:
                body = (b'{"ok": false, "error": "the viewer is serving too many connections '
                        b'(at most %d); try again"}' % MAX_CONNECTIONS)
                request.sendall(b"HTTP/1.1 503 Service Unavailable\r\nContent-Type: "
                                b"application/json\r\nConnection: close\r\nContent-Length: "
                                + str(len(body)).encode() + b"\r\n\r\n" + body)
            except OSError:
                pass
            self.shutdown_request(request)
            return
        try:
            super().process_request(request, client_address)
        except BaseException:
            self.slots.release()
            raise

    def process_request_thread(self, request: Any, client_address: Any) -> None:
        try:
            super().process_request_thread(request, client_address)
        finally:
            self.slots.release()

    def handle_error(self, request: Any, client_address: Any) -> None:
        """A client that resets or times out is one line (with ``verbose``), not a traceback."""
        e = sys.exc_info()[1]
        if isinstance(e, (ConnectionError, TimeoutError, socket.timeout)):
            if self.viewer.verbose:
                print(f"viewer: connection from {client_address[0]} ended: "
                      f"{type(e).__name__}", file=sys.stderr, flush=True)
            return
        super().handle_error(request, client_address)


class _HTTPServer6(_HTTPServer):
    address_family = socket.AF_INET6


class _Handler(http.server.BaseHTTPRequestHandler):
    server: _HTTPServer
    server_version = "braitenberg-viewer"
    sys_version = ""
    protocol_version = "HTTP/1.1"
    timeout = 60  # a client that stops reading (or sending) releases its thread

    def log_message(self, format: str, *args: Any) -> None:  # noqa: A002 -- base signature
        if self.server.viewer.verbose:
            super().log_message(format, *args)

    # ------------------------------------------------------------------ helpers

    def _send(self, status: int, body: bytes, content_type: str,
              cookie: str | None = None) -> None:
        self.send_response(status)
        self.send_header("Content-Type", content_type)
        self.send_header("Content-Length", str(len(body)))
        if cookie is not None:
            # the page's own requests (API, event stream) carry the token from here on
            self.send_header("Set-Cookie",
                             f"{TOKEN_COOKIE}={cookie}; Path=/; HttpOnly; SameSite=Strict")
        for k, v in _SECURITY_HEADERS.items():
            self.send_header(k, v)
        self.end_headers()
        if self.command != "HEAD":
            self.wfile.write(body)

    def _json(self, status: int, payload: Any) -> None:
        self._send(status, to_json(payload).encode(), "application/json")

    def _error(self, status: int, message: str) -> None:
        self._json(status, {"ok": False, "error": message})

    def _host_ok(self) -> bool:
        viewer = self.server.viewer
        if viewer.token is not None:
            return self._token_ok(viewer.token)
        if viewer.allow_remote:
            return True
        host = self.headers.get("Host", "")
        if host not in viewer.allowed_hosts:
            self._error(
                421,
                f"Host {host!r} is not this viewer's address; open {viewer.url} instead",
            )
            return False
        origin = self.headers.get("Origin")
        if origin is not None and origin != "null":
            parts = urlsplit(origin)
            if parts.netloc not in viewer.allowed_hosts:
                self._error(403, f"requests from {origin!r} are not accepted")
                return False
        return True

    def _token_ok(self, token: str) -> bool:
        """A remote viewer answers only requests that carry its token: in the URL
        (``?token=...``, what the printed address holds) or in the cookie the page sets."""
        import hmac
        from http.cookies import SimpleCookie
        from urllib.parse import parse_qs

        given = parse_qs(urlsplit(self.path).query).get("token", [""])[0]
        if not given:
            cookie: SimpleCookie = SimpleCookie()
            try:
                cookie.load(self.headers.get("Cookie", ""))
            except Exception:  # noqa: BLE001 -- a malformed cookie is no token
                cookie = SimpleCookie()
            morsel = cookie.get(TOKEN_COOKIE)
            given = morsel.value if morsel is not None else ""
        if given and hmac.compare_digest(given.encode(), token.encode()):
            return True
        self.close_connection = True
        self._error(403, "this viewer needs its token: open the address it printed when it "
                         "started (it ends with ?token=...)")
        return False

    # ------------------------------------------------------------------ verbs

    def do_GET(self) -> None:  # noqa: N802 -- http.server's naming
        """Serves the page, its files, the JSON API and the event stream."""
        try:
            if not self._host_ok():
                return
            path = urlsplit(self.path).path
            viewer = self.server.viewer
            session = viewer.session
            if path in ("/", "/index.html"):
                self._send(200, _load_static("index.html"), STATIC_FILES["index.html"],
                           cookie=viewer.token)
            elif path.startswith("/static/") and path[len("/static/") :] in STATIC_FILES:
                name = path[len("/static/") :]
                self._send(200, _load_static(name), STATIC_FILES[name])
            elif path == "/api/info":
                self._json(200, session.info())
            elif path == "/api/world":
                self._json(200, session.world_geometry())
            elif path == "/api/state":
                self._json(200, session.status())
            elif path == "/api/recording":
                if isinstance(session, ReplaySession):
                    self._send(200, session.data_json().encode(), "application/json")
                else:
                    self._error(404, "no recording: this viewer runs a live simulation")
            elif path == "/events":
                self._events()
            elif path == "/favicon.ico":
                self._send(204, b"", "image/x-icon")
            else:
                self._error(404, f"no such page {path!r}; the viewer is at /")
        except (BrokenPipeError, ConnectionResetError, TimeoutError, socket.timeout):
            self.close_connection = True
        except Exception as e:  # noqa: BLE001 -- one bad request must not stop the server
            self._internal(e)

    do_HEAD = do_GET

    def do_POST(self) -> None:  # noqa: N802 -- http.server's naming
        """Accepts one JSON command at ``/api/command``."""
        try:
            if not self._host_ok():
                return
            path = urlsplit(self.path).path
            if path != "/api/command":
                self._error(404, f"no such endpoint {path!r}; commands go to /api/command")
                return
            ctype = self.headers.get("Content-Type", "")
            if ctype.split(";")[0].strip().lower() != "application/json":
                self._error(415, "send commands as Content-Type: application/json")
                return
            length_text = self.headers.get("Content-Length")
            if length_text is None or not length_text.isdigit():
                self.close_connection = True
                self._error(411, "a command needs a Content-Length header")
                return
            length = int(length_text)
            if length > MAX_BODY_BYTES:
                self.close_connection = True
                self._error(
                    413, f"message too large ({length} bytes; at most {MAX_BODY_BYTES})"
                )
                return
            body = self.rfile.read(length)
            if len(body) != length:
                self.close_connection = True
                self._error(400, f"the body ended after {len(body)} of {length} bytes")
                return
            try:
                command = parse_command(body)
                reply = self.server.viewer.session.submit(command)
            except ProtocolError as e:
                self._error(400, str(e))
            except ConflictError as e:
                self._error(409, str(e))
            except CoreRejected as e:
                self._error(422, str(e))
            except TimeoutError:
                self._error(503, "the simulation did not answer in time; try again")
            else:
                self._json(200, reply)
        except (BrokenPipeError, ConnectionResetError, socket.timeout):
            self.close_connection = True
        except Exception as e:  # noqa: BLE001 -- one bad request must not stop the server
            self._internal(e)

    def _method_not_allowed(self) -> None:
        self.close_connection = True
        self._error(405, f"method {self.command} is not supported; use GET or POST")

    do_PUT = do_DELETE = do_PATCH = do_OPTIONS = _method_not_allowed

    def _internal(self, e: Exception) -> None:
        import traceback

        traceback.print_exc(file=sys.stderr)
        self.close_connection = True
        try:
            self._error(500, f"internal error: {type(e).__name__}: {e}")
        except OSError:
            pass

    # ------------------------------------------------------------------ event stream

    def _events(self) -> None:
        session = self.server.viewer.session
        if not isinstance(session, LiveSession):
            self._error(404, "no event stream: this viewer replays a recording")
            return
        viewer = self.server.viewer
        with viewer.streams_lock:
            if viewer.streams >= MAX_STREAMS:
                self._error(503, f"too many open viewer tabs (at most {MAX_STREAMS}); close some")
                return
            viewer.streams += 1
        try:
            self._stream(session)
        finally:
            with viewer.streams_lock:
                viewer.streams -= 1

    def _stream(self, session: LiveSession) -> None:
        self.close_connection = True
        # a tab that stops reading fills the socket buffer; then a write blocks and, after
        # this long, fails, freeing the stream's slot and thread
        self.connection.settimeout(STREAM_WRITE_TIMEOUT_S)
        try:
            self.connection.setsockopt(socket.SOL_SOCKET, socket.SO_SNDBUF,
                                       STREAM_SEND_BUFFER_BYTES)
        except OSError:
            pass
        self.send_response(200)
        self.send_header("Content-Type", "text/event-stream")
        for k, v in _SECURITY_HEADERS.items():
            self.send_header(k, v)
        self.send_header("Connection", "close")
        self.end_headers()
        if self.command == "HEAD":
            return
        broadcaster = session.broadcaster
        logs = {"trail": session.trail, "samples": session.samples}
        cursors = {name: (-1, 0) for name in logs}
        seq, _, text = broadcaster.latest()
        self.wfile.write(b"retry: 1000\n\n")
        while not broadcaster.closed and not self.server.viewer.stopping:
            out = []
            for name, log in logs.items():
                epoch, end, reset, items = log.since(*cursors[name])
                if reset or items:
                    delta = {"epoch": epoch, "reset": reset, "items": items}
                    out.append(f"event: {name}\ndata: {to_json(delta)}\n\n")
                    cursors[name] = (epoch, end)
            out.append(f"event: state\ndata: {text}\n\n")
            self.wfile.write("".join(out).encode())
            self.wfile.flush()
            while True:
                got = broadcaster.wait(seq, KEEPALIVE_S)
                if got is not None:
                    seq, text = got
                    break
                if broadcaster.closed or self.server.viewer.stopping:
                    return
                self.wfile.write(b": keep-alive\n\n")
                self.wfile.flush()


class ViewerServer:
    """The viewer as an object: build it, :meth:`start` it (non-blocking), read :attr:`url`,
    :meth:`stop` it; also a context manager.

    Args:
        scenario: a :class:`braitenberg.sim.Scenario`, or a path to a scenario file
            (``.toml``/``.json``/``.yaml``); ``None`` with no ``replay`` shows thesis figure
            3-13 (avoid obstacle and move to goal).
        replay: a :class:`braitenberg.sim.Recording` or a path to one saved as ``.npz``;
            the page then plays it back with a time slider (``scenario`` may supply the world
            if the recording has none).
        host: address to bind; loopback only unless ``allow_remote``.
        port: TCP port; 0 picks a free one.
        allow_remote: bind a non-loopback address (anyone who can reach it can drive the
            viewer; a warning is printed to stderr).
        verbose: log every request to stderr.

    Raises:
        ValueError: a non-loopback ``host`` without ``allow_remote``, or a recording without
            a scenario.
        braitenberg.ScenarioError, OSError: the scenario or recording cannot be loaded, or the
            port cannot be bound.
    """

    def __init__(
        self,
        scenario: Any = None,
        replay: Any = None,
        host: str = "127.0.0.1",
        port: int = 0,
        allow_remote: bool = False,
        verbose: bool = False,
    ) -> None:
        if not isinstance(host, str) or not host:
            raise ValueError(f"host must be a non-empty string (got {host!r})")
        if isinstance(port, bool) or not isinstance(port, int) or not 0 <= port <= 65535:
            raise ValueError(f"port must be an integer in 0 .. 65535 (got {port!r})")
        if not allow_remote and not is_loopback(host):
            raise ValueError(
                f"refusing to serve the viewer on {host!r}: it is not a loopback address, and "
                "anyone who can reach it could drive the simulation; use 127.0.0.1, or pass "
                "allow_remote=True (command line: --allow-remote) if you mean it"
            )
        self.allow_remote = allow_remote
        self.verbose = verbose
        #: A remote viewer's per-session secret (None on loopback): every request must carry
        #: it, as notebook servers do.
        self.token: str | None = (secrets.token_urlsafe(24)
                                  if allow_remote and not is_loopback(host) else None)
        self.stopping = False
        self.streams = 0
        self.streams_lock = threading.Lock()
        self.session: LiveSession | ReplaySession = _make_session(scenario, replay)
        family_v6 = ":" in host
        cls = _HTTPServer6 if family_v6 else _HTTPServer
        try:
            self._httpd = cls((host, port), _Handler)
        except OSError:
            self.session.close()
            raise
        self._httpd.viewer = self
        self.host = host
        self.port = int(self._httpd.server_address[1])
        shown = f"[{host}]" if family_v6 else host
        self.url = f"http://{shown}:{self.port}/"
        if self.token is not None:
            self.url += f"?token={self.token}"
        self.allowed_hosts = {f"{shown}:{self.port}", f"localhost:{self.port}"}
        if is_loopback(host):
            self.allowed_hosts |= {f"127.0.0.1:{self.port}", f"[::1]:{self.port}"}
        if allow_remote and not is_loopback(host):
            print(
                f"warning: the braitenberg viewer listens on {host}:{self.port}; anyone who "
                "can reach this address and has the token in its URL can see and drive the "
                "simulation",
                file=sys.stderr,
                flush=True,
            )
        self._thread: threading.Thread | None = None
        self._serving = False
        self._closed = False

    @property
    def mode(self) -> str:
        """``"live"`` or ``"replay"``."""
        return self.session.mode

    def start(self) -> ViewerServer:
        """Starts serving in background threads and returns ``self``."""
        if self._thread is None and not self._closed:
            self.session.start()
            self._serving = True
            self._thread = threading.Thread(
                target=self._httpd.serve_forever,
                kwargs={"poll_interval": 0.1},
                name="braitenberg-viewer-http",
                daemon=True,
            )
            self._thread.start()
        return self

    def serve_forever(self) -> None:
        """Serves in the calling thread until :meth:`stop` (from another thread) or Ctrl-C."""
        self.session.start()
        self._serving = True
        try:
            self._httpd.serve_forever(poll_interval=0.1)
        finally:
            self._serving = False
            self._close()

    def stop(self) -> None:
        """Stops serving, ends the event streams and the simulation thread. Idempotent."""
        self.stopping = True
        self.session.close()
        if self._serving:
            self._serving = False
            self._httpd.shutdown()
        if self._thread is not None:
            self._thread.join(timeout=5.0)
            self._thread = None
        self._close()

    def _close(self) -> None:
        if not self._closed:
            self._closed = True
            self.stopping = True
            self.session.close()
            self._httpd.server_close()

    def inspect(self, fn: Any) -> Any:
        """Live mode: runs ``fn(simulation)`` in the simulation thread and returns its result
        (for tests and scripts; the page sees what ``fn`` changes at the next frame)."""
        if not isinstance(self.session, LiveSession):
            raise ValueError("inspect needs a live simulation; this viewer replays a recording")
        return self.session.inspect(fn)

    def __enter__(self) -> ViewerServer:
        """Starts serving (see :meth:`start`)."""
        return self.start()

    def __exit__(self, *exc: object) -> None:
        """Stops serving (see :meth:`stop`)."""
        self.stop()


def _load_scenario(scenario: Any) -> Any:
    from braitenberg import sim

    if scenario is None:
        from braitenberg import _native

        return sim.Scenario.from_str(_native.builtin_scenarios()[DEFAULT_SCENARIO], format="toml")
    if isinstance(scenario, (str, os.PathLike)):
        return sim.Scenario.load(os.fspath(scenario))
    if isinstance(scenario, sim.Scenario):
        return scenario
    raise TypeError(
        f"scenario must be a braitenberg.sim.Scenario or a path to a scenario file "
        f"(got {type(scenario).__name__})"
    )


def _make_session(scenario: Any, replay: Any) -> LiveSession | ReplaySession:
    from braitenberg import sim

    if replay is None:
        return LiveSession(_load_scenario(scenario))
    if isinstance(replay, (str, os.PathLike)):
        path = os.fspath(replay)
        if not str(path).endswith(".npz"):
            raise ValueError(
                f"replay {path!r}: only .npz recordings carry everything a replay needs "
                "(save one with Recording.save('run.npz'))"
            )
        rec = sim.Recording.load(path)
    elif isinstance(replay, sim.Recording):
        rec = replay
    else:
        raise TypeError(
            f"replay must be a braitenberg.sim.Recording or a path to a .npz recording "
            f"(got {type(replay).__name__})"
        )
    scn = _load_scenario(scenario) if scenario is not None else None
    return ReplaySession(rec, scn)


def serve(
    scenario: Any = None,
    replay: Any = None,
    host: str = "127.0.0.1",
    port: int = 0,
    allow_remote: bool = False,
    open_browser: bool = False,
) -> None:
    """Runs the viewer until Ctrl-C (the command line's ``braitenberg view``).

    Prints the page's address (``http://127.0.0.1:PORT/``) as the first line on stdout and
    flushes it; with ``open_browser`` also opens it in the default browser. Arguments as
    :class:`ViewerServer`.
    """
    server = ViewerServer(
        scenario=scenario, replay=replay, host=host, port=port, allow_remote=allow_remote
    )
    print(server.url, flush=True)
    if open_browser:
        webbrowser.open(server.url)
    try:
        server.serve_forever()
    except KeyboardInterrupt:
        pass
    finally:
        server._close()

