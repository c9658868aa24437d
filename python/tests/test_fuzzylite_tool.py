"""Conformance with the real fuzzylite: Debian's `fuzzylite` 6.0 command-line tool (C++).

`make fuzzylite-tool` installs it (`python-test` depends on it); without it every test here
skips. The helpers (exports, FLD evaluation at a high resolution) are those of
`crates/fuzzy/data/conformance/fuzzylite6/regenerate.py`, which made the committed exports.

- `test_committed_exports_are_the_tools`: the committed `.fld` tables are what the tool computes
  now for the committed exports (the Rust test `fuzzylite6_exports_agree_with_fuzzylites_evaluation`
  compares this crate with them).
- `test_fuzzylite_reads_what_we_write`: every file this crate reads (conformance corpus, thesis
  systems, fuzzylite's examples), written as `.fll` and as fuzzylite-dialect `.fcl`, loads in
  the tool and agrees with this crate within 1e-5 of each output's range at 100 000 samples
  (a bisector, smallest or largest of maximum within one sample more); the two Sugeno
  examples where fuzzylite 6 skips rules of activation at most 1e-6 are stated apart and
  checked against pyfuzzylite with that threshold.
"""

from __future__ import annotations

import importlib.util
import math
import re
import subprocess
import sys
from pathlib import Path

import _fuzzy_file
import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]
DATA = REPO / "crates" / "fuzzy" / "data"
HERE6 = DATA / "conformance" / "fuzzylite6"

_spec = importlib.util.spec_from_file_location("fuzzylite6_regenerate", HERE6 / "regenerate.py")
rg = importlib.util.module_from_spec(_spec)
sys.modules[_spec.name] = rg  # dataclasses look their module up
_spec.loader.exec_module(rg)

pytestmark = pytest.mark.skipif(
    rg.tool() is None,
    reason="the fuzzylite command-line tool is not installed (Debian package `fuzzylite`: "
           "make fuzzylite-tool)")

RES = rg.RESOLUTION

# fuzzylite 6 skips every rule whose activation is at most 1e-6 (`Rule::trigger`:
# `Op::isGt(degree, 0.0)`, tolerance 1e-6); this crate and pyfuzzylite 8 fire them. For these
# sources the bell terms give such degrees to rules whose linear outputs lie far beyond the
# output range, so the outputs differ by up to the stated share of the range.
FUZZYLITE6_THRESHOLD = {
    "fuzzylite-examples/takagi_sugeno/matlab/invkine1.fll": 2e-3,
    "fuzzylite-examples/takagi_sugeno/matlab/invkine2.fll": 2e-3,
}

# What our fuzzylite-dialect writer refuses because fuzzylite 6 would read it differently.
REFUSED_FOR_FUZZYLITE = {
    "conformance/tipper_cogs.fcl":
        "term `average` of `tip` concluded by two rules (singletons with COGS and ACCU)",
}


@pytest.fixture(scope="session")
def fuzzy_file() -> str:
    return _fuzzy_file.build()


def ours(fuzzy_file, path, names, rows, tmp_path):
    return _fuzzy_file.evaluate(fuzzy_file, path, names, rows, tmp_path, "--resolution", str(RES))


def worst(outputs, rows, theirs, mine, what):
    dev = 0.0
    for k, o in enumerate(outputs):
        for i, row in enumerate(rows):
            a, b = theirs[i][k], mine[i][k]
            assert math.isnan(a) == math.isnan(b), f"{what} `{o.name}` at {row}: {a} vs {b}"
            if not math.isnan(a):
                dev = max(dev, abs(a - b) / (o.hi - o.lo))
    return dev


def test_tool_is_fuzzylite_6():
    done = subprocess.run([rg.tool(), "--help"], capture_output=True, text=True)
    assert "version: 6.0" in done.stdout, done.stdout[:300]


def committed():
    return sorted(str(p.relative_to(HERE6)) for p in HERE6.rglob("*.fld"))


def test_the_corpus_is_the_chosen_selection():
    names = {Path(r).name.split(".")[0] for r in committed()}
    assert names == set(rg.CORPUS) | set(rg.HELDOUT)
    assert len(committed()) == 2 * (len(rg.CORPUS) + len(rg.HELDOUT))


@pytest.mark.parametrize("rel", committed())
def test_committed_exports_are_the_tools(rel):
    export = HERE6 / rel[: -len(".fld")]
    stem = Path(rel[: -len(".fld")]).stem
    src = {**rg.CORPUS, **rg.HELDOUT}[stem]
    # The export is what the tool writes today from the source.
    fresh = export.with_name("fresh" + export.suffix)
    try:
        rg.run("-i", str(DATA / src), "-o", str(fresh))
        assert fresh.read_text() == export.read_text(), f"{rel}: the tool exports differently"
    finally:
        fresh.unlink(missing_ok=True)
    inputs, outputs, fld = rg.evaluate(export)
    _, rows, now = rg.read_fld(fld, len(inputs))
    _, rows_then, then = rg.read_fld((HERE6 / rel).read_text(), len(inputs))
    assert rows == rows_then
    assert worst(outputs, rows, now, then, rel) <= 1e-15


def sources() -> list[str]:
    out = [str(p.relative_to(DATA)) for p in sorted((DATA / "conformance").rglob("*"))
           if p.suffix in (".fis", ".fll", ".fcl") and "fuzzylite6" not in p.parts]
    out += [str(p.relative_to(DATA)) for p in sorted((DATA / "thesis").glob("*.fll"))]
    out += [str(p.relative_to(DATA)) for p in sorted((DATA / "fuzzylite-examples").rglob("*.fll"))]
    return out


@pytest.mark.parametrize("fmt", ["fll", "fcl"])
@pytest.mark.parametrize("rel", sources())
def test_fuzzylite_reads_what_we_write(fuzzy_file, tmp_path, rel, fmt):
    src = DATA / rel
    load = subprocess.run([fuzzy_file, "eval", str(src)], capture_output=True, text=True).stderr
    if any(why in load for why in ("cannot be mapped", "at least one term", "invalid universe")):
        pytest.skip("this crate does not read the source (named by test_conformance.py)")
    out = tmp_path / f"ours.{fmt}"
    cmd = [fuzzy_file, "convert", str(src), str(out)]
    if fmt == "fcl":
        cmd += ["--dialect", "fuzzylite"]
    done = subprocess.run(cmd, capture_output=True, text=True)
    if rel in REFUSED_FOR_FUZZYLITE and fmt == "fcl":
        assert done.returncode != 0 and REFUSED_FOR_FUZZYLITE[rel] in done.stderr, done.stderr
        return
    if done.returncode != 0:
        # Refused by name (the writers' documented limits, e.g. FLL has no singleton term).
        assert "cannot be mapped exactly" in done.stderr, done.stderr
        pytest.skip(done.stderr.strip())
    inputs, outputs, fld = rg.evaluate(out)
    _, rows, theirs = rg.read_fld(fld, len(inputs))
    header, mine = ours(fuzzy_file, src, [v.name for v in inputs], rows, tmp_path)
    assert header == [o.name for o in outputs]
    dev = worst(outputs, rows, theirs, mine, rel)
    on_grid = any(o.defuzzifier in ("Bisector", "SmallestOfMaximum", "LargestOfMaximum")
                  for o in outputs)
    bound = FUZZYLITE6_THRESHOLD.get(rel, max(1e-5, 1.0 / RES) if on_grid else 1e-5)
    print(f"{rel} as our {fmt}: fuzzylite 6 within {dev:.1e} of the range (bound {bound:.0e})")
    assert dev <= bound, f"{rel}: {dev:.3e}"
    if rel in FUZZYLITE6_THRESHOLD:
        threshold_explains(tmp_path / "read.fll", out, inputs, outputs, rows, theirs, mine)


def threshold_explains(fll_path, written, inputs, outputs, rows, theirs, mine):
    """pyfuzzylite on fuzzylite 6's reading of the file: with General activation it gives this
    crate's outputs, with `Threshold > 0.000001` fuzzylite 6's."""
    fl = pytest.importorskip("fuzzylite")
    rg.run("-i", str(written), "-o", str(fll_path), "-decimals", "17")
    text = fll_path.read_text()
    for activation, expected in (("General", mine), ("Threshold > 0.000001", theirs)):
        engine = fl.FllImporter().from_string(
            re.sub(r"activation: \w+", f"activation: {activation}", text))
        got = []
        for row in rows:
            for v, x in zip(engine.input_variables, row):
                v.value = x
            engine.process()
            got.append([float(np.ravel(o.value)[0]) for o in engine.output_variables])
        assert worst(outputs, rows, expected, got, activation) <= 1e-9, activation
