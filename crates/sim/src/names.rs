//! The names of enum values, taken from their serde form so that a name is written once: in
//! the `#[serde(rename_all = ...)]` of the enum. Bindings and command lines turn names into
//! values and back with these instead of keeping tables of their own.
//!
//! ```
//! use braitenberg_sim::names;
//! use braitenberg_sim::recording::EndReason;
//! assert_eq!(names::name_of(&EndReason::GoalsReached).as_deref(), Some("goals_reached"));
//! assert_eq!(names::from_name::<EndReason>("time_limit"), Some(EndReason::TimeLimit));
//! assert_eq!(names::from_name::<EndReason>("finished"), None);
//! assert_eq!(names::names_of::<EndReason>(),
//!            ["time_limit", "collision", "goals_reached", "running"]);
//! ```

use serde::de::value::{Error as ValueError, StrDeserializer};
use serde::de::{self, Deserialize, DeserializeOwned, IntoDeserializer, Visitor};
use serde::{Serialize, forward_to_deserialize_any};

/// The serde name of an enum value: the variant name of a unit, newtype, tuple or struct
/// variant (externally tagged, the serde default), or the tag of an internally tagged enum
/// whose tag field is `kind` (as [`crate::world::Obstacle`]). `None` for numbers, sequences
/// and other values that serialize to neither a string nor a map. Pass enums: a struct gives
/// its `kind` field or the name of its only field, which is no variant name.
///
/// ```
/// use braitenberg_sim::{names, world::Obstacle};
/// assert_eq!(names::name_of(&Obstacle::point([1.0, 2.0])).as_deref(), Some("point"));
/// assert_eq!(names::name_of(&3.0), None);
/// ```
pub fn name_of<T: Serialize + ?Sized>(value: &T) -> Option<String> {
    match serde_json::to_value(value).ok()? {
        serde_json::Value::String(s) => Some(s),
        serde_json::Value::Object(map) => match map.get("kind") {
            Some(serde_json::Value::String(kind)) => Some(kind.clone()),
            _ if map.len() == 1 => map.keys().next().cloned(),
            _ => None,
        },
        _ => None,
    }
}

/// The unit variant of `T` whose serde name (or alias) is `name`, or `None`.
///
/// ```
/// use braitenberg_sim::{names, nav::Family};
/// assert_eq!(names::from_name::<Family>("traps"), Some(Family::Traps));
/// assert_eq!(names::from_name::<Family>("Traps"), None);
/// ```
pub fn from_name<T: DeserializeOwned>(name: &str) -> Option<T> {
    let d: StrDeserializer<'_, ValueError> = name.into_deserializer();
    T::deserialize(d).ok()
}

/// The serde names of the variants of the enum `T` (each followed by its aliases), in
/// declaration order: every name [`from_name`] takes; empty if `T` is not an enum that deserializes through `deserialize_enum` (serde's derive
/// for externally tagged enums does).
///
/// ```
/// use braitenberg_sim::{names, TextFormat};
/// assert_eq!(names::names_of::<TextFormat>(), ["toml", "json", "yaml", "yml"]);
/// ```
pub fn names_of<'de, T: Deserialize<'de>>() -> &'static [&'static str] {
    let mut catch = VariantCatcher { variants: &[] };
    let _ = T::deserialize(&mut catch);
    catch.variants
}

/// Quoted names joined for a message: `"a"`, `"a" or "b"`, `"a", "b" or "c"`.
///
/// ```
/// assert_eq!(braitenberg_sim::names::quoted_list(&["toml", "json", "yaml"]),
///            "\"toml\", \"json\" or \"yaml\"");
/// ```
pub fn quoted_list(names: &[&str]) -> String {
    let quoted: Vec<String> = names.iter().map(|n| format!("{n:?}")).collect();
    match quoted.split_last() {
        None => String::new(),
        Some((last, [])) => last.clone(),
        Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
    }
}

/// A deserializer that only records the variant list `deserialize_enum` is given.
struct VariantCatcher {
    variants: &'static [&'static str],
}

impl<'de> de::Deserializer<'de> for &mut VariantCatcher {
    type Error = ValueError;

    fn deserialize_any<V: Visitor<'de>>(self, _visitor: V) -> Result<V::Value, ValueError> {
        Err(de::Error::custom("not an enum"))
    }

    fn deserialize_enum<V: Visitor<'de>>(
        self,
        _name: &'static str,
        variants: &'static [&'static str],
        _visitor: V,
    ) -> Result<V::Value, ValueError> {
        self.variants = variants;
        Err(de::Error::custom("variant names only"))
    }

    forward_to_deserialize_any! {
        bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string bytes byte_buf
        option unit unit_struct newtype_struct seq tuple tuple_struct map struct identifier
        ignored_any
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::format::TextFormat;
    use crate::recording::EndReason;
    use crate::robot::{Integrator, TorqueDistribution};
    use crate::world::Obstacle;

    #[test]
    fn names_round_trip_for_unit_enums() {
        for &n in names_of::<EndReason>() {
            let v: EndReason = from_name(n).unwrap();
            assert_eq!(name_of(&v).as_deref(), Some(n));
        }
        assert_eq!(names_of::<Integrator>(), ["exact_arc", "rk4"]);
        assert_eq!(
            names_of::<TorqueDistribution>(),
            ["equal_magnitude", "minimum_norm"]
        );
        assert_eq!(name_of(&Integrator::Rk4).as_deref(), Some("rk4"));
        assert_eq!(
            from_name::<TorqueDistribution>("minimum_norm"),
            Some(TorqueDistribution::MinimumNorm)
        );
    }

    #[test]
    fn aliases_parse_and_are_listed() {
        assert_eq!(from_name::<TextFormat>("yml"), Some(TextFormat::Yaml));
        assert!(names_of::<TextFormat>().contains(&"yml"));
    }

    #[test]
    fn internally_tagged_kinds_and_non_enums() {
        let poly = Obstacle::Polygon {
            points_m: vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]],
        };
        assert_eq!(name_of(&poly).as_deref(), Some("polygon"));
        assert_eq!(name_of(&[1.0, 2.0]), None);
        assert!(names_of::<f64>().is_empty());
        assert_eq!(from_name::<EndReason>(""), None);
    }

    #[test]
    fn quoted_lists() {
        assert_eq!(quoted_list(&[]), "");
        assert_eq!(quoted_list(&["a"]), "\"a\"");
        assert_eq!(quoted_list(&["a", "b"]), "\"a\" or \"b\"");
    }
}
