//! The serde form of a [`Definition`]: each rule in the postfix form or as rule text.

use alloc::string::String;
use alloc::vec::Vec;
use core::fmt;
use core::marker::PhantomData;

use serde::Deserialize;
use serde::de::value::MapAccessDeserializer;
use serde::de::{self, Deserializer, MapAccess, Visitor};

use crate::Real;
use crate::error::FuzzyError;
use crate::parser::parse_rule;
use crate::rule::Rule;
use crate::seq::{Seq, Text};
use crate::system::{DEFAULT_RESOLUTION, Definition, Operators};
use crate::variable::{InputVariable, OutputVariable};

/// One rule as written: its text, or its postfix form.
#[derive(Debug, Clone, PartialEq)]
pub enum RuleSpec<'a, T> {
    /// Rule text, parsed against the definition's variables by [`DefinitionSpec::resolve`].
    Text(Text<'a>),
    /// The engine's postfix form.
    Postfix(Rule<'a, T>),
}

impl<'de, T: Deserialize<'de>> Deserialize<'de> for RuleSpec<'_, T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct RuleVisitor<T>(PhantomData<T>);

        impl<'de, T: Deserialize<'de>> Visitor<'de> for RuleVisitor<T> {
            type Value = RuleSpec<'static, T>;

            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str(A_RULE)
            }

            fn visit_str<E: de::Error>(self, v: &str) -> Result<Self::Value, E> {
                Ok(RuleSpec::Text(Text::Owned(String::from(v))))
            }

            fn visit_string<E: de::Error>(self, v: String) -> Result<Self::Value, E> {
                Ok(RuleSpec::Text(Text::Owned(v)))
            }

            fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<Self::Value, A::Error> {
                Rule::deserialize(MapAccessDeserializer::new(map)).map(RuleSpec::Postfix)
            }
        }

        d.deserialize_any(RuleVisitor(PhantomData))
    }
}

/// A [`Definition`] as written (JSON, TOML, YAML, a Python dict): its rules not yet parsed.
///
/// Each rule is a [`RuleSpec`]: a string is rule text (`"if x is near then y is left with
/// 0.5"`, the syntax of [`parse_rule`](crate::parse_rule)), a table the postfix [`Rule`].
/// [`resolve`](Self::resolve) parses the texts against the spec's own variables.
/// `Definition`'s `Deserialize` reads the same form in one step (so every format that reads a
/// definition takes rule text; it parses each text as it reads it when the variables come
/// first, so a tracked error path ends at the rule); the two steps here are for callers that
/// want the rule's index and parse error as values ([`RuleTextError`]) rather than as a
/// message.
///
/// Keys are checked: an unknown one is refused with the list of the expected ones.
/// `operators` and `resolution` may be absent (or null): MATLAB's operators,
/// [`DEFAULT_RESOLUTION`].
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(
    rename = "Definition",
    deny_unknown_fields,
    bound(deserialize = "T: Deserialize<'de>")
)]
pub struct DefinitionSpec<'a, T> {
    /// Name of the system.
    pub name: Text<'a>,
    /// Inputs.
    pub inputs: Seq<'a, InputVariable<'a, T>>,
    /// Outputs.
    pub outputs: Seq<'a, OutputVariable<'a, T>>,
    /// Rules, as text or postfix.
    pub rules: Vec<RuleSpec<'a, T>>,
    /// Connectives (absent or null: [`Operators::MAMDANI`]; a missing one takes its default).
    #[serde(default, deserialize_with = "null_is_default")]
    pub operators: Operators,
    /// Samples for sets without a closed-form centroid (absent or null:
    /// [`DEFAULT_RESOLUTION`]).
    #[serde(
        default = "default_resolution",
        deserialize_with = "null_is_resolution"
    )]
    pub resolution: usize,
}

fn default_resolution() -> usize {
    DEFAULT_RESOLUTION
}

/// A value, or its type's default for `null` (every format's "not given").
pub(crate) fn null_is_default<'de, D: Deserializer<'de>, X: Deserialize<'de> + Default>(
    d: D,
) -> Result<X, D::Error> {
    Ok(Option::<X>::deserialize(d)?.unwrap_or_default())
}

fn null_is_resolution<'de, D: Deserializer<'de>>(d: D) -> Result<usize, D::Error> {
    Ok(Option::<usize>::deserialize(d)?.unwrap_or(DEFAULT_RESOLUTION))
}

/// A rule text that does not parse against its definition's variables.
#[derive(Debug, Clone, PartialEq)]
pub struct RuleTextError {
    /// 0-based index of the rule in the definition's `rules`.
    pub index: usize,
    /// The rule's text.
    pub text: String,
    /// The parse error ([`FuzzyError::Parse`], with the column in `text`).
    pub error: FuzzyError,
}

impl fmt::Display for RuleTextError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "rules[{}] `{}`: {}", self.index, self.text, self.error)
    }
}

impl core::error::Error for RuleTextError {
    fn source(&self) -> Option<&(dyn core::error::Error + 'static)> {
        Some(&self.error)
    }
}

impl<'a, T: Real> DefinitionSpec<'a, T> {
    /// The definition, its rule texts parsed against its variables (unchecked otherwise:
    /// [`FuzzySystem::new`](crate::FuzzySystem::new) checks it).
    ///
    /// # Errors
    /// [`RuleTextError`] for the first rule text that does not parse.
    ///
    /// ```
    /// use braitenberg_fuzzy::DefinitionSpec;
    /// let json = r#"{"name": "t",
    ///   "inputs": [{"name": "x", "universe": {"min": 0, "max": 1},
    ///               "terms": [{"name": "near", "type": "ramp", "start": 1, "end": 0}]}],
    ///   "outputs": [{"name": "y", "universe": {"min": 0, "max": 1},
    ///                "terms": [{"name": "left", "type": "ramp", "start": 0, "end": 1}]}],
    ///   "rules": ["if x is near then y is left", "if x is nearby then y is left"]}"#;
    /// let spec: DefinitionSpec<'static, f64> = serde_json::from_str(json).unwrap();
    /// let e = spec.resolve().unwrap_err();
    /// assert_eq!(e.index, 1);
    /// assert!(e.to_string().starts_with("rules[1] `if x is nearby then y is left`: "));
    /// assert!(e.to_string().contains("column 9"));
    /// ```
    // Read once per definition; the error holds the parse error as a value, for callers.
    #[allow(clippy::result_large_err)]
    pub fn resolve(self) -> Result<Definition<'a, T>, RuleTextError> {
        let Self {
            name,
            inputs,
            outputs,
            rules,
            operators,
            resolution,
        } = self;
        let mut parsed = Vec::with_capacity(rules.len());
        for (index, rule) in rules.into_iter().enumerate() {
            parsed.push(match rule {
                RuleSpec::Postfix(rule) => rule,
                RuleSpec::Text(text) => {
                    parse_rule(&text, &inputs, &outputs).map_err(|error| RuleTextError {
                        index,
                        text: String::from(text.as_str()),
                        error,
                    })?
                }
            });
        }
        Ok(Definition {
            name,
            inputs,
            outputs,
            rules: Seq::Owned(parsed),
            operators,
            resolution,
        })
    }
}

/// What a rule entry may be, for `expecting` messages.
const A_RULE: &str = "a rule: its text (\"if x is near then y is left\") or its postfix form \
                      (a table with `antecedent`, `consequents` and `weight`)";

/// One rule of a definition whose variables are already read: text is parsed at once, so a
/// bad text is refused at its own place (`rules[3]` in a tracked path).
struct RuleSeed<'x, 'a, T> {
    index: usize,
    inputs: &'x [InputVariable<'a, T>],
    outputs: &'x [OutputVariable<'a, T>],
}

impl<'de, T: Real + Deserialize<'de>> de::DeserializeSeed<'de> for RuleSeed<'_, '_, T> {
    type Value = Rule<'static, T>;

    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<Self::Value, D::Error> {
        d.deserialize_any(self)
    }
}

impl<'de, T: Real + Deserialize<'de>> Visitor<'de> for RuleSeed<'_, '_, T> {
    type Value = Rule<'static, T>;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(A_RULE)
    }

    fn visit_str<E: de::Error>(self, v: &str) -> Result<Self::Value, E> {
        parse_rule(v, self.inputs, self.outputs).map_err(|error| {
            E::custom(RuleTextError {
                index: self.index,
                text: String::from(v),
                error,
            })
        })
    }

    fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<Self::Value, A::Error> {
        Rule::deserialize(MapAccessDeserializer::new(map))
    }
}

/// The `rules` list of a definition whose variables are already read.
struct RulesSeed<'x, 'a, T> {
    inputs: &'x [InputVariable<'a, T>],
    outputs: &'x [OutputVariable<'a, T>],
}

impl<'de, T: Real + Deserialize<'de>> de::DeserializeSeed<'de> for RulesSeed<'_, '_, T> {
    type Value = Vec<Rule<'static, T>>;

    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<Self::Value, D::Error> {
        d.deserialize_seq(self)
    }
}

impl<'de, T: Real + Deserialize<'de>> Visitor<'de> for RulesSeed<'_, '_, T> {
    type Value = Vec<Rule<'static, T>>;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a list of rules")
    }

    fn visit_seq<A: de::SeqAccess<'de>>(self, mut seq: A) -> Result<Self::Value, A::Error> {
        // The hint is the format's claim; cap it so a hostile one cannot reserve much.
        let mut rules = Vec::with_capacity(seq.size_hint().unwrap_or(0).min(256));
        while let Some(rule) = seq.next_element_seed(RuleSeed {
            index: rules.len(),
            inputs: self.inputs,
            outputs: self.outputs,
        })? {
            rules.push(rule);
        }
        Ok(rules)
    }
}

/// The keys of a definition.
#[derive(Deserialize)]
#[serde(field_identifier, rename_all = "snake_case")]
enum Field {
    Name,
    Inputs,
    Outputs,
    Rules,
    Operators,
    Resolution,
}

const FIELDS: &[&str] = &[
    "name",
    "inputs",
    "outputs",
    "rules",
    "operators",
    "resolution",
];

/// The rules of a definition being read: parsed, or (when they came before the variables)
/// still to parse.
enum Rules<'a, T> {
    Parsed(Vec<Rule<'a, T>>),
    Pending(Vec<RuleSpec<'a, T>>),
}

struct DefinitionVisitor<'a, T>(PhantomData<Definition<'a, T>>);

impl<'de, 'a, T: Real + Deserialize<'de>> Visitor<'de> for DefinitionVisitor<'a, T> {
    type Value = Definition<'a, T>;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a fuzzy system definition (a table with `name`, `inputs`, `outputs`, `rules`)")
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Self::Value, A::Error> {
        let mut name: Option<Text<'a>> = None;
        let mut inputs: Option<Seq<'a, InputVariable<'a, T>>> = None;
        let mut outputs: Option<Seq<'a, OutputVariable<'a, T>>> = None;
        let mut rules: Option<Rules<'a, T>> = None;
        let mut operators: Option<Option<Operators>> = None;
        let mut resolution: Option<Option<usize>> = None;
        while let Some(key) = map.next_key::<Field>()? {
            let duplicate = match key {
                Field::Name => name.replace(map.next_value()?).is_some(),
                Field::Inputs => inputs.replace(map.next_value()?).is_some(),
                Field::Outputs => outputs.replace(map.next_value()?).is_some(),
                Field::Operators => operators.replace(map.next_value()?).is_some(),
                Field::Resolution => resolution.replace(map.next_value()?).is_some(),
                Field::Rules => {
                    let read = if let (Some(i), Some(o)) = (&inputs, &outputs) {
                        Rules::Parsed(map.next_value_seed(RulesSeed {
                            inputs: i,
                            outputs: o,
                        })?)
                    } else {
                        Rules::Pending(map.next_value()?)
                    };
                    rules.replace(read).is_some()
                }
            };
            if duplicate {
                let field = match key {
                    Field::Name => "name",
                    Field::Inputs => "inputs",
                    Field::Outputs => "outputs",
                    Field::Rules => "rules",
                    Field::Operators => "operators",
                    Field::Resolution => "resolution",
                };
                return Err(de::Error::duplicate_field(field));
            }
        }
        let name = name.ok_or_else(|| de::Error::missing_field("name"))?;
        let inputs = inputs.ok_or_else(|| de::Error::missing_field("inputs"))?;
        let outputs = outputs.ok_or_else(|| de::Error::missing_field("outputs"))?;
        let operators = operators.flatten().unwrap_or_default();
        let resolution = resolution.flatten().unwrap_or(DEFAULT_RESOLUTION);
        let rules = match rules.ok_or_else(|| de::Error::missing_field("rules"))? {
            Rules::Parsed(parsed) => parsed,
            Rules::Pending(pending) => {
                let spec = DefinitionSpec {
                    name,
                    inputs,
                    outputs,
                    rules: pending,
                    operators,
                    resolution,
                };
                return spec.resolve().map_err(de::Error::custom);
            }
        };
        Ok(Definition {
            name,
            inputs,
            outputs,
            rules: Seq::Owned(rules),
            operators,
            resolution,
        })
    }
}

/// Reads a definition as [`DefinitionSpec`] describes it: rules in the postfix form or as
/// rule text; an unparsable rule text is refused naming its index and column
/// (`rules[2] `...`: rule text, column 9: ...`). Text is parsed as it is read when the
/// variables come first (as they are written), so a tracked path points at the rule.
impl<'de, T: Real + Deserialize<'de>> Deserialize<'de> for Definition<'_, T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_struct("Definition", FIELDS, DefinitionVisitor(PhantomData))
    }
}
