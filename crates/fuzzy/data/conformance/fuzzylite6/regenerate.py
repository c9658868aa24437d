"""Exports and reference evaluations made with the real fuzzylite 6 command-line tool.

Debian's `fuzzylite` package (6.0+dfsg-6; `make fuzzylite-tool` installs it) provides the
`fuzzylite` binary of fuzzylite 6.0 (C++). This script

1. exports the chosen systems (fuzzylite's example set and the thesis systems, see CORPUS and
   HELDOUT) with it, in fuzzylite's default format settings (3 decimals):
   `fuzzylite -i SRC.fll -o NAME.fis` and `fuzzylite -i SRC.fll -o NAME.fcl`;
2. evaluates each export with fuzzylite itself on a grid (`NAME.fis.fld`, `NAME.fcl.fld`): the
   tool imports the export, writes the engine it read as FLL at 17 decimals
   (`fuzzylite -i NAME.fis -o tmp.fll -decimals 17`), the resolution of every integral
   defuzzifier is raised to RESOLUTION in that FLL (fuzzylite 6 reads a `.fis` or `.fcl` at its
   default of 100 samples; neither format can hold a resolution), and the tool evaluates it:
   `fuzzylite -i tmp.fll -of fld -d grid.fld -dheader true -dinputs true -decimals 17 -o
   NAME.fis.fld`.

Run from the repository root: `python crates/fuzzy/data/conformance/fuzzylite6/regenerate.py`.
`python/tests/test_fuzzylite_tool.py` imports the helpers below; the Rust test
`crates/fuzzy/tests/formats_dialects.rs` compares this crate's reading of every export with the
`.fld` tables written here.
"""

from __future__ import annotations

import itertools
import re
import shutil
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

HERE = Path(__file__).resolve().parent
DATA = HERE.parents[1]
EXAMPLES = DATA / "fuzzylite-examples"
THESIS = DATA / "thesis"

# Samples of fuzzylite's integral defuzzifiers in the reference evaluations (and of this crate's
# curved sets in the comparisons): the sampled centroid of a piecewise-linear set is within
# about (range / RESOLUTION)^2 of the exact one, a bisector or maximum within range / RESOLUTION.
RESOLUTION = 100_000
SAMPLED = r"Centroid|Bisector|SmallestOfMaximum|LargestOfMaximum|MeanOfMaximum"

# name in this directory: source (under crates/fuzzy/data). Chosen to cover every construct the
# exports have: both rule-index spellings of the .fis export (`1.000`, `0.000`, negative for
# NOT), infinite trapezoid shoulders, every named term class the engine has, Sugeno constant
# and linear outputs, hedges in FCL, several outputs, WeightedAverage/WeightedSum.
CORPUS = {
    "two_sensor_example": "thesis/two_sensor_example.fll",
    "obstacle_avoidance": "thesis/obstacle_avoidance.fll",
    "move_to_goal": "thesis/move_to_goal.fll",
    "mamdani_tipper": "fuzzylite-examples/mamdani/matlab/tipper.fll",
    "mamdani_tip_calculator": "fuzzylite-examples/mamdani/octave/mamdani_tip_calculator.fll",
    "simple_dimmer": "fuzzylite-examples/mamdani/simple_dimmer.fll",
    "terms_bell": "fuzzylite-examples/terms/bell.fll",
    "terms_discrete": "fuzzylite-examples/terms/discrete.fll",
    "terms_gaussian_product": "fuzzylite-examples/terms/gaussian_product.fll",
    "terms_pi_shape": "fuzzylite-examples/terms/pi_shape.fll",
    "terms_rectangle": "fuzzylite-examples/terms/rectangle.fll",
    "terms_sigmoid_difference": "fuzzylite-examples/terms/sigmoid_difference.fll",
    "terms_zs_shape": "fuzzylite-examples/terms/zs_shape.fll",
    "sugeno_fpeaks": "fuzzylite-examples/takagi_sugeno/matlab/fpeaks.fll",
    "sugeno_heart_disease_risk": "fuzzylite-examples/takagi_sugeno/octave/heart_disease_risk.fll",
    "sugeno_linear_tip_calculator":
        "fuzzylite-examples/takagi_sugeno/octave/linear_tip_calculator.fll",
}

# Chosen before any comparison was run and not looked at while fixing the readers or writers;
# run once, unchanged, when they were done.
HELDOUT = {
    "wall_following": "thesis/wall_following.fll",
    "mamdani_shower": "fuzzylite-examples/mamdani/matlab/shower.fll",
    "investment_portfolio": "fuzzylite-examples/mamdani/octave/investment_portfolio.fll",
    "terms_sigmoid_product": "fuzzylite-examples/terms/sigmoid_product.fll",
    "terms_trapezoid": "fuzzylite-examples/terms/trapezoid.fll",
    "sugeno_invkine1": "fuzzylite-examples/takagi_sugeno/matlab/invkine1.fll",
    "sugeno_tanksg": "fuzzylite-examples/takagi_sugeno/matlab/tanksg.fll",
}


class FuzzyliteError(RuntimeError):
    """The tool refused a file (it prints its error and exits 0, leaving the output empty)."""


def tool() -> str | None:
    return shutil.which("fuzzylite")


def run(*args: str) -> str:
    """Runs the tool; its errors (`[syntax error] ...` on stdout, exit status 0) raise."""
    exe = tool()
    if exe is None:
        raise FuzzyliteError("the fuzzylite tool is not installed (make fuzzylite-tool)")
    done = subprocess.run([exe, *args], capture_output=True, text=True)
    message = (done.stdout + done.stderr).strip()
    if done.returncode != 0 or "error]" in message:
        raise FuzzyliteError(message or f"exit status {done.returncode}")
    out = args[args.index("-o") + 1]
    if not Path(out).exists() or Path(out).stat().st_size == 0:
        raise FuzzyliteError(message or f"fuzzylite wrote nothing to {out}")
    return message


@dataclass
class Variable:
    name: str
    lo: float
    hi: float
    defuzzifier: str = ""


def variables(fll: str) -> tuple[list[Variable], list[Variable]]:
    """Inputs and outputs (names, ranges, defuzzifier) of an FLL text the tool wrote."""
    inputs: list[Variable] = []
    outputs: list[Variable] = []
    current: Variable | None = None
    for line in fll.splitlines():
        head, _, rest = line.strip().partition(":")
        rest = rest.strip()
        if line.startswith("InputVariable:"):
            current = Variable(rest, 0.0, 0.0)
            inputs.append(current)
        elif line.startswith("OutputVariable:"):
            current = Variable(rest, 0.0, 0.0)
            outputs.append(current)
        elif not line.startswith(" "):
            current = None
        elif current is not None and head == "range":
            lo, hi = rest.split()
            current.lo, current.hi = float(lo), float(hi)
        elif current is not None and head == "defuzzifier":
            current.defuzzifier = rest.split()[0]
    return inputs, outputs


def with_resolution(fll: str, resolution: int) -> str:
    return re.sub(rf"(?m)^(  defuzzifier: (?:{SAMPLED})) \d+", rf"\1 {resolution}", fll)


def grid(inputs: list[Variable]) -> list[tuple[float, ...]]:
    """Points over every input's range and 5 % beyond (the readers' out-of-range handling is
    part of the comparison): a full grid for up to three inputs, 100 seeded points for more."""
    bounds = [(v.lo - 0.05 * (v.hi - v.lo), v.hi + 0.05 * (v.hi - v.lo)) for v in inputs]
    n = len(inputs)
    if n > 3:
        # A small linear congruential generator: the same points on every machine.
        state = 20261224
        rows = []
        for _ in range(100):
            row = []
            for lo, hi in bounds:
                state = (state * 6364136223846793005 + 1442695040888963407) % 2**64
                row.append(round(lo + (hi - lo) * (state >> 11) / 2**53, 6))
            rows.append(tuple(row))
        return rows
    per_axis = {1: 51, 2: 11, 3: 6}[n]
    axes = [[round(lo + (hi - lo) * i / (per_axis - 1), 9) for i in range(per_axis)]
            for lo, hi in bounds]
    return list(itertools.product(*axes))


def read_fld(text: str, n_inputs: int) -> tuple[list[str], list[tuple[float, ...]], list[list[float]]]:
    """Header, input rows and output rows of an FLD table (`nan` where fuzzylite has none)."""
    lines = [ln.split() for ln in text.splitlines() if ln.strip() and not ln.startswith("#")]
    header = lines[0]
    rows = [tuple(float(x) for x in ln[:n_inputs]) for ln in lines[1:]]
    outs = [[float(x) for x in ln[n_inputs:]] for ln in lines[1:]]
    return header, rows, outs


def evaluate(path: Path, rows: list[tuple[float, ...]] | None = None,
             resolution: int = RESOLUTION) -> tuple[list[Variable], list[Variable], str]:
    """fuzzylite's reading of `path` (any format it imports) evaluated on `rows` (default: the
    grid of its inputs) at `resolution` samples: (inputs, outputs, FLD text with header and
    inputs)."""
    with tempfile.TemporaryDirectory() as tmp:
        fll = Path(tmp) / "read.fll"
        run("-i", str(path), "-o", str(fll), "-decimals", "17")
        text = fll.read_text()
        inputs, outputs = variables(text)
        fll.write_text(with_resolution(text, resolution))
        if rows is None:
            rows = grid(inputs)
        data = Path(tmp) / "grid.fld"
        data.write_text(" ".join(v.name for v in inputs) + "\n"
                        + "".join(" ".join(repr(x) for x in r) + "\n" for r in rows))
        out = Path(tmp) / "out.fld"
        run("-i", str(fll), "-of", "fld", "-d", str(data), "-dheader", "true", "-dinputs",
            "true", "-decimals", "17", "-o", str(out))
        return inputs, outputs, out.read_text()


def main() -> int:
    if tool() is None:
        print("the fuzzylite tool is not installed: make fuzzylite-tool", file=sys.stderr)
        return 1
    for sub, chosen in (("", CORPUS), ("heldout", HELDOUT)):
        target = HERE / sub
        target.mkdir(exist_ok=True)
        for name, src in chosen.items():
            for fmt in ("fis", "fcl"):
                out = target / f"{name}.{fmt}"
                run("-i", str(DATA / src), "-o", str(out))
                _, _, fld = evaluate(out)
                (target / f"{name}.{fmt}.fld").write_text(fld)
                print(f"{out.relative_to(DATA)} <- {src}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
