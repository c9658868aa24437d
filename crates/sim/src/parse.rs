//! Deserialisation with the full path of the offending field in every error.
//!
//! [`serde_path_to_error`] tracks the path while the format's own deserialiser runs, so a
//! type error reads `robot.start.x_m: invalid type: string "a", expected f64 (TOML line 7,
//! column 19)`. Two things it cannot see are refined here:
//!
//! - `unknown field` and `missing field` errors are raised at the enclosing table; the
//!   field's own name is appended to the path.
//! - Internally tagged and untagged enums (a behaviour's `type`, an obstacle's `kind`, a sonar
//!   ring given as a preset or a table) buffer their content before choosing a variant, so the
//!   path stops at the enum (`behaviors[2]`). The document is then probed: each key of that
//!   table is removed in turn (each list element replaced) and the document deserialised
//!   again; the entry whose removal makes the error go away (or change) is the culprit, and
//!   the search goes on inside it.
//!
//! Errors without a path (malformed text) stay [`SimError::Parse`].

use serde::de::DeserializeOwned;
use serde_json::Value;

use crate::error::SimError;
use crate::format::TextFormat;

/// One segment of a field path.
#[derive(Debug, Clone, PartialEq, Eq)]
enum Segment {
    Key(String),
    Index(usize),
}

fn render(path: &[Segment]) -> String {
    let mut s = String::new();
    for seg in path {
        match seg {
            Segment::Key(k) => {
                if !s.is_empty() {
                    s.push('.');
                }
                s.push_str(k);
            }
            Segment::Index(i) => {
                s.push('[');
                s.push_str(&i.to_string());
                s.push(']');
            }
        }
    }
    s
}

fn segments(path: &serde_path_to_error::Path) -> Vec<Segment> {
    use serde_path_to_error::Segment as S;
    path.iter()
        .filter_map(|s| match s {
            S::Seq { index } => Some(Segment::Index(*index)),
            S::Map { key } => Some(Segment::Key(key.clone())),
            S::Enum { variant } => Some(Segment::Key(variant.clone())),
            S::Unknown => None,
        })
        .collect()
}

/// The name between the first pair of backticks after `prefix` (the field of ``unknown field `x` ``).
fn quoted_after<'m>(message: &'m str, prefix: &str) -> Option<&'m str> {
    let rest = message.strip_prefix(prefix)?.strip_prefix('`')?;
    rest.split('`').next()
}

/// The first value a serde message quotes (`string "x"`, ``variant `teleport` ``,
/// ``integer `-1` ``): the offending input.
fn mentioned_value(message: &str) -> Option<&str> {
    let start = message.find(['`', '"'])?;
    let quote = message[start..].chars().next()?;
    let rest = &message[start + 1..];
    rest.find(quote).map(|end| &rest[..end])
}

/// Whether `value` holds `token` (a string equal to it, or a number that prints as it).
fn holds(value: &Value, token: &str) -> bool {
    match value {
        Value::String(s) => s == token,
        Value::Number(n) => {
            n.to_string() == token
                || token
                    .parse::<f64>()
                    .is_ok_and(|t| n.as_f64().is_some_and(|x| x.to_bits() == t.to_bits()))
        }
        Value::Bool(b) => b.to_string() == token,
        Value::Array(a) => a.iter().any(|v| holds(v, token)),
        Value::Object(m) => m.values().any(|v| holds(v, token)),
        Value::Null => false,
    }
}

/// What a failed deserialisation says, format-independent.
struct Failure {
    path: Vec<Segment>,
    message: String,
    line_col: Option<(usize, usize)>,
}

fn line_col_of(text: &str, byte: usize) -> (usize, usize) {
    let before = &text[..byte.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

fn strip_suffix_at(message: &str, line: usize, col: usize) -> String {
    let suffix = format!(" at line {line} column {col}");
    message
        .strip_suffix(suffix.as_str())
        .unwrap_or(message)
        .to_string()
}

/// Runs the format's deserialiser under path tracking. `Err(None)` would be a success, so the
/// result is `Ok(value)` or the failure; a syntax error (no document) gives an empty path and
/// `syntax = true`.
fn attempt<T: DeserializeOwned>(format: TextFormat, text: &str) -> Result<T, (Failure, bool)> {
    match format {
        TextFormat::Toml => {
            let de = toml::Deserializer::parse(text).map_err(|e| {
                let lc = e.span().map(|s| line_col_of(text, s.start));
                (
                    Failure {
                        path: Vec::new(),
                        message: e.message().to_string(),
                        line_col: lc,
                    },
                    true,
                )
            })?;
            serde_path_to_error::deserialize(de).map_err(|e| {
                let path = segments(e.path());
                let inner = e.into_inner();
                let lc = inner.span().map(|s| line_col_of(text, s.start));
                (
                    Failure {
                        path,
                        message: inner.message().to_string(),
                        line_col: lc,
                    },
                    false,
                )
            })
        }
        TextFormat::Json => {
            let mut de = serde_json::Deserializer::from_str(text);
            let out: T = serde_path_to_error::deserialize(&mut de).map_err(|e| {
                let path = segments(e.path());
                let inner = e.into_inner();
                let syntax = inner.is_syntax() || inner.is_eof() || inner.is_io();
                let (l, c) = (inner.line(), inner.column());
                (
                    Failure {
                        path,
                        message: strip_suffix_at(&inner.to_string(), l, c),
                        line_col: (l > 0).then_some((l, c)),
                    },
                    syntax,
                )
            })?;
            de.end().map_err(|e| {
                let (l, c) = (e.line(), e.column());
                (
                    Failure {
                        path: Vec::new(),
                        message: strip_suffix_at(&e.to_string(), l, c),
                        line_col: Some((l, c)),
                    },
                    true,
                )
            })?;
            Ok(out)
        }
        TextFormat::Yaml => {
            let de = serde_yaml_ng::Deserializer::from_str(text);
            let direct = serde_path_to_error::deserialize(de);
            if direct.is_err()
                && let Some(read) = yaml_without_tags(text)
            {
                return Ok(read);
            }
            direct.map_err(|e| {
                let path = segments(e.path());
                let inner = e.into_inner();
                let loc = inner.location().map(|l| (l.line(), l.column()));
                let mut message = inner.to_string();
                if let Some((l, c)) = loc {
                    message = strip_suffix_at(&message, l, c);
                }
                // Text that is no YAML at all is a syntax error, wherever the scanner stopped.
                let syntax = serde_yaml_ng::from_str::<serde_yaml_ng::Value>(text).is_err();
                (
                    Failure {
                        path,
                        message,
                        line_col: loc,
                    },
                    syntax,
                )
            })
        }
    }
}

/// `text` read with every YAML tag taken as the one-key map it stands for (`!default 0.0` as
/// `{default: 0.0}`), through a JSON value; `None` if that fails too. `serde_yaml_ng` writes an
/// enum variant with data as a tag, which reads back directly but not where serde buffers
/// the value first (inside an internally tagged enum: a behaviour spec holding an inline fuzzy
/// system with a `no_rule_fired` policy). A tag-free document reads the same either way, so
/// this only runs after the direct read failed; an open shoulder's `.inf` becomes the `null`
/// that fuzzy terms read as the infinity of their side.
fn yaml_without_tags<T: DeserializeOwned>(text: &str) -> Option<T> {
    fn untagged(value: serde_yaml_ng::Value) -> serde_yaml_ng::Value {
        use serde_yaml_ng::Value;
        match value {
            Value::Tagged(t) => {
                let t = *t;
                let name = t.tag.to_string();
                let name = name.strip_prefix('!').unwrap_or(&name).to_owned();
                let mut map = serde_yaml_ng::Mapping::new();
                map.insert(Value::String(name), untagged(t.value));
                Value::Mapping(map)
            }
            Value::Sequence(items) => Value::Sequence(items.into_iter().map(untagged).collect()),
            Value::Mapping(map) => Value::Mapping(
                map.into_iter()
                    .map(|(k, v)| (untagged(k), untagged(v)))
                    .collect(),
            ),
            other => other,
        }
    }
    let value: serde_yaml_ng::Value = serde_yaml_ng::from_str(text).ok()?;
    let json = serde_json::to_value(untagged(value)).ok()?;
    serde_json::from_value(json).ok()
}

/// The document as a JSON value, to probe (`None` when the format's value type cannot hold it).
fn as_json(format: TextFormat, text: &str) -> Option<Value> {
    match format {
        TextFormat::Toml => {
            let v: toml::Value = toml::from_str(text).ok()?;
            serde_json::to_value(v).ok()
        }
        TextFormat::Json => serde_json::from_str(text).ok(),
        TextFormat::Yaml => {
            let v: serde_yaml_ng::Value = serde_yaml_ng::from_str(text).ok()?;
            serde_json::to_value(v).ok()
        }
    }
}

/// The error of deserialising `doc` as `T`, as `(path, message)`; `None` on success.
fn json_error<T: DeserializeOwned>(doc: &Value) -> Option<(Vec<Segment>, String)> {
    match serde_path_to_error::deserialize::<_, T>(doc) {
        Ok(_) => None,
        Err(e) => Some((segments(e.path()), e.into_inner().to_string())),
    }
}

fn node_mut<'v>(doc: &'v mut Value, path: &[Segment]) -> Option<&'v mut Value> {
    let mut node = doc;
    for seg in path {
        node = match (seg, node) {
            (Segment::Key(k), Value::Object(m)) => m.get_mut(k)?,
            (Segment::Index(i), Value::Array(a)) => a.get_mut(*i)?,
            _ => return None,
        };
    }
    Some(node)
}

/// One step down from `path`: the child of that node whose removal (key) or replacement
/// (list element) changes the error, or `None` if no single child is to blame.
fn blame_child<T: DeserializeOwned>(
    doc: &Value,
    path: &[Segment],
    baseline: &(Vec<Segment>, String),
) -> Option<Segment> {
    let mut probe = doc.clone();
    let children: Vec<Segment> = match node_mut(&mut probe, path)? {
        Value::Object(m) => m.keys().cloned().map(Segment::Key).collect(),
        Value::Array(a) => (0..a.len()).map(Segment::Index).collect(),
        _ => return None,
    };
    let mut fixes = Vec::new();
    let mut changes = Vec::new();
    for child in children {
        let mut p = doc.clone();
        let node = node_mut(&mut p, path)?;
        match (&child, node) {
            (Segment::Key(k), Value::Object(m)) => {
                m.remove(k);
            }
            (Segment::Index(i), Value::Array(a)) => a[*i] = Value::from(0),
            _ => return None,
        }
        match json_error::<T>(&p) {
            None => fixes.push(child),
            Some(e) if &e != baseline => {
                let missing_self = matches!(&child, Segment::Key(k)
                    if quoted_after(&e.1, "missing field ") == Some(k.as_str()));
                changes.push((child, missing_self));
            }
            Some(_) => {}
        }
    }
    if let [only] = fixes.as_slice() {
        return Some(only.clone());
    }
    if !fixes.is_empty() {
        return None;
    }
    // A list element: the last one whose replacement changes the error (replacing an earlier
    // one moves the first error there).
    if changes.iter().all(|(c, _)| matches!(c, Segment::Index(_))) {
        return changes.last().map(|(c, _)| c.clone());
    }
    if let [(only, _)] = changes.as_slice() {
        return Some(only.clone());
    }
    let others: Vec<&Segment> = changes
        .iter()
        .filter(|(_, missing_self)| !missing_self)
        .map(|(c, _)| c)
        .collect();
    if let [only] = others.as_slice() {
        return Some((*only).clone());
    }
    // Several candidates (a tag and a field are both required): the one holding the value
    // the message quotes.
    let token = mentioned_value(&baseline.1)?;
    let node = node_mut(&mut probe, path)?;
    let holding: Vec<&Segment> = changes
        .iter()
        .map(|(c, _)| c)
        .filter(|c| match (c, &*node) {
            (Segment::Key(k), Value::Object(m)) => {
                m.get(k.as_str()).is_some_and(|v| holds(v, token))
            }
            _ => false,
        })
        .collect();
    match holding.as_slice() {
        [only] => Some((*only).clone()),
        _ => None,
    }
}

/// Deserialises `text`; every error names the field path and, where the format gives it,
/// the line and column.
/// The deepest nesting of YAML flow collections (`[` and `{`) a scenario may have: far more
/// than any scenario needs, far less than what makes the YAML parser slow (10^5 nested `[`
/// took 85 s).
pub(crate) const MAX_YAML_NESTING: usize = 64;

/// Refuses YAML text whose flow collections nest deeper than [`MAX_YAML_NESTING`], in one
/// linear pass (quoted scalars and comments are skipped).
fn check_yaml_nesting(text: &str) -> Result<(), SimError> {
    let (mut depth, mut line, mut column) = (0usize, 1usize, 0usize);
    let mut quote: Option<char> = None;
    let mut comment = false;
    let mut previous = '\n';
    let mut escaped = false;
    for c in text.chars() {
        column += 1;
        if c == '\n' {
            (line, column, comment) = (line + 1, 0, false);
            if quote.is_none() {
                previous = c;
                continue;
            }
        }
        if comment {
            continue;
        }
        match quote {
            Some('"') if escaped => escaped = false,
            Some('"') if c == '\\' => escaped = true,
            Some(q) if c == q => quote = None,
            Some(_) => {}
            None => match c {
                '"' | '\'' => quote = Some(c),
                '#' if previous.is_whitespace() => comment = true,
                '[' | '{' => {
                    depth += 1;
                    if depth > MAX_YAML_NESTING {
                        return Err(SimError::Parse {
                            format: TextFormat::Yaml,
                            message: format!(
                                "collections nested more than {MAX_YAML_NESTING} deep (yaml \
                                 line {line}, column {column}): no scenario needs that; \
                                 flatten the value"
                            ),
                        });
                    }
                }
                ']' | '}' => depth = depth.saturating_sub(1),
                _ => {}
            },
        }
        previous = c;
    }
    Ok(())
}

pub(crate) fn parse<T: DeserializeOwned>(format: TextFormat, text: &str) -> Result<T, SimError> {
    // A UTF-8 byte-order mark (Excel's and Notepad's "UTF-8") is not part of any format.
    let text = text.strip_prefix('\u{FEFF}').unwrap_or(text);
    if format == TextFormat::Yaml {
        check_yaml_nesting(text)?;
    }
    let (failure, syntax) = match attempt::<T>(format, text) {
        Ok(v) => return Ok(v),
        Err(f) => f,
    };
    let at = failure
        .line_col
        .map(|(l, c)| format!(" ({format} line {l}, column {c})"))
        .unwrap_or_default();
    if syntax {
        return Err(SimError::Parse {
            format,
            message: format!("{}{at}", failure.message),
        });
    }
    Err(refine::<T>(
        failure.path,
        failure.message,
        as_json(format, text).as_ref(),
        Some(format),
        &at,
    ))
}

/// Deserialises a document already held as a JSON value (a Python dict, say), with the same
/// field paths as [`parse`] and no line or column.
pub(crate) fn parse_value<T: DeserializeOwned>(doc: &Value) -> Result<T, SimError> {
    match serde_path_to_error::deserialize::<_, T>(doc) {
        Ok(v) => Ok(v),
        Err(e) => Err(refine::<T>(
            segments(e.path()),
            e.into_inner().to_string(),
            Some(doc),
            None,
            "",
        )),
    }
}

/// The error for a failed deserialisation as `T`: the tracked `path` refined by probing `doc`
/// (see the module docs), the field's name appended for unknown and missing fields, and `at`
/// (the line and column, if any) appended to the message.
fn refine<T: DeserializeOwned>(
    mut path: Vec<Segment>,
    mut message: String,
    doc: Option<&Value>,
    format: Option<TextFormat>,
    at: &str,
) -> SimError {
    // Inside a tagged or untagged enum the tracked path stops at the enum: probe deeper.
    if let Some(doc) = doc
        && let Some(baseline) = json_error::<T>(doc)
    {
        // A missing field has no entry to blame: its name is appended below.
        if baseline.0 == path && quoted_after(&message, "missing field ").is_none() {
            while let Some(child) = blame_child::<T>(doc, &path, &baseline) {
                path.push(child);
                if path.len() > 64 {
                    break;
                }
            }
        }
    }
    // YAML prefixes the path it saw itself (`behaviors[0]: ...`) unless at the root; the full
    // path leads anyway.
    let yaml_prefixed = format == Some(TextFormat::Yaml) && !path.is_empty();
    if let Some((head, rest)) = message.split_once(": ").filter(|_| yaml_prefixed) {
        let path_like = !head.is_empty()
            && head
                .chars()
                .all(|c| c.is_alphanumeric() || "_.[]-".contains(c));
        if path_like {
            message = rest.to_string();
        }
    }
    for prefix in ["unknown field ", "missing field "] {
        if let Some(name) = quoted_after(&message, prefix)
            && path.last() != Some(&Segment::Key(name.to_string()))
        {
            path.push(Segment::Key(name.to_string()));
        }
    }
    if path.is_empty() {
        return SimError::Parse {
            format: format.unwrap_or(TextFormat::Json),
            message: format!("{message}{at}"),
        };
    }
    message.push_str(at);
    SimError::InvalidField {
        field: render(&path),
        reason: message,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rendering_and_line_columns() {
        let p = vec![
            Segment::Key("behaviors".into()),
            Segment::Index(2),
            Segment::Key("gain_per_s".into()),
        ];
        assert_eq!(render(&p), "behaviors[2].gain_per_s");
        assert_eq!(line_col_of("ab\ncd\nef", 4), (2, 2));
        assert_eq!(line_col_of("ab", 0), (1, 1));
        assert_eq!(
            quoted_after("unknown field `gian`, expected one of", "unknown field "),
            Some("gian")
        );
    }
}
