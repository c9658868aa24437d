"""Prints the ```python block of README.md's "## Python" section (what `make package-check`
runs in a fresh venv outside the repository; python/tests/test_data.py runs it too)."""

import re
import sys
from pathlib import Path


def python_block(readme: Path) -> str:
    text = readme.read_text(encoding="utf-8")
    section = text.split("\n## Python\n", 1)[1].split("\n## ", 1)[0]
    match = re.search(r"```python\n(.*?)```", section, re.S)
    if match is None:
        raise SystemExit(f"{readme}: the Python section has no ```python block")
    return match.group(1)


if __name__ == "__main__":
    root = Path(__file__).resolve().parents[1]
    sys.stdout.write(python_block(Path(sys.argv[1]) if len(sys.argv) > 1 else root / "README.md"))
