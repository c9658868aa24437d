"""Compare this crate's evaluation of FLL files with pyfuzzylite's (by hand; the automated
check, with the files in this directory, is python/tests/test_conformance.py).

    cargo build -p braitenberg-fuzzy --example fuzzy_file
    pip install pyfuzzylite==8.0.6
    python3 crates/fuzzy/data/conformance/pyfuzzylite_check.py target/debug/examples/fuzzy_file \
        crates/fuzzy/data/thesis/*.fll [--resolution 200000]

For every file it evaluates a grid over the input ranges with both engines and prints the
largest absolute difference of the outputs (NaN in pyfuzzylite must be "no value" here).
pyfuzzylite samples Mamdani sets at the defuzzifier's resolution while this crate integrates
piecewise-linear sets exactly, so differences shrink as 1/resolution^2; `--resolution N`
rewrites every `Centroid`/`Bisector` resolution to N first. Results recorded on 2026-12-14
(pyfuzzylite 8.0.6): thesis files at resolution 1000: <= 1e-5; at 200000: <= 1e-9;
Sugeno files: <= 1e-14.
"""
import itertools
import math
import re
import subprocess
import sys
import tempfile

import fuzzylite as fl


def check(binary, path, resolution=None):
    text = open(path).read()
    if resolution:
        text = re.sub(r"(defuzzifier: (?:Centroid|Bisector|SmallestOfMaximum|LargestOfMaximum)) \d+",
                      rf"\1 {resolution}", text)
    with tempfile.NamedTemporaryFile("w", suffix=".fll", delete=False) as f:
        f.write(text)
        fll = f.name
    engine = fl.FllImporter().from_string(text)
    inputs = engine.input_variables
    n = 5 if len(inputs) > 3 else 9
    axes = [[v.minimum + (v.maximum - v.minimum) * i / (n - 1) for i in range(n)] for v in inputs]
    rows = list(itertools.product(*axes))
    with tempfile.NamedTemporaryFile("w", suffix=".csv", delete=False) as f:
        f.write(",".join(v.name for v in inputs) + "\n")
        for r in rows:
            f.write(",".join(repr(x) for x in r) + "\n")
        grid = f.name
    ours = subprocess.run([binary, "eval", fll, "--csv", grid], capture_output=True, text=True,
                          check=True).stdout.strip().split("\n")[1:]
    worst = 0.0
    for r, line in zip(rows, ours):
        for v, x in zip(inputs, r):
            v.value = x
        engine.process()
        theirs = [float(o.value) for o in engine.output_variables]
        mine = [float(c) if c else math.nan for c in line.split(",")[len(inputs):]]
        for a, b in zip(theirs, mine):
            if math.isnan(a) or math.isnan(b):
                if not (math.isnan(a) and math.isnan(b)):
                    raise SystemExit(f"{path} at {r}: {theirs} vs {mine}")
                continue
            worst = max(worst, abs(a - b))
    print(f"{path}: {len(rows)} points, largest difference {worst:.3e}")


if __name__ == "__main__":
    args = sys.argv[1:]
    res = None
    if "--resolution" in args:
        i = args.index("--resolution")
        res = int(args[i + 1])
        del args[i:i + 2]
    for p in args[1:]:
        check(args[0], p, res)
