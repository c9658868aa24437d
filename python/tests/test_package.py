import braitenberg


def test_version_is_the_crate_version():
    assert braitenberg.__version__.count(".") == 2


def test_sim_module_is_exported():
    from braitenberg import sim

    assert braitenberg.sim is sim
    for name in sim.__all__:
        assert getattr(sim, name).__doc__, name
    assert {"ScenarioError", "SimulationError", "sim"} <= set(braitenberg.__all__)


def _requirement_lines(text):
    lines = (line.split("#", 1)[0].strip() for line in text.splitlines())
    return [line.replace(" ", "") for line in lines if line]


def test_the_test_extra_is_what_the_tests_need():
    """pyproject's `test` extra lists requirements-dev.txt, less the build tool (maturin) and
    what every install has (`dependencies`)."""
    import pathlib

    import pytest

    tomllib = pytest.importorskip("tomllib")
    python = pathlib.Path(__file__).resolve().parents[1]
    if not (python / "pyproject.toml").is_file():
        pytest.skip("needs the repository checkout")
    pyproject = tomllib.loads((python / "pyproject.toml").read_text(encoding="utf-8"))
    extra = [r.replace(" ", "") for r in pyproject["project"]["optional-dependencies"]["test"]]
    dev = _requirement_lines((python / "requirements-dev.txt").read_text(encoding="utf-8"))
    core = [r.replace(" ", "") for r in pyproject["project"]["dependencies"]]
    dev = [r for r in dev if not r.startswith("maturin") and r not in core]
    assert sorted(extra) == sorted(dev)


def test_installed_metadata_is_complete():
    from importlib.metadata import metadata

    meta = metadata("braitenberg")
    assert meta["License-Expression"] == "MIT OR Apache-2.0"
    assert "braitenberg developers" in meta["Author"]
    urls = dict(u.split(", ", 1) for u in meta.get_all("Project-URL"))
    assert {"Homepage", "Repository", "Documentation", "Changelog", "Issues"} <= set(urls)
    assert "robotics" in meta["Keywords"]
    description = meta.get_payload() or meta["Description"] or ""  # the README
    assert "braitenberg.data" in description
    extras = set(meta.get_all("Provides-Extra"))
    assert {"plot", "data", "distributed", "tune", "gym", "test"} <= extras


def test_readme_links_work_on_pypi():
    """PyPI shows README.md with no repository around it: every link is absolute, and each one
    into the repository names a file or folder that exists at that path."""
    import pathlib
    import re

    import pytest

    root = pathlib.Path(__file__).resolve().parents[2]
    if not (root / "README.md").is_file():
        pytest.skip("needs the repository checkout")
    text = (root / "README.md").read_text(encoding="utf-8")
    targets = re.findall(r"\]\s?\(([^)\s]+)\)", text)
    assert len(targets) > 10
    relative = [t for t in targets if not re.match(r"(https?:|mailto:)", t)]
    assert relative == []
    base = "https://github.com/braitenberg-robotics/braitenberg/"
    inside = [t for t in targets if t.startswith(base)]
    assert len(inside) >= 10
    for url in inside:
        kind, branch, path = url[len(base):].split("#")[0].split("/", 2)
        assert (kind, branch) in (("blob", "main"), ("tree", "main")), url
        assert (root / path).is_dir() if kind == "tree" else (root / path).is_file(), url


def test_readme_command_lines_marked_checked_run_anywhere():
    """The README lines `make package-check` runs in a fresh venv use built-in names only."""
    import pathlib
    import sys

    import pytest

    root = pathlib.Path(__file__).resolve().parents[2]
    if not (root / "ci" / "readme_cli_lines.py").is_file():
        pytest.skip("needs the repository checkout")
    sys.path.insert(0, str(root / "ci"))
    try:
        from readme_cli_lines import checked_lines
    finally:
        sys.path.pop(0)
    lines = checked_lines(root / "README.md")
    assert len(lines) >= 5
    for line in lines:
        assert line.startswith("braitenberg "), line
        assert "scenarios/" not in line and "crates/" not in line, line
