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
/// UTF-8 byte-order mark (Excel's and some editors' "UTF-8"). Devices, FIFOs and directories
/// are refused before they are opened.
///
/// # Errors
/// [`SimError::Io`]: the I/O error, not a regular file, too large, or not UTF-8.
pub(crate) fn read_text(path: &Path) -> Result<String, SimError> {
    let io = |source| SimError::Io {
        path: path.to_path_buf(),
        source,
    };
    let bytes = read_bounded(path, MAX_FILE_BYTES).map_err(io)?;
    let text = String::from_utf8(bytes).map_err(|e| {
        io(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!(
                "not UTF-8 text (invalid byte at offset {})",
                e.utf8_error().valid_up_to()
            ),
        ))
    })?;
    Ok(match text.strip_prefix('\u{feff}') {
        Some(rest) => rest.to_owned(),
        None => text,
    })
}

/// At most `limit` bytes of the regular file at `path`; devices, FIFOs, sockets and
/// directories are refused before they are opened, and the read stops one byte past `limit`
/// whatever size the file reports. (braitenberg-fuzzy's `formats::read_bounded` does the same
/// for fuzzy files; the simulator uses that crate without `std`, so it has its own.)
fn read_bounded(path: &Path, limit: usize) -> std::io::Result<Vec<u8>> {
    use std::io::Read as _;
    let meta = std::fs::metadata(path)?;
    // a directory fails below with the system's own error (EISDIR); a device or FIFO
    // must not be opened at all
    if !meta.is_file() && !meta.is_dir() {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            "not a regular file (a device, FIFO or socket); give the path of a file",
        ));
    }
    let too_large = |n: u64| {
        std::io::Error::new(
            std::io::ErrorKind::FileTooLarge,
            format!("{n} bytes or more, over the limit of {limit} bytes"),
        )
    };
    if meta.len() > limit as u64 {
        return Err(too_large(meta.len()));
    }
    let mut bytes = Vec::new();
    std::fs::File::open(path)?
        .take(limit as u64 + 1)
        .read_to_end(&mut bytes)?;
    if bytes.len() > limit {
        return Err(too_large(bytes.len() as u64));
    }
    Ok(bytes)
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
    let format = TextFormat::from_path(path)?;
    let text = read_text(path)?;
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
