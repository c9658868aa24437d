//! The dialects of the FCL reader and writer, and round trips of the conformance corpus
//! (`data/conformance/`, held-out files included, and fuzzylite's examples) through every
//! format and dialect.
#![cfg(feature = "std")]
#![allow(clippy::float_cmp, clippy::missing_panics_doc, unreachable_pub)]

use std::path::{Path, PathBuf};

use braitenberg_fuzzy::formats::{self, Dialect, ErrorKind, Format, fcl, fis};
use braitenberg_fuzzy::{Definition, FuzzySystem, MembershipFunction as Mf, NoRuleFired};

type Def = Definition<'static, f64>;

/// The fuzz targets' checks and helpers (`as_matlab_writes`, `same_definition`, `iec_shapes`).
#[path = "../fuzz/src/lib.rs"]
#[allow(dead_code)]
mod check;
use check::{as_matlab_writes, iec_shapes, same_definition as same};

const TARGETS: [(Format, Dialect); 6] = [
    (Format::Fis, Dialect::Standard),
    (Format::Fis, Dialect::Fuzzylite),
    (Format::Fll, Dialect::Standard),
    (Format::Fcl, Dialect::Standard),
    (Format::Fcl, Dialect::Fuzzylite),
    (Format::Fcl, Dialect::JFuzzyLogic),
];

fn data(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("data").join(rel)
}

fn corpus() -> Vec<PathBuf> {
    // The files of the formats, in sorted order (READMEs and evaluations left out).
    let mut out = braitenberg_test_support::files_under(&data("conformance"));
    out.extend(braitenberg_test_support::files_under(&data(
        "fuzzylite-examples",
    )));
    out.retain(|p| Format::from_path(p).is_some());
    out.sort();
    out
}

/// Input points over every universe and 5 % beyond (a grid, or a fixed scatter).
fn grid(def: &Def) -> Vec<Vec<f64>> {
    let n = def.inputs.len();
    let per: usize = match n {
        1 => 41,
        2 => 13,
        3 => 6,
        _ => 3,
    };
    let mut out = Vec::new();
    let total = per.pow(n.min(5) as u32);
    for mut k in 0..total {
        let mut p = Vec::new();
        for v in def.inputs.iter() {
            let t = -0.05 + 1.1 * (k % per) as f64 / (per - 1) as f64;
            p.push(v.universe.min * (1.0 - t) + v.universe.max * t);
            k /= per;
        }
        out.push(p);
    }
    out
}

/// The outputs on the grid, bit for bit (errors as NaN).
fn outputs(def: &Def) -> Vec<u64> {
    let mut def = def.clone();
    // FCL has no resolution: compare the sampled (curved) sets at one resolution.
    def.resolution = 2001;
    let points = grid(&def);
    let sys = FuzzySystem::new(def).unwrap();
    let mut out = Vec::new();
    for p in &points {
        match sys.evaluate_to_vec(p) {
            Ok(v) => out.extend(v.iter().map(|x| x.to_bits())),
            Err(_) => out.extend(sys.outputs().iter().map(|_| f64::NAN.to_bits())),
        }
    }
    out
}

/// Every corpus file, read, written in every format and dialect that holds it and read again:
/// a second write and read gives the same system (structurally) and the same outputs bit for
/// bit; the first read-back keeps the outputs bit for bit wherever the target holds every
/// shape by name (FLL, fuzzylite's FCL, the file's own format), and within 1e-9 of the output
/// range where shapes become point lists (standard and jFuzzyLogic FCL: the same function,
/// interpolated in another order).
#[test]
fn corpus_round_trips_through_every_format_and_dialect() {
    let (mut files, mut written, mut exact) = (0, 0, 0);
    for path in corpus() {
        let Ok(def) = formats::load(&path) else {
            continue;
        };
        files += 1;
        let own = Format::from_path(&path).unwrap();
        let before = outputs(&def);
        for (format, dialect) in TARGETS {
            let what = format!("{} -> {format:?} {}", path.display(), dialect.name());
            let Ok(text) = format.write_dialect(&def, dialect) else {
                continue;
            };
            written += 1;
            let back = format
                .read(&text)
                .unwrap_or_else(|e| panic!("{what}: {e}\n{text}"));
            let text2 = format.write_dialect(&back, dialect).unwrap();
            assert_eq!(text, text2, "{what}: the writer is not a fixpoint");
            let back2 = format.read(&text2).unwrap();
            assert!(
                same(&back, &back2),
                "{what}: read(write(read(write(x)))) differs"
            );
            let after = outputs(&back);
            assert_eq!(
                after,
                outputs(&back2),
                "{what}: outputs differ on the second trip"
            );
            // Standard FCL writes named shapes (fuzzylite's export) as point lists: the same
            // function, another structure; the definition is kept where the shapes are IEC's.
            let iec = iec_shapes(&def);
            let native = format == Format::Fll
                || dialect == Dialect::Fuzzylite
                || (format == own && dialect == Dialect::Standard && (own != Format::Fcl || iec));
            if after == before {
                exact += 1;
            } else {
                assert!(!native, "{what}: outputs are not bit-identical");
                let span = def.outputs.iter().map(|o| o.universe.max - o.universe.min);
                let spans: Vec<f64> = span.collect();
                for (k, (a, b)) in before.iter().zip(&after).enumerate() {
                    let (a, b) = (f64::from_bits(*a), f64::from_bits(*b));
                    let s = spans[k % spans.len()];
                    assert!(
                        (a.is_nan() && b.is_nan()) || (a - b).abs() <= 1e-9 * s,
                        "{what}: {a} vs {b}"
                    );
                }
            }
            if format == own && dialect == Dialect::Standard && (own != Format::Fcl || iec) {
                // MATLAB has no rectangle or ramp (fuzzylite's `.fis` has them): they are
                // written as `trapmf` with the same degrees and read back as trapezoids.
                let expected = if own == Format::Fis {
                    as_matlab_writes(&def)
                } else {
                    def.clone()
                };
                assert!(
                    same(&expected, &back),
                    "{what}: read(write(x)) differs from x"
                );
            }
        }
    }
    eprintln!("{files} files, {written} written, {exact} bit-identical");
    assert!(files >= 60, "only {files} corpus files read");
}

fn conformance(rel: &str) -> String {
    std::fs::read_to_string(data(&format!("conformance/{rel}"))).unwrap()
}

#[test]
fn fuzzylite_fcl_export_reads_with_its_shapes_defaults_and_rules() {
    let def = fcl::read(&conformance("fuzzylite_export_tipper.fcl")).unwrap();
    assert_eq!(&*def.name, "tipper");
    assert!(
        matches!(def.inputs[0].terms[0].membership, Mf::Gaussian { mean, sigma } if mean == 0.0 && sigma == 1.5)
    );
    assert!(
        matches!(def.inputs[1].terms[0].membership, Mf::Trapezoid { a, .. } if a == f64::NEG_INFINITY)
    );
    assert_eq!(def.outputs[0].no_rule_fired, NoRuleFired::Error);
    assert_eq!(def.rules.len(), 3);
    assert_eq!(def.rules[1].weight, 0.5);
    let sugeno = fcl::read(&conformance("fuzzylite_export_sugeno.fcl")).unwrap();
    let o = &sugeno.outputs[0];
    assert!(o.defuzzifier.is_sugeno());
    assert!(matches!(o.terms[0].membership, Mf::Constant { value } if value == 1.5));
    // `Linear 1 1` over two inputs: the constant term is 0.
    assert!(
        matches!(&o.terms[2].membership, Mf::Linear { coefficients } if coefficients.len() == 3 && coefficients[2] == 0.0)
    );
}

#[test]
fn fuzzylite_and_matlab_fis_keys_and_comments_read() {
    let def = fis::read(&conformance("fuzzylite_export_heater.fis")).unwrap();
    assert_eq!(def.rules.len(), 4);
    assert!(matches!(
        def.outputs[0].terms[0].membership,
        Mf::Rectangle { .. }
    ));
    assert!(
        matches!(def.inputs[0].terms[0].membership, Mf::Ramp { start, end } if start == 20.0 && end == 0.0)
    );
    fis::read(&conformance("matlab_r2018b.fis")).unwrap();
    let custom = conformance("matlab_r2018b.fis").replace("AndMethod='min'", "AndMethod='myand'");
    let e = fis::read(&custom).unwrap_err();
    assert_eq!(e.kind, ErrorKind::Unsupported);
    assert!(e.to_string().contains("AndMethod 'myand'"), "{e}");
    assert!(e.line > 0 && e.column > 0, "{e}");
    let custom = conformance("matlab_r2018b.fis").replace("'gaussmf',[1.5 0]", "'mymf',[1.5 0]");
    let e = fis::read(&custom).unwrap_err();
    assert!(
        e.to_string().contains("membership function type 'mymf'"),
        "{e}"
    );
}

#[test]
fn jfuzzylogic_fcl_reads_its_functions_and_placements() {
    let def = fcl::read(&conformance("jfuzzylogic_tipper.fcl")).unwrap();
    // `gbell a b mean`, `sigm gain center`.
    assert!(
        matches!(def.inputs[0].terms[1].membership, Mf::Bell { width, slope, center } if width == 2.0 && slope == 4.0 && center == 5.0)
    );
    assert!(
        matches!(def.inputs[0].terms[2].membership, Mf::Sigmoid { slope, center } if slope == 2.0 && center == 8.0)
    );
    // The RANGE given with the declaration.
    assert_eq!(
        (def.inputs[1].universe.min, def.inputs[1].universe.max),
        (0.0, 10.0)
    );
}

/// What cannot be mapped exactly is refused by name, with its line and column.
#[test]
fn inexact_dialect_constructs_are_refused_by_name() {
    let base = conformance("jfuzzylogic_tipper.fcl");
    let cases = [
        (
            "TERM poor := gauss 0 1.5;",
            "TERM poor := cosine 2 0;",
            "cosine",
        ),
        (
            "TERM poor := gauss 0 1.5;",
            "TERM poor := dsigm 2 1 1 5;",
            "dsigm 2 1 1 5",
        ),
        (
            "TERM poor := gauss 0 1.5;",
            "TERM poor := trape 0 0 1 3;",
            "trape 0 0 1 3 of an input",
        ),
        (
            "TERM poor := gauss 0 1.5;",
            "TERM poor := Concave 1 2;",
            "term class `Concave`",
        ),
        (
            "TERM poor := gauss 0 1.5;",
            "TERM poor := Triangle 0 1 2 0.5;",
            "height 0.5",
        ),
        (
            "TERM poor := gauss 0 1.5;",
            "TERM poor := singletons (1, 0.5);",
            "`singletons`",
        ),
        (
            "TERM poor := gauss 0 1.5;",
            "TERM poor := Function sin x;",
            "term class `Function`",
        ),
        ("METHOD : COG;", "METHOD : MM;", "METHOD MM"),
        ("ACCU : MAX;", "ACCU : NSUM;", "ACCU : NSUM"),
        ("ACCU : MAX;", "ACCU : SUM;", "ACCU : SUM"),
        (
            "DEFAULT := 0;",
            "DEFAULT := nan | NC;",
            "DEFAULT := nan | NC",
        ),
        ("AND : MIN;", "AND : HAMACHER;", "AND : HAMACHER"),
    ];
    for (from, to, named) in cases {
        let text = base.replacen(from, to, 1);
        assert_ne!(text, base, "{from}");
        let e = fcl::read(&text).unwrap_err();
        assert_eq!(e.kind, ErrorKind::Unsupported, "{to}: {e}");
        assert!(e.to_string().contains(named), "{to}: {e}");
        assert!(e.line > 0 && e.column > 0, "{to}: {e}");
    }
}

/// The fuzzylite dialect puts ACCU in DEFUZZIFY (fuzzylite refuses it in a RULEBLOCK), uses
/// fuzzylite's keywords and rule text, and keeps what the standard cannot hold.
#[test]
fn fuzzylite_dialect_is_what_fuzzylites_importer_reads() {
    let def = fcl::read(&conformance("fuzzylite_export_tipper.fcl")).unwrap();
    let text = fcl::write_dialect(&def, Dialect::Fuzzylite).unwrap();
    let mut block = "";
    for line in text.lines().map(str::trim) {
        if ["FUZZIFY", "DEFUZZIFY", "RULEBLOCK"]
            .iter()
            .any(|b| line.starts_with(b))
        {
            block = line.split(' ').next().unwrap();
        }
        if line.starts_with("ACCU") {
            assert_eq!(block, "DEFUZZIFY", "{text}");
        }
        assert!(
            !line.contains("(*"),
            "fuzzylite has no (* *) comments\n{text}"
        );
    }
    assert!(text.contains("TERM poor := Gaussian 0 1.5;"), "{text}");
    assert!(text.contains("DEFAULT := nan;"), "{text}");
    assert!(
        text.contains(
            "RULE 2 : if service is good and food is not very rancid then tip is average with 0.5;"
        ),
        "{text}"
    );
    let standard = fcl::write(&def);
    assert!(standard.is_err(), "a Gaussian has no IEC point list");
    let jfl = fcl::write_dialect(&def, Dialect::JFuzzyLogic).unwrap_err();
    assert!(
        jfl.to_string().contains("nan") || jfl.to_string().contains("Error"),
        "{jfl}"
    );
    assert_eq!(Dialect::from_name("FuzzyLite"), Some(Dialect::Fuzzylite));
    let e = Format::Fll
        .write_dialect(&def, Dialect::Fuzzylite)
        .unwrap_err();
    assert!(e.to_string().contains("dialect `fuzzylite`"), "{e}");
    let e = Format::Fis
        .write_dialect(&def, Dialect::JFuzzyLogic)
        .unwrap_err();
    assert!(e.to_string().contains("dialect `jfuzzylogic`"), "{e}");
}

/// fuzzylite 6's own evaluations of the files it exported (`data/conformance/fuzzylite6/`,
/// made by `regenerate.py` there with Debian's fuzzylite 6.0 tool): `NAME.fis.fld` holds the
/// grid and fuzzylite's outputs for `NAME.fis` with its integral defuzzifiers at
/// `FUZZYLITE6_RESOLUTION` samples. Each export is read by this crate (curved sets sampled at the
/// same resolution) and must agree within the stated bound of each output's range.
const FUZZYLITE6_RESOLUTION: usize = 100_000;

/// The bound for an export (of each output's range), and why. Sampling: fuzzylite's centroid
/// of a piecewise-linear set on 100 000 samples is within about 1e-10 of the exact one (this
/// crate integrates it exactly), curved sets are sampled the same way on both sides, Sugeno
/// outputs differ by rounding only. fuzzylite 6 also skips every rule whose activation is at
/// most 1e-6 (`Rule::trigger`: `Op::isGt(degree, 0.0)` with its tolerance 1e-6; pyfuzzylite 8
/// and this crate do not): where Gaussian or bell terms give such tiny degrees the outputs
/// differ by those rules' share (`python/tests/test_fuzzylite_tool.py` checks that pyfuzzylite
/// with `activation: Threshold > 0.000001` reproduces fuzzylite 6 there).
fn fuzzylite6_bound(name: &str) -> (f64, &'static str) {
    match name {
        "mamdani_tipper" => (
            1e-6,
            "rules below fuzzylite 6's 1e-6 activation (Gaussian terms)",
        ),
        "heldout/sugeno_invkine1" => (
            2e-3,
            "rules below fuzzylite 6's 1e-6 activation (bell terms, outputs far beyond the range)",
        ),
        "heldout/sugeno_tanksg" => (
            1e-5,
            "rules below fuzzylite 6's 1e-6 activation (Gaussian terms)",
        ),
        _ => (1e-8, "sampling (centroid on 100 000 samples) and rounding"),
    }
}

/// Exports this crate refuses by name, and the name: none since the `.fis` reader maps
/// fuzzylite's hedge fractions (`-2.300` in `heldout/investment_portfolio.fis` is `not
/// extremely` of the second term; the held-out set found it, refused by name until then).
const FUZZYLITE6_REFUSED: [(&str, &str); 0] = [];

fn fld_number(s: &str) -> f64 {
    match s {
        "nan" | "-nan" | "NaN" => f64::NAN,
        _ => s
            .parse()
            .unwrap_or_else(|_| panic!("not a number in an FLD table: {s}")),
    }
}

#[test]
fn fuzzylite6_exports_agree_with_fuzzylites_evaluation() {
    let dir = data("conformance/fuzzylite6");
    let mut files = braitenberg_test_support::files_under(&dir);
    files.retain(|p| Format::from_path(p).is_some());
    assert!(
        files.len() >= 40,
        "only {} fuzzylite 6 exports",
        files.len()
    );
    for path in files {
        let rel = path
            .strip_prefix(&dir)
            .unwrap()
            .to_string_lossy()
            .replace('\\', "/");
        let stem = rel.rsplit_once('.').unwrap().0.to_string();
        if let Some(named) = FUZZYLITE6_REFUSED.iter().find(|r| r.0 == rel).map(|r| r.1) {
            let e = formats::load(&path).unwrap_err();
            assert_eq!(e.kind, ErrorKind::Unsupported, "{rel}: {e}");
            assert!(e.to_string().contains(named), "{rel}: {e}");
            continue;
        }
        let mut def = formats::load(&path).unwrap_or_else(|e| panic!("{rel}: {e}"));
        def.resolution = FUZZYLITE6_RESOLUTION;
        let fld = std::fs::read_to_string(format!("{}.fld", path.display())).unwrap();
        let mut lines = fld.lines().filter(|l| !l.trim().is_empty());
        let header: Vec<&str> = lines.next().unwrap().split_whitespace().collect();
        let n_in = def.inputs.len();
        let names: Vec<&str> = def
            .inputs
            .iter()
            .map(|v| &*v.name)
            .chain(def.outputs.iter().map(|o| &*o.name))
            .collect();
        assert_eq!(header, names, "{rel}: the table's columns");
        let (bound, why) = fuzzylite6_bound(&stem);
        let sys = FuzzySystem::new(def.clone()).unwrap();
        let mut worst = 0.0_f64;
        for line in lines {
            let row: Vec<f64> = line.split_whitespace().map(fld_number).collect();
            let ours: Vec<f64> = match sys.evaluate_to_vec(&row[..n_in]) {
                Ok(v) => v,
                Err(_) => vec![f64::NAN; def.outputs.len()],
            };
            for (k, o) in def.outputs.iter().enumerate() {
                let (theirs, mine) = (row[n_in + k], ours[k]);
                assert_eq!(
                    theirs.is_nan(),
                    mine.is_nan(),
                    "{rel} `{}` at {:?}: fuzzylite {theirs}, ours {mine}",
                    o.name,
                    &row[..n_in]
                );
                if !theirs.is_nan() {
                    worst = worst.max((theirs - mine).abs() / (o.universe.max - o.universe.min));
                }
            }
        }
        eprintln!(
            "{rel}: max deviation {worst:.1e} of the output range (bound {bound:.0e}: {why})"
        );
        assert!(
            worst <= bound,
            "{rel}: {worst:.3e} over the stated {bound:.0e} ({why})"
        );
    }
}

/// fuzzylite's `.fis` hedges (its `FisImporter`/`FisExporter`: the fraction of a rule index,
/// `.01` seldom, `.05` somewhat, `.2` very, `.3` extremely, `.4` very very, `.99` any; a
/// negative index adds `not`, outermost) read and write in the fuzzylite dialect; MATLAB's
/// dialect and MATLAB files refuse them by name.
#[test]
fn fuzzylite_fis_hedges_read_and_write_as_index_fractions() {
    use braitenberg_fuzzy::formats::fll;
    let text = "Engine: h\n\
        InputVariable: a\n  range: 0 1\n  term: low Triangle -0.5 0 1\n  term: high Triangle 0 1 1.5\n\
        InputVariable: b\n  range: 0 1\n  term: low Ramp 1 0\n  term: high Ramp 0 1\n\
        OutputVariable: y\n  range: 0 1\n  aggregation: Maximum\n  defuzzifier: Centroid 100\n  default: nan\n\
        \x20 term: t1 Triangle 0 0.2 0.4\n  term: t2 Triangle 0.2 0.4 0.6\n  term: t3 Triangle 0.4 0.6 0.8\n\
        RuleBlock: r\n  conjunction: AlgebraicProduct\n  disjunction: Maximum\n  implication: Minimum\n\
        \x20 rule: if a is seldom low and b is not somewhat high then y is t1\n\
        \x20 rule: if a is very high or b is not very low then y is t2\n\
        \x20 rule: if a is extremely low and b is not extremely high then y is t3\n\
        \x20 rule: if a is very very high and b is any then y is t1 with 0.5\n\
        \x20 rule: if a is not any then y is t2\n";
    let def = fll::read(text).unwrap();
    let e = fis::write(&def).unwrap_err();
    assert_eq!(e.kind, ErrorKind::Unsupported, "{e}");
    assert!(e.to_string().contains("hedge `seldom` on `a`"), "{e}");
    let out = fis::write_dialect(&def, Dialect::Fuzzylite).unwrap();
    let rules: Vec<&str> = out
        .lines()
        .skip_while(|l| *l != "[Rules]")
        .skip(1)
        .collect();
    assert_eq!(
        rules,
        [
            "1.01 -2.05, 1 (1) : 1",
            "2.2 -1.2, 2 (1) : 2",
            "1.3 -2.3, 3 (1) : 1",
            "2.4 0.99, 1 (0.5) : 1",
            "-0.99 0, 2 (1) : 1",
        ],
        "{out}"
    );
    assert!(out.contains("Version=6.0"), "{out}");
    let back = fis::read(&out).unwrap();
    assert_eq!(outputs(&def), outputs(&back));
    // fuzzylite writes three decimals; `any` with a term is a rule fuzzylite cannot load;
    // consequent hedges (activation degree in fuzzylite) and unknown fractions are refused.
    let three = out.replace("1.3 -2.3, 3", "1.300 -2.300, 3.000");
    assert_eq!(outputs(&fis::read(&three).unwrap()), outputs(&back));
    for (bad, named) in [
        (
            "2.4 1.99, 1 (0.5)",
            "index 1.99 (fuzzylite's hedge `any` with a term)",
        ),
        ("1.3 -2.3, 3.3 (1)", "hedge `extremely` in a consequent"),
        ("1.3 -2.3, -3 (1)", "hedge `not` in a consequent"),
        (
            "1.3 -2.3, -3.05 (1)",
            "hedge `not somewhat` in a consequent",
        ),
        ("1.3 -2.7, 3 (1)", "index -2.7"),
    ] {
        let old = if bad.starts_with("2.4") {
            "2.4 0.99, 1 (0.5)"
        } else {
            "1.3 -2.3, 3 (1)"
        };
        let e = fis::read(&out.replace(old, bad)).unwrap_err();
        assert_eq!(e.kind, ErrorKind::Unsupported, "{e}");
        assert!(e.to_string().contains(named), "{bad}: {e}");
    }
    // A MATLAB file (Version 2.0) does not have them.
    let e = fis::read(&out.replace("Version=6.0", "Version=2.0")).unwrap_err();
    assert!(
        e.to_string()
            .contains("index 1.01 (fuzzylite's hedge `seldom`)"),
        "{e}"
    );
    // The engine's cube (`Extremely`) is no fuzzylite hedge.
    let mut cube = fll::read(&text.replace("extremely low", "very low")).unwrap();
    let mut rules = cube.rules.to_vec();
    let mut nodes = rules[2].antecedent.to_vec();
    for n in &mut nodes {
        if *n == braitenberg_fuzzy::Node::Hedge(braitenberg_fuzzy::Hedge::Very) {
            *n = braitenberg_fuzzy::Node::Hedge(braitenberg_fuzzy::Hedge::Extremely);
        }
    }
    rules[2].antecedent = nodes.into();
    cube.rules = rules.into();
    let e = fis::write_dialect(&cube, Dialect::Fuzzylite).unwrap_err();
    assert!(e.to_string().contains("it has no cube"), "{e}");
}

/// IEC 61131-7 has no hedges: in FCL a term may be called `any` or `very`, and a rule
/// that ends on that word names the term; fuzzylite's `x IS any` (no such term) stays the hedge.
/// (Found by the `fis` fuzz target: a `.fis` term `any` written to FCL read back as the hedge.)
#[test]
fn fcl_term_names_that_are_hedge_words_are_terms() {
    use braitenberg_fuzzy::format_rule;
    let text = |terms: &str, rule: &str| {
        format!(
            "FUNCTION_BLOCK h\nVAR_INPUT x : REAL; END_VAR\nVAR_OUTPUT y : REAL; END_VAR\n\
             FUZZIFY x\n{terms}RANGE := (0 .. 1);\nEND_FUZZIFY\n\
             DEFUZZIFY y\nTERM t := (0, 0) (0.5, 1) (1, 0);\nMETHOD : COG;\nDEFAULT := 0;\n\
             RANGE := (0 .. 1);\nEND_DEFUZZIFY\n\
             RULEBLOCK r\nAND : MIN;\nACT : MIN;\nACCU : MAX;\nRULE 1 : IF {rule} THEN y IS t;\nEND_RULEBLOCK\n\
             END_FUNCTION_BLOCK\n"
        )
    };
    // At x = 0 the terms `any`, `not` and `very` are 0 (the rule does not fire: DEFAULT 0),
    // the hedge `any` is 1 (the rule fires: y = 0.5, the centroid of t).
    let at_zero = |def: &Def| -> (String, f64) {
        let sys = FuzzySystem::new(def.clone()).unwrap();
        let rule = format_rule(&sys.rules()[0], sys.inputs(), sys.outputs());
        (rule, sys.evaluate_to_vec(&[0.0]).unwrap()[0])
    };
    // (`NOT` is a keyword: no term can be called `not`.)
    let named =
        "TERM low := (0, 1) (1, 0);\nTERM any := (0, 0) (1, 1);\nTERM very := (0, 0) (1, 1);\n";
    for (rule, expected, y) in [
        ("x IS any", "if x is any then y is t", 0.0),
        ("x IS very", "if x is very then y is t", 0.0),
        ("x IS NOT any", "if x is not any then y is t", 0.5),
        ("x IS very low", "if x is very low then y is t", 0.5),
    ] {
        let def = fcl::read(&text(named, rule)).unwrap_or_else(|e| panic!("{rule}: {e}"));
        let (got, value) = at_zero(&def);
        assert_eq!((got.as_str(), value), (expected, y), "{rule}");
        // IEC's own text has no hedges; fuzzylite's dialect writes them.
        let again = Format::Fcl.write_dialect(&def, Dialect::Fuzzylite).unwrap();
        let back = fcl::read(&again).unwrap();
        assert!(same(&def, &back), "{rule}\n{again}");
        assert_eq!(at_zero(&back).1, y, "{rule}\n{again}");
    }
    // Without a term of that name, fuzzylite's `x IS any` is the hedge: it fires everywhere.
    let def = fcl::read(&text("TERM low := (0, 1) (1, 0);\n", "x IS any")).unwrap();
    assert_eq!(at_zero(&def).1, 0.5);
}
