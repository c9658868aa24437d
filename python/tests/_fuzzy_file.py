"""The `fuzzy_file` example of braitenberg-fuzzy, the conformance tests' view of this crate.

``build()`` compiles it (release mode) and gives its path; ``evaluate(...)`` runs ``fuzzy_file
eval`` on a grid of inputs and reads the outputs back.
"""

from __future__ import annotations

import csv
import io
import json
import math
import subprocess
from collections.abc import Sequence
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]


def build() -> str:
    """Path of the `fuzzy_file` example binary, built in release mode by cargo."""
    built = subprocess.run(
        ["cargo", "build", "--release", "-q", "-p", "braitenberg-fuzzy", "--example",
         "fuzzy_file", "--message-format=json"],
        cwd=REPO, capture_output=True, text=True, check=True,
    )
    for line in built.stdout.splitlines():
        msg = json.loads(line)
        if (msg.get("reason") == "compiler-artifact" and msg["target"]["name"] == "fuzzy_file"
                and msg.get("executable")):
            return str(msg["executable"])
    raise AssertionError("cargo did not report the fuzzy_file executable")


def evaluate(fuzzy_file: str, path: Path, names: Sequence[str],
             rows: Sequence[Sequence[float]], tmp_path: Path,
             *options: str) -> tuple[list[str], list[list[float]]]:
    """This crate's outputs for the system file ``path`` at ``rows`` of the inputs ``names``
    (``options`` go before ``--csv``): the output names and one list of values per row, NaN
    where an output has no value."""
    grid_csv = tmp_path / "grid.csv"
    with grid_csv.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(names)
        w.writerows([repr(x) for x in r] for r in rows)
    done = subprocess.run([fuzzy_file, "eval", str(path), *options, "--csv", str(grid_csv)],
                          capture_output=True, text=True)
    assert done.returncode == 0, f"{path.name}: {done.stderr}"
    table = list(csv.reader(io.StringIO(done.stdout)))
    n = len(names)
    return table[0][n:], [[float(c) if c else math.nan for c in line[n:]] for line in table[1:]]
