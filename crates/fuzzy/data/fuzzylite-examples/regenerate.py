"""Regenerate the fuzzylite example files in this directory.

    python regenerate.py [FUZZY_FILE]

Every example engine that pyfuzzylite ships in its `fuzzylite.examples` package is built by
pyfuzzylite itself and written with its own `FllExporter` to `<package path>/<module>.fll`
(e.g. `mamdani/matlab/mam21.fll`). pyfuzzylite 8 has no FIS exporter, so when the path of this
repository's `fuzzy_file` example binary is given, each FLL file that braitenberg-fuzzy reads
and that MATLAB's format can hold is also converted to `.fis` with it (`fuzzy_file convert`);
files it cannot convert are left as FLL only. See README.md for the origin and licence.
"""

import importlib
import inspect
import pkgutil
import subprocess
import sys
from pathlib import Path

import fuzzylite as fl
import fuzzylite.examples

HERE = Path(__file__).resolve().parent


def engines():
    """(relative path without extension, engine) for every shipped example."""
    prefix = fuzzylite.examples.__name__ + "."
    for info in pkgutil.walk_packages(fuzzylite.examples.__path__, prefix):
        if info.ispkg:
            continue
        module = importlib.import_module(info.name)
        for _, cls in inspect.getmembers(module, inspect.isclass):
            if cls.__module__ == module.__name__ and hasattr(cls(), "engine"):
                yield info.name[len(prefix):].replace(".", "/"), cls().engine


def main(argv):
    fuzzy_file = argv[1] if len(argv) > 1 else None
    for old in list(HERE.rglob("*.fll")) + list(HERE.rglob("*.fis")):
        old.unlink()
    count = 0
    for rel, engine in engines():
        fll = HERE / f"{rel}.fll"
        fll.parent.mkdir(parents=True, exist_ok=True)
        fll.write_text(fl.FllExporter().to_string(engine) + "\n")
        count += 1
        if fuzzy_file:
            fis = fll.with_suffix(".fis")
            done = subprocess.run([fuzzy_file, "convert", str(fll), str(fis)],
                                  capture_output=True, text=True)
            if done.returncode != 0 and fis.exists():
                fis.unlink()
    print(f"pyfuzzylite {fl.__version__}: wrote {count} examples under {HERE}")


if __name__ == "__main__":
    main(sys.argv)
