//! [`ObjectId`]: which object of a world a query or an error names.

use core::fmt;

use serde::{Deserialize, Serialize};

/// Which world object a query found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum ObjectId {
    /// Segment `segment` of `walls[index]`.
    Wall {
        /// Index into [`WorldSpec::walls`](crate::world::WorldSpec::walls).
        index: u32,
        /// Which segment of that wall (0 for a plain segment).
        segment: u32,
    },
    /// `obstacles[index]`.
    Obstacle {
        /// Index into [`WorldSpec::obstacles`](crate::world::WorldSpec::obstacles).
        index: u32,
    },
}

impl fmt::Display for ObjectId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ObjectId::Wall { index, segment } => write!(f, "walls[{index}] (segment {segment})"),
            ObjectId::Obstacle { index } => write!(f, "obstacles[{index}]"),
        }
    }
}
