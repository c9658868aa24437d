//! The dialects of the FCL reader and writer, and round trips of the conformance corpus
//! (`data/conformance/`, held-out files included, and fuzzylite's examples) through every
//! format and dialect.
#![cfg(feature = "std")]
#![allow(clippy::float_cmp, clippy::missing_panics_doc, unreachable_pub)]

use std::path::{Path, PathBuf};

use braitenberg_fuzzy::formats::{self, Dialect, ErrorKind, Format, fcl, fis};
use braitenberg_fuzzy::{Definition, FuzzySystem, MembershipFunction as Mf, NoRuleFired};

type Def = Definition<'static, f64>;

const TARGETS: [(Format, Dialect); 5] = [
    (Format::Fis, Dialect::Standard),
    (Format::Fll, Dialect::Standard),
    (Format::Fcl, Dialect::Standard),
    (Format::Fcl, Dialect::Fuzzylite),
    (Format::Fcl, Dialect::JFuzzyLogic),
];

fn data(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("data").join(rel)
}

fn files_under(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            files_under(&path, out);
        } else if Format::from_path(&path).is_some() {
            out.push(path);
        }
    }
}

fn corpus() -> Vec<PathBuf> {
    let mut out = Vec::new();
    files_under(&data("conformance"), &mut out);
    files_under(&data("fuzzylite-examples"), &mut out);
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

fn same(a: &Def, b: &Def) -> bool {
    format!("{a:?}") == format!("{b:?}")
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
            let native = format == Format::Fll
                || dialect == Dialect::Fuzzylite
                || (format == own && dialect == Dialect::Standard);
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
            if format == own && dialect == Dialect::Standard {
                assert!(same(&def, &back), "{what}: read(write(x)) differs from x");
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
    let e = Format::Fis
        .write_dialect(&def, Dialect::Fuzzylite)
        .unwrap_err();
    assert!(e.to_string().contains("dialect `fuzzylite`"), "{e}");
}
