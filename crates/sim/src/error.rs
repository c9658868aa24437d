//! Errors of the simulator crate.

use std::path::PathBuf;

use crate::format::TextFormat;
use crate::object::ObjectId;

/// Everything that can go wrong while building or querying a simulated world.
///
/// Every variant carries the context needed to fix the input: the field path
/// (`obstacles[2].radius_m`), the file, the format or the object involved.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SimError {
    /// A configuration value (world, sonar, footprint) is out of its domain.
    ///
    /// `field` is the path of the value in serde's notation, for example
    /// `obstacles[2].radius_m` or `sonars[0].beam_width_rad`.
    #[error("{field}: {reason}")]
    InvalidField {
        /// Path of the offending value, e.g. `walls[1].points_m[3]`.
        field: String,
        /// What is wrong with it, e.g. `must be finite and > 0 (got 0)`.
        reason: String,
    },
    /// A world, ring or footprint text could not be parsed.
    #[error("cannot parse {format} text: {message}")]
    Parse {
        /// The format that was being parsed.
        format: TextFormat,
        /// The parser's message (TOML and YAML name the key, JSON gives line and column).
        message: String,
    },
    /// A value could not be written in the requested format.
    #[error("cannot write {format} text: {message}")]
    Serialize {
        /// The format that was being written.
        format: TextFormat,
        /// The serializer's message.
        message: String,
    },
    /// A file could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// A file name whose extension is none of `toml`, `json`, `yaml`, `yml`.
    #[error("{}: unknown world file format (expected .toml, .json, .yaml or .yml)", path.display())]
    UnknownFormat {
        /// The file.
        path: PathBuf,
    },
    /// An index that names no object of the world.
    #[error("no {kind} with index {index} (the world has {count})")]
    NoSuchObject {
        /// `"obstacle"`, `"goal"`, `"wall"` or `"target"`.
        kind: &'static str,
        /// The index asked for.
        index: usize,
        /// How many objects of that kind the world has.
        count: usize,
    },
    /// A start posture whose footprint overlaps a world object.
    #[error(
        "start posture ({x_m} m, {y_m} m) overlaps {object} at ({contact_x_m} m, {contact_y_m} m)"
    )]
    StartInCollision {
        /// World x of the start posture \[m\].
        x_m: f64,
        /// World y of the start posture \[m\].
        y_m: f64,
        /// The object that is overlapped.
        object: ObjectId,
        /// World x of the contact point \[m\].
        contact_x_m: f64,
        /// World y of the contact point \[m\].
        contact_y_m: f64,
    },
    /// A caller-provided output buffer is shorter than needed.
    #[error("output buffer holds {got} readings but {needed} are needed")]
    BufferTooSmall {
        /// Slots needed.
        needed: usize,
        /// Slots provided.
        got: usize,
    },
    /// The drive refused a command or a time step.
    #[error("drive: {0}")]
    Robot(#[from] braitenberg_robot::RobotError),
}

impl From<braitenberg_control::ControlError> for SimError {
    fn from(e: braitenberg_control::ControlError) -> Self {
        use braitenberg_control::ControlError as C;
        match e {
            C::InvalidField { field, reason } => Self::InvalidField { field, reason },
            C::NoSuchObject { kind, index, count } => Self::NoSuchObject { kind, index, count },
            // `ControlError` is non-exhaustive: a future variant keeps its message.
            other => Self::InvalidField {
                field: String::from("control"),
                reason: other.to_string(),
            },
        }
    }
}

impl From<braitenberg_control::validate::Invalid> for SimError {
    fn from(e: braitenberg_control::validate::Invalid) -> Self {
        let (field, reason) = e.into_parts();
        Self::InvalidField { field, reason }
    }
}

impl SimError {
    /// Shorthand for [`SimError::InvalidField`].
    pub(crate) fn field(field: impl Into<String>, reason: impl Into<String>) -> Self {
        Self::InvalidField {
            field: field.into(),
            reason: reason.into(),
        }
    }
}
