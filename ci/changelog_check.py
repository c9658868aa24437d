"""The CHANGELOG habit, checked: a commit that changes what users get (a crate's sources, the
Python package, the bindings, the shipped scenarios, the command line) updates CHANGELOG.md in
the same commit, unless its message says `[no changelog]` (a refactor, a test, a comment).

    python ci/changelog_check.py [REV]      # default HEAD; `make test` runs it on HEAD

Exit status 1 names the files; a checkout without the parent commit is skipped with a message.
"""

import subprocess
import sys

USER_VISIBLE = ("crates/fuzzy/src/", "crates/robot/src/", "crates/control/src/",
                "crates/sim/src/", "python/src/", "python/py_src/", "scenarios/")


def git(*args: str) -> str:
    return subprocess.run(["git", *args], check=True, capture_output=True, text=True).stdout


def main(rev: str = "HEAD") -> int:
    try:
        git("rev-parse", "--verify", "--quiet", f"{rev}^")
    except subprocess.CalledProcessError:
        print(f"changelog-check: {rev} has no parent commit here: skipped")
        return 0
    message = git("log", "-1", "--format=%B", rev)
    changed = git("diff", "--name-only", f"{rev}^", rev).split()
    visible = [f for f in changed if f.startswith(USER_VISIBLE) and not f.endswith(".pyc")]
    if not visible or "CHANGELOG.md" in changed or "[no changelog]" in message:
        print(f"changelog-check: {rev} ok ({len(visible)} user-visible files changed)")
        return 0
    print(f"changelog-check: {rev} changes {len(visible)} user-visible files without a line in "
          "CHANGELOG.md:\n  " + "\n  ".join(visible[:20]) + "\nadd the change to CHANGELOG.md "
          "(or say `[no changelog]` in the commit message for a change users do not see)")
    return 1


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:2]))
