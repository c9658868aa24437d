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
