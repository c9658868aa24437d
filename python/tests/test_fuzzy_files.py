"""FuzzySystem.load / save / from_string / to_string: .fis, .fll and .fcl from Python."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

import braitenberg
from braitenberg.fuzzy import FuzzySystem, ParseError, thesis

THESIS_DIR = Path(__file__).resolve().parents[2] / "crates" / "fuzzy" / "data" / "thesis"
SYSTEMS = ("two_sensor_example", "obstacle_avoidance", "move_to_goal",
           "move_to_goal_clear_ahead", "wall_following")
FORMATS = ("fis", "fll", "fcl")


def grid(system: FuzzySystem, n: int = 200, seed: int = 7) -> np.ndarray:
    """``n`` random input rows inside the universes, plus each universe's corners."""
    rng = np.random.default_rng(seed)
    lo = np.array([u[0] for u in system.inputs.values()])
    hi = np.array([u[1] for u in system.inputs.values()])
    rows = lo + (hi - lo) * rng.random((n, len(lo)))
    return np.vstack([rows, lo, hi, (lo + hi) / 2])


def assert_same_outputs(a: FuzzySystem, b: FuzzySystem) -> None:
    assert list(a.inputs) == list(b.inputs) and list(a.outputs) == list(b.outputs)
    x = grid(a)
    np.testing.assert_allclose(a.evaluate_array(x), b.evaluate_array(x), rtol=0, atol=1e-9)


@pytest.mark.parametrize("fmt", FORMATS)
@pytest.mark.parametrize("name", SYSTEMS)
def test_thesis_files_evaluate_like_the_thesis_systems(name: str, fmt: str) -> None:
    loaded = FuzzySystem.load(THESIS_DIR / f"{name}.{fmt}")
    assert loaded.name == name
    assert_same_outputs(loaded, getattr(thesis, name)())


def test_two_sensor_file_gives_the_thesis_value() -> None:
    for fmt in FORMATS:
        s = FuzzySystem.load(str(THESIS_DIR / f"two_sensor_example.{fmt}"))
        assert s.evaluate(left=8.0, right=20.0)["steer"] == pytest.approx(-0.8686, abs=5e-4)


@pytest.mark.parametrize("fmt", FORMATS)
@pytest.mark.parametrize("name", SYSTEMS)
def test_round_trips(name: str, fmt: str, tmp_path: Path) -> None:
    system = getattr(thesis, name)()
    text = system.to_string(fmt)
    assert system.to_string("." + fmt.upper()) == text  # the name is case- and dot-blind
    back = FuzzySystem.from_string(text, fmt)
    assert_same_outputs(back, system)
    assert back.to_string(fmt) == text  # writing what was read gives the same text
    path = tmp_path / f"{name}.{fmt}"
    system.save(path)
    assert path.read_text(encoding="utf-8") == text
    assert_same_outputs(FuzzySystem.load(path), system)
    # The upper-case extension names the same format.
    upper = tmp_path / f"{name}.{fmt.upper()}"
    system.save(str(upper))
    assert upper.read_text(encoding="utf-8") == text


def test_a_system_read_from_a_file_round_trips_exactly() -> None:
    # The writer may spell a shape differently (a ramp becomes MATLAB's trapmf), but what was
    # read once comes back equal.
    for name in SYSTEMS:
        for fmt in FORMATS:
            once = FuzzySystem.load(THESIS_DIR / f"{name}.{fmt}")
            assert FuzzySystem.from_string(once.to_string(fmt), fmt) == once, (name, fmt)


def test_conversion_between_formats(tmp_path: Path) -> None:
    src = FuzzySystem.load(THESIS_DIR / "wall_following.fll")
    src.save(tmp_path / "w.fis")
    FuzzySystem.load(tmp_path / "w.fis").save(tmp_path / "w.fcl")
    assert_same_outputs(FuzzySystem.load(tmp_path / "w.fcl"), thesis.wall_following())


def test_parse_error_has_line_and_column(tmp_path: Path) -> None:
    text = (THESIS_DIR / "two_sensor_example.fis").read_text(encoding="utf-8")
    lines = text.splitlines()
    k = next(i for i, ln in enumerate(lines) if ln.startswith("Range="))
    lines[k] = "Range=[0 twenty]"
    bad = "\n".join(lines) + "\n"
    with pytest.raises(ParseError) as e:
        FuzzySystem.from_string(bad, "fis")
    err = e.value
    assert isinstance(err, braitenberg.DefinitionError) and isinstance(err, ValueError)
    assert err.kind == "syntax" and err.format == "fis"
    assert err.line == k + 1
    assert err.column == lines[k].index("twenty") + 1
    assert "twenty" in err.found and err.path is None
    assert f"line {k + 1}, column {err.column}" in str(err)
    path = tmp_path / "bad.fis"
    path.write_text(bad, encoding="utf-8")
    with pytest.raises(ParseError) as e:
        FuzzySystem.load(path)
    assert e.value.line == k + 1 and e.value.path == str(path)
    assert str(e.value).startswith(f"{path}: ")


def test_parse_errors_of_fll_and_fcl() -> None:
    with pytest.raises(ParseError) as e:
        FuzzySystem.from_string("Engine: x\nInputVariable: a\n  range: 0 zero\n", "fll")
    assert e.value.format == "fll" and e.value.line == 3 and e.value.column > 0
    with pytest.raises(ParseError) as e:
        FuzzySystem.from_string("FUNCTION_BLOCK x\nVAR_INPUT\n  a : REAL\n", "fcl")
    assert e.value.format == "fcl" and e.value.line >= 3
    with pytest.raises(ParseError) as e:
        FuzzySystem.from_string("", "fis")
    assert e.value.format == "fis"


def test_unsupported_construct_when_reading() -> None:
    text = thesis.two_sensor_example().to_string("fis")
    lines = text.splitlines()
    k = lines.index("DefuzzMethod='centroid'")
    lines[k] = "DefuzzMethod='xyz'"
    with pytest.raises(ParseError) as e:
        FuzzySystem.from_string("\n".join(lines), "fis")
    assert e.value.kind == "unsupported" and e.value.construct == "DefuzzMethod 'xyz'"
    assert (e.value.line, e.value.column) == (k + 1, len("DefuzzMethod=") + 1)
    assert "centroid" in e.value.reason and e.value.expected == e.value.reason


def test_binary_input_is_a_parse_error(tmp_path: Path) -> None:
    path = tmp_path / "bin.fll"
    path.write_bytes(b"Engine: x\n\xff\xfe\x00")
    with pytest.raises(ParseError) as e:
        FuzzySystem.load(path)
    assert e.value.line == 2 and e.value.path == str(path)


def test_unknown_extension_and_format(tmp_path: Path) -> None:
    system = thesis.two_sensor_example()
    other = tmp_path / "system.xml"
    other.write_text("<fis/>", encoding="utf-8")
    for call in (lambda: FuzzySystem.load(other), lambda: system.save(other)):
        with pytest.raises(braitenberg.InputError, match=r"system\.xml.*\.fis, \.fll or \.fcl"):
            call()
    assert other.read_text(encoding="utf-8") == "<fis/>"  # save refused before writing
    with pytest.raises(braitenberg.InputError, match="no extension"):
        system.save(tmp_path / "system")
    with pytest.raises(ValueError, match='unknown fuzzy file format "json"; use "fis"'):
        system.to_string("json")
    with pytest.raises(ValueError, match='unknown fuzzy file format "matlab"'):
        FuzzySystem.from_string("", "matlab")


def test_missing_file_and_folder(tmp_path: Path) -> None:
    missing = tmp_path / "missing.fis"
    with pytest.raises(FileNotFoundError) as e:
        FuzzySystem.load(missing)
    assert e.value.filename == str(missing) and str(missing) in str(e.value)
    with pytest.raises(FileNotFoundError) as e:
        thesis.wall_following().save(tmp_path / "no" / "such" / "w.fll")
    assert "w.fll" in str(e.value)
    folder = tmp_path / "folder.fis"
    folder.mkdir()
    with pytest.raises(IsADirectoryError):
        FuzzySystem.load(folder)


def test_unsupported_construct_when_writing() -> None:
    # FCL cannot express this system exactly (it has no out-of-range policy, and writes
    # point-list shapes only).
    from braitenberg.fuzzy import Gaussian, Triangle, Variable

    s = FuzzySystem.build(
        name="g", inputs=[Variable("x", (0, 1), terms={"mid": Gaussian(0.5, 0.1)})],
        outputs=[Variable("y", (0, 1), terms={"lo": Triangle(0, 0, 1)})],
        rules=["if x is mid then y is lo"])
    with pytest.raises(braitenberg.DefinitionError) as e:
        s.to_string("fcl")
    assert e.value.kind == "unsupported" and e.value.format == "fcl"
    assert not isinstance(e.value, ParseError)
    assert e.value.construct and e.value.construct in str(e.value)
    assert e.value.reason in str(e.value) and e.value.path is None
    # ... while MATLAB's format has gaussmf.
    assert_same_outputs(FuzzySystem.from_string(s.to_string("fis"), "fis"), s)


def test_pathlike_and_str_paths(tmp_path: Path) -> None:
    s = thesis.move_to_goal()
    s.save(os.fspath(tmp_path / "m.fll"))
    assert_same_outputs(FuzzySystem.load(os.fspath(tmp_path / "m.fll")), s)


CONFORMANCE_DIR = THESIS_DIR.parent / "conformance"


@pytest.mark.parametrize("dialect", ["standard", "fuzzylite", "jfuzzylogic"])
def test_fcl_dialects_round_trip(tmp_path: Path, dialect: str) -> None:
    src = FuzzySystem.load(THESIS_DIR / "obstacle_avoidance.fll")
    text = src.to_string("fcl", dialect=dialect)
    assert_same_outputs(FuzzySystem.from_string(text, "fcl"), src)
    src.save(tmp_path / "o.fcl", dialect=dialect)
    assert (tmp_path / "o.fcl").read_text(encoding="utf-8") == text
    if dialect == "fuzzylite":
        # fuzzylite refuses ACCU in a RULEBLOCK: it goes into each DEFUZZIFY block.
        rule_block = text[text.index("RULEBLOCK"):]
        assert "ACCU" not in rule_block and "ACCU : MAX;" in text


def test_fcl_dialect_errors() -> None:
    src = FuzzySystem.load(CONFORMANCE_DIR / "fuzzylite_export_tipper.fcl")
    with pytest.raises(braitenberg.InputError, match="unknown FCL dialect"):
        src.to_string("fcl", dialect="matlab")
    with pytest.raises(braitenberg.DefinitionError, match="dialect `fuzzylite`"):
        src.to_string("fll", dialect="fuzzylite")
    with pytest.raises(braitenberg.DefinitionError, match="dialect `jfuzzylogic`"):
        src.to_string("fis", dialect="jfuzzylogic")
    # fuzzylite's own .fis (hedges as index fractions, Version=6.0)
    assert "Version=6.0" in src.to_string("fis", dialect="fuzzylite")
    # Gaussians have no IEC point list; fuzzylite's dialect names them.
    with pytest.raises(braitenberg.DefinitionError, match="point lists and singletons"):
        src.to_string("fcl")
    assert "TERM poor := Gaussian 0 1.5;" in src.to_string("fcl", dialect="fuzzylite")


def test_cli_convert_dialect(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from braitenberg import cli

    out = tmp_path / "t.fcl"
    src = str(CONFORMANCE_DIR / "jfuzzylogic_tipper.fcl")
    assert cli.main(["fuzzy", "convert", src, str(out), "--dialect", "fuzzylite"]) == 0
    assert "ACCU : MAX;" in out.read_text(encoding="utf-8")
    assert_same_outputs(FuzzySystem.load(out), FuzzySystem.load(src))
    assert cli.main(["fuzzy", "convert", src, str(tmp_path / "t.fis"), "--dialect",
                     "fuzzylite"]) != 0
    assert "--dialect fuzzylite is for .fcl files" in capsys.readouterr().err
