"""Cross-check against independent engines: pyfuzzylite and scikit-fuzzy.

Peers are built from the description our own API produces (``json.loads(system.to_json())``),
so the whole path (Python description -> Rust -> description -> peer) is covered. Outputs must
agree within 1e-3 of the output range, the peers running at high resolution (pyfuzzylite
centroid over 100 000 samples, scikit-fuzzy universes of 10 001 points) while ours is exact.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from _peers import SkfuzzySystem, fuzzylite_engine, fuzzylite_evaluate
from braitenberg.fuzzy import FuzzySystem, Trapezoid, Triangle, Variable, thesis

THESIS = [
    thesis.two_sensor_example,
    thesis.obstacle_avoidance,
    thesis.move_to_goal,
    thesis.move_to_goal_clear_ahead,
    thesis.wall_following,
]
NO_RULE = -999.0  # the random systems' no-rule-fired value, outside every universe


def description(system: FuzzySystem) -> dict:
    return json.loads(system.to_json())


def sample_inputs(system: FuzzySystem, n: int, rng: np.random.Generator) -> np.ndarray:
    """Uniform inside each universe, a tenth beyond each bound, plus the bounds themselves."""
    cols = []
    for lo, hi in system.inputs.values():
        w = hi - lo
        col = rng.uniform(lo - 0.1 * w, hi + 0.1 * w, n)
        col[:2] = (lo, hi)
        cols.append(col)
    return np.column_stack(cols)


def tolerances(system: FuzzySystem) -> np.ndarray:
    return np.array([1e-3 * (hi - lo) for lo, hi in system.outputs.values()])


def assert_agree(ours: np.ndarray, peer: np.ndarray, tol: np.ndarray, x: np.ndarray) -> None:
    fired = ~np.isnan(peer)
    bad = fired & (np.abs(ours - peer) > tol)
    rows = np.nonzero(bad.any(axis=1))[0]
    assert rows.size == 0, (
        f"{rows.size} rows disagree, e.g. inputs {x[rows[0]]}: ours {ours[rows[0]]}, "
        f"peer {peer[rows[0]]}"
    )


@pytest.mark.parametrize("make", THESIS, ids=lambda f: f.__name__)
def test_thesis_systems_match_pyfuzzylite(make):
    system = make()
    rng = np.random.default_rng(7)
    x = sample_inputs(system, 200, rng)
    ours = system.evaluate_array(x)
    desc = description(system)
    peer = fuzzylite_evaluate(fuzzylite_engine(desc), x)
    # Where no rule fires (e.g. both two-sensor sonars at 0 m), ours gives the default value.
    defaults = np.array([o["no_rule_fired"]["default"] for o in desc["outputs"]])
    unfired = np.isnan(peer)
    assert unfired.mean() < 0.05
    np.testing.assert_array_equal(ours[unfired], np.broadcast_to(defaults, ours.shape)[unfired])
    assert_agree(ours, peer, tolerances(system), x)


@pytest.mark.parametrize("make", THESIS, ids=lambda f: f.__name__)
def test_thesis_systems_match_skfuzzy(make):
    system = make()
    rng = np.random.default_rng(11)
    x = sample_inputs(system, 25, rng)
    ours = system.evaluate_array(x)
    peer_system = SkfuzzySystem(description(system))
    peer = np.array([peer_system.evaluate(row) for row in x])
    assert not np.isnan(peer).all()
    assert_agree(ours, peer, tolerances(system), x)


def random_shape(rng: np.random.Generator, lo: float, hi: float, open_ok: bool):
    w = hi - lo
    pts = np.sort(rng.uniform(lo - 0.2 * w, hi + 0.2 * w, 4))
    pts[1:] = np.maximum(pts[1:], pts[:-1] + 1e-3 * w)
    if rng.random() < 0.5:
        return Triangle(pts[0], pts[1], pts[2])
    a, b, c, d = pts
    if open_ok and rng.random() < 0.2:
        a = b = -math.inf
    elif open_ok and rng.random() < 0.2:
        c = d = math.inf
    return Trapezoid(a, b, c, d)


def random_system(rng: np.random.Generator, index: int) -> FuzzySystem:
    def variable(name: str, output: bool) -> Variable:
        lo = float(rng.uniform(-10, 5))
        hi = lo + float(rng.uniform(1, 20))
        n = int(rng.integers(2, 5))
        terms = {f"t{k}": random_shape(rng, lo, hi, open_ok=not output) for k in range(n)}
        if output:
            return Variable(name, (lo, hi), terms=terms, no_rule_fired=NO_RULE)
        return Variable(name, (lo, hi), terms=terms)

    inputs = [variable(f"x{i}", False) for i in range(int(rng.integers(1, 4)))]
    outputs = [variable(f"y{i}", True) for i in range(int(rng.integers(1, 3)))]

    def clause() -> str:
        v = inputs[int(rng.integers(len(inputs)))]
        term = list(v.terms)[int(rng.integers(len(v.terms)))]
        neg = "not " if rng.random() < 0.2 else ""
        return f"{v.name} is {neg}{term}"

    def consequent(v: Variable) -> str:
        return f"{v.name} is {list(v.terms)[int(rng.integers(len(v.terms)))]}"

    rules = []
    for _ in range(int(rng.integers(3, 9))):
        form = rng.integers(4)
        if form == 0:
            ante = clause()
        elif form == 1:
            ante = " and ".join(clause() for _ in range(int(rng.integers(2, 4))))
        elif form == 2:
            ante = " or ".join(clause() for _ in range(int(rng.integers(2, 4))))
        else:
            ante = f"({clause()} or {clause()}) and {clause()}"
        heads = [o for o in outputs if rng.random() < 0.6] or [outputs[0]]
        rules.append(f"if {ante} then " + " and ".join(consequent(o) for o in heads))
    return FuzzySystem.build(name=f"random{index}", inputs=inputs, outputs=outputs, rules=rules)


def test_random_mamdani_systems_match_pyfuzzylite():
    rng = np.random.default_rng(2024)
    checked = 0
    for index in range(25):
        system = random_system(rng, index)
        x = sample_inputs(system, 100, rng)
        ours = system.evaluate_array(x)
        # 20 000 centroid samples put the peer's discretisation error (about 5e-5 of the
        # output range) 20 times under the tolerance, at a fifth of the default's cost.
        peer = fuzzylite_evaluate(fuzzylite_engine(description(system), 20_000), x)
        # No rule fired exactly where the peer says so.
        np.testing.assert_array_equal(np.isnan(peer), ours == NO_RULE)
        assert_agree(ours, peer, tolerances(system), x)
        checked += int((~np.isnan(peer)).sum())
    assert checked > 1500


def test_random_mamdani_systems_match_skfuzzy():
    rng = np.random.default_rng(99)
    for index in range(8):
        system = random_system(rng, index)
        x = sample_inputs(system, 12, rng)
        ours = system.evaluate_array(x)
        peer_system = SkfuzzySystem(description(system))
        peer = np.array([peer_system.evaluate(row) for row in x])
        assert_agree(ours, peer, tolerances(system), x)
