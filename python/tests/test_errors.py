"""Every error kind maps to its exception class, with a message naming what is wrong."""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np
import pytest

import braitenberg
from braitenberg import (
    BraitenbergError,
    DefinitionError,
    FuzzyError,
    InputError,
    NoRuleFiredError,
    ParseError,
)
from braitenberg.fuzzy import FuzzySystem, Linear, Ramp, Singleton, Triangle, Variable, thesis


def test_hierarchy():
    assert issubclass(FuzzyError, BraitenbergError)
    assert issubclass(BraitenbergError, Exception)
    for cls in (DefinitionError, InputError):
        assert issubclass(cls, FuzzyError) and issubclass(cls, ValueError)
    assert issubclass(ParseError, DefinitionError)
    assert issubclass(NoRuleFiredError, FuzzyError)
    assert not issubclass(NoRuleFiredError, ValueError)
    assert issubclass(braitenberg.ScenarioError, BraitenbergError)
    assert issubclass(braitenberg.ScenarioError, ValueError)
    assert issubclass(braitenberg.SimulationError, BraitenbergError)
    assert not issubclass(braitenberg.SimulationError, ValueError)
    for cls in (BraitenbergError, FuzzyError, DefinitionError, ParseError, InputError,
                NoRuleFiredError, braitenberg.ScenarioError, braitenberg.SimulationError):
        assert cls.__module__ == "braitenberg"
        assert cls.__doc__


def x_input(**terms):
    return Variable("x", (0, 10), terms=terms or {"near": Triangle(0, 0, 5)})


def y_output(**kw):
    kw.setdefault("terms", {"left": Triangle(0, 1, 2)})
    return Variable("y", (0, 2), **kw)


def build(inputs=None, outputs=None, rules=None, **kw):
    return FuzzySystem.build(
        name="t",
        inputs=inputs if inputs is not None else [x_input()],
        outputs=outputs if outputs is not None else [y_output()],
        rules=rules if rules is not None else ["if x is near then y is left"],
        **kw,
    )


# (build arguments, exception class, kind, attributes, words the message must contain)
DEFINITION_CASES = [
    (
        dict(inputs=[Variable("x", (5, 1), terms={"near": Triangle(0, 0, 5)})]),
        DefinitionError, "invalid_universe", {"variable": "x", "min": 5.0, "max": 1.0}, ["`x`"],
    ),
    (
        dict(inputs=[x_input(near=Triangle(3, 1, 5))]),
        DefinitionError, "invalid_membership", {"variable": "x", "term": "near"},
        ["`x`", "`near`", "left <= peak <= right"],
    ),
    (
        dict(inputs=[Variable("x", (0, 10), terms={})], rules=[]),
        DefinitionError, "invalid_variable", {"variable": "x"}, ["`x`", "at least one term"],
    ),
    (
        dict(outputs=[y_output(terms={"left": Triangle(0, 1, 2), "c": Singleton(1)})]),
        DefinitionError, "invalid_variable", {"variable": "y"}, ["`y`", "singletons"],
    ),
    (
        dict(inputs=[x_input(), Variable("x", (0, 1), terms={"a": Ramp(0, 1)})]),
        DefinitionError, "duplicate_name", {"name": "x"}, ["`x`", "twice"],
    ),
    (
        dict(rules=["if x is near then y is left with 0.5", {"antecedent": [], "consequents": [],
                                                              "weight": 1.0}]),
        DefinitionError, "invalid_rule", {"rule": 1}, ["rule 2", "no antecedent"],
    ),
    (
        dict(rules=[{"antecedent": [{"is": {"input": 0, "term": 0}}],
                     "consequents": [{"output": 0, "term": 0}], "weight": 1.5}]),
        DefinitionError, "invalid_weight", {"rule": 0, "weight": 1.5}, ["rule 1", "1.5"],
    ),
    (
        dict(resolution=1),
        DefinitionError, "invalid_configuration", {}, ["resolution"],
    ),
    (
        dict(outputs=[y_output(no_rule_fired=math.inf)]),
        DefinitionError, "invalid_variable", {"variable": "y"}, ["`y`", "finite"],
    ),
    (
        dict(outputs=[y_output(terms={"a": Linear([1.0, 2.0, 3.0])}, defuzzifier="weighted_sum")],
             rules=["if x is near then y is a"]),
        DefinitionError, "invalid_membership", {"variable": "y", "term": "a"},
        ["coefficient per input"],
    ),
    (
        dict(inputs=[Variable("x", (0, 10), terms={f"t{i}": Ramp(0, 10) for i in range(256)})],
             rules=["if x is t0 then y is left"]),
        DefinitionError, "capacity_exceeded", {"limit": 255}, ["at most 255"],
    ),
]


@pytest.mark.parametrize("kwargs, cls, kind, attrs, words", DEFINITION_CASES)
def test_definition_errors(kwargs, cls, kind, attrs, words):
    with pytest.raises(cls) as info:
        build(**kwargs)
    e = info.value
    assert type(e) is cls
    assert e.kind == kind
    for name, value in attrs.items():
        assert getattr(e, name) == value, name
    for w in words:
        assert w in str(e), (w, str(e))


@pytest.mark.parametrize(
    "text, column, found",
    [
        ("if x is nearby then y is left", 9, "nearby"),
        ("if z is near then y is left", 4, "z"),
        ("if x near then y is left", 6, "near"),
        ("if x is near then y is left with 2", 34, "out-of-range weight"),
        ("if x is near then", 18, ""),
    ],
)
def test_parse_errors_carry_column_rule_and_text(text, column, found):
    with pytest.raises(ParseError) as info:
        build(rules=["if x is near then y is left", text])
    e = info.value
    assert e.kind == "parse"
    assert e.column == column
    assert e.found == found
    assert e.rule == 1
    assert e.text == text
    assert f"column {column}" in str(e) and "rule 2" in str(e)
    assert isinstance(e, ValueError)


def test_unreadable_descriptions():
    with pytest.raises(DefinitionError, match=r"inputs\[0\] `x`.*unknown variant `triangel`") as i:
        FuzzySystem.from_dict({
            "name": "t",
            "inputs": [{"name": "x", "universe": {"min": 0, "max": 1},
                        "terms": [{"name": "a", "type": "triangel"}]}],
            "outputs": [], "rules": [],
        })
    assert i.value.kind == "invalid_description"
    d = thesis.two_sensor_example().to_dict()
    with pytest.raises(DefinitionError,
                       match="unknown field `resolutoin`, expected one of `name`, `inputs`"):
        FuzzySystem.from_dict({**d, "resolutoin": 10})
    with pytest.raises(DefinitionError, match="missing field `rules`"):
        FuzzySystem.from_dict({k: v for k, v in d.items() if k != "rules"})
    with pytest.raises(DefinitionError, match="conjunction.*mininum"):
        build(conjunction="mininum")
    with pytest.raises(DefinitionError,
                       match=r"^operators\.and: unknown field `and`, expected one of `conjunction`"):
        FuzzySystem.from_dict({**d, "operators": {"and": "minimum"}})
    with pytest.raises(InputError, match="expected a dict"):
        FuzzySystem.from_dict([1, 2])
    with pytest.raises(InputError, match="inputs\\[0\\]: expected a Variable or a dict"):
        build(inputs=[42])
    with pytest.raises(InputError, match="one string"):
        build(rules="if x is near then y is left")
    with pytest.raises(ValueError):  # json.JSONDecodeError
        FuzzySystem.from_json("{not json")


def test_variable_argument_errors():
    with pytest.raises(InputError, match="`defuzzifier` does not apply to an input"):
        build(inputs=[Variable("x", (0, 1), terms={"a": Ramp(0, 1)}, defuzzifier="centroid")])
    with pytest.raises(InputError, match="`out_of_range` does not apply to an output"):
        build(outputs=[y_output(out_of_range="clamp")])
    with pytest.raises(InputError, match="no_rule_fired must be"):
        build(outputs=[y_output(no_rule_fired="sometimes")])
    with pytest.raises(InputError, match=r"universe must be \(min, max\)"):
        build(inputs=[Variable("x", 5, terms={"a": Ramp(0, 1)})])


def test_input_errors():
    s = thesis.two_sensor_example()
    with pytest.raises(InputError) as info:
        s.evaluate(left=math.nan, right=1.0)
    assert info.value.kind == "input_not_finite" and info.value.variable == "left"
    assert "`left`" in str(info.value)

    with pytest.raises(InputError) as info:
        s.evaluate_values([1.0])
    e = info.value
    assert (e.kind, e.what, e.expected, e.found) == ("wrong_length", "inputs", 2, 1)

    with pytest.raises(InputError) as info:
        s.evaluate(left=1.0, right=2.0, middle=3.0)
    assert info.value.kind == "unknown_name" and info.value.name == "middle"
    assert "`middle`" in str(info.value)

    with pytest.raises(InputError, match="missing value for input\\(s\\) right"):
        s.evaluate(left=1.0)
    with pytest.raises(InputError, match="input `right`: expected a number, got str"):
        s.evaluate(left=1.0, right="far")
    with pytest.raises(InputError, match="got a string"):
        s.evaluate_values("ab")
    with pytest.raises(InputError, match="input `left`: expected a number, got list"):
        s.evaluate([1.0], [2.0])  # positional: one number per input
    with pytest.raises(InputError, match="one mapping or one sequence, or as 2 positional"):
        s.evaluate([1.0], right=2.0)
    with pytest.raises(InputError) as info:
        s.aggregated_set("speed", [0.0])
    assert info.value.kind == "unknown_name" and "`speed`" in str(info.value)
    with pytest.raises(InputError, match="rule_format"):
        s.to_dict(rule_format="infix")


def test_out_of_range_and_batch_rows():
    s = build(inputs=[Variable("x", (0, 10), terms={"near": Triangle(0, 0, 5)},
                               out_of_range="reject")])
    with pytest.raises(InputError) as info:
        s.evaluate(x=12.0)
    e = info.value
    assert (e.kind, e.variable, e.value, e.min, e.max) == ("input_out_of_range", "x", 12.0, 0, 10)
    assert "`x` = 12" in str(e) and "[0, 10]" in str(e)

    with pytest.raises(InputError) as info:
        s.evaluate_array(np.array([[1.0], [2.0], [11.0]]))
    assert info.value.row == 2 and str(info.value).startswith("row 2: ")


def test_no_rule_fired():
    s = build(outputs=[y_output(no_rule_fired="error")])
    with pytest.raises(NoRuleFiredError) as info:
        s.evaluate(x=8.0)
    e = info.value
    assert e.kind == "no_rule_fired" and e.output == "y" and "`y`" in str(e)
    with pytest.raises(NoRuleFiredError) as info:
        s.evaluate_array(np.array([[1.0], [8.0]]))
    assert info.value.row == 1
    assert isinstance(info.value, braitenberg.BraitenbergError)


def test_errors_are_exceptions_not_panics():
    # Anything the bindings are given ends as an Exception subclass, never a PanicException
    # (a BaseException).
    s = thesis.obstacle_avoidance()
    bad_args = [None, 3, "x", [None] * 6, {"left": None}, np.zeros(6, dtype=np.int64),
                np.full(6, np.inf), np.zeros((1, 6, 1))]
    for arg in bad_args:
        for method in (s.evaluate, s.evaluate_values, s.evaluate_array):
            try:
                method(arg)
            except Exception:
                pass


def test_names_that_rule_text_cannot_express_are_refused():
    from braitenberg.fuzzy import DefinitionError, FuzzySystem, Triangle, Variable

    with pytest.raises(DefinitionError) as info:
        FuzzySystem.build(
            name="bad",
            inputs=[Variable("front left", (0, 1), terms={"t": Triangle(0, 0.5, 1)})],
            outputs=[Variable("out", (0, 1), terms={"u": Triangle(0, 0.5, 1)})],
            rules=[],
        )
    assert info.value.kind == "invalid_name"
    assert "front left" in str(info.value)


@pytest.mark.skipif(not os.path.exists("/dev/zero"), reason="needs /dev/zero")
def test_device_files_and_fifos_are_refused_before_reading(tmp_path):
    """A device reports size 0 and never ends; a FIFO blocks the open until a writer comes.
    Both are refused by name, at once."""
    import time

    from braitenberg import sim
    from braitenberg.fuzzy import FuzzySystem

    (tmp_path / "zero.fis").symlink_to("/dev/zero")
    (tmp_path / "zero.toml").symlink_to("/dev/zero")
    os.mkfifo(tmp_path / "pipe.fll")
    started = time.perf_counter()
    for load, name in ((FuzzySystem.load, "zero.fis"), (FuzzySystem.load, "pipe.fll"),
                       (sim.Scenario.load, "zero.toml")):
        with pytest.raises(OSError, match="not a regular file"):
            load(str(tmp_path / name))
    assert time.perf_counter() - started < 5


def test_a_utf8_bom_is_accepted_in_scenario_files(tmp_path):
    from braitenberg import sim

    text = (Path(__file__).resolve().parents[2] / "scenarios" / "avoid_gain.toml").read_text()
    for ext, body in (("toml", text), ("yaml", sim.Scenario.from_str(text, "toml").to_string(
            "yaml")), ("json", sim.Scenario.from_str(text, "toml").to_string("json"))):
        p = tmp_path / f"bom.{ext}"
        p.write_bytes(b"\xef\xbb\xbf" + body.encode())
        assert sim.Scenario.load(str(p)).name == "avoid_gain", ext


def test_move_obstacle_round_trip_is_exact():
    """move_obstacle sets the position (it used to apply a delta, losing bits on a round
    trip far away and back)."""
    from braitenberg import sim

    s = sim.Simulation(sim.Scenario.load(
        str(Path(__file__).resolve().parents[2] / "scenarios" / "avoid_gain.toml")))
    start = s.world_geometry()["obstacles"][0]
    for x, y in ((1e9, -1e9), (0.1, 0.2), (12345.678, 1e-7), (0.1, 0.2)):
        s.move_obstacle(0, x, y)
    moved = s.world_geometry()["obstacles"][0]
    assert moved == {**start, "center": [0.1, 0.2]}


def test_outputs_that_overflow_are_refused_not_passed_on():
    """Found by test_properties.py: a Sugeno plane under out_of_range = allow gave inf for a
    huge input; the engine now refuses it, naming the output."""
    from braitenberg import InputError

    path = Path(__file__).resolve().parents[2] / "crates/fuzzy/data/conformance"
    s = FuzzySystem.load(path / "fuzzylite_export_sugeno.fcl")
    assert math.isfinite(s.evaluate_values((1.0, 0.0))[0])
    with pytest.raises(InputError, match=r"output `.*` came out NaN or infinite") as e:
        s.evaluate_values((8.98846567431158e307, 0.0))
    assert e.value.kind == "output_not_finite"


def test_robot_refuses_splits_that_overflow_and_absurd_angles():
    """Found by test_properties.py: a coefficient of 3.7e-306 made a torque of inf; angles of
    1e308 rad made sigma_derivative NaN."""
    from braitenberg import RobotValueError, robot

    with pytest.raises(RobotValueError, match="effort_nm / sum"):
        robot.distribute_torque([0.0, 0.0, 0.0, 3.7e-306], 670.0)
    c = robot.Chassis.thesis()
    with pytest.raises(RobotValueError, match=r"beta_1_rad = 1e308 is out of range; its magnitude must be at most 1e6"):
        c.sigma_derivative(1e308, -8e307)
