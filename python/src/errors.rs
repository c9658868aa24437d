//! Python exceptions, and the one mapping from [`braitenberg_fuzzy::FuzzyError`] to them.
//!
//! ```text
//! Exception
//! └── BraitenbergError
//!     └── FuzzyError                      (also: internal errors such as a too-small scratch)
//!         ├── DefinitionError(ValueError) a system description that `FuzzySystem::new` refuses
//!         │   └── ParseError              rule text or a .fis/.fll/.fcl file that does not
//!         │                               parse (`line`, `column`)
//!         ├── InputError(ValueError)      an input value or argument an evaluation refuses
//!         └── NoRuleFiredError            no rule fired for an output whose policy is "error"
//!     └── RobotError                      a `braitenberg_robot::RobotError` the robot model
//!         │                               cannot avoid: steer limit, unsupported command,
//!         │                               non-holonomic twist
//!         └── RobotValueError(ValueError) a bad value: configuration (wheel, parameter,
//!                                         coincident wheels), NaN/infinite or out-of-range
//!                                         input, bad time step, or an argument the bindings
//!                                         cannot convert (shape, type, unknown name)
//!     └── ScenarioError(ValueError)       a scenario (or a value given to a simulation) the
//!     │                                   simulator refuses: bad file, format, unknown field,
//!     │                                   NaN, bad value, robot inside an object, bad index
//!     │                                   or gain name (`field` names the value)
//!     └── SimulationError                 a run that cannot go on (the drive refuses a
//!                                         command, an internal buffer error)
//! ```
//!
//! Every exception carries `kind` (the core error variant in `snake_case`, or
//! `"invalid_argument"` / `"invalid_description"` for what the bindings refuse before the core
//! sees it) and the variant's fields as attributes (`variable`, `term`, `rule`, `column`, ...).

use braitenberg_fuzzy::FuzzyError as CoreError;
use braitenberg_fuzzy::formats::{ErrorKind, FormatError};
use braitenberg_robot::RobotError as RobotCore;
use braitenberg_sim::SimError;
use pyo3::create_exception;
use pyo3::exceptions::{PyException, PyValueError};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyString, PyTuple, PyType};

create_exception!(
    braitenberg,
    BraitenbergError,
    PyException,
    "Base class of every error raised by braitenberg."
);
create_exception!(
    braitenberg,
    FuzzyError,
    BraitenbergError,
    "An error of the fuzzy engine; `kind` names the variant and its fields are attributes."
);
create_exception!(
    braitenberg,
    NoRuleFiredError,
    FuzzyError,
    "No rule fired for an output whose no-rule-fired policy is \"error\" (attribute `output`)."
);

create_exception!(
    braitenberg,
    RobotError,
    BraitenbergError,
    "An error of the robot model (braitenberg.robot); `kind` names the variant (`steer_limit`, \
     `unsupported_command`, `non_holonomic`; for RobotValueError `invalid_wheel`, \
     `invalid_parameter`, `coincident_wheels`, `non_finite`, `out_of_range`, \
     `invalid_time_step`, `invalid_argument`, `invalid_description`) and its fields are \
     attributes (`wheel` as FrontLeft/RearLeft/RearRight/FrontRight with `wheel_index` 0-3, \
     `field`, `value`, `requirement`, `what`, `limit`, `dt_s`, `drive`, `reason`, ..., and \
     `row` for array functions)."
);

create_exception!(
    braitenberg,
    SimulationError,
    BraitenbergError,
    "A simulation that cannot go on: the drive refused a command (`kind == \"drive\"`, \
     `robot_kind` names the robot error) or an internal error; `kind` names the variant."
);

/// The exception classes with two bases (`FuzzyError` and `ValueError`), made once per
/// interpreter with `type(name, bases, namespace)`: `create_exception!` takes a single base.
struct ValueErrors {
    definition: Py<PyType>,
    parse: Py<PyType>,
    input: Py<PyType>,
}

static VALUE_ERRORS: PyOnceLock<ValueErrors> = PyOnceLock::new();

/// `RobotValueError(RobotError, ValueError)`, made once per interpreter like [`ValueErrors`].
static ROBOT_VALUE_ERROR: PyOnceLock<Py<PyType>> = PyOnceLock::new();

fn robot_value_error(py: Python<'_>) -> PyResult<&Py<PyType>> {
    ROBOT_VALUE_ERROR.get_or_try_init(py, || {
        let robot = py.get_type::<RobotError>();
        let value = py.get_type::<PyValueError>();
        new_class(
            py,
            "RobotValueError",
            &PyTuple::new(py, [&robot, &value])?,
            "A value the robot model refuses: a bad chassis or drive configuration (wheel, \
             parameter, coincident wheels), a NaN/infinite or out-of-range input, a bad time \
             step, or an argument the bindings cannot convert (wrong shape, type or name).",
        )
    })
}

/// `ScenarioError(BraitenbergError, ValueError)`, made once per interpreter.
static SCENARIO_ERROR: PyOnceLock<Py<PyType>> = PyOnceLock::new();

fn scenario_error(py: Python<'_>) -> PyResult<&Py<PyType>> {
    SCENARIO_ERROR.get_or_try_init(py, || {
        let base = py.get_type::<BraitenbergError>();
        let value = py.get_type::<PyValueError>();
        new_class(
            py,
            "ScenarioError",
            &PyTuple::new(py, [&base, &value])?,
            "A scenario, or a value given to a simulation, that the simulator refuses. `kind` \
             names the variant (`invalid_field`, `parse`, `serialize`, `io`, \
             `unknown_format`, `no_such_object`, `start_in_collision`, `invalid_argument`) and \
             `field` names the value (`robot.start.x_m`, `gains.avoid`, \
             `world.obstacles[3]`; None when the problem has no field), with more attributes \
             per kind (`reason`, `format`, `path`, `index`, `count`, `object`, ...).",
        )
    })
}

fn new_class<'py>(
    py: Python<'py>,
    name: &str,
    bases: &Bound<'py, PyTuple>,
    doc: &str,
) -> PyResult<Py<PyType>> {
    let namespace = PyDict::new(py);
    namespace.set_item("__module__", "braitenberg")?;
    namespace.set_item("__doc__", doc)?;
    let class = py
        .get_type::<PyType>()
        .call1((name, bases, namespace))?
        .cast_into::<PyType>()?;
    Ok(class.unbind())
}

fn value_errors(py: Python<'_>) -> PyResult<&ValueErrors> {
    VALUE_ERRORS.get_or_try_init(py, || {
        let fuzzy = py.get_type::<FuzzyError>();
        let value = py.get_type::<PyValueError>();
        let definition = new_class(
            py,
            "DefinitionError",
            &PyTuple::new(py, [&fuzzy, &value])?,
            "A system description the engine refuses: a bad universe, membership function, \
             variable, rule, weight or setting (attributes name the variable, term or rule).",
        )?;
        let parse = new_class(
            py,
            "ParseError",
            &PyTuple::new(py, [definition.bind(py)])?,
            "Rule text, or a .fis/.fll/.fcl file or text, that does not parse (attributes \
             `column`, `expected`, `found`; `rule` and `text` when raised while building a \
             system; `format`, `line`, `construct` and `path` (None for text) for files).",
        )?;
        let input = new_class(
            py,
            "InputError",
            &PyTuple::new(py, [&fuzzy, &value])?,
            "An input value or argument an evaluation refuses: NaN, out of range, wrong count, \
             unknown name, wrong array shape or dtype (attributes `variable`, `value`, `row`...).",
        )?;
        Ok(ValueErrors {
            definition,
            parse,
            input,
        })
    })
}

/// The Python type name of `obj` (`"?"` if it has none), for "expected ..., got T" messages.
pub(crate) fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type()
        .name()
        .map_or_else(|_| String::from("?"), |n| n.to_string())
}

/// Adds the exception classes to the module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("BraitenbergError", py.get_type::<BraitenbergError>())?;
    m.add("FuzzyError", py.get_type::<FuzzyError>())?;
    m.add("NoRuleFiredError", py.get_type::<NoRuleFiredError>())?;
    let v = value_errors(py)?;
    m.add("DefinitionError", v.definition.bind(py))?;
    m.add("ParseError", v.parse.bind(py))?;
    m.add("InputError", v.input.bind(py))?;
    m.add("RobotError", py.get_type::<RobotError>())?;
    m.add("RobotValueError", robot_value_error(py)?.bind(py))?;
    m.add("ScenarioError", scenario_error(py)?.bind(py))?;
    m.add("SimulationError", py.get_type::<SimulationError>())?;
    Ok(())
}

/// Which class an error becomes.
#[derive(Clone, Copy)]
enum Class {
    Fuzzy,
    Definition,
    Parse,
    Input,
    NoRuleFired,
    Robot,
    RobotValue,
    Scenario,
    Simulation,
}

/// An attribute value of an exception.
enum Attr {
    Str(String),
    Int(usize),
    Float(f64),
    None,
}

impl Attr {
    fn into_py(self, py: Python<'_>) -> PyResult<Bound<'_, PyAny>> {
        Ok(match self {
            Self::Str(s) => PyString::new(py, &s).into_any(),
            Self::Int(i) => i.into_pyobject(py)?.into_any(),
            Self::Float(f) => f.into_pyobject(py)?.into_any(),
            Self::None => py.None().into_bound(py),
        })
    }
}

fn s(v: impl core::fmt::Display) -> Attr {
    Attr::Str(v.to_string())
}

/// An exception about to be raised: class, message, `kind` and attributes.
pub(crate) struct Raise {
    class: Class,
    kind: &'static str,
    message: String,
    attrs: Vec<(&'static str, Attr)>,
}

impl Raise {
    /// A bad argument value (wrong type, shape, dtype, count or name): `InputError`.
    pub(crate) fn argument(message: impl Into<String>) -> Self {
        Self {
            class: Class::Input,
            kind: "invalid_argument",
            message: message.into(),
            attrs: Vec::new(),
        }
    }

    /// A description the bindings cannot read into the core's types: `DefinitionError`.
    pub(crate) fn description(message: impl Into<String>) -> Self {
        Self {
            class: Class::Definition,
            kind: "invalid_description",
            message: message.into(),
            attrs: Vec::new(),
        }
    }

    /// The mapping of every core error variant to its class and attributes.
    pub(crate) fn fuzzy(error: &CoreError) -> Self {
        use CoreError as E;
        let (class, kind, attrs) = match *error {
            E::InvalidUniverse { variable, min, max } => (
                Class::Definition,
                "invalid_universe",
                vec![
                    ("variable", s(variable)),
                    ("min", Attr::Float(min)),
                    ("max", Attr::Float(max)),
                ],
            ),
            E::InvalidMembership {
                variable,
                term,
                reason,
            } => (
                Class::Definition,
                "invalid_membership",
                vec![
                    ("variable", s(variable)),
                    ("term", s(term)),
                    ("reason", s(reason)),
                ],
            ),
            E::InvalidVariable { variable, reason } => (
                Class::Definition,
                "invalid_variable",
                vec![("variable", s(variable)), ("reason", s(reason))],
            ),
            E::DuplicateName { name } => {
                (Class::Definition, "duplicate_name", vec![("name", s(name))])
            }
            E::InvalidName { name } => (Class::Definition, "invalid_name", vec![("name", s(name))]),
            E::InvalidRule { rule, reason } => (
                Class::Definition,
                "invalid_rule",
                vec![("rule", Attr::Int(rule)), ("reason", s(reason))],
            ),
            E::InvalidWeight { rule, weight } => (
                Class::Definition,
                "invalid_weight",
                vec![("rule", Attr::Int(rule)), ("weight", Attr::Float(weight))],
            ),
            E::InvalidConfiguration { reason } => (
                Class::Definition,
                "invalid_configuration",
                vec![("reason", s(reason))],
            ),
            E::CapacityExceeded { what, limit } => (
                Class::Definition,
                "capacity_exceeded",
                vec![("what", s(what)), ("limit", Attr::Int(limit))],
            ),
            E::InputNotFinite { variable } => (
                Class::Input,
                "input_not_finite",
                vec![("variable", s(variable))],
            ),
            E::InputOutOfRange {
                variable,
                value,
                min,
                max,
            } => (
                Class::Input,
                "input_out_of_range",
                vec![
                    ("variable", s(variable)),
                    ("value", Attr::Float(value)),
                    ("min", Attr::Float(min)),
                    ("max", Attr::Float(max)),
                ],
            ),
            E::OutputNotFinite { output } => (
                Class::Input,
                "output_not_finite",
                vec![("output", s(output))],
            ),
            E::NoRuleFired { output } => (
                Class::NoRuleFired,
                "no_rule_fired",
                vec![("output", s(output))],
            ),
            E::WrongLength {
                what,
                expected,
                found,
            } => (
                Class::Input,
                "wrong_length",
                vec![
                    ("what", s(what)),
                    ("expected", Attr::Int(expected)),
                    ("found", Attr::Int(found)),
                ],
            ),
            E::ScratchTooSmall {
                what,
                needed,
                available,
            } => (
                Class::Fuzzy,
                "scratch_too_small",
                vec![
                    ("what", s(what)),
                    ("needed", Attr::Int(needed)),
                    ("available", Attr::Int(available)),
                ],
            ),
            E::UnknownName { kind, name } => (
                Class::Input,
                "unknown_name",
                vec![("what", s(kind)), ("name", s(name))],
            ),
            E::Parse {
                column,
                expected,
                found,
            } => (
                Class::Parse,
                "parse",
                vec![
                    ("column", Attr::Int(column)),
                    ("expected", s(expected)),
                    ("found", s(found)),
                ],
            ),
            // `FuzzyError` is `#[non_exhaustive]`: a variant added later is still a FuzzyError.
            _ => (Class::Fuzzy, "other", Vec::new()),
        };
        Self {
            class,
            kind,
            message: error.to_string(),
            attrs,
        }
    }

    /// A bad argument of a robot function (wrong type, shape or name): `RobotValueError`.
    pub(crate) fn robot_argument(message: impl Into<String>) -> Self {
        Self {
            class: Class::RobotValue,
            kind: "invalid_argument",
            message: message.into(),
            attrs: Vec::new(),
        }
    }

    /// A robot configuration the bindings cannot read into the crate's types:
    /// `RobotValueError`.
    pub(crate) fn robot_description(message: impl Into<String>) -> Self {
        Self {
            class: Class::RobotValue,
            kind: "invalid_description",
            message: message.into(),
            attrs: Vec::new(),
        }
    }

    /// The mapping of every robot error variant to its class and attributes.
    pub(crate) fn robot(error: &RobotCore) -> Self {
        use RobotCore as E;
        let wheel = |id: braitenberg_robot::WheelId| s(format_args!("{id:?}"));
        let (class, kind, attrs) = match *error {
            E::InvalidWheel {
                wheel: id,
                field,
                value,
                requirement,
            } => (
                Class::RobotValue,
                "invalid_wheel",
                vec![
                    ("wheel", wheel(id)),
                    ("wheel_index", Attr::Int(id.index())),
                    ("field", s(field)),
                    ("value", Attr::Float(value)),
                    ("requirement", s(requirement)),
                ],
            ),
            E::InvalidParameter {
                field,
                value,
                requirement,
            } => (
                Class::RobotValue,
                "invalid_parameter",
                vec![
                    ("field", s(field)),
                    ("value", Attr::Float(value)),
                    ("requirement", s(requirement)),
                ],
            ),
            E::CoincidentWheels {
                first,
                second,
                distance_m,
                min_distance_m,
            } => (
                Class::RobotValue,
                "coincident_wheels",
                vec![
                    ("first", wheel(first)),
                    ("second", wheel(second)),
                    ("distance_m", Attr::Float(distance_m)),
                    ("min_distance_m", Attr::Float(min_distance_m)),
                ],
            ),
            E::NonFinite { what, value } => (
                Class::RobotValue,
                "non_finite",
                vec![("what", s(what)), ("value", Attr::Float(value))],
            ),
            E::OutOfRange { what, value, limit } => (
                Class::RobotValue,
                "out_of_range",
                vec![
                    ("what", s(what)),
                    ("value", Attr::Float(value)),
                    ("limit", Attr::Float(limit)),
                ],
            ),
            E::InvalidTimeStep { dt_s } => (
                Class::RobotValue,
                "invalid_time_step",
                vec![("dt_s", Attr::Float(dt_s))],
            ),
            E::SteerLimit {
                wheel: id,
                heading_rad,
                min_rad,
                max_rad,
            } => (
                Class::Robot,
                "steer_limit",
                vec![
                    ("wheel", wheel(id)),
                    ("wheel_index", Attr::Int(id.index())),
                    ("heading_rad", Attr::Float(heading_rad)),
                    ("min_rad", Attr::Float(min_rad)),
                    ("max_rad", Attr::Float(max_rad)),
                ],
            ),
            E::UnsupportedCommand {
                drive,
                command,
                reason,
            } => (
                Class::Robot,
                "unsupported_command",
                vec![
                    ("drive", s(drive)),
                    ("command", s(command)),
                    ("reason", s(reason)),
                ],
            ),
            E::NonHolonomic {
                drive,
                vx_mps,
                vy_mps,
                yaw_rate_radps,
                reason,
            } => (
                Class::Robot,
                "non_holonomic",
                vec![
                    ("drive", s(drive)),
                    ("vx_mps", Attr::Float(vx_mps)),
                    ("vy_mps", Attr::Float(vy_mps)),
                    ("yaw_rate_radps", Attr::Float(yaw_rate_radps)),
                    ("reason", s(reason)),
                ],
            ),
            // `RobotError` is `#[non_exhaustive]`: a variant added later is still a RobotError.
            _ => (Class::Robot, "other", Vec::new()),
        };
        Self {
            class,
            kind,
            message: error.to_string(),
            attrs,
        }
    }

    /// A bad argument of a simulator function (an unknown format name, a path that is not
    /// text): `ScenarioError` (kind `"invalid_argument"`, `field` the argument).
    pub(crate) fn sim_argument(field: Option<&str>, message: impl Into<String>) -> Self {
        Self {
            class: Class::Scenario,
            kind: "invalid_argument",
            message: message.into(),
            attrs: vec![("field", field.map_or(Attr::None, s))],
        }
    }

    /// A scenario dict that does not deserialize: `ScenarioError` (kind `"invalid_field"` with
    /// `field` the path of the offending value, or `"parse"` when there is no path).
    pub(crate) fn scenario_parse(field: Option<&str>, message: impl Into<String>) -> Self {
        Self {
            class: Class::Scenario,
            kind: if field.is_some() {
                "invalid_field"
            } else {
                "parse"
            },
            message: message.into(),
            attrs: vec![
                ("field", field.map_or(Attr::None, s)),
                ("format", s("dict")),
            ],
        }
    }

    /// The mapping of every simulator error variant to its class and attributes.
    pub(crate) fn sim(error: &SimError) -> Self {
        use SimError as E;
        let object = |o: &braitenberg_sim::ObjectId| match *o {
            braitenberg_sim::ObjectId::Wall { index, .. } => format!("world.walls[{index}]"),
            braitenberg_sim::ObjectId::Obstacle { index } => format!("world.obstacles[{index}]"),
        };
        let (class, kind, attrs) = match error {
            E::InvalidField { field, reason } => (
                Class::Scenario,
                "invalid_field",
                vec![("field", s(field)), ("reason", s(reason))],
            ),
            E::Parse { format, message } => (
                Class::Scenario,
                "parse",
                vec![
                    ("field", Attr::None),
                    ("format", s(format)),
                    ("reason", s(message)),
                ],
            ),
            E::Serialize { format, message } => (
                Class::Scenario,
                "serialize",
                vec![
                    ("field", Attr::None),
                    ("format", s(format)),
                    ("reason", s(message)),
                ],
            ),
            E::Io { path, source } => (
                Class::Scenario,
                "io",
                vec![
                    ("field", Attr::None),
                    ("path", s(path.display())),
                    ("reason", s(source)),
                ],
            ),
            E::UnknownFormat { path } => (
                Class::Scenario,
                "unknown_format",
                vec![("field", Attr::None), ("path", s(path.display()))],
            ),
            E::NoSuchObject { kind, index, count } => (
                Class::Scenario,
                "no_such_object",
                vec![
                    ("field", s(format_args!("world.{kind}s[{index}]"))),
                    ("what", s(kind)),
                    ("index", Attr::Int(*index)),
                    ("count", Attr::Int(*count)),
                ],
            ),
            E::StartInCollision {
                x_m,
                y_m,
                object: o,
                contact_x_m,
                contact_y_m,
            } => (
                Class::Scenario,
                "start_in_collision",
                vec![
                    ("field", s("robot.start")),
                    ("x_m", Attr::Float(*x_m)),
                    ("y_m", Attr::Float(*y_m)),
                    ("object", s(object(o))),
                    ("contact_x_m", Attr::Float(*contact_x_m)),
                    ("contact_y_m", Attr::Float(*contact_y_m)),
                ],
            ),
            E::BufferTooSmall { needed, got } => (
                Class::Simulation,
                "buffer_too_small",
                vec![("needed", Attr::Int(*needed)), ("got", Attr::Int(*got))],
            ),
            E::Robot(r) => (
                Class::Simulation,
                "drive",
                vec![("robot_kind", s(Raise::robot(r).kind))],
            ),
            // `SimError` is `#[non_exhaustive]`: a variant added later is a SimulationError.
            _ => (Class::Simulation, "other", Vec::new()),
        };
        Self {
            class,
            kind,
            message: error.to_string(),
            attrs,
        }
    }

    /// A `.fis`/`.fll`/`.fcl` reader or writer error. Reading: syntax and unsupported
    /// constructs are `ParseError` (attributes `format`, `line`, `column`, `construct`,
    /// `expected`, `found`, `path`); a definition the engine refuses is the class of its
    /// [`CoreError`] with `format`, `line` and `path` added. Writing: a construct the format
    /// cannot express is `DefinitionError` (kind `"unsupported"`). `path` (None for text) is
    /// at the start of the message.
    pub(crate) fn format(error: &FormatError, path: Option<&str>, writing: bool) -> Self {
        let mut raise = match &error.kind {
            ErrorKind::Definition(e) => {
                let mut r = Self::fuzzy(e);
                r.message = error.to_string();
                r
            }
            ErrorKind::Syntax => Self {
                class: Class::Parse,
                kind: "syntax",
                message: error.to_string(),
                attrs: vec![("expected", s(&error.expected)), ("found", s(&error.found))],
            },
            // `Io` (only from `formats::load`/`save`; the bindings load through
            // `Format::load`, whose `LoadError::Io` keeps the system's error and becomes an
            // `OSError` before it gets here) and variants added later: an unsupported
            // construct.
            _ => Self {
                class: if writing {
                    Class::Definition
                } else {
                    Class::Parse
                },
                kind: "unsupported",
                message: error.to_string(),
                attrs: vec![
                    ("reason", s(&error.expected)),
                    ("expected", s(&error.expected)),
                    ("found", s(&error.found)),
                ],
            },
        };
        // A rule-text error inside a file keeps the column within its rule.
        if !raise.attrs.iter().any(|(k, _)| *k == "column") {
            raise.attrs.push(("column", Attr::Int(error.column)));
        }
        raise.attrs.push(("format", s(error.format)));
        raise.attrs.push(("line", Attr::Int(error.line)));
        raise.attrs.push(("construct", s(&error.construct)));
        raise
            .attrs
            .push(("path", path.map_or(Attr::None, |p| Attr::Str(p.to_owned()))));
        if let Some(p) = path {
            raise.message = format!("{p}: {}", raise.message);
        }
        raise
    }

    /// Adds an attribute (replacing one of the same name).
    pub(crate) fn with_attr_int(mut self, name: &'static str, value: usize) -> Self {
        self.attrs.retain(|(k, _)| *k != name);
        self.attrs.push((name, Attr::Int(value)));
        self
    }

    /// Adds the 0-based row of a batch evaluation (attribute `row`, message prefix).
    pub(crate) fn at_row(mut self, row: usize) -> Self {
        self.message = format!("row {row}: {}", self.message);
        self.attrs.push(("row", Attr::Int(row)));
        self
    }

    /// Adds the 0-based index and text of the rule being built (attributes `rule`, `text`).
    pub(crate) fn in_rule(mut self, index: usize, text: &str) -> Self {
        self.message = format!("rule {} `{text}`: {}", index + 1, self.message);
        self.attrs.retain(|(k, _)| *k != "rule");
        self.attrs.push(("rule", Attr::Int(index)));
        self.attrs.push(("text", s(text)));
        self
    }

    /// Prefixes the message with where the problem is (e.g. `inputs[2] "front_left"`).
    pub(crate) fn within(mut self, place: &str) -> Self {
        self.message = format!("{place}: {}", self.message);
        self
    }

    fn build(self, py: Python<'_>) -> PyResult<PyErr> {
        let class = match self.class {
            Class::Fuzzy => py.get_type::<FuzzyError>(),
            Class::NoRuleFired => py.get_type::<NoRuleFiredError>(),
            Class::Definition => value_errors(py)?.definition.bind(py).clone(),
            Class::Parse => value_errors(py)?.parse.bind(py).clone(),
            Class::Input => value_errors(py)?.input.bind(py).clone(),
            Class::Robot => py.get_type::<RobotError>(),
            Class::RobotValue => robot_value_error(py)?.bind(py).clone(),
            Class::Scenario => scenario_error(py)?.bind(py).clone(),
            Class::Simulation => py.get_type::<SimulationError>(),
        };
        let exc = class.call1((self.message,))?;
        exc.setattr("kind", self.kind)?;
        for (name, value) in self.attrs {
            exc.setattr(name, value.into_py(py)?)?;
        }
        Ok(PyErr::from_value(exc))
    }

    /// The Python exception (or, should building it fail, the error that stopped it).
    pub(crate) fn into_pyerr(self, py: Python<'_>) -> PyErr {
        self.build(py).unwrap_or_else(|e| e)
    }
}

/// `FuzzyError` -> the Python exception of its kind.
pub(crate) fn fuzzy_err(py: Python<'_>, error: &CoreError) -> PyErr {
    Raise::fuzzy(error).into_pyerr(py)
}

/// A bad argument -> `InputError`.
pub(crate) fn argument_err(py: Python<'_>, message: impl Into<String>) -> PyErr {
    Raise::argument(message).into_pyerr(py)
}

/// An unreadable description -> `DefinitionError`.
pub(crate) fn description_err(py: Python<'_>, message: impl Into<String>) -> PyErr {
    Raise::description(message).into_pyerr(py)
}

/// `RobotError` -> `RobotError` or `RobotValueError`, by variant.
pub(crate) fn robot_err(py: Python<'_>, error: &RobotCore) -> PyErr {
    Raise::robot(error).into_pyerr(py)
}

/// `SimError` -> `ScenarioError` or `SimulationError`, by variant; a file that cannot be read
/// ([`SimError::Io`]) is an [`os_error`], like every I/O problem of the package.
pub(crate) fn sim_err(py: Python<'_>, error: &SimError) -> PyErr {
    if let SimError::Io { path, source } = error {
        return os_error(source, &path.display().to_string());
    }
    Raise::sim(error).into_pyerr(py)
}

/// An I/O error -> `OSError(errno, strerror, path)`, which Python turns into the subclass of
/// the errno (`FileNotFoundError`, `PermissionError`, `IsADirectoryError`, ...); an error
/// without an errno (a device refused, a file over the size limit) is a plain `OSError`
/// naming the path.
pub(crate) fn os_error(e: &std::io::Error, path: &str) -> PyErr {
    match e.raw_os_error() {
        Some(code) => {
            let text = e.to_string();
            let strerror = text
                .strip_suffix(&format!(" (os error {code})"))
                .unwrap_or(&text)
                .to_owned();
            pyo3::exceptions::PyOSError::new_err((code, strerror, path.to_owned()))
        }
        None => pyo3::exceptions::PyOSError::new_err(format!("{path}: {e}")),
    }
}

/// A bad argument of a simulator function -> `ScenarioError` (kind `"invalid_argument"`).
pub(crate) fn sim_argument_err(
    py: Python<'_>,
    field: Option<&str>,
    message: impl Into<String>,
) -> PyErr {
    Raise::sim_argument(field, message).into_pyerr(py)
}

/// A bad argument of a robot function -> `RobotValueError` (kind `"invalid_argument"`).
pub(crate) fn robot_argument_err(py: Python<'_>, message: impl Into<String>) -> PyErr {
    Raise::robot_argument(message).into_pyerr(py)
}
