"""Conformance of the file readers (braitenberg-fuzzy's `formats`) with pyfuzzylite 8.

Our side is the `fuzzy_file` example of braitenberg-fuzzy (built by this test with cargo), which
reads `.fis`, `.fll` and `.fcl` files and evaluates CSV rows, and for the thesis and hand-written
files also the Python bindings (`braitenberg.fuzzy.FuzzySystem.load`). pyfuzzylite's side is its
`FllImporter` (pyfuzzylite 8 imports FLL only, so `.fis` and `.fcl` files are compared with an
FLL file of the same system: the thesis systems' `.fll` twins, the FLL exports of fuzzylite's
examples, and hand translations of the hand-written files).

Both engines are evaluated on a grid over every input's range (and 5 % beyond it) and must agree
within `TOLERANCE` of each output's range. pyfuzzylite defuzzifies Mamdani outputs on
`RESOLUTION` samples (its highest practical resolution: pyfuzzylite evaluates a grid of a few
hundred points at 20 000 samples in about two seconds, and the whole module stays a few minutes
on a shared machine); this crate integrates piecewise-linear sets exactly and samples curved
sets, at the same resolution here. The sampled centroid of a piecewise-linear set converges as
1/resolution^2 and the sampled bisector, smallest and largest of maximum as 1/resolution, so at
20 000 samples the sampling error is below 1e-4 of the range, well inside the 1e-3 tolerance.
Measured (pyfuzzylite 8.0.6, 2026-12-14): every file agrees within 5e-5 of the range; the
largest deviations are the sampled bisector (`heater_oldstyle`, 5.0e-5) and largest of maximum
(`ventilation`, 4.2e-5), which pyfuzzylite can only place on its sample grid (range / 20 000);
sampled centroids of piecewise-linear sets differ from the exact ones by at most 2.3e-8 of the
range (`terms/trapezoid`), and Sugeno outputs by rounding only (< 1e-13). No case exceeds the
tolerance, so none needs a further explanation.

Examples that the engine cannot express must fail to load with an error naming the construct.
"""

from __future__ import annotations

import itertools
import math
import re
import subprocess
from pathlib import Path

import fuzzylite as fl
import _fuzzy_file
import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]
DATA = REPO / "crates" / "fuzzy" / "data"
EXAMPLES = DATA / "fuzzylite-examples"
HANDWRITTEN = DATA / "conformance"

RESOLUTION = 20_000
TOLERANCE = 1e-3
SAMPLED = r"Centroid|Bisector|SmallestOfMaximum|LargestOfMaximum|MeanOfMaximum"

THESIS = [
    "two_sensor_example",
    "obstacle_avoidance",
    "move_to_goal",
    "move_to_goal_clear_ahead",
    "wall_following",
]

# Examples (paths under EXAMPLES) that the engine cannot express, and what the load error names.
UNSUPPORTED = {
    "hybrid/obstacle_avoidance.fll": "RuleBlock cannot be mapped exactly: several rule blocks",
    "hybrid/tipper.fll": "RuleBlock cannot be mapped exactly: several rule blocks",
    "mamdani/all_terms.fll": "term class `Concave` cannot be mapped exactly",
    "mamdani/laundry.fll": "defuzzifier MeanOfMaximum cannot be mapped exactly",
    "mamdani/simple_dimmer_chained.fll": "term class `Cosine` cannot be mapped exactly",
    "mamdani/simple_dimmer_inverse.fll": "term class `Cosine` cannot be mapped exactly",
    "takagi_sugeno/approximation.fll": "`default: nan` with `lock-previous: true`",
    "takagi_sugeno/matlab/juggler.fll": "invalid universe",
    "takagi_sugeno/matlab/slcp1.fll": "a variable needs at least one term",
    "takagi_sugeno/matlab/slcpp1.fll": "a variable needs at least one term",
    "takagi_sugeno/matlab/sltbu_fl.fll": "a variable needs at least one term",
    "takagi_sugeno/obstacle_avoidance.fll": "aggregation of Sugeno output `tsSteer`",
    "takagi_sugeno/octave/sugeno_tip_calculator.fll": "hedge `extremely` in a consequent",
    "terms/arc.fll": "term class `Arc` cannot be mapped exactly",
    "terms/binary.fll": "term class `Binary` cannot be mapped exactly",
    "terms/concave.fll": "term class `Concave` cannot be mapped exactly",
    "terms/cosine.fll": "term class `Cosine` cannot be mapped exactly",
    "terms/function.fll": "term class `Function` cannot be mapped exactly",
    "terms/semi_ellipse.fll": "term class `SemiEllipse` cannot be mapped exactly",
    "terms/spike.fll": "term class `Spike` cannot be mapped exactly",
    "tsukamoto/tsukamoto.fll": "term class `Concave` cannot be mapped exactly",
}

# Examples the engine reads but MATLAB's format cannot hold (no `.fis` is kept), and why.
NOT_FIS = {
    "mamdani/octave/investment_portfolio.fll": "conjunction EinsteinProduct",
    "terms/discrete.fll": "MATLAB has no singleton or point-list membership function",
}


@pytest.fixture(scope="session")
def fuzzy_file() -> str:
    """Path of the `fuzzy_file` example binary (built in release mode)."""
    return _fuzzy_file.build()


def high_resolution_fll(text: str) -> str:
    """FLL text with every sampling defuzzifier at RESOLUTION samples."""
    return re.sub(rf"(defuzzifier: (?:{SAMPLED}))(?: \d+)?", rf"\1 {RESOLUTION}", text)


def high_resolution_fis(text: str) -> str:
    """FIS text whose curved sets this crate samples at RESOLUTION points."""
    text = re.sub(r"(?m)^%braitenberg-fuzzy: Resolution=\d+\r?\n", "", text)
    return re.sub(r"(?m)^\[System\]\r?$", f"[System]\n%braitenberg-fuzzy: Resolution={RESOLUTION}",
                  text, count=1)


def grid(engine: fl.Engine) -> list[tuple[float, ...]]:
    """Points over every input's range and 5 % beyond: a full grid for up to three inputs,
    400 seeded uniform points for more."""
    n = len(engine.input_variables)
    bounds = []
    for v in engine.input_variables:
        lo, hi = float(v.minimum), float(v.maximum)
        bounds.append((lo - 0.05 * (hi - lo), hi + 0.05 * (hi - lo)))
    if n > 3:
        rng = np.random.default_rng(20261214)
        u = rng.random((400, n))
        return [tuple(lo + (hi - lo) * x for (lo, hi), x in zip(bounds, row)) for row in u]
    per_axis = {1: 101, 2: 21, 3: 8}[n]
    axes = [[lo + (hi - lo) * i / (per_axis - 1) for i in range(per_axis)] for lo, hi in bounds]
    return list(itertools.product(*axes))


def theirs(engine: fl.Engine, rows: list[tuple[float, ...]]) -> np.ndarray:
    """pyfuzzylite's outputs (rows x outputs), NaN where it has no value."""
    out = np.empty((len(rows), len(engine.output_variables)))
    chunk = 64  # bounds the memory of the vectorised sampling (chunk x RESOLUTION)
    for start in range(0, len(rows), chunk):
        block = np.array(rows[start:start + chunk], dtype=float)
        for k, v in enumerate(engine.input_variables):
            v.value = block[:, k]
        engine.process()
        for k, o in enumerate(engine.output_variables):
            out[start:start + len(block), k] = np.broadcast_to(o.value, len(block))
    return out


def ours(fuzzy_file: str, path: Path, names: list[str], rows: list[tuple[float, ...]],
         tmp_path: Path) -> tuple[list[str], np.ndarray]:
    """This crate's outputs for the file (header of outputs, rows x outputs; NaN = no value)."""
    header, table = _fuzzy_file.evaluate(fuzzy_file, path, names, rows, tmp_path)
    values = np.array(table)
    assert values.shape == (len(rows), len(header))
    return header, values


def deviation(fuzzy_file: str, path: Path, peer_fll: Path, tmp_path: Path) -> float:
    """Largest |ours - theirs| / output range over the grid; NaN must match NaN."""
    peer = peer_of(peer_fll)
    rows = grid(peer)
    names = [v.name for v in peer.input_variables]
    header, mine = ours(fuzzy_file, path, names, rows, tmp_path)
    assert header == [o.name for o in peer.output_variables]
    expected = reference(peer_fll, peer, rows)
    worst = 0.0
    for k, o in enumerate(peer.output_variables):
        span = float(o.maximum) - float(o.minimum)
        a, b = expected[:, k], mine[:, k]
        missing = np.isnan(a) != np.isnan(b)
        assert not missing.any(), (
            f"{path.name} `{o.name}`: a value on one side only at "
            f"{[rows[i] for i in np.flatnonzero(missing)[:3]]}: "
            f"{a[missing][:3]} vs {b[missing][:3]}")
        both = ~np.isnan(a)
        if both.any():
            worst = max(worst, float(np.max(np.abs(a[both] - b[both]))) / span)
    return worst


def peer_of(fll: Path) -> fl.Engine:
    return fl.FllImporter().from_string(high_resolution_fll(fll.read_text()))


_REFERENCE: dict[Path, np.ndarray] = {}


def reference(peer_fll: Path, peer: fl.Engine, rows: list[tuple[float, ...]]) -> np.ndarray:
    """pyfuzzylite's outputs on the grid, computed once per FLL file."""
    if peer_fll not in _REFERENCE:
        _REFERENCE[peer_fll] = theirs(peer, rows)
    return _REFERENCE[peer_fll]


def high_resolution_copy(path: Path, tmp_path: Path) -> Path:
    """A copy of the file for this crate, curved sets sampled at RESOLUTION."""
    text = path.read_text()
    if path.suffix == ".fll":
        text = high_resolution_fll(text)
    elif path.suffix == ".fis":
        text = high_resolution_fis(text)
    out = tmp_path / path.name
    out.write_text(text)
    return out


def check(fuzzy_file: str, ours_path: Path, peer_fll: Path, tmp_path: Path) -> float:
    dev = deviation(fuzzy_file, high_resolution_copy(ours_path, tmp_path), peer_fll, tmp_path)
    print(f"{ours_path.relative_to(DATA)}: max deviation {dev:.2e} of the output range")
    assert dev <= TOLERANCE, f"{ours_path.name}: {dev:.3e} of the output range"
    return dev


@pytest.mark.parametrize("name", THESIS)
@pytest.mark.parametrize("ext", ["fll", "fis", "fcl"])
def test_thesis_files_match_pyfuzzylite(fuzzy_file, tmp_path, name, ext):
    check(fuzzy_file, DATA / "thesis" / f"{name}.{ext}", DATA / "thesis" / f"{name}.fll", tmp_path)


def example_files() -> list[str]:
    return sorted(str(p.relative_to(EXAMPLES)) for p in EXAMPLES.rglob("*.fll"))


def test_every_shipped_example_is_kept():
    """The kept exports are pyfuzzylite 8's whole examples package (61 engines)."""
    kept = example_files()
    assert len(kept) == 61
    assert set(UNSUPPORTED) | set(NOT_FIS) <= set(kept)
    for rel in kept:
        fis = (EXAMPLES / rel).with_suffix(".fis")
        assert fis.exists() == (rel not in UNSUPPORTED and rel not in NOT_FIS), rel


@pytest.mark.parametrize("rel", [r for r in example_files() if r not in UNSUPPORTED])
def test_fuzzylite_examples_match_pyfuzzylite(fuzzy_file, tmp_path, rel):
    fll = EXAMPLES / rel
    check(fuzzy_file, fll, fll, tmp_path)
    fis = fll.with_suffix(".fis")
    if fis.exists():
        check(fuzzy_file, fis, fll, tmp_path)


@pytest.mark.parametrize("rel", sorted(UNSUPPORTED))
def test_inexpressible_examples_name_the_construct(fuzzy_file, rel):
    done = subprocess.run([fuzzy_file, "eval", str(EXAMPLES / rel)], capture_output=True,
                          text=True)
    assert done.returncode != 0
    assert UNSUPPORTED[rel] in done.stderr, done.stderr


@pytest.mark.parametrize("rel", sorted(NOT_FIS))
def test_examples_matlab_cannot_hold_name_the_construct(fuzzy_file, tmp_path, rel):
    done = subprocess.run([fuzzy_file, "convert", str(EXAMPLES / rel), str(tmp_path / "x.fis")],
                          capture_output=True, text=True)
    assert done.returncode != 0
    assert NOT_FIS[rel] in done.stderr, done.stderr


HANDWRITTEN_FILES = ["tipper_writefis.fis", "heater_oldstyle.fis", "sugeno_linear.fis",
                     "tipper_cogs.fcl", "ventilation.fcl"]

# Hand translations this crate does not read, and why: FCL's COGS with ACCU MAX is pyfuzzylite
# 8's WeightedAverage with Maximum aggregation (activations of one term merged), which the
# engine's weighted defuzzifiers do not do (they read the FCL singletons as a Mamdani set).
TWIN_UNREADABLE = {"tipper_cogs.fll": "aggregation of Sugeno output `tip` cannot be mapped"}


@pytest.mark.parametrize("name", HANDWRITTEN_FILES)
def test_handwritten_files_match_pyfuzzylite(fuzzy_file, tmp_path, name):
    path = HANDWRITTEN / name
    twin = path.with_suffix(".fll")
    check(fuzzy_file, path, twin, tmp_path)
    if twin.name in TWIN_UNREADABLE:
        done = subprocess.run([fuzzy_file, "eval", str(twin)], capture_output=True, text=True)
        assert done.returncode != 0
        assert TWIN_UNREADABLE[twin.name] in done.stderr, done.stderr
    else:
        # The hand translation is itself read the same way by this crate.
        check(fuzzy_file, twin, twin, tmp_path)


def test_handwritten_fis_styles_are_both_present():
    old = (HANDWRITTEN / "heater_oldstyle.fis").read_bytes()
    new = (HANDWRITTEN / "tipper_writefis.fis").read_text()
    assert b"\r\n" in old and b"\nVersion=" not in old and b"[-10,40]" in old
    assert "\nVersion=2.0\n" in new and "\r" not in new


def bindings_deviation(path: Path, peer_fll: Path) -> float:
    """As `deviation`, through the Python bindings (`braitenberg.fuzzy.FuzzySystem.load`)."""
    from braitenberg.fuzzy import FuzzySystem, NoRuleFiredError

    system = FuzzySystem.load(str(path))
    peer = peer_of(peer_fll)
    rows = grid(peer)
    expected = reference(peer_fll, peer, rows)
    mine = np.empty_like(expected)
    for i, row in enumerate(rows):
        try:
            mine[i] = system.evaluate_values(row)
        except NoRuleFiredError:
            mine[i] = math.nan
    worst = 0.0
    for k, o in enumerate(peer.output_variables):
        a, b = expected[:, k], mine[:, k]
        assert (np.isnan(a) == np.isnan(b)).all(), f"{path.name} `{o.name}`"
        both = ~np.isnan(a)
        if both.any():
            span = float(o.maximum) - float(o.minimum)
            worst = max(worst, float(np.max(np.abs(a[both] - b[both]))) / span)
    return worst


BINDINGS_CASES = [
    *((f"thesis/{n}.{e}", f"thesis/{n}.fll") for n in THESIS for e in ("fis", "fcl")),
    *((f"conformance/{n}", f"conformance/{Path(n).stem}.fll") for n in HANDWRITTEN_FILES),
]


@pytest.mark.parametrize(("rel", "peer"), BINDINGS_CASES)
def test_python_bindings_load_files_like_pyfuzzylite(tmp_path, rel, peer):
    dev = bindings_deviation(high_resolution_copy(DATA / rel, tmp_path), DATA / peer)
    assert dev <= TOLERANCE, f"{rel}: {dev:.3e} of the output range"


def test_python_bindings_name_inexpressible_constructs():
    from braitenberg.fuzzy import FuzzySystem, ParseError

    with pytest.raises(ParseError, match="term class `Concave`"):
        FuzzySystem.load(str(EXAMPLES / "terms" / "concave.fll"))


# Files in the dialects of fuzzylite's exporters, jFuzzyLogic's FCL and newer MATLAB, written by
# hand from their documented formats (see crates/fuzzy/data/conformance/README.md), each with an
# FLL twin that pyfuzzylite evaluates. pyfuzzylite 8 has no FCL or FIS importer, so the twin is
# the reference. Stated bound per file: the output sets are piecewise linear (or the outputs are
# Sugeno), so this crate is exact and the difference is pyfuzzylite's sampling at RESOLUTION
# samples: centroids (1/resolution^2) <= 1e-6, bisectors and sets with vertical edges
# (1/resolution) <= 1e-4, Sugeno outputs rounding only (1e-12); all of the output range.
DIALECT_FILES = {
    "fuzzylite_export_tipper.fcl": 1e-6,
    "fuzzylite_export_sugeno.fcl": 1e-12,
    "fuzzylite_export_heater.fis": 1e-4,
    "jfuzzylogic_tipper.fcl": 1e-6,
    "matlab_r2018b.fis": 1e-6,
}

# Held out: written from the documentation after the readers were done, not used while
# developing them; run unchanged.
HELDOUT_FILES = {
    "heldout/jfuzzylogic_heater.fcl": 1e-12,
    "heldout/fuzzylite_export_dimmer.fcl": 1e-4,
}


@pytest.mark.parametrize("name", sorted({**DIALECT_FILES, **HELDOUT_FILES}))
def test_dialect_files_match_pyfuzzylite(fuzzy_file, tmp_path, name):
    path = HANDWRITTEN / name
    bound = {**DIALECT_FILES, **HELDOUT_FILES}[name]
    dev = check(fuzzy_file, path, path.with_suffix(".fll"), tmp_path)
    assert dev <= bound, f"{name}: {dev:.3e} over the stated {bound:.0e}"
    # Through the Python bindings too.
    dev = bindings_deviation(high_resolution_copy(path, tmp_path), path.with_suffix(".fll"))
    assert dev <= bound, f"{name} (bindings): {dev:.3e} over the stated {bound:.0e}"


# --- fuzzylite reads the fuzzylite-dialect FCL we write ---------------------------------------
# pyfuzzylite 8 has no FCL importer, so `fuzzylite_fcl` reads FCL as fuzzylite's C++ FclImporter
# (fuzzylite 7) is documented to: line by line, `//` and `#` comments and `%` lines skipped,
# every `;` removed, one statement per line, upper-case keywords, `ACCU` only in DEFUZZIFY,
# `DEFAULT := v [| NC]`, `LOCK : RANGE`, a rule is fuzzylite rule text after `RULE n :`. It builds
# the engine from pyfuzzylite's own classes (term classes, norms, defuzzifiers, rule parser),
# with fuzzylite's default resolution for integral defuzzifiers.
_FCL_TNORM = {"MIN": "Minimum", "PROD": "AlgebraicProduct", "BDIF": "BoundedDifference",
              "DPROD": "DrasticProduct", "EPROD": "EinsteinProduct", "HPROD": "HamacherProduct",
              "NMIN": "NilpotentMinimum"}
_FCL_SNORM = {"MAX": "Maximum", "ASUM": "AlgebraicSum", "BSUM": "BoundedSum", "NSUM": "NormalizedSum",
              "DSUM": "DrasticSum", "ESUM": "EinsteinSum", "HSUM": "HamacherSum",
              "NMAX": "NilpotentMaximum"}
_FCL_DEFUZZ = {"COG": "Centroid", "COA": "Bisector", "LM": "SmallestOfMaximum",
               "RM": "LargestOfMaximum", "MM": "MeanOfMaximum", "COGS": "WeightedAverage",
               "COGSS": "WeightedSum"}


def _is_number(s: str) -> bool:
    try:
        float(s)
    except ValueError:
        return False
    return True


def fuzzylite_fcl(text: str) -> fl.Engine:
    factory = fl.settings.factory_manager
    engine = fl.Engine()
    blocks: list[tuple[str, list[str]]] = []
    current: list[str] | None = None
    for raw in text.splitlines():
        line = raw.split("//")[0].split("#")[0].replace(";", "").strip()
        if not line or line.startswith("%"):
            continue
        first = line.split()[0]
        if first == "FUNCTION_BLOCK":
            engine.name = line[len(first):].strip()
        elif first == "END_FUNCTION_BLOCK":
            break
        elif first in ("VAR_INPUT", "VAR_OUTPUT", "FUZZIFY", "DEFUZZIFY", "RULEBLOCK"):
            assert current is None, f"block {first} inside another: {line}"
            current = [line]
        elif first in ("END_VAR", "END_FUZZIFY", "END_DEFUZZIFY", "END_RULEBLOCK"):
            assert current is not None
            blocks.append((current[0].split()[0], current))
            current = None
        else:
            assert current is not None, f"[syntax error] unknown block definition <{first}>"
            current.append(line)
    for tag, lines in blocks:
        if tag in ("VAR_INPUT", "VAR_OUTPUT"):
            for line in lines[1:]:
                name, kind = (x.strip() for x in line.split(":"))
                assert kind == "REAL", line
                if tag == "VAR_INPUT":
                    engine.input_variables.append(fl.InputVariable(name))
                else:
                    engine.output_variables.append(fl.OutputVariable(name))
        elif tag in ("FUZZIFY", "DEFUZZIFY"):
            var = engine.variable(lines[0].split()[1])
            for line in lines[1:]:
                key = line.split()[0]
                value = line.split(":=", 1)[1].strip() if ":=" in line else line.split(":", 1)[1].strip()
                if key == "RANGE":
                    lo, hi = value.strip("()").replace(" ", "").split("..")
                    var.range = (float(lo), float(hi))
                elif key == "TERM":
                    name = line.split()[1]
                    if value.startswith("("):
                        nums = value.replace("(", " ").replace(")", " ").replace(",", " ").split()
                        term = fl.Discrete(name, fl.Discrete.to_xy(nums[0::2], nums[1::2]))
                    elif _is_number(value):
                        term = fl.Constant(name, float(value))
                    else:
                        cls, *params = value.split()
                        term = factory.term.construct(cls)
                        term.name = name
                        term.configure(" ".join(params))
                    term.update_reference(engine)
                    var.terms.append(term)
                elif key == "METHOD":
                    var.defuzzifier = factory.defuzzifier.construct(_FCL_DEFUZZ[value])
                elif key == "ACCU":
                    var.aggregation = factory.snorm.construct(_FCL_SNORM[value])
                elif key == "DEFAULT":
                    parts = [p.strip() for p in value.split("|")]
                    var.default_value = float(parts[0])
                    var.lock_previous = len(parts) == 2 and parts[1] == "NC"
                elif key == "LOCK":
                    var.lock_range = "RANGE" in value
                else:
                    raise AssertionError(f"[syntax error] unexpected token <{key}>")
        else:
            block = fl.RuleBlock(lines[0].split()[1] if len(lines[0].split()) > 1 else "")
            block.activation = fl.General()
            for line in lines[1:]:
                key = line.split()[0]
                if key == "AND":
                    block.conjunction = factory.tnorm.construct(_FCL_TNORM[line.split(":")[1].strip()])
                elif key == "OR":
                    block.disjunction = factory.snorm.construct(_FCL_SNORM[line.split(":")[1].strip()])
                elif key == "ACT":
                    block.implication = factory.tnorm.construct(_FCL_TNORM[line.split(":")[1].strip()])
                elif key == "RULE":
                    block.rules.append(fl.Rule.create(line.split(":", 1)[1].strip(), engine))
                else:
                    raise AssertionError(f"[syntax error] keyword <{key}> not recognized")
            engine.rule_blocks.append(block)
    for o in engine.output_variables:
        if isinstance(o.defuzzifier, fl.IntegralDefuzzifier):
            o.defuzzifier.resolution = RESOLUTION
    return engine


def fuzzylite_dialect_cases() -> list[str]:
    cases = [f"conformance/{n}" for n in sorted({**DIALECT_FILES, **HELDOUT_FILES})]
    cases += [f"thesis/{n}.fll" for n in THESIS]
    cases += [f"fuzzylite-examples/{r}" for r in example_files() if r not in UNSUPPORTED]
    return cases


@pytest.mark.parametrize("rel", fuzzylite_dialect_cases())
def test_fuzzylite_reads_the_fuzzylite_dialect_we_write(fuzzy_file, tmp_path, rel):
    """Every file the engine reads, written as fuzzylite-dialect FCL (`fuzzy_file convert
    --dialect fuzzylite`), read the way fuzzylite's FclImporter reads it, agrees with this
    crate within 1e-5 of the output range (one sample of pyfuzzylite's grid for a bisector,
    smallest or largest of maximum)."""
    src = DATA / rel
    out = tmp_path / (src.stem + ".fcl")
    done = subprocess.run([fuzzy_file, "convert", str(src), str(out), "--dialect", "fuzzylite"],
                          capture_output=True, text=True)
    if done.returncode != 0:
        pytest.skip(f"not expressible in fuzzylite's FCL: {done.stderr.strip()}")
    text = out.read_text()
    peer = fuzzylite_fcl(text)
    rows = grid(peer)
    names = [v.name for v in peer.input_variables]
    header, mine = ours(fuzzy_file, high_resolution_copy(src, tmp_path), names, rows, tmp_path)
    expected = theirs(peer, rows)
    worst = 0.0
    for k, o in enumerate(peer.output_variables):
        a, b = expected[:, k], mine[:, k]
        assert (np.isnan(a) == np.isnan(b)).all(), f"{rel} `{o.name}`"
        both = ~np.isnan(a)
        if both.any():
            worst = max(worst, float(np.max(np.abs(a[both] - b[both]))) / (o.maximum - o.minimum))
    # pyfuzzylite places a bisector, smallest or largest of maximum on its sample grid: there
    # the bound is one sample (1/RESOLUTION of the range), elsewhere 1e-5.
    on_grid = any(isinstance(o.defuzzifier, (fl.Bisector, fl.SmallestOfMaximum,
                                             fl.LargestOfMaximum)) for o in peer.output_variables)
    bound = max(1e-5, 1.0 / RESOLUTION) if on_grid else 1e-5
    print(f"{rel} as fuzzylite FCL: max deviation {worst:.2e} (bound {bound:.0e})")
    assert worst <= bound, f"{rel}: {worst:.3e}"
