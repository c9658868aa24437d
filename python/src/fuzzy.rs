//! `braitenberg.fuzzy.FuzzySystem`: a checked system plus its scratch, and the thesis systems.
//!
//! Descriptions cross the boundary as plain Python data (dicts, lists, floats) read and written
//! by `pythonize` through the core crate's own `serde` form (rules as text or postfix), so the
//! format is the crate's; the binding adds `Variable` objects and the place of a bad value.

use braitenberg_fuzzy::formats::{self, Format, LoadError};
use braitenberg_fuzzy::{
    Definition, DefinitionSpec, FuzzyError as CoreError, FuzzySystem, Scratch, format_rule, thesis,
};
use numpy::{
    AllowTypeChange, PyArray1, PyArray2, PyArrayDescr, PyArrayDescrMethods, PyArrayLike1,
    PyArrayMethods, PyUntypedArray, PyUntypedArrayMethods, dtype,
};
use pyo3::intern;
use pyo3::prelude::*;
use pyo3::types::{
    PyBool, PyBytes, PyDict, PyFloat, PyInt, PyList, PyMapping, PyString, PyTuple, PyType,
};
use pythonize::pythonize;
use std::path::{Path, PathBuf};

use crate::errors::{Raise, argument_err, description_err, fuzzy_err, os_error, type_name};

/// A fuzzy inference system (Mamdani or Sugeno), ready to evaluate.
///
/// Build one with :meth:`FuzzySystem.build` (keyword arguments and the term classes of
/// :mod:`braitenberg.fuzzy`), :meth:`FuzzySystem.from_dict` / :meth:`FuzzySystem.from_json`
/// (a description), read one with :meth:`FuzzySystem.load` / :meth:`FuzzySystem.from_string`
/// (``.fis``, ``.fll``, ``.fcl``), or take a thesis system from
/// :mod:`braitenberg.fuzzy.thesis`.
///
/// The system keeps the working memory of its last evaluation, which
/// :meth:`firing_strengths` and :meth:`aggregated_set` read and outputs whose no-rule-fired
/// policy is "hold" use. One system is meant for one thread at a time: use :meth:`copy`
/// to get an independent one.
#[pyclass(name = "FuzzySystem", module = "braitenberg.fuzzy")]
pub(crate) struct PyFuzzySystem {
    system: FuzzySystem<'static, f64>,
    scratch: Scratch<f64>,
    inputs: Vec<f64>,
    outputs: Vec<f64>,
    input_names: Vec<Py<PyString>>,
    output_names: Vec<Py<PyString>>,
}

impl PyFuzzySystem {
    fn wrap(py: Python<'_>, system: FuzzySystem<'static, f64>) -> Self {
        let scratch = Scratch::new(&system);
        let input_names = system
            .inputs()
            .iter()
            .map(|v| PyString::intern(py, &v.name).unbind())
            .collect();
        let output_names = system
            .outputs()
            .iter()
            .map(|v| PyString::intern(py, &v.name).unbind())
            .collect();
        Self {
            inputs: vec![0.0; system.inputs().len()],
            outputs: vec![0.0; system.outputs().len()],
            system,
            scratch,
            input_names,
            output_names,
        }
    }

    fn checked(py: Python<'_>, definition: Definition<'static, f64>) -> PyResult<Self> {
        FuzzySystem::new(definition)
            .map(|system| Self::wrap(py, system))
            .map_err(|e| fuzzy_err(py, &e))
    }

    /// Evaluates `self.inputs` into `self.outputs`.
    fn run(&mut self, py: Python<'_>) -> PyResult<()> {
        self.system
            .evaluate(&self.inputs, &mut self.scratch, &mut self.outputs)
            .map_err(|e| fuzzy_err(py, &e))
    }

    fn output_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (name, &v) in self.output_names.iter().zip(&self.outputs) {
            d.set_item(name.bind(py), v)?;
        }
        Ok(d)
    }

    fn input_named(&self, py: Python<'_>, name: &Bound<'_, PyAny>) -> PyResult<usize> {
        let text = name.cast::<PyString>().map_err(|_| {
            argument_err(
                py,
                format!("input names are strings, got {}", type_name(name)),
            )
        })?;
        let text = text.to_cow()?;
        self.system.input_index(&text).ok_or_else(|| {
            fuzzy_err(
                py,
                &CoreError::UnknownName {
                    kind: "input",
                    name: text.as_ref().into(),
                },
            )
        })
    }

    fn output_named(&self, py: Python<'_>, name: &str) -> PyResult<usize> {
        self.system.output_index(name).ok_or_else(|| {
            fuzzy_err(
                py,
                &CoreError::UnknownName {
                    kind: "output",
                    name: name.into(),
                },
            )
        })
    }

    /// Reads input values by name from a mapping (every input exactly once).
    fn fill_by_name(&mut self, py: Python<'_>, mapping: &Bound<'_, PyAny>) -> PyResult<()> {
        let mut seen = vec![false; self.inputs.len()];
        if let Ok(d) = mapping.cast::<PyDict>() {
            for (key, value) in d.iter() {
                self.set_named(py, &key, &value, &mut seen)?;
            }
        } else {
            let m = mapping.cast::<PyMapping>()?;
            for pair in m.items()?.iter() {
                let pair = pair.cast::<PyTuple>()?;
                self.set_named(py, &pair.get_item(0)?, &pair.get_item(1)?, &mut seen)?;
            }
        }
        if seen.iter().all(|&s| s) {
            return Ok(());
        }
        let missing: Vec<&str> = self
            .system
            .inputs()
            .iter()
            .zip(&seen)
            .filter(|&(_, &s)| !s)
            .map(|(v, _)| &*v.name)
            .collect();
        Err(argument_err(
            py,
            format!("missing value for input(s) {}", missing.join(", ")),
        ))
    }

    fn set_named(
        &mut self,
        py: Python<'_>,
        key: &Bound<'_, PyAny>,
        value: &Bound<'_, PyAny>,
        seen: &mut [bool],
    ) -> PyResult<()> {
        let i = self.input_named(py, key)?;
        let name = self.system.inputs().get(i).map_or("?", |v| &*v.name);
        let x = number(py, value, name)?;
        if let (Some(slot), Some(s)) = (self.inputs.get_mut(i), seen.get_mut(i)) {
            *slot = x;
            *s = true;
        }
        Ok(())
    }

    /// Reads input values by position from a tuple, list, 1-D float64 array or other sequence.
    fn fill_by_position(&mut self, py: Python<'_>, values: &Bound<'_, PyAny>) -> PyResult<()> {
        let n = self.inputs.len();
        let wrong = |found: usize| {
            fuzzy_err(
                py,
                &CoreError::WrongLength {
                    what: "inputs",
                    expected: n,
                    found,
                },
            )
        };
        if let Ok(t) = values.cast::<PyTuple>() {
            if t.len() != n {
                return Err(wrong(t.len()));
            }
            for ((slot, item), var) in self.inputs.iter_mut().zip(t).zip(self.system.inputs()) {
                *slot = number(py, &item, &var.name)?;
            }
        } else if let Ok(l) = values.cast::<PyList>() {
            if l.len() != n {
                return Err(wrong(l.len()));
            }
            for ((slot, item), var) in self.inputs.iter_mut().zip(l).zip(self.system.inputs()) {
                *slot = number(py, &item, &var.name)?;
            }
        } else if values.cast::<PyUntypedArray>().is_ok() {
            let shape = format!("({n},)");
            let a = float64_array(values, "inputs", &shape)?;
            let a = a.cast::<PyArray1<f64>>().map_err(|_| {
                argument_err(
                    py,
                    format!(
                        "inputs: expected shape {shape}, got an array of shape {}",
                        shape_text(a.shape())
                    ),
                )
            })?;
            let copied = array1_to_vec(py, a)?;
            if copied.len() != n {
                return Err(wrong(copied.len()));
            }
            self.inputs.copy_from_slice(&copied);
        } else if values.cast::<PyString>().is_ok() {
            return Err(argument_err(
                py,
                "expected a sequence of numbers, got a string",
            ));
        } else {
            let items: Vec<Bound<'_, PyAny>> =
                values.try_iter()?.collect::<PyResult<_>>().map_err(|_| {
                    argument_err(
                        py,
                        format!(
                            "expected a sequence of {n} numbers, got {}",
                            type_name(values)
                        ),
                    )
                })?;
            if items.len() != n {
                return Err(wrong(items.len()));
            }
            for ((slot, item), var) in self.inputs.iter_mut().zip(&items).zip(self.system.inputs())
            {
                *slot = number(py, item, &var.name)?;
            }
        }
        Ok(())
    }
}

/// Copies a 1-D float64 array (the cheap safe copy when contiguous, a strided walk otherwise).
fn array1_to_vec(py: Python<'_>, a: &Bound<'_, PyArray1<f64>>) -> PyResult<Vec<f64>> {
    if let Ok(v) = a.to_vec() {
        return Ok(v);
    }
    let ro = a
        .try_readonly()
        .map_err(|e| argument_err(py, e.to_string()))?;
    Ok(ro.as_array().iter().copied().collect())
}

/// Integers of at most this magnitude (2**53) are exactly float64 values.
const EXACT_INTEGER: u64 = 1 << 53;

/// An integer (Python or numpy) as the float64 equal to it, if there is one within 2**53.
fn exact_integer(value: &Bound<'_, PyAny>) -> Option<f64> {
    // i64 first, u64 for numpy's uint64 (which does not extract as i128).
    let (magnitude, x) = match value.extract::<i64>() {
        Ok(i) => (i.unsigned_abs(), i as f64),
        Err(_) => value.extract::<u64>().map(|u| (u, u as f64)).ok()?,
    };
    (magnitude <= EXACT_INTEGER).then_some(x)
}

/// One input value: a float, an integer float64 holds exactly (within 2**53), a numpy
/// float16/32/64 or integer scalar, or an object with `__float__`; never a bool.
fn number(py: Python<'_>, value: &Bound<'_, PyAny>, input: &str) -> PyResult<f64> {
    if let Ok(f) = value.cast::<PyFloat>() {
        return Ok(f.value());
    }
    let refused =
        |got: String| argument_err(py, format!("input `{input}`: expected a number, got {got}"));
    let inexact = || {
        refused(format!(
            "the integer {value}, which float64 cannot hold exactly (beyond 2**53)"
        ))
    };
    if value.cast::<PyBool>().is_ok() {
        return Err(refused(format!("the bool {value}")));
    }
    if value.cast::<PyInt>().is_ok() {
        return exact_integer(value).ok_or_else(inexact);
    }
    // numpy scalars (and 0-d arrays) by their dtype, as `evaluate_array` takes arrays.
    let dtype = value.getattr(intern!(py, "dtype")).ok();
    if let Some(dtype) = dtype.as_ref().and_then(|d| d.cast::<PyArrayDescr>().ok()) {
        return match dtype.kind() {
            b'i' | b'u' => exact_integer(value).ok_or_else(inexact),
            b'f' if dtype.itemsize() <= 8 => value
                .extract::<f64>()
                .map_err(|_| refused(type_name(value))),
            _ => Err(refused(format!(
                "{} of dtype {}",
                type_name(value),
                dtype.str()?
            ))),
        };
    }
    value
        .extract::<f64>()
        .map_err(|_| refused(type_name(value)))
}

/// `(2,)`, `(3, 2)`, `()`: a shape as numpy prints it.
fn shape_text(shape: &[usize]) -> String {
    if let [n] = shape {
        format!("({n},)")
    } else {
        let dims: Vec<String> = shape.iter().map(ToString::to_string).collect();
        format!("({})", dims.join(", "))
    }
}

/// `obj` as a float64 ndarray, for the argument `arg` of shape `shape` (both for errors).
///
/// A float64 array is taken as it is; any other real array, and any array-like (lists,
/// tuples, nested lists), is converted when every value is exactly a float64: float16,
/// float32, and integers within 2**53. Bools, complex numbers, extended precision (which
/// would round), strings and objects are refused. The shape is the caller's to check.
fn float64_array<'py>(
    obj: &Bound<'py, PyAny>,
    arg: &str,
    shape: &str,
) -> PyResult<Bound<'py, PyUntypedArray>> {
    let py = obj.py();
    let expected = |got: String| {
        argument_err(
            py,
            format!("{arg}: expected real numbers of shape {shape}, got {got}"),
        )
    };
    if obj.cast::<PyString>().is_ok() || obj.cast::<PyBytes>().is_ok() {
        return Err(expected(format!("a {}", type_name(obj))));
    }
    let given = obj.cast::<PyUntypedArray>().is_ok();
    let array = if given {
        obj.clone()
    } else {
        py.import(intern!(py, "numpy"))?
            .call_method1(intern!(py, "asarray"), (obj,))
            .map_err(|e| {
                expected(format!(
                    "a {} that is not an array of numbers ({})",
                    type_name(obj),
                    e.value(py)
                ))
            })?
    };
    let array = array
        .cast_into::<PyUntypedArray>()
        .map_err(|_| expected(format!("a {}", type_name(obj))))?;
    let descr = array.dtype();
    let what = || -> PyResult<String> {
        let (d, s) = (descr.str()?, shape_text(array.shape()));
        Ok(if given {
            format!("an array of dtype {d} and shape {s}")
        } else {
            format!("a {} (as an array: dtype {d}, shape {s})", type_name(obj))
        })
    };
    match descr.kind() {
        b'f' if descr.itemsize() <= 8 => {}
        b'i' | b'u' => {
            if !array.is_empty() {
                for end in [intern!(py, "min"), intern!(py, "max")] {
                    if exact_integer(&array.call_method0(end)?).is_none() {
                        return Err(expected(format!(
                            "{} with integers beyond 2**53, which float64 cannot hold exactly",
                            what()?
                        )));
                    }
                }
            }
        }
        b'b' => {
            return Err(expected(format!(
                "{}; booleans are not inputs (convert with x.astype(float) if 0.0/1.0 is meant)",
                what()?
            )));
        }
        b'f' => {
            return Err(expected(format!(
                "{}, which float64 would round; convert with numpy.asarray(x, dtype=numpy.float64) \
                 if that is meant",
                what()?
            )));
        }
        _ => return Err(expected(what()?)),
    }
    if descr.is_equiv_to(&dtype::<f64>(py)) {
        return Ok(array);
    }
    let converted = array.call_method1(intern!(py, "astype"), (dtype::<f64>(py),))?;
    Ok(converted.cast_into::<PyUntypedArray>()?)
}

/// `items` (the `inputs` or `outputs` of a description) as a list of dicts: `Variable`
/// objects (anything with `to_dict(role)`) are converted, dicts kept as they are.
fn variable_list<'py>(items: &Bound<'py, PyAny>, role: &str) -> PyResult<Bound<'py, PyList>> {
    let py = items.py();
    let not_a_list = || {
        argument_err(
            py,
            format!("{role}s: expected a list, got {}", type_name(items)),
        )
    };
    if items.cast::<PyString>().is_ok() || items.cast::<PyDict>().is_ok() {
        return Err(not_a_list());
    }
    let list = PyList::empty(py);
    for (index, item) in items.try_iter().map_err(|_| not_a_list())?.enumerate() {
        let item = item?;
        if item.cast::<PyDict>().is_ok() {
            list.append(item)?;
        } else if item.hasattr(intern!(py, "to_dict"))? {
            list.append(item.call_method1(intern!(py, "to_dict"), (role,))?)?;
        } else {
            return Err(argument_err(
                py,
                format!(
                    "{role}s[{index}]: expected a Variable or a dict, got {}",
                    type_name(&item)
                ),
            ));
        }
    }
    Ok(list)
}

/// A description as a dict the crate's serde form reads: a copy of the mapping with its
/// variables as dicts ([`variable_list`]); the arguments the crate would misread refused by
/// name (`rules` as one string rather than a list).
fn description_dict<'py>(description: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyDict>> {
    let py = description.py();
    let mapping = description.cast::<PyMapping>().map_err(|_| {
        argument_err(
            py,
            format!(
                "expected a dict description, got {}",
                type_name(description)
            ),
        )
    })?;
    let d = PyDict::new(py);
    d.update(mapping)?;
    for role in ["input", "output"] {
        let key = if role == "input" { "inputs" } else { "outputs" };
        if let Some(items) = d.get_item(key)? {
            d.set_item(key, variable_list(&items, role)?)?;
        }
    }
    if let Some(rules) = d.get_item("rules")?
        && rules.cast::<PyString>().is_ok()
    {
        return Err(argument_err(
            py,
            "rules: expected a list of rules, got one string",
        ));
    }
    Ok(d)
}

/// `path` as text, each list item followed by its `name` when it has one:
/// ``inputs[0] `x`.terms[2] `far` ``.
fn place_of(root: &Bound<'_, PyAny>, path: &serde_path_to_error::Path) -> String {
    use serde_path_to_error::Segment;
    use std::fmt::Write;
    let mut place = String::new();
    let mut node = Some(root.clone());
    for segment in path {
        match segment {
            Segment::Seq { index } => {
                let _ = write!(place, "[{index}]");
                node = node.and_then(|n| n.get_item(index).ok());
                let name = node
                    .as_ref()
                    .and_then(|n| n.cast::<PyDict>().ok()?.get_item("name").ok()?)
                    .and_then(|n| n.cast_into::<PyString>().ok());
                if let Some(name) = name {
                    let _ = write!(place, " `{name}`");
                }
            }
            Segment::Map { key } | Segment::Enum { variant: key } => {
                if !place.is_empty() {
                    place.push('.');
                }
                place.push_str(key);
                node = node.and_then(|n| n.get_item(key.as_str()).ok());
            }
            Segment::Unknown => node = None,
        }
    }
    place
}

/// The system a description describes: read by the crate's serde form ([`DefinitionSpec`]:
/// unknown keys refused, rules as text or postfix), its rule texts parsed, then checked.
///
/// A value the serde form refuses is a `DefinitionError` naming its place
/// (``inputs[0] `x`.universe``); a rule text that does not parse a `ParseError` with `rule`,
/// `text` and `column`; a definition the engine refuses the error of its kind.
fn from_description(description: &Bound<'_, PyAny>) -> PyResult<PyFuzzySystem> {
    let py = description.py();
    let d = description_dict(description)?;
    let mut de = pythonize::Depythonizer::from_object(d.as_any());
    let spec: DefinitionSpec<'static, f64> =
        serde_path_to_error::deserialize(&mut de).map_err(|e| {
            let place = place_of(d.as_any(), e.path());
            let message = e.into_inner().to_string();
            if place.is_empty() {
                Raise::description(message)
            } else {
                Raise::description(message).within(&place)
            }
            .into_pyerr(py)
        })?;
    let definition = spec.resolve().map_err(|e| {
        Raise::fuzzy(&e.error)
            .in_rule(e.index, &e.text)
            .into_pyerr(py)
    })?;
    PyFuzzySystem::checked(py, definition)
}

#[pymethods]
impl PyFuzzySystem {
    /// Builds a system from keyword arguments.
    ///
    /// Args:
    ///     name: the system's name.
    ///     inputs: :class:`Variable` objects (or dicts in the description format), in the
    ///         order :meth:`evaluate_values` takes their values.
    ///     outputs: :class:`Variable` objects (or dicts), in the order results come back.
    ///     rules: rule text such as ``"if x is near and not y is far then z is left with 0.5"``
    ///         (or dicts in the postfix form of ``to_dict(rule_format="postfix")``).
    ///     conjunction, implication: a T-norm name: ``"minimum"``, ``"algebraic_product"``,
    ///         ``"bounded_difference"``, ``"drastic_product"``, ``"einstein_product"``,
    ///         ``"hamacher_product"``, ``"nilpotent_minimum"`` (default ``"minimum"``).
    ///     disjunction, aggregation: an S-norm name: ``"maximum"``, ``"algebraic_sum"``,
    ///         ``"bounded_sum"``, ``"drastic_sum"``, ``"einstein_sum"``, ``"hamacher_sum"``,
    ///         ``"nilpotent_maximum"`` (default ``"maximum"``).
    ///     resolution: samples over an output universe for sets without an exact centroid
    ///         (default 1000).
    ///
    /// The same as :meth:`from_dict` of the description these arguments make.
    ///
    /// Raises:
    ///     DefinitionError: the engine refuses the definition (names the variable, term or rule).
    ///     ParseError: a rule does not parse (``column``, ``rule``, ``text``).
    #[classmethod]
    #[pyo3(signature = (*, name, inputs, outputs, rules, conjunction=None, disjunction=None, implication=None, aggregation=None, resolution=None))]
    #[allow(clippy::too_many_arguments)]
    fn build(
        _cls: &Bound<'_, pyo3::types::PyType>,
        py: Python<'_>,
        name: &str,
        inputs: &Bound<'_, PyAny>,
        outputs: &Bound<'_, PyAny>,
        rules: &Bound<'_, PyAny>,
        conjunction: Option<&Bound<'_, PyAny>>,
        disjunction: Option<&Bound<'_, PyAny>>,
        implication: Option<&Bound<'_, PyAny>>,
        aggregation: Option<&Bound<'_, PyAny>>,
        resolution: Option<usize>,
    ) -> PyResult<Self> {
        let d = PyDict::new(py);
        d.set_item("name", name)?;
        d.set_item("inputs", inputs)?;
        d.set_item("outputs", outputs)?;
        d.set_item("rules", rules)?;
        let operators = PyDict::new(py);
        for (key, value) in [
            ("conjunction", conjunction),
            ("disjunction", disjunction),
            ("implication", implication),
            ("aggregation", aggregation),
        ] {
            if let Some(value) = value {
                operators.set_item(key, value)?;
            }
        }
        if !operators.is_empty() {
            d.set_item("operators", operators)?;
        }
        if let Some(resolution) = resolution {
            d.set_item("resolution", resolution)?;
        }
        from_description(d.as_any())
    }

    /// Builds a system from a description: a dict as :meth:`to_dict` returns it (keys
    /// ``name``, ``inputs``, ``outputs``, ``rules``, optional ``operators`` and ``resolution``;
    /// any other key is refused). Variables may be :class:`Variable` objects; each rule is
    /// text or a dict in the postfix form.
    ///
    /// Raises:
    ///     DefinitionError: the description is malformed (the message names the place, e.g.
    ///         ``inputs[0] `x`.universe``) or the engine refuses it.
    ///     ParseError: a rule does not parse (``column``, ``rule``, ``text``).
    ///     InputError: the description is not a dict, or its variables not a list.
    #[classmethod]
    fn from_dict(
        _cls: &Bound<'_, pyo3::types::PyType>,
        description: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        from_description(description)
    }

    /// Builds a system from JSON text (as :meth:`to_json` writes it; Python's ``json``
    /// dialect, so open shoulders may be ``Infinity`` / ``-Infinity``).
    ///
    /// Raises:
    ///     json.JSONDecodeError: the text is not JSON.
    ///     DefinitionError, ParseError: as :meth:`from_dict`.
    #[classmethod]
    fn from_json(cls: &Bound<'_, pyo3::types::PyType>, text: &str) -> PyResult<Self> {
        let py = cls.py();
        let value = py.import("json")?.call_method1("loads", (text,))?;
        Self::from_dict(cls, &value)
    }

    /// The description of this system: a dict of plain Python values that
    /// :meth:`from_dict` reads back. Rules are text (``rule_format="text"``, default) or the
    /// engine's postfix form (``rule_format="postfix"``).
    #[pyo3(signature = (rule_format = "text"))]
    fn to_dict<'py>(&self, py: Python<'py>, rule_format: &str) -> PyResult<Bound<'py, PyAny>> {
        let value = pythonize(py, self.system.definition())
            .map_err(|e| description_err(py, e.to_string()))?;
        match rule_format {
            "postfix" => {}
            "text" => {
                let texts: Vec<String> = self
                    .system
                    .rules()
                    .iter()
                    .map(|r| format_rule(r, self.system.inputs(), self.system.outputs()))
                    .collect();
                value.set_item("rules", texts)?;
            }
            other => {
                return Err(argument_err(
                    py,
                    format!("rule_format must be \"text\" or \"postfix\", got {other:?}"),
                ));
            }
        }
        Ok(value)
    }

    /// The description as JSON text (Python's ``json`` dialect: infinite shoulders are
    /// written ``Infinity``). ``indent`` as for ``json.dumps``.
    #[pyo3(signature = (indent = None, rule_format = "text"))]
    fn to_json(
        &self,
        py: Python<'_>,
        indent: Option<&Bound<'_, PyAny>>,
        rule_format: &str,
    ) -> PyResult<String> {
        let d = self.to_dict(py, rule_format)?;
        crate::dumps_json(py, d.as_any(), indent)
    }

    /// A thesis system that ships with the package, by name (``"obstacle_avoidance"``,
    /// ``"two_sensor_example.fis"``, ...): the same as ``braitenberg.data.fuzzy_system(name)``,
    /// which this calls; :func:`braitenberg.data.fuzzy_systems` lists the names.
    ///
    /// Raises:
    ///     braitenberg.data.UnknownNameError: no such system (a ``KeyError`` and
    ///         ``ValueError``; the message lists the systems that ship).
    #[classmethod]
    fn builtin<'py>(
        cls: &Bound<'py, PyType>,
        name: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let py = cls.py();
        py.import(intern!(py, "braitenberg.data"))?
            .call_method1(intern!(py, "fuzzy_system"), (name,))
    }

    /// Reads a system from a file, in the format its extension names: ``.fis`` (MATLAB Fuzzy
    /// Logic Toolbox), ``.fll`` (fuzzylite) or ``.fcl`` (IEC 61131-7), case-insensitive.
    ///
    /// Raises:
    ///     FileNotFoundError, OSError: the file cannot be read (``filename`` is the path).
    ///     InputError: the extension is none of the three.
    ///     ParseError: the text does not parse, or uses a construct the engine cannot
    ///         express exactly (``line``, ``column``, ``format``, ``construct`` and ``path``
    ///         are attributes; the message starts with the path).
    ///     DefinitionError: the file parses but the engine refuses the system.
    #[classmethod]
    #[allow(clippy::needless_pass_by_value)] // pyo3 extracts `os.PathLike` / str as an owned path
    fn load(cls: &Bound<'_, pyo3::types::PyType>, path: PathBuf) -> PyResult<Self> {
        let py = cls.py();
        let shown = path.display().to_string();
        let def = format_of_path(py, &path)?
            .load(&path)
            .map_err(|e| match e {
                LoadError::Io { source, .. } => os_error(&source, &shown),
                LoadError::Format(e) => Raise::format(&e, Some(&shown), false).into_pyerr(py),
            })?;
        FuzzySystem::new(def)
            .map(|system| Self::wrap(py, system))
            .map_err(|e| Raise::fuzzy(&e).within(&shown).into_pyerr(py))
    }

    /// Writes the system to a file, in the format its extension names (``.fis``, ``.fll`` or
    /// ``.fcl``); :meth:`load` reads it back to an equal system.
    ///
    /// Raises:
    ///     InputError: the extension is none of the three.
    ///     DefinitionError: the format cannot express a construct of this system exactly
    ///         (kind ``"unsupported"``, ``construct`` names it; e.g. a curved term in FCL).
    ///     FileNotFoundError, OSError: the file cannot be written.
    ///
    /// ``dialect`` (FCL only): ``"standard"`` (IEC 61131-7, default), ``"fuzzylite"`` (loads in
    /// fuzzylite: ``ACCU`` in ``DEFUZZIFY``, its term classes and rule text) or
    /// ``"jfuzzylogic"`` (jFuzzyLogic's functions).
    #[allow(clippy::needless_pass_by_value)] // pyo3 extracts `os.PathLike` / str as an owned path
    #[pyo3(signature = (path, dialect = "standard"))]
    fn save(&self, py: Python<'_>, path: PathBuf, dialect: &str) -> PyResult<()> {
        let shown = path.display().to_string();
        let format = format_of_path(py, &path)?;
        let dialect = dialect_named(py, dialect)?;
        let text = format
            .write_dialect(self.system.definition(), dialect)
            .map_err(|e| Raise::format(&e, Some(&shown), true).into_pyerr(py))?;
        std::fs::write(&path, text).map_err(|e| os_error(&e, &shown))
    }

    /// Reads a system from text in ``format``: ``"fis"``, ``"fll"`` or ``"fcl"``.
    ///
    /// Raises:
    ///     InputError: an unknown format name.
    ///     ParseError: the text does not parse (``line`` and ``column`` are 1-based;
    ///         ``path`` is None).
    ///     DefinitionError: the text parses but the engine refuses the system.
    #[classmethod]
    fn from_string(
        cls: &Bound<'_, pyo3::types::PyType>,
        text: &str,
        format: &str,
    ) -> PyResult<Self> {
        let py = cls.py();
        let format = format_named(py, format)?;
        let def = format
            .read(text)
            .map_err(|e| Raise::format(&e, None, false).into_pyerr(py))?;
        Self::checked(py, def)
    }

    /// The system as text in ``format``: ``"fis"``, ``"fll"`` or ``"fcl"`` (what :meth:`save`
    /// writes to a file), FCL in ``dialect`` (``"standard"``, ``"fuzzylite"``, ``"jfuzzylogic"``).
    ///
    /// Raises:
    ///     InputError: an unknown format name.
    ///     DefinitionError: the format cannot express a construct of this system exactly.
    #[pyo3(name = "to_string", signature = (format, dialect = "standard"))]
    fn to_text(&self, py: Python<'_>, format: &str, dialect: &str) -> PyResult<String> {
        let dialect = dialect_named(py, dialect)?;
        format_named(py, format)?
            .write_dialect(self.system.definition(), dialect)
            .map_err(|e| Raise::format(&e, None, true).into_pyerr(py))
    }

    /// Evaluates the system and returns ``{output name: value}``.
    ///
    /// Inputs by name (``evaluate(left=8.0, right=20.0)`` or ``evaluate({"left": 8.0, ...})``)
    /// or by position: one number per input (``evaluate(8.0, 20.0)``) or one sequence
    /// (``evaluate([8.0, 20.0])``, a tuple, or a 1-D array of any real dtype).
    /// ``system(...)`` is the same. A value is a float, an integer float64 holds exactly
    /// (within 2**53) or a numpy float/integer scalar; bools are refused.
    ///
    /// Raises:
    ///     InputError: a missing, unknown, non-numeric, NaN or (policy ``"reject"``)
    ///         out-of-range input, or the wrong number of inputs.
    ///     NoRuleFiredError: no rule fired for an output whose policy is ``"error"``.
    #[pyo3(signature = (*args, **kwargs))]
    fn evaluate<'py>(
        &mut self,
        py: Python<'py>,
        args: &Bound<'py, PyTuple>,
        kwargs: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        match (args.len(), kwargs) {
            (0, Some(kw)) => self.fill_by_name(py, kw.as_any())?,
            (1, None) => {
                let arg = args.get_item(0)?;
                if arg.cast::<PyMapping>().is_ok() {
                    self.fill_by_name(py, &arg)?;
                } else if arg.cast::<PyString>().is_ok() || arg.try_iter().is_ok() {
                    self.fill_by_position(py, &arg)?;
                } else {
                    // One value: the input of a one-input system.
                    self.fill_by_position(py, args.as_any())?;
                }
            }
            (n, None) if n >= 2 => self.fill_by_position(py, args.as_any())?,
            (n, kw) => {
                let names: Vec<String> = self
                    .system
                    .inputs()
                    .iter()
                    .map(|v| format!("{}=...", v.name))
                    .collect();
                return Err(argument_err(
                    py,
                    format!(
                        "pass the inputs one way: by keyword ({}), as one mapping or one \
                         sequence, or as {} positional numbers in input order; got {n} \
                         positional and {} keyword argument(s)",
                        names.join(", "),
                        self.inputs.len(),
                        kw.map_or(0, PyDictMethods::len)
                    ),
                ));
            }
        }
        self.run(py)?;
        self.output_dict(py)
    }

    /// Same as :meth:`evaluate`.
    #[pyo3(signature = (*args, **kwargs))]
    fn __call__<'py>(
        &mut self,
        py: Python<'py>,
        args: &Bound<'py, PyTuple>,
        kwargs: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        self.evaluate(py, args, kwargs)
    }

    /// The fast path for one evaluation: input values in order (a tuple, list or 1-D array of
    /// any real dtype, converted exactly as :meth:`evaluate_array` does) to a tuple of output
    /// values in order.
    ///
    /// Raises:
    ///     InputError, NoRuleFiredError: as :meth:`evaluate`.
    fn evaluate_values<'py>(
        &mut self,
        py: Python<'py>,
        values: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyTuple>> {
        self.fill_by_position(py, values)?;
        self.run(py)?;
        PyTuple::new(py, &self.outputs)
    }

    /// Evaluates many rows at once, without holding the GIL.
    ///
    /// ``array`` has shape ``(n_inputs,)`` or ``(n_rows, n_inputs)``; the result, float64,
    /// has shape ``(n_outputs,)`` or ``(n_rows, n_outputs)``. ``array`` is an ndarray of any
    /// real dtype or an array-like (a list, tuple or nested list), converted to float64 only
    /// where that is exact: float16, float32 (a Gymnasium observation gives the outputs of the
    /// same values in float64) and integers within 2**53. Bool, complex, extended precision
    /// (``numpy.longdouble``), string and object arrays are refused, never narrowed or
    /// reinterpreted; a float64 array is read without a copy of its own. Rows are evaluated
    /// in order with this system's working memory (so "hold" outputs carry from row to row),
    /// and afterwards describe the last row.
    ///
    /// ``threads``: how many threads a 2-D batch may use; ``None`` (default) as many as the
    /// machine has cores, ``1`` only the calling thread. Each thread takes at least 2048 rows,
    /// and a system with a "hold" output always runs on one; the results are bit-identical
    /// whatever the count.
    ///
    /// Raises:
    ///     InputError: a dtype or shape it does not take (the message names ``array``, the
    ///         shape expected and what was given), or a refused input (attribute ``row``, the
    ///         first failing row).
    ///     NoRuleFiredError: as :meth:`evaluate` (attribute ``row``).
    ///     ValueError: ``threads`` below 1.
    #[pyo3(signature = (array, *, threads = None))]
    fn evaluate_array<'py>(
        &mut self,
        py: Python<'py>,
        array: &Bound<'py, PyAny>,
        threads: Option<i64>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let threads = match threads {
            None => 0,
            Some(t) if t >= 1 => usize::try_from(t).unwrap_or(usize::MAX),
            Some(t) => {
                return Err(argument_err(
                    py,
                    format!("threads must be at least 1 (or None for all cores), got {t}"),
                ));
            }
        };
        let ni = self.inputs.len();
        let no = self.outputs.len();
        if ni == 0 || no == 0 {
            // `FuzzySystem::new` refuses such systems; checked here so `chunks_exact` cannot panic.
            return Err(argument_err(py, "the system has no inputs or no outputs"));
        }
        let expected_shape = format!("({ni},) or (n_rows, {ni})");
        let array = float64_array(array, "array", &expected_shape)?;
        let (values, rows, two_d) = if let Ok(a) = array.cast::<PyArray2<f64>>() {
            let ro = a
                .try_readonly()
                .map_err(|e| argument_err(py, e.to_string()))?;
            let &[rows, cols] = ro.shape() else {
                return Err(argument_err(py, "array: expected a 2-D array"));
            };
            if cols != ni {
                return Err(argument_err(
                    py,
                    format!("array: expected shape (n_rows, {ni}), got ({rows}, {cols})"),
                ));
            }
            // `as_slice` is memory order, which is row order only for C-contiguous arrays.
            let values: Vec<f64> = match ro.as_slice() {
                Ok(s) if ro.is_c_contiguous() => s.to_vec(),
                _ => ro.as_array().iter().copied().collect(),
            };
            (values, rows, true)
        } else if let Ok(a) = array.cast::<PyArray1<f64>>() {
            let values = array1_to_vec(py, a)?;
            if values.len() != ni {
                return Err(argument_err(
                    py,
                    format!("array: expected shape ({ni},), got ({},)", values.len()),
                ));
            }
            (values, 1, false)
        } else {
            return Err(argument_err(
                py,
                format!(
                    "array: expected shape {expected_shape}, got shape {}",
                    shape_text(array.shape())
                ),
            ));
        };
        let mut out = vec![0.0; rows * no];
        let system = &self.system;
        let scratch = &mut self.scratch;
        let mut batch = || system.evaluate_rows_parallel(&values, scratch, &mut out, threads);
        let result = if two_d { py.detach(batch) } else { batch() };
        result.map_err(|e| Raise::fuzzy(&e.error).at_row(e.row).into_pyerr(py))?;
        if let Some(last) = out.rchunks_exact(no).next() {
            self.outputs.copy_from_slice(last);
        }
        let flat = PyArray1::from_vec(py, out);
        if two_d {
            Ok(flat.reshape([rows, no])?.into_any())
        } else {
            Ok(flat.into_any())
        }
    }

    /// The firing strength of every rule in the last evaluation (float64 ndarray, one per
    /// rule, in :attr:`rules` order; zeros before the first evaluation).
    fn firing_strengths<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.system.firing_strengths(&self.scratch))
    }

    /// The degree of ``output``'s aggregated fuzzy set at each of ``xs`` in the last
    /// evaluation (float64 ndarray; zeros for a Sugeno output or before any evaluation).
    ///
    /// Raises:
    ///     InputError: ``output`` is not an output's name.
    // pyo3 extracts arguments by value.
    #[allow(clippy::needless_pass_by_value)]
    fn aggregated_set<'py>(
        &self,
        py: Python<'py>,
        output: &str,
        xs: PyArrayLike1<'py, f64, AllowTypeChange>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let o = self.output_named(py, output)?;
        let degrees = xs
            .as_array()
            .iter()
            .map(|&x| self.system.aggregated_degree(&self.scratch, o, x))
            .collect::<Result<Vec<f64>, _>>()
            .map_err(|e| fuzzy_err(py, &e))?;
        Ok(PyArray1::from_vec(py, degrees))
    }

    /// Whether any rule fired for ``output`` in the last evaluation.
    ///
    /// Raises:
    ///     InputError: ``output`` is not an output's name.
    fn output_fired(&self, py: Python<'_>, output: &str) -> PyResult<bool> {
        let o = self.output_named(py, output)?;
        Ok(self.system.output_fired(&self.scratch, o))
    }

    /// Forgets the last evaluation (held outputs start again from their initial values).
    fn reset(&mut self) {
        self.scratch = Scratch::new(&self.system);
    }

    /// An independent copy of the system with fresh working memory.
    fn copy(&self, py: Python<'_>) -> Self {
        Self::wrap(py, self.system.clone())
    }

    fn __copy__(&self, py: Python<'_>) -> Self {
        self.copy(py)
    }

    fn __deepcopy__(&self, py: Python<'_>, _memo: &Bound<'_, PyAny>) -> Self {
        self.copy(py)
    }

    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, (Bound<'py, PyAny>,))> {
        let py = slf.py();
        let d = slf.borrow().to_dict(py, "postfix")?;
        Ok((slf.get_type().getattr("from_dict")?, (d,)))
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<Self>()
            .ok()
            .and_then(|o| {
                o.try_borrow()
                    .ok()
                    .map(|o| o.system.definition() == self.system.definition())
            })
            .unwrap_or(false)
    }

    /// The system's name.
    #[getter]
    fn name(&self) -> &str {
        self.system.name()
    }

    /// ``{input name: (min, max)}``, in input order.
    #[getter]
    fn inputs<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (name, v) in self.input_names.iter().zip(self.system.inputs()) {
            d.set_item(name.bind(py), (v.universe.min, v.universe.max))?;
        }
        Ok(d)
    }

    /// ``{output name: (min, max)}``, in output order.
    #[getter]
    fn outputs<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (name, v) in self.output_names.iter().zip(self.system.outputs()) {
            d.set_item(name.bind(py), (v.universe.min, v.universe.max))?;
        }
        Ok(d)
    }

    /// The rules as text, in order.
    #[getter]
    fn rules(&self) -> Vec<String> {
        self.system
            .rules()
            .iter()
            .map(|r| format_rule(r, self.system.inputs(), self.system.outputs()))
            .collect()
    }

    fn __repr__(&self) -> String {
        let names = |v: Vec<&str>| {
            v.iter()
                .map(|n| format!("{n:?}"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        format!(
            "FuzzySystem(name={:?}, inputs=[{}], outputs=[{}], rules={})",
            self.system.name(),
            names(self.system.inputs().iter().map(|v| &*v.name).collect()),
            names(self.system.outputs().iter().map(|v| &*v.name).collect()),
            self.system.rules().len()
        )
    }
}

const FORMAT_NAMES: &str = "\"fis\" (MATLAB), \"fll\" (fuzzylite) or \"fcl\" (IEC 61131-7)";

/// `"fis"`, `".FLL"`, ... -> the format.
fn format_named(py: Python<'_>, name: &str) -> PyResult<Format> {
    let bare = name.strip_prefix('.').unwrap_or(name).to_ascii_lowercase();
    match bare.as_str() {
        "fis" => Ok(Format::Fis),
        "fll" => Ok(Format::Fll),
        "fcl" => Ok(Format::Fcl),
        _ => Err(argument_err(
            py,
            format!("unknown fuzzy file format {name:?}; use {FORMAT_NAMES}"),
        )),
    }
}

/// `"fuzzylite"`, ... -> the FCL dialect.
fn dialect_named(py: Python<'_>, name: &str) -> PyResult<formats::Dialect> {
    formats::Dialect::from_name(name).ok_or_else(|| {
        argument_err(
            py,
            format!(
                "unknown FCL dialect {name:?}; use \"standard\", \"fuzzylite\" or \"jfuzzylogic\""
            ),
        )
    })
}

/// The format a path's extension names.
fn format_of_path(py: Python<'_>, path: &Path) -> PyResult<Format> {
    Format::from_path(path).ok_or_else(|| {
        let ext = path.extension().map_or_else(
            || "no extension".to_owned(),
            |e| format!(".{}", e.to_string_lossy()),
        );
        argument_err(
            py,
            format!(
                "{}: unknown fuzzy file type ({ext}); use the extension .fis, .fll or .fcl",
                path.display()
            ),
        )
    })
}

fn thesis_system(
    py: Python<'_>,
    system: Result<FuzzySystem<'static, f64>, CoreError>,
) -> PyResult<PyFuzzySystem> {
    system
        .map(|s| PyFuzzySystem::wrap(py, s))
        .map_err(|e| fuzzy_err(py, &e))
}

/// Section 3.2's two-sensor example: ``left``, ``right`` sonar [m] to ``steer`` [rad, CCW
/// positive]; ``left=8, right=20`` gives about -0.87 rad (turn right).
#[pyfunction]
pub(crate) fn two_sensor_example(py: Python<'_>) -> PyResult<PyFuzzySystem> {
    thesis_system(py, thesis::two_sensor_example())
}

/// Table 3-1: six sonar ranges [m], left to right, to ``steer`` [rad, CCW positive].
#[pyfunction]
pub(crate) fn obstacle_avoidance(py: Python<'_>) -> PyResult<PyFuzzySystem> {
    thesis_system(py, thesis::obstacle_avoidance())
}

/// Table 3-2, narrow "ahead": goal distance ``del_xy`` [m] and bearing ``del_theta`` [rad]
/// to ``speed`` [m/s] and ``steer`` [rad].
#[pyfunction]
pub(crate) fn move_to_goal(py: Python<'_>) -> PyResult<PyFuzzySystem> {
    thesis_system(py, thesis::move_to_goal())
}

/// Table 3-2 with the wide "clear ahead" of figure 3-15.
#[pyfunction]
pub(crate) fn move_to_goal_clear_ahead(py: Python<'_>) -> PyResult<PyFuzzySystem> {
    thesis_system(py, thesis::move_to_goal_clear_ahead())
}

/// Table 3-3: ``front``, ``left``, ``right`` sonar ranges [m] to ``wallsteer`` [rad].
#[pyfunction]
pub(crate) fn wall_following(py: Python<'_>) -> PyResult<PyFuzzySystem> {
    thesis_system(py, thesis::wall_following())
}

/// Adds the class and the thesis functions to the module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyFuzzySystem>()?;
    m.add_function(wrap_pyfunction!(two_sensor_example, m)?)?;
    m.add_function(wrap_pyfunction!(obstacle_avoidance, m)?)?;
    m.add_function(wrap_pyfunction!(move_to_goal, m)?)?;
    m.add_function(wrap_pyfunction!(move_to_goal_clear_ahead, m)?)?;
    m.add_function(wrap_pyfunction!(wall_following, m)?)?;
    Ok(())
}
