"""The viewer's message protocol: every command the page may send, and its validation.

A command is one JSON object ``{"type": NAME, ...fields}`` sent by ``POST /api/command``.
:func:`parse_command` turns the raw request body into a :class:`Command` or raises
:class:`ProtocolError`, whose message says what was wrong, where, and how to fix it; the
server answers it with HTTP 400 and ``{"ok": false, "error": message}``.

=================  ======================================================================
``type``           fields (all required, nothing else allowed)
=================  ======================================================================
``start``          --
``stop``           --
``pause``          --
``step``           ``n``: integer, 1 .. :data:`MAX_STEP_TICKS`
``speed``          ``value``: one of :data:`SPEEDS`
``set_posture``    ``x_m``, ``y_m``: finite numbers; ``heading_rad``: finite number,
                   ``|heading_rad| <=`` :data:`MAX_ABS_HEADING_RAD`
``move_obstacle``  ``index``: integer >= 0; ``x_m``, ``y_m``: finite numbers
``move_goal``      ``index``: integer >= 0; ``x_m``, ``y_m``: finite numbers
``set_gain``       ``name``: non-empty string; ``value``: finite number in
                   [:data:`MIN_GAIN`, :data:`MAX_GAIN`]
``clear_trail``    --
=================  ======================================================================

Ranges that depend on the scenario (positions inside the world, an existing obstacle, goal
or behaviour) are checked by the session, which knows the scenario.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from typing import Any

#: Largest accepted request body [bytes].
MAX_BODY_BYTES = 16 * 1024
#: Most ticks one ``step`` command may ask for.
MAX_STEP_TICKS = 100_000
#: Simulation speeds: the simulated clock runs at wall-clock speed, ten times faster, or as
#: fast as the core goes.
SPEEDS = ("realtime", "x10", "max")
#: Accepted range of a behaviour gain.
MIN_GAIN = 0.0
#: Accepted range of a behaviour gain.
MAX_GAIN = 100.0
#: Largest accepted absolute heading [rad] (the session wraps it to (-pi, pi]).
MAX_ABS_HEADING_RAD = 1000.0


class ProtocolError(ValueError):
    """A malformed or invalid message from the page (answered with HTTP 400)."""


@dataclass(frozen=True)
class Command:
    """A validated command: its ``type`` and its checked fields."""

    type: str
    args: dict[str, Any] = field(default_factory=dict)


def _number(cmd: str, name: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ProtocolError(
            f"command {cmd!r}: field {name!r} must be a number (got {type(value).__name__} "
            f"{_short(value)})"
        )
    v = float(value)
    if not math.isfinite(v):
        raise ProtocolError(f"command {cmd!r}: field {name!r} must be finite (got {v})")
    return v


def _integer(cmd: str, name: str, value: Any, lo: int, hi: int | None) -> int:
    if isinstance(value, bool) or not isinstance(value, int):
        raise ProtocolError(
            f"command {cmd!r}: field {name!r} must be an integer (got {type(value).__name__} "
            f"{_short(value)})"
        )
    if value < lo or (hi is not None and value > hi):
        limit = f"{lo} .. {hi}" if hi is not None else f">= {lo}"
        raise ProtocolError(f"command {cmd!r}: field {name!r} must be {limit} (got {value})")
    return value


def _short(value: Any) -> str:
    text = json.dumps(value) if not isinstance(value, float) else repr(value)
    return text if len(text) <= 40 else text[:37] + "..."


def _speed(cmd: str, name: str, value: Any) -> str:
    if value not in SPEEDS:
        raise ProtocolError(
            f"command {cmd!r}: field {name!r} must be one of {', '.join(SPEEDS)} "
            f"(got {_short(value)})"
        )
    return str(value)


def _name(cmd: str, name: str, value: Any) -> str:
    if not isinstance(value, str) or not value or len(value) > 200:
        raise ProtocolError(
            f"command {cmd!r}: field {name!r} must be a non-empty string of at most 200 "
            f"characters (got {_short(value)})"
        )
    return value


def _gain(cmd: str, name: str, value: Any) -> float:
    v = _number(cmd, name, value)
    if not MIN_GAIN <= v <= MAX_GAIN:
        raise ProtocolError(
            f"command {cmd!r}: field {name!r} must be in [{MIN_GAIN:g}, {MAX_GAIN:g}] (got {v:g})"
        )
    return v


def _heading(cmd: str, name: str, value: Any) -> float:
    v = _number(cmd, name, value)
    if abs(v) > MAX_ABS_HEADING_RAD:
        raise ProtocolError(
            f"command {cmd!r}: field {name!r} must be within +-{MAX_ABS_HEADING_RAD:g} rad "
            f"(got {v:g})"
        )
    return v


def _step_n(cmd: str, name: str, value: Any) -> int:
    return _integer(cmd, name, value, 1, MAX_STEP_TICKS)


def _index(cmd: str, name: str, value: Any) -> int:
    return _integer(cmd, name, value, 0, None)


_FIELDS: dict[str, dict[str, Any]] = {
    "start": {},
    "stop": {},
    "pause": {},
    "step": {"n": _step_n},
    "speed": {"value": _speed},
    "set_posture": {"x_m": _number, "y_m": _number, "heading_rad": _heading},
    "move_obstacle": {"index": _index, "x_m": _number, "y_m": _number},
    "move_goal": {"index": _index, "x_m": _number, "y_m": _number},
    "set_gain": {"name": _name, "value": _gain},
    "clear_trail": {},
}

#: Every command type the page may send.
COMMANDS = tuple(_FIELDS)


def _reject_constant(name: str) -> float:
    raise ProtocolError(f"the message contains {name}, which is not JSON; send finite numbers")


def parse_command(body: bytes) -> Command:
    """Parses and validates one request body (UTF-8 JSON object).

    Raises:
        ProtocolError: the body is too large, not UTF-8, not JSON, not an object, has an
            unknown ``type``, misses a field, has an unknown field, or a field has the wrong
            type or range.
    """
    if len(body) > MAX_BODY_BYTES:
        raise ProtocolError(
            f"message too large ({len(body)} bytes; at most {MAX_BODY_BYTES} are accepted)"
        )
    try:
        text = body.decode("utf-8")
    except UnicodeDecodeError as e:
        raise ProtocolError(f"the message is not UTF-8 text ({e})") from None
    try:
        msg = json.loads(text, parse_constant=_reject_constant)
    except json.JSONDecodeError as e:
        raise ProtocolError(
            f"the message is not valid JSON: {e.msg} at line {e.lineno} column {e.colno}"
        ) from None
    except RecursionError:
        raise ProtocolError("the message is nested too deeply") from None
    if not isinstance(msg, dict):
        raise ProtocolError(
            f'the message must be a JSON object like {{"type": "start"}} (got {type(msg).__name__})'
        )
    kind = msg.get("type")
    if not isinstance(kind, str) or kind not in _FIELDS:
        raise ProtocolError(
            f"unknown command type {_short(kind)}; known: {', '.join(COMMANDS)}"
        )
    spec = _FIELDS[kind]
    extra = sorted(k for k in msg if k != "type" and k not in spec)
    if extra:
        allowed = ", ".join(spec) or "none"
        raise ProtocolError(
            f"command {kind!r}: unknown field(s) {', '.join(map(repr, extra))} "
            f"(allowed: {allowed})"
        )
    args: dict[str, Any] = {}
    for name, check in spec.items():
        if name not in msg:
            raise ProtocolError(f"command {kind!r}: missing field {name!r}")
        args[name] = check(kind, name, msg[name])
    return Command(kind, args)
