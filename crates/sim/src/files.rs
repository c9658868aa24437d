//! Fuzzy system files named in behaviour and motivation specs: the control crate reads no
//! files, so the simulator loads them before it builds a stack.

use std::path::Path;

use braitenberg_control::{BehaviorSpec, MotivationSpec};
use braitenberg_fuzzy::FuzzySystem;

use crate::error::SimError;
use crate::format::TextFormat;

/// Largest scenario, world or fuzzy-system text file the simulator reads \[bytes\].
pub(crate) const MAX_FILE_BYTES: usize = 16 << 20;

/// The text of the regular file at `path`, at most [`MAX_FILE_BYTES`], without a leading
/// UTF-8 byte-order mark (Excel's and some editors' "UTF-8"): braitenberg-fuzzy's
/// [`read_text`](braitenberg_fuzzy::fs::read_text), the loader of every text file. Devices,
/// FIFOs and directories are refused before they are opened.
///
/// # Errors
/// [`SimError::Io`]: the I/O error, not a regular file, too large, or not UTF-8 (the offset,
/// line and column of the first bad byte).
pub(crate) fn read_text(path: &Path) -> Result<String, SimError> {
    braitenberg_fuzzy::fs::read_text(path, MAX_FILE_BYTES).map_err(|source| SimError::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// The text of the file at `path` and its format (from the extension): what every loader of a
/// scenario, world or fuzzy-system file reads first.
///
/// # Errors
/// [`SimError::UnknownFormat`] (before the file is opened), then those of [`read_text`].
pub(crate) fn read_document(path: &Path) -> Result<(String, TextFormat), SimError> {
    let format = TextFormat::from_path(path)?;
    Ok((read_text(path)?, format))
}

/// Loads a fuzzy system from a TOML/JSON/YAML file (format from the extension).
///
/// # Errors
/// [`SimError::Io`], [`SimError::UnknownFormat`], or [`SimError::InvalidField`] naming `field`
/// with the parser's or checker's message.
pub fn load_fuzzy_system(
    path: impl AsRef<Path>,
    field: &str,
) -> Result<FuzzySystem<'static, f64>, SimError> {
    let path = path.as_ref();
    let (text, format) = read_document(path)?;
    format
        .parse::<FuzzySystem<'static, f64>>(&text)
        .map_err(|e| SimError::field(field, format!("{}: {e}", path.display())))
}

/// Loads the `system_file` of one spec slot into its `system` (a slot with both set is left
/// for the spec's own "not both" error).
fn load_slot(
    slot: Option<(&mut Option<FuzzySystem<'static, f64>>, &mut Option<String>)>,
    field: &str,
) -> Result<(), SimError> {
    if let Some((system, file @ Some(_))) = slot
        && system.is_none()
    {
        let path = file.take().unwrap_or_default();
        *system = Some(load_fuzzy_system(&path, field)?);
    }
    Ok(())
}

/// Loads every `system_file` of `behaviors` (fields `behaviors[i].<type>.system_file`).
///
/// # Errors
/// As [`load_fuzzy_system`].
pub(crate) fn load_behavior_files(behaviors: &mut [BehaviorSpec]) -> Result<(), SimError> {
    for (i, b) in behaviors.iter_mut().enumerate() {
        let field = format!("behaviors[{i}].{}.system_file", b.type_name());
        load_slot(b.system_slots_mut(), &field)?;
    }
    Ok(())
}

/// Loads the fuzzy emotions' `system_file` (field `motivation.fuzzy_emotions.system_file`).
///
/// # Errors
/// As [`load_fuzzy_system`].
pub(crate) fn load_motivation_file(motivation: &mut MotivationSpec) -> Result<(), SimError> {
    load_slot(
        motivation.system_slots_mut(),
        "motivation.fuzzy_emotions.system_file",
    )
}

/// Builds one behaviour from its spec, reading its `system_file` if it names one (the control
/// crate's `BehaviorSpec::build` reads no files).
///
/// # Errors
/// As [`load_fuzzy_system`] (field `<type>.system_file`) and `BehaviorSpec::build`.
pub fn build_behavior(
    spec: &BehaviorSpec,
) -> Result<Box<dyn braitenberg_control::Behavior>, SimError> {
    let mut spec = spec.clone();
    let field = format!("{}.system_file", spec.type_name());
    load_slot(spec.system_slots_mut(), &field)?;
    Ok(spec.build()?)
}
