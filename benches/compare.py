#!/usr/bin/env python3
"""Runs a criterion bench of this tree against the same bench on an older commit, in one run.

    python3 benches/compare.py BASE_REV [--bench fuzzy_engine] [--filter varied_inputs]
                               [--rounds 2] [--measurement-time 4]

The base commit is checked out in a git worktree (target/compare/base) and gets this tree's
bench sources (benches/*.rs, benches/Cargo.toml and benches/examples), so the two binaries run
the very same benchmark code against the two versions of the crates. The binaries then run in turn, base, new, base, new, ... (the
machines have 2 cores shared with builds: alternating spreads the load over both), each round
into its own criterion folder. Printed: per benchmark, the median of each round's median for
base and new, and new / base.
"""

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def run(cmd, **kw):
    print("+", " ".join(str(c) for c in cmd), flush=True)
    subprocess.run(cmd, check=True, **kw)


def bench_binary(tree: Path, target: Path, bench: str) -> Path:
    out = subprocess.run(
        ["cargo", "bench", "--no-run", "--message-format=json", "-p", "braitenberg-benches",
         "--bench", bench],
        cwd=tree, env={**os.environ, "CARGO_TARGET_DIR": str(target)}, check=True,
        capture_output=True, text=True).stdout
    for line in out.splitlines():
        msg = json.loads(line)
        if msg.get("reason") == "compiler-artifact" and msg.get("executable") and \
                msg["target"]["name"] == bench:
            return Path(msg["executable"])
    raise SystemExit(f"no executable for bench {bench} in {tree}")


def medians(home: Path) -> dict[str, float]:
    found = {}
    for est in home.rglob("new/estimates.json"):
        name = str(est.parent.parent.relative_to(home))
        found[name] = json.loads(est.read_text())["median"]["point_estimate"]
    return found


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("base")
    p.add_argument("--bench", default="fuzzy_engine")
    p.add_argument("--filter", default="varied_inputs")
    p.add_argument("--rounds", type=int, default=2)
    p.add_argument("--measurement-time", default="4")
    a = p.parse_args()
    work = ROOT / "target" / "compare"
    base_tree = work / "base"
    if base_tree.exists():
        run(["git", "worktree", "remove", "--force", str(base_tree)], cwd=ROOT)
    run(["git", "worktree", "add", "--detach", "--force", str(base_tree), a.base], cwd=ROOT)
    for src in (ROOT / "benches").glob("*.rs"):
        shutil.copy(src, base_tree / "benches" / src.name)
    shutil.copy(ROOT / "benches" / "Cargo.toml", base_tree / "benches" / "Cargo.toml")
    if (ROOT / "benches" / "examples").is_dir():
        shutil.copytree(ROOT / "benches" / "examples", base_tree / "benches" / "examples",
                        dirs_exist_ok=True)
    binaries = {
        "base": bench_binary(base_tree, work / "base-target", a.bench),
        "new": bench_binary(ROOT, ROOT / "target", a.bench),
    }
    results: dict[str, dict[str, list[float]]] = {"base": {}, "new": {}}
    for r in range(a.rounds):
        for which, exe in binaries.items():
            home = work / f"criterion-{which}-{r}"
            shutil.rmtree(home, ignore_errors=True)
            run([exe, "--bench", a.filter, "--warm-up-time", "1", "--measurement-time",
                 a.measurement_time], env={**os.environ, "CRITERION_HOME": str(home)},
                stdout=subprocess.DEVNULL)
            for name, ns in medians(home).items():
                results[which].setdefault(name, []).append(ns)
    print(f"\n{a.bench} {a.filter}: base {a.base}, new = this tree; median of {a.rounds} "
          "rounds' medians")
    print(f"{'benchmark':48s} {'base':>10s} {'new':>10s} {'new/base':>9s}")
    for name in sorted(results["new"]):
        b = statistics.median(results["base"].get(name, [float("nan")]))
        n = statistics.median(results["new"][name])
        print(f"{name:48s} {b:8.1f}ns {n:8.1f}ns {n / b:9.3f}")
    run(["git", "worktree", "remove", "--force", str(base_tree)], cwd=ROOT)
    return 0


if __name__ == "__main__":
    sys.exit(main())
