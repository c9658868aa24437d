//! [`TextFormat`]: TOML, JSON or YAML, the format of every text file of the simulator
//! (scenarios, worlds, sonar rings, footprints), with the parsers and writers that give the
//! full path of an offending field in their errors.

use core::fmt;
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::error::SimError;

/// The text format of every file the simulator reads and writes: scenarios, worlds, sonar
/// rings, footprints and fuzzy-system descriptions.
///
/// Its serde names (`"toml"`, `"json"`, `"yaml"`, and `"yml"` for YAML) are the names
/// [`TextFormat::from_name`] and [`TextFormat::from_path`] take.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TextFormat {
    /// TOML (`.toml`).
    Toml,
    /// JSON (`.json`).
    Json,
    /// YAML (`.yaml`, `.yml`).
    #[serde(alias = "yml")]
    Yaml,
}

impl fmt::Display for TextFormat {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            TextFormat::Toml => "TOML",
            TextFormat::Json => "JSON",
            TextFormat::Yaml => "YAML",
        })
    }
}

impl TextFormat {
    /// The format named by a file's extension.
    ///
    /// # Errors
    ///
    /// [`SimError::UnknownFormat`] for any other extension.
    ///
    /// ```
    /// use braitenberg_sim::TextFormat;
    /// assert_eq!(TextFormat::from_path("arena.yml")?, TextFormat::Yaml);
    /// assert!(TextFormat::from_path("arena.txt").is_err());
    /// # Ok::<(), braitenberg_sim::SimError>(())
    /// ```
    pub fn from_path(path: impl AsRef<Path>) -> Result<Self, SimError> {
        let path = path.as_ref();
        path.extension()
            .and_then(|e| e.to_str())
            .and_then(Self::from_name)
            .ok_or_else(|| SimError::UnknownFormat {
                path: path.to_path_buf(),
            })
    }

    /// The format of a name, in any case: `"toml"`, `"json"`, `"yaml"` or `"yml"` (the
    /// serde names; [`crate::names::names_of`] lists them for messages).
    ///
    /// ```
    /// use braitenberg_sim::TextFormat;
    /// assert_eq!(TextFormat::from_name("JSON"), Some(TextFormat::Json));
    /// assert_eq!(TextFormat::from_name("yml"), Some(TextFormat::Yaml));
    /// assert_eq!(TextFormat::from_name("xml"), None);
    /// ```
    pub fn from_name(name: &str) -> Option<Self> {
        crate::names::from_name(&name.to_ascii_lowercase())
    }

    /// Deserialises any serde type from text in this format (no validation).
    ///
    /// # Errors
    ///
    /// [`SimError::InvalidField`] naming the full path of the offending field
    /// (`behaviors[2].gain_per_s`, `world.obstacles[0].at_m[1]`, an unknown key's own path)
    /// with the parser's message and, where the format gives it, the line and column;
    /// [`SimError::Parse`] for malformed text (no field to name), with line and column.
    ///
    /// ```
    /// use braitenberg_sim::{SimError, TextFormat, WorldSpec};
    /// let e = TextFormat::Toml
    ///     .parse::<WorldSpec>("[[obstacles]]\nkind = \"point\"\nat_m = [1.0, \"x\"]\n")
    ///     .unwrap_err();
    /// assert!(matches!(&e, SimError::InvalidField { field, .. } if field == "obstacles[0].at_m[1]"), "{e}");
    /// ```
    pub fn parse<T: serde::de::DeserializeOwned>(self, text: &str) -> Result<T, SimError> {
        crate::parse::parse(self, text)
    }

    /// Serialises any serde type as text in this format.
    ///
    /// # Errors
    ///
    /// [`SimError::Serialize`] with the serializer's message.
    pub fn write<T: Serialize>(self, value: &T) -> Result<String, SimError> {
        let err = |message: String| SimError::Serialize {
            format: self,
            message,
        };
        match self {
            TextFormat::Toml => toml::to_string_pretty(value).map_err(|e| err(e.to_string())),
            TextFormat::Json => serde_json::to_string_pretty(value).map_err(|e| err(e.to_string())),
            TextFormat::Yaml => serde_yaml_ng::to_string(value).map_err(|e| err(e.to_string())),
        }
    }
}
