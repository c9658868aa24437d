"""Parser benchmark: time per MB of every file format at 1 to 16 MB of input.

A parser linear in its input takes the same time per MB at every size; the issue "hostile and
careless input" found the FCL reader quadratic on long lines (an 8 MB file took 110 s) and
YAML super-quadratic in nesting. Each format gets valid inputs of growing size (the fuzzy
formats: one input whose term has that many points, the longest-line case, refused by name
past 100 000 points, and the refusal timed like a parse; the scenario formats: that many
point obstacles), parsed ``--repeat`` times; the script prints the median
seconds and seconds per MB, and exits 1 if the largest size's time per MB is more than
``--flat`` times the smallest's.

    .venv/bin/python python/bench/bench_parsers.py [--sizes-mb 1,2,4,8,16] [--repeat 3]
        [--flat 3]

The fuzzy readers refuse input over 16 MiB (``MAX_INPUT_BYTES``), so their largest size is
just under it.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from collections.abc import Callable


def _points(n: int, sep: str, fmt: str) -> str:
    return sep.join(fmt.format(x=100.0 * i / n, y=0.5 if i % 2 else 1.0) for i in range(n))


def fcl(n: int) -> str:
    return (
        "FUNCTION_BLOCK t\nVAR_INPUT x : REAL; END_VAR\nVAR_OUTPUT y : REAL; END_VAR\n"
        "FUZZIFY x\nRANGE := (0 .. 100);\n"
        f"TERM a := {_points(n, ' ', '({x:.6f}, {y})')};\nEND_FUZZIFY\n"
        "DEFUZZIFY y\nRANGE := (0 .. 1);\nTERM b := (0,0) (0.5,1) (1,0);\nMETHOD : COG;\n"
        "DEFAULT := 0;\nEND_DEFUZZIFY\nRULEBLOCK r\nAND : MIN;\nACT : MIN;\nACCU : MAX;\n"
        "RULE 1 : IF x IS a THEN y IS b;\nEND_RULEBLOCK\nEND_FUNCTION_BLOCK\n")


def fll(n: int) -> str:
    return (
        "Engine: t\nInputVariable: x\n  enabled: true\n  range: 0.000 100.000\n"
        f"  term: a Discrete {_points(n, ' ', '{x:.6f} {y}')}\n"
        "OutputVariable: y\n  enabled: true\n  range: 0.000 1.000\n  aggregation: Maximum\n"
        "  defuzzifier: Centroid 100\n  default: 0\n  term: b Triangle 0.000 0.500 1.000\n"
        "RuleBlock: r\n  enabled: true\n  conjunction: Minimum\n  implication: Minimum\n"
        "  rule: if x is a then y is b\n")


def scenario(n: int, fmt: str) -> str:
    from braitenberg import sim

    d = sim.Scenario.builtin("avoid_gain").to_dict()
    d["world"] = dict(d["world"])
    d["world"]["obstacles"] = [
        {"kind": "point", "at_m": [0.5 + (i % 190) * 0.1, 0.5 + ((i // 190) % 190) * 0.1]}
        for i in range(n)]
    return sim.Scenario.from_dict(d).to_string(fmt)


def sized(make: Callable[[int], str], target_bytes: int) -> str:
    """``make(n)`` with ``n`` grown until the text has about ``target_bytes`` bytes."""
    n = 1000
    text = make(n)
    n = max(1, int(n * target_bytes / max(1, len(text.encode()))))
    text = make(n)
    while len(text.encode()) > target_bytes:
        n = int(n * 0.98)
        text = make(n)
    return text


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--sizes-mb", default="1,2,4,8,16")
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--flat", type=float, default=3.0,
                   help="largest allowed ratio of the biggest size's s/MB to the smallest's")
    args = p.parse_args(argv)

    import braitenberg
    from braitenberg import sim
    from braitenberg.fuzzy import FuzzySystem

    limit = 16 * 1024 * 1024 - 1024
    formats: dict[str, tuple[Callable[[int], str], Callable[[str], object]]] = {
        "fcl": (fcl, lambda t: FuzzySystem.from_string(t, "fcl")),
        "fll": (fll, lambda t: FuzzySystem.from_string(t, "fll")),
        "toml": (lambda n: scenario(n, "toml"), lambda t: sim.Scenario.from_str(t, "toml")),
        "json": (lambda n: scenario(n, "json"), lambda t: sim.Scenario.from_str(t, "json")),
        "yaml": (lambda n: scenario(n, "yaml"), lambda t: sim.Scenario.from_str(t, "yaml")),
    }
    sizes = [float(s) for s in args.sizes_mb.split(",")]
    failed = False
    for name, (make, parse) in formats.items():
        per_mb = []
        for mb in sizes:
            text = sized(make, min(int(mb * 1e6), limit))
            times = []
            outcome = "parsed"
            for _ in range(args.repeat):
                t0 = time.perf_counter()
                try:
                    parse(text)
                except braitenberg.BraitenbergError as e:
                    # over a capacity (100 000 points): refused, and the refusal must be as
                    # quick per MB as a parse
                    outcome = f"refused: {str(e)[:70]}"
                times.append(time.perf_counter() - t0)
            size = len(text.encode()) / 1e6
            med = statistics.median(times)
            per_mb.append(med / size)
            print(f"{name:5s} {size:6.2f} MB  {med:8.4f} s  {med / size * 1e3:8.3f} ms/MB  "
                  f"{outcome}")
        ratio = per_mb[-1] / per_mb[0]
        flat = ratio <= args.flat
        failed |= not flat
        print(f"{name:5s} time per MB at {sizes[-1]:g} MB / at {sizes[0]:g} MB: {ratio:.2f}"
              + ("" if flat else f"  (over {args.flat:g}: not linear)"))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
