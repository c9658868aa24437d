//! Evaluate or convert fuzzy systems stored as MATLAB `.fis`, fuzzylite `.fll` or IEC 61131-7
//! `.fcl` files.
//!
//! ```text
//! cargo run -p braitenberg-fuzzy --example fuzzy_file -- eval FILE x=1 y=2
//! cargo run -p braitenberg-fuzzy --example fuzzy_file -- eval FILE --csv inputs.csv
//! cargo run -p braitenberg-fuzzy --example fuzzy_file -- convert IN OUT
//! ```
//!
//! `eval` with `name=value` pairs prints one `output=value` line per output. With `--csv`, the
//! file's header names the inputs (any order, every input once) and each row is one evaluation;
//! the result is the same CSV with one column per output appended (empty when the evaluation
//! fails, with the error on stderr). `--resolution N` samples curved sets at N points instead of
//! the file's resolution (FCL has none: the engine's default). `convert` picks both formats by
//! the file extensions.

/// The CLI (the file formats need the library's `std` feature).
#[cfg(feature = "std")]
mod cli {
    use std::io::Write;
    use std::process::ExitCode;

    use braitenberg_fuzzy::FuzzySystem;
    use braitenberg_fuzzy::formats;

    const USAGE: &str = "usage:
      fuzzy_file eval FILE [--resolution N] name=value ...
      fuzzy_file eval FILE [--resolution N] --csv INPUTS.csv
      fuzzy_file convert IN OUT [--dialect standard|fuzzylite|jfuzzylogic]
    FILE, IN and OUT end in .fis (MATLAB), .fll (fuzzylite) or .fcl (IEC 61131-7); --dialect
    picks the dialect of an FCL or .fis OUT (.fis: standard or fuzzylite).";

    pub(crate) fn main() -> ExitCode {
        let args: Vec<String> = std::env::args().skip(1).collect();
        match run(&args) {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                let _ = writeln!(std::io::stderr(), "error: {e}");
                ExitCode::FAILURE
            }
        }
    }

    fn run(args: &[String]) -> Result<(), String> {
        match args.first().map(String::as_str) {
            Some("eval") if args.len() >= 2 => {
                let mut def = formats::load(&args[1]).map_err(|e| e.to_string())?;
                let mut rest = &args[2..];
                if rest.first().map(String::as_str) == Some("--resolution") {
                    let n = rest.get(1).ok_or_else(|| String::from(USAGE))?;
                    def.resolution = n
                        .parse()
                        .map_err(|_| format!("--resolution `{n}`: expected a whole number"))?;
                    rest = &rest[2..];
                }
                let sys = FuzzySystem::new(def).map_err(|e| e.to_string())?;
                if rest.first().map(String::as_str) == Some("--csv") {
                    let path = rest.get(1).ok_or_else(|| String::from(USAGE))?;
                    eval_csv(&sys, path)
                } else {
                    eval_pairs(&sys, rest)
                }
            }
            Some("convert") if args.len() == 3 || (args.len() == 5 && args[3] == "--dialect") => {
                let dialect = match args.get(4) {
                    Some(name) => formats::Dialect::from_name(name)
                        .ok_or_else(|| format!("unknown dialect `{name}`\n{USAGE}"))?,
                    None => formats::Dialect::Standard,
                };
                let def = formats::load(&args[1]).map_err(|e| e.to_string())?;
                formats::save_dialect(&args[2], &def, dialect).map_err(|e| e.to_string())
            }
            _ => Err(String::from(USAGE)),
        }
    }

    fn eval_pairs(sys: &FuzzySystem<'static, f64>, pairs: &[String]) -> Result<(), String> {
        let mut inputs = vec![f64::NAN; sys.inputs().len()];
        for p in pairs {
            let (name, value) = p
                .split_once('=')
                .ok_or_else(|| format!("`{p}`: give inputs as name=value"))?;
            let i = sys.input_index(name).ok_or_else(|| {
                format!(
                    "`{name}` is not an input; the inputs are {}",
                    input_names(sys)
                )
            })?;
            inputs[i] = value
                .parse()
                .map_err(|_| format!("`{value}` (for `{name}`) is not a number"))?;
        }
        if let Some(i) = inputs.iter().position(|v| v.is_nan()) {
            return Err(format!(
                "missing a value for input `{}`",
                sys.inputs()[i].name
            ));
        }
        let out = sys.evaluate_to_vec(&inputs).map_err(|e| e.to_string())?;
        let mut stdout = std::io::stdout().lock();
        for (v, x) in sys.outputs().iter().zip(out) {
            writeln!(stdout, "{}={x}", v.name).map_err(|e| e.to_string())?;
        }
        Ok(())
    }

    fn input_names(sys: &FuzzySystem<'static, f64>) -> String {
        sys.inputs()
            .iter()
            .map(|v| v.name.to_string())
            .collect::<Vec<_>>()
            .join(", ")
    }

    fn eval_csv(sys: &FuzzySystem<'static, f64>, path: &str) -> Result<(), String> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))?;
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty());
        let (_, header) = lines.next().ok_or_else(|| format!("{path}: empty file"))?;
        let cols: Vec<&str> = header.split(',').map(str::trim).collect();
        let mut index = Vec::with_capacity(cols.len());
        for c in &cols {
            let i = sys.input_index(c).ok_or_else(|| {
                format!(
                    "{path}, line 1: `{c}` is not an input; the inputs are {}",
                    input_names(sys)
                )
            })?;
            if index.contains(&i) {
                return Err(format!("{path}, line 1: column `{c}` appears twice"));
            }
            index.push(i);
        }
        if index.len() != sys.inputs().len() {
            return Err(format!(
                "{path}, line 1: the header must name every input: {}",
                input_names(sys)
            ));
        }
        let mut stdout = std::io::stdout().lock();
        let outs: Vec<String> = sys.outputs().iter().map(|v| v.name.to_string()).collect();
        writeln!(stdout, "{},{}", cols.join(","), outs.join(",")).map_err(|e| e.to_string())?;
        let mut scratch = braitenberg_fuzzy::Scratch::new(sys);
        let mut inputs = vec![0.0; sys.inputs().len()];
        let mut result = vec![0.0; sys.outputs().len()];
        for (n, line) in lines {
            let cells: Vec<&str> = line.split(',').map(str::trim).collect();
            if cells.len() != cols.len() {
                return Err(format!(
                    "{path}, line {}: expected {} values, found {}",
                    n + 1,
                    cols.len(),
                    cells.len()
                ));
            }
            for (k, c) in cells.iter().enumerate() {
                inputs[index[k]] = c.parse().map_err(|_| {
                    format!(
                        "{path}, line {}, column {}: `{c}` is not a number",
                        n + 1,
                        k + 1
                    )
                })?;
            }
            let values = match sys.evaluate(&inputs, &mut scratch, &mut result) {
                Ok(()) => result.iter().map(f64::to_string).collect::<Vec<_>>(),
                Err(e) => {
                    let _ = writeln!(std::io::stderr(), "{path}, line {}: {e}", n + 1);
                    vec![String::new(); result.len()]
                }
            };
            writeln!(stdout, "{},{}", cells.join(","), values.join(","))
                .map_err(|e| e.to_string())?;
        }
        Ok(())
    }
}

#[cfg(feature = "std")]
fn main() -> std::process::ExitCode {
    cli::main()
}

#[cfg(not(feature = "std"))]
fn main() {
    use std::io::Write;
    let _ = writeln!(
        std::io::stderr(),
        "fuzzy_file needs the `std` feature of braitenberg-fuzzy"
    );
}
