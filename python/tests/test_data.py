"""braitenberg.data: the built-in scenarios and thesis systems, and the copies they come from."""

from __future__ import annotations

import ast
import importlib.util
import re
from pathlib import Path

import numpy as np
import pytest

from braitenberg import _native, data, sim
from braitenberg.fuzzy import FuzzySystem, thesis

REPO = Path(__file__).resolve().parents[2]
PACKAGE = REPO / "python" / "py_src" / "braitenberg"
SCENARIOS = REPO / "scenarios"
COPIES = REPO / "python" / "scenarios"
THESIS_FILES = REPO / "crates" / "fuzzy" / "data" / "thesis"

needs_checkout = pytest.mark.skipif(
    not (SCENARIOS.is_dir() and COPIES.is_dir()), reason="needs the repository checkout"
)


@needs_checkout
def test_the_crates_copy_of_the_scenarios_is_current() -> None:
    """python/scenarios/ (what the extension embeds, and what an sdist carries) is scenarios/."""
    repo = {p.name: p.read_bytes() for p in SCENARIOS.glob("*.toml")}
    copy = {p.name: p.read_bytes() for p in COPIES.glob("*.toml")}
    stale = sorted(n for n in repo.keys() | copy.keys() if repo.get(n) != copy.get(n))
    assert not stale, (
        f"python/scenarios/ differs from scenarios/ in {stale}: run `make package-data` "
        "(and rebuild: make python-build)"
    )


@needs_checkout
def test_the_built_module_embeds_the_current_scenarios() -> None:
    repo = {p.name: p.read_text(encoding="utf-8") for p in SCENARIOS.glob("*.toml")}
    embedded = _native.builtin_scenarios()
    assert sorted(embedded) == sorted(repo), (
        "python/src/sim.rs SCENARIO_FILES must list every scenarios/*.toml"
    )
    stale = sorted(n for n in repo if embedded[n] != repo[n])
    assert not stale, f"the extension was built from older {stale}: make python-build"


def test_every_builtin_scenario_loads_and_validates() -> None:
    names = data.scenarios()
    assert names == sorted(names)
    assert {"avoid_gain", "goal_loop", "navigate", "wall_following"} <= set(names)
    for name in names:
        scenario = data.scenario(name)
        assert isinstance(scenario, sim.Scenario)
        scenario.validate()
        assert data.scenario(f"{name}.toml") == scenario
        assert scenario == sim.Scenario.from_str(data.scenario_text(name), "toml")


def test_scenario_text_is_the_file_with_its_comments() -> None:
    text = data.scenario_text("vehicles")
    assert text.lstrip().startswith("#")
    assert text == _native.builtin_scenarios()["vehicles.toml"]


def test_unknown_scenario_says_which_exist() -> None:
    with pytest.raises(data.UnknownNameError) as info:
        data.scenario("avoid_gian")
    message = str(info.value)
    assert "'avoid_gian'" in message
    assert "did you mean 'avoid_gain'" in message
    for name in data.scenarios():
        assert name in message
    # catchable as a lookup and as a bad value
    assert isinstance(info.value, KeyError) and isinstance(info.value, ValueError)
    with pytest.raises(KeyError, match="built-in scenarios are"):
        data.scenario_text("scenarios/avoid_gain.toml")
    with pytest.raises(ValueError, match="built-in scenarios are"):
        data.scenario(3)  # type: ignore[arg-type]


def test_every_thesis_system_loads_and_matches_the_builtin() -> None:
    rows = np.random.default_rng(3).uniform(0.0, 10.0, (200, 6))
    assert data.fuzzy_systems() == sorted(data.fuzzy_systems())
    for name in data.fuzzy_systems():
        system = data.fuzzy_system(name)
        assert isinstance(system, FuzzySystem)
        builtin = getattr(thesis, name)()
        n = len(system.inputs)
        np.testing.assert_array_equal(
            system.evaluate_array(rows[:, :n]), builtin.evaluate_array(rows[:, :n])
        )
        for fmt in data.FUZZY_FORMATS:
            text = data.fuzzy_system_text(name, fmt)
            again = FuzzySystem.from_string(text, fmt)
            np.testing.assert_allclose(
                again.evaluate_array(rows[:, :n]), builtin.evaluate_array(rows[:, :n]),
                rtol=1e-12, atol=1e-12,
            )
        assert data.fuzzy_system(f"{name}.fll").to_string("fis") == system.to_string("fis")


@pytest.mark.skipif(not THESIS_FILES.is_dir(), reason="needs the repository checkout")
def test_thesis_texts_are_the_files_the_fuzzy_crate_ships() -> None:
    shipped = {p.name for p in THESIS_FILES.iterdir() if p.suffix[1:] in data.FUZZY_FORMATS}
    assert shipped == {
        f"{name}.{fmt}" for name in data.fuzzy_systems() for fmt in data.FUZZY_FORMATS
    }
    for name in data.fuzzy_systems():
        for fmt in data.FUZZY_FORMATS:
            path = THESIS_FILES / f"{name}.{fmt}"
            assert data.fuzzy_system_text(name, fmt) == path.read_text(encoding="utf-8"), path


def test_unknown_fuzzy_system_or_format() -> None:
    with pytest.raises(data.UnknownNameError, match="did you mean 'obstacle_avoidance'") as info:
        data.fuzzy_system("obstacle_avoid")
    for name in data.fuzzy_systems():
        assert name in str(info.value)
    with pytest.raises(ValueError, match="'fis', 'fll', 'fcl'.*'json'"):
        data.fuzzy_system_text("wall_following", "json")


def test_builtin_classmethods_are_the_data_functions() -> None:
    for name in data.scenarios():
        scenario = sim.Scenario.builtin(name)
        assert type(scenario) is sim.Scenario and scenario == data.scenario(name)
    assert sim.Scenario.builtin("navigate.toml") == data.scenario("navigate")
    for name in data.fuzzy_systems():
        system = FuzzySystem.builtin(name)
        assert type(system) is FuzzySystem and system == data.fuzzy_system(name)
        assert system == getattr(thesis, name)()
    assert FuzzySystem.builtin("two_sensor_example.fis") == thesis.two_sensor_example()
    # A new system every call (its own working memory).
    assert FuzzySystem.builtin("wall_following") is not FuzzySystem.builtin("wall_following")


@pytest.mark.parametrize("name", ["avoid_gian", "scenarios/avoid_gain.toml", 3])
def test_unknown_builtin_scenario_is_the_data_error(name: object) -> None:
    with pytest.raises(data.UnknownNameError) as want:
        data.scenario(name)  # type: ignore[arg-type]
    with pytest.raises(data.UnknownNameError) as got:
        sim.Scenario.builtin(name)  # type: ignore[arg-type]
    assert str(got.value) == str(want.value)


@pytest.mark.parametrize("name", ["obstacle_avoid", "two_sensor_example.json", None])
def test_unknown_builtin_fuzzy_system_is_the_data_error(name: object) -> None:
    with pytest.raises(data.UnknownNameError) as want:
        data.fuzzy_system(name)  # type: ignore[arg-type]
    with pytest.raises(data.UnknownNameError) as got:
        FuzzySystem.builtin(name)  # type: ignore[arg-type]
    assert str(got.value) == str(want.value)
    assert "obstacle_avoidance" in str(got.value)


def _readme_python_blocks(section: str) -> list[str]:
    text = (REPO / "README.md").read_text(encoding="utf-8")
    body = text.split(f"\n## {section}\n", 1)[1].split("\n## ", 1)[0]
    return re.findall(r"```python\n(.*?)```", body, re.S)


@pytest.mark.skipif(not (REPO / "README.md").is_file(), reason="needs the repository checkout")
def test_readme_navigate_block_runs_outside_a_checkout(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    (block,) = _readme_python_blocks("Navigate a cluttered world")
    for path in ("crates/", "scenarios/", "open("):
        assert path not in block.replace("# scenarios/navigate.toml", ""), (
            f"README's navigation block reads a checkout's file ({path})"
        )
    monkeypatch.chdir(tmp_path)
    namespace: dict[str, object] = {"__name__": "readme"}
    exec(compile(block, "README.md", "exec"), namespace)
    rec = namespace["rec"]
    assert isinstance(rec, sim.Recording) and rec.end
    assert "traps" in namespace["result"].tables  # type: ignore[attr-defined]


def test_export_writes_files_that_load(tmp_path: Path) -> None:
    written = data.export(tmp_path)
    assert len(written) == len(data.scenarios()) + 3 * len(data.fuzzy_systems())
    assert sim.Scenario.load(tmp_path / "scenarios" / "goal_loop.toml") == data.scenario(
        "goal_loop"
    )
    fis = FuzzySystem.load(tmp_path / "fuzzy" / "two_sensor_example.fis")
    assert fis.to_string("fis") == data.fuzzy_system("two_sensor_example").to_string("fis")
    (tmp_path / "scenarios" / "goal_loop.toml").write_text("# mine\n")
    with pytest.raises(FileExistsError, match="overwrite=True"):
        data.export(tmp_path)
    assert (tmp_path / "scenarios" / "goal_loop.toml").read_text() == "# mine\n"
    data.export(tmp_path, overwrite=True)
    assert (tmp_path / "scenarios" / "goal_loop.toml").read_text() == data.scenario_text(
        "goal_loop"
    )


def readme_python_block() -> str:
    """The ```python block of README.md's "## Python" section, as `make package-check` takes it
    (ci/readme_python_block.py) to run it in a fresh venv outside the repository."""
    spec = importlib.util.spec_from_file_location("readme_block", REPO / "ci" / "readme_python_block.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    block: str = module.python_block(REPO / "README.md")
    return block


@pytest.mark.skipif(not (REPO / "ci" / "readme_python_block.py").is_file(),
                    reason="needs the repository checkout")
def test_readme_python_block_runs_outside_a_checkout(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    pytest.importorskip("pandas")
    pytest.importorskip("matplotlib")
    block = readme_python_block()
    for path in ("crates/", "scenarios/"):
        assert path not in block, f"README's Python block reads a checkout's file ({path})"
    monkeypatch.chdir(tmp_path)
    exec(compile(block, "README.md", "exec"), {"__name__": "readme"})
    assert (tmp_path / "gains.png").is_file()


# Files a pip user does not have: docstrings may name them only as the source repository's.
_REPO_ONLY = re.compile(r"crates/|scenarios/README\.md|CONVENTIONS\.md|tests/\w+\.rs")


def _docstrings(path: Path) -> list[tuple[str, str]]:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    found = []
    for node in ast.walk(tree):
        if isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)):
            doc = ast.get_docstring(node)
            if doc:
                found.append((getattr(node, "name", "module"), doc))
    return found


@pytest.mark.skipif(not PACKAGE.is_dir(), reason="needs the repository checkout")
def test_docstrings_do_not_send_pip_users_to_missing_files() -> None:
    bad = []
    for path in sorted(PACKAGE.rglob("*.py")):
        for where, doc in _docstrings(path):
            for paragraph in re.split(r"\n\s*\n", doc):
                plain = " ".join(paragraph.split())
                if _REPO_ONLY.search(plain) and "source repository" not in plain:
                    bad.append(f"{path.relative_to(PACKAGE)}:{where}: {paragraph[:80]!r}")
    assert not bad, "docstrings naming files that are not in the wheel:\n" + "\n".join(bad)
