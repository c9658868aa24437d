"""Prints the command lines of README.md's ```sh blocks marked `# checked` (what
`make package-check` runs, in an empty folder of a fresh venv outside the repository), without
their comments."""

import re
import sys
from pathlib import Path


def checked_lines(readme: Path) -> list[str]:
    text = readme.read_text(encoding="utf-8")
    lines = []
    for block in re.findall(r"```sh\n(.*?)```", text, re.S):
        for line in block.splitlines():
            command, _, comment = line.partition("#")
            if comment.strip() == "checked":
                lines.append(command.strip())
    if not lines:
        raise SystemExit(f"{readme}: no command line is marked `# checked`")
    return lines


if __name__ == "__main__":
    root = Path(__file__).resolve().parents[1]
    readme = Path(sys.argv[1]) if len(sys.argv) > 1 else root / "README.md"
    sys.stdout.write("set -e\n" + "".join(f"{line}\n" for line in checked_lines(readme)))
