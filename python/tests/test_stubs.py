"""The type stubs match the built native module (mypy.stubtest) and the package type-checks."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("mypy")

PACKAGE = Path(__file__).resolve().parent.parent / "py_src" / "braitenberg"


def run(cache: Path, *args: str) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "MYPY_CACHE_DIR": str(cache)}  # keep the work tree clean
    return subprocess.run(
        [sys.executable, "-m", *args],
        capture_output=True,
        text=True,
        timeout=600,
        check=False,
        env=env,
        cwd=cache,  # stubtest writes .mypy_cache in its working directory
    )


@pytest.fixture(scope="module")
def cache(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """One mypy cache for both runs: the second reuses what the first parsed (numpy's stubs)."""
    return tmp_path_factory.mktemp("mypy")


def test_stubtest_native_module(cache: Path) -> None:
    r = run(cache, "mypy.stubtest", "braitenberg._native")
    assert r.returncode == 0, r.stdout + r.stderr


def test_package_type_checks(cache: Path) -> None:
    r = run(cache, "mypy", str(PACKAGE))
    assert r.returncode == 0, r.stdout + r.stderr
