//! `braitenberg.robot`: the 4WS4WD robot of thesis chapter 4 (`braitenberg-robot`), plus the
//! differential and car-like drives.
//!
//! Conversions only: Python values become the crate's types, the crate's results become Python
//! values (numpy arrays for per-wheel data), every `RobotError` becomes `RobotError` or
//! `RobotValueError` through `errors.rs`. Every choice about motion is the crate's.

use braitenberg_robot::{
    self as core_robot, BodyTwist, CarLike, ChassisConfig, ChassisGeometry, DifferentialDrive,
    Drive, DriveCommand, FourWheelSteer, Icr, IkSolution, Posture, RobotError as RobotCore,
    TickRecord, WheelCommand, WheelId,
};
use numpy::{
    AllowTypeChange, PyArray1, PyArray2, PyArrayLike1, PyArrayLike2, PyArrayMethods,
    PyUntypedArrayMethods,
};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyMapping, PyString, PyTuple, PyType};
use pythonize::{depythonize, pythonize};

use braitenberg_sim::names;

use crate::errors::{Raise, robot_argument_err, robot_err, type_name};

// ---------------------------------------------------------------------------------------------
// Argument conversion

/// `N` numbers from a sequence or 1-D array (any numeric dtype).
fn numbers<const N: usize>(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<[f64; N]> {
    let py = obj.py();
    let wrong = |found: String| {
        robot_argument_err(py, format!("{what}: expected {N} numbers, got {found}"))
    };
    if obj.cast::<PyString>().is_ok() {
        return Err(wrong(String::from("a string")));
    }
    let a: PyArrayLike1<'_, f64, AllowTypeChange> =
        obj.extract().map_err(|_| wrong(type_name(obj)))?;
    let view = a.as_array();
    if view.len() != N {
        return Err(wrong(format!("{} values", view.len())));
    }
    let mut out = [0.0; N];
    for (o, x) in out.iter_mut().zip(view.iter()) {
        *o = *x;
    }
    Ok(out)
}

/// A `(n, cols)` float64 matrix (row-major copy) from an ndarray or nested sequence.
fn rows(obj: &Bound<'_, PyAny>, cols: usize, what: &str) -> PyResult<(Vec<f64>, usize)> {
    let py = obj.py();
    let a: PyArrayLike2<'_, f64, AllowTypeChange> = obj.extract().map_err(|_| {
        robot_argument_err(
            py,
            format!(
                "{what}: expected a 2-D array of shape (n, {cols}), got {}",
                type_name(obj)
            ),
        )
    })?;
    let &[n, c] = a.shape() else {
        return Err(robot_argument_err(
            py,
            format!("{what}: expected a 2-D array"),
        ));
    };
    if c != cols {
        return Err(robot_argument_err(
            py,
            format!("{what}: expected shape (n, {cols}), got ({n}, {c})"),
        ));
    }
    Ok((a.as_array().iter().copied().collect(), n))
}

fn twist_arg(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<BodyTwist> {
    let t = if let Ok(t) = obj.cast::<PyBodyTwist>() {
        t.get().inner
    } else {
        let [vx, vy, w] = numbers::<3>(obj, what)?;
        BodyTwist::new(vx, vy, w)
    };
    t.check_finite().map_err(|e| robot_err(obj.py(), &e))?;
    Ok(t)
}

/// The model's check of a steer pair given to one of its pure helpers.
fn pair_arg(py: Python<'_>, beta_1_rad: f64, beta_2_rad: f64) -> PyResult<()> {
    core_robot::check_steer_pair(beta_1_rad, beta_2_rad).map_err(|e| robot_err(py, &e))
}

fn posture_arg(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Posture> {
    let p = if let Ok(p) = obj.cast::<PyPosture>() {
        p.get().inner
    } else {
        let [x, y, h] = numbers::<3>(obj, what)?;
        Posture::new(x, y, h)
    };
    [
        ("posture.x_m", p.x_m),
        ("posture.y_m", p.y_m),
        ("posture.heading_rad", p.heading_rad),
    ]
    .into_iter()
    .try_for_each(|(name, v)| core_robot::check_finite(name, v))
    .map_err(|e| robot_err(obj.py(), &e))?;
    Ok(p)
}

fn wheels_arg(angles: &Bound<'_, PyAny>, speeds: &Bound<'_, PyAny>) -> PyResult<[WheelCommand; 4]> {
    let a = numbers::<4>(angles, "angles")?;
    let s = numbers::<4>(speeds, "speeds")?;
    let mut out = [WheelCommand::default(); 4];
    for ((o, a), s) in out.iter_mut().zip(a).zip(s) {
        *o = WheelCommand::new(a, s);
    }
    Ok(out)
}

/// The wheel angles a steering starts from: four numbers, or all wheels at 0 rad for `None`.
fn previous_angles_arg(obj: Option<&Bound<'_, PyAny>>) -> PyResult<[f64; 4]> {
    match obj {
        Some(a) if !a.is_none() => numbers::<4>(a, "previous_angles"),
        _ => Ok([0.0; 4]),
    }
}

fn wheel_arg(py: Python<'_>, wheel: usize) -> PyResult<WheelId> {
    WheelId::ALL.get(wheel).copied().ok_or_else(|| {
        robot_argument_err(
            py,
            format!(
                "wheel = {wheel}: a wheel index is 0 (front left), 1 (rear left), 2 (rear right) \
                 or 3 (front right)"
            ),
        )
    })
}

/// The value of the enum `T` named `name` (its serde name), or a `RobotValueError` for
/// `argument` that lists the names.
fn enum_arg<T: serde::de::DeserializeOwned>(
    py: Python<'_>,
    argument: &str,
    name: &str,
) -> PyResult<T> {
    names::from_name(name).ok_or_else(|| {
        robot_argument_err(
            py,
            format!(
                "{argument} = {name:?}: expected {}",
                names::quoted_list(names::names_of::<T>())
            ),
        )
    })
}

/// The serde name of a value of an enum.
fn enum_name<T: serde::Serialize>(value: &T) -> String {
    names::name_of(value).unwrap_or_default()
}

/// The command of one row of `run`: which crate command three numbers are.
#[derive(Clone, Copy)]
enum CommandKind {
    Twist,
    Steer,
    SteerEta,
}

impl CommandKind {
    fn parse(py: Python<'_>, name: &str) -> PyResult<Self> {
        match name {
            "twist" => Ok(Self::Twist),
            "steer" => Ok(Self::Steer),
            "steer_eta" => Ok(Self::SteerEta),
            other => Err(robot_argument_err(
                py,
                format!(
                    "command kind {other:?}: expected \"twist\" (vx_mps, vy_mps, \
                     yaw_rate_radps), \"steer\" (speed_mps, beta_1_rad, beta_2_rad) or \
                     \"steer_eta\" (eta_per_s, beta_1_rad, beta_2_rad)"
                ),
            )),
        }
    }

    fn command(self, a: f64, b: f64, c: f64) -> DriveCommand {
        match self {
            Self::Twist => DriveCommand::Twist(BodyTwist::new(a, b, c)),
            Self::Steer => DriveCommand::Steer {
                speed_mps: a,
                beta_1_rad: b,
                beta_2_rad: c,
            },
            Self::SteerEta => DriveCommand::SteerEta {
                eta_per_s: a,
                beta_1_rad: b,
                beta_2_rad: c,
            },
        }
    }
}

/// A drive command: a `BodyTwist`, or a tuple `("twist", vx, vy, w)`,
/// `("steer", speed, beta_1, beta_2)`, `("steer_eta", eta, beta_1, beta_2)`.
fn command_arg(obj: &Bound<'_, PyAny>) -> PyResult<DriveCommand> {
    let py = obj.py();
    if let Ok(t) = obj.cast::<PyBodyTwist>() {
        return Ok(DriveCommand::Twist(t.get().inner));
    }
    let wrong = || {
        robot_argument_err(
            py,
            format!(
                "command: expected a BodyTwist or a tuple (\"twist\", vx_mps, vy_mps, \
                 yaw_rate_radps), (\"steer\", speed_mps, beta_1_rad, beta_2_rad) or \
                 (\"steer_eta\", eta_per_s, beta_1_rad, beta_2_rad), got {}",
                type_name(obj)
            ),
        )
    };
    if obj.cast::<PyString>().is_ok() {
        return Err(wrong());
    }
    let items: Vec<Bound<'_, PyAny>> = obj
        .try_iter()
        .map_err(|_| wrong())?
        .collect::<PyResult<_>>()
        .map_err(|_| wrong())?;
    let [kind, a, b, c] = items.as_slice() else {
        return Err(wrong());
    };
    let kind: String = kind.extract().map_err(|_| wrong())?;
    let kind = CommandKind::parse(py, &kind)?;
    let num = |v: &Bound<'_, PyAny>| -> PyResult<f64> {
        v.extract::<f64>().map_err(|_| {
            robot_argument_err(
                py,
                format!("command: expected numbers, got {}", type_name(v)),
            )
        })
    };
    Ok(kind.command(num(a)?, num(b)?, num(c)?))
}

/// A configuration dict for a drive: `overrides` (keys of the crate's config) over `default`.
fn config_with<T>(py: Python<'_>, default: &T, overrides: Option<&Bound<'_, PyAny>>) -> PyResult<T>
where
    T: serde::Serialize + serde::de::DeserializeOwned + Clone,
{
    let Some(overrides) = overrides.filter(|o| !o.is_none()) else {
        return Ok(default.clone());
    };
    let base = to_python(py, default)?.cast_into::<PyDict>()?;
    let mapping = overrides.cast::<PyMapping>().map_err(|_| {
        robot_argument_err(
            py,
            format!("config: expected a mapping, got {}", type_name(overrides)),
        )
    })?;
    for pair in mapping.items()?.iter() {
        let pair = pair.cast::<PyTuple>()?;
        let key = pair.get_item(0)?;
        if !base.contains(&key)? {
            let known: Vec<String> = base.keys().iter().map(|k| k.to_string()).collect();
            return Err(robot_argument_err(
                py,
                format!(
                    "config: unknown key {key}; known keys: {}",
                    known.join(", ")
                ),
            ));
        }
        base.set_item(key, pair.get_item(1)?)?;
    }
    depythonize(&base).map_err(|e| {
        Raise::robot_description(e.to_string())
            .within("config")
            .into_pyerr(py)
    })
}

// ---------------------------------------------------------------------------------------------
// Result conversion

/// A crate value as plain Python values (its serde form); a failure is a `RobotValueError`
/// of kind ``invalid_description``.
fn to_python<'py, T: serde::Serialize + ?Sized>(
    py: Python<'py>,
    value: &T,
) -> PyResult<Bound<'py, PyAny>> {
    pythonize(py, value).map_err(|e| Raise::robot_description(e.to_string()).into_pyerr(py))
}

type Matrix<'py> = Bound<'py, PyArray2<f64>>;
type Vector<'py> = Bound<'py, PyArray1<f64>>;

fn array4<'py>(py: Python<'py>, a: &[f64; 4]) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, a)
}

/// A row-major `(rows, cols)` array.
fn matrix(py: Python<'_>, values: Vec<f64>, rows: usize, cols: usize) -> PyResult<Matrix<'_>> {
    PyArray1::from_vec(py, values).reshape([rows, cols])
}

fn nalgebra_matrix<'py, R, C, S>(
    py: Python<'py>,
    m: &nalgebra::Matrix<f64, R, C, S>,
) -> PyResult<Bound<'py, PyArray2<f64>>>
where
    R: nalgebra::Dim,
    C: nalgebra::Dim,
    S: nalgebra::RawStorage<f64, R, C>,
{
    let (r, c) = m.shape();
    let mut v = Vec::with_capacity(r * c);
    for row in m.row_iter() {
        v.extend(row.iter().copied());
    }
    matrix(py, v, r, c)
}

fn vector3<'py>(py: Python<'py>, v: &nalgebra::Vector3<f64>) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, v.as_slice())
}

fn fmt_f(x: f64) -> String {
    format!("{x:?}")
}

fn rows_err(py: Python<'_>, row: usize, e: &RobotCore) -> PyErr {
    Raise::robot(e).at_row(row).into_pyerr(py)
}

// ---------------------------------------------------------------------------------------------
// Value classes

/// The `#[pymethods]` of a frozen class of three named numbers wrapping the crate type
/// `$inner` (whose `new` takes them in this order and `to_vector` gives them as a vector):
/// the constructor (each number defaults to 0), a getter per number, ``to_array``,
/// ``__hash__``, ``__repr__`` (``Name(a=.., b=.., c=..)``) and ``__reduce__``, plus the class's
/// own methods (`$extra`).
macro_rules! three_number_methods {
    (
        $ty:ident($inner:ident) {
            $(#[doc = $doc_a:literal])* $a:ident,
            $(#[doc = $doc_b:literal])* $b:ident,
            $(#[doc = $doc_c:literal])* $c:ident $(,)?
        } { $($extra:tt)* }
    ) => {
        #[pymethods]
        impl $ty {
            #[new]
            #[pyo3(signature = ($a = 0.0, $b = 0.0, $c = 0.0))]
            fn new($a: f64, $b: f64, $c: f64) -> Self {
                Self {
                    inner: $inner::new($a, $b, $c),
                }
            }

            $(#[doc = $doc_a])*
            #[getter]
            fn $a(&self) -> f64 {
                self.inner.$a
            }

            $(#[doc = $doc_b])*
            #[getter]
            fn $b(&self) -> f64 {
                self.inner.$b
            }

            $(#[doc = $doc_c])*
            #[getter]
            fn $c(&self) -> f64 {
                self.inner.$c
            }

            #[doc = concat!(
                "``(", stringify!($a), ", ", stringify!($b), ", ", stringify!($c),
                ")`` as a float64 array of shape ``(3,)``."
            )]
            // Python methods take `&self`.
            #[allow(clippy::wrong_self_convention)]
            fn to_array<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
                vector3(py, &self.inner.to_vector())
            }

            fn __hash__(&self) -> u64 {
                hash_floats(&[self.inner.$a, self.inner.$b, self.inner.$c])
            }

            fn __repr__(&self) -> String {
                format!(
                    concat!(
                        stringify!($inner), "(", stringify!($a), "={}, ", stringify!($b),
                        "={}, ", stringify!($c), "={})"
                    ),
                    fmt_f(self.inner.$a),
                    fmt_f(self.inner.$b),
                    fmt_f(self.inner.$c)
                )
            }

            fn __reduce__<'py>(slf: &Bound<'py, Self>) -> (Bound<'py, PyType>, (f64, f64, f64)) {
                let v = slf.get().inner;
                (slf.get_type(), (v.$a, v.$b, v.$c))
            }

            $($extra)*
        }
    };
}

/// Position and heading of the body in the world frame (thesis equation 4.1):
/// ``Posture(x_m, y_m, heading_rad)``, heading counter-clockwise from world x [rad].
///
/// Immutable, comparable and hashable. Wherever a posture is expected, a sequence of three
/// numbers ``(x_m, y_m, heading_rad)`` works too.
#[pyclass(name = "Posture", module = "braitenberg.robot", frozen, eq)]
#[derive(Clone, Copy, PartialEq)]
pub(crate) struct PyPosture {
    inner: Posture,
}

fn hash_floats(values: &[f64]) -> u64 {
    use core::hash::{Hash, Hasher};
    let mut h = std::hash::DefaultHasher::new();
    for v in values {
        // -0.0 == 0.0, so they must hash alike.
        let v = if *v == 0.0 { 0.0 } else { *v };
        v.to_bits().hash(&mut h);
    }
    h.finish()
}

three_number_methods!(PyPosture(Posture) {
    /// World x of the body origin [m].
    x_m,
    /// World y of the body origin [m].
    y_m,
    /// Heading of the body x axis, counter-clockwise from world x [rad].
    heading_rad,
} {
    /// ``R(theta)`` of equation 4.2 (corner entry 1, printed 0): world rates to body rates,
    /// a ``(3, 3)`` array.
    fn rotation_matrix<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        nalgebra_matrix(py, &self.inner.rotation_matrix())
    }

    /// The posture rate ``xi_dot = R(theta)^T twist`` of equation 4.11, shape ``(3,)``
    /// [m/s, m/s, rad/s].
    fn world_rate<'py>(
        &self,
        py: Python<'py>,
        twist: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let t = twist_arg(twist, "twist")?;
        Ok(vector3(py, &self.inner.world_rate(&t)))
    }

    /// The same posture with the heading wrapped into ``[-pi, pi)``.
    fn wrapped(&self) -> Self {
        Self {
            inner: self.inner.wrapped(),
        }
    }

    /// A world point ``(x, y)`` [m] expressed in the body frame, as ``(x_m, y_m)``.
    fn world_to_body(&self, x_world_m: f64, y_world_m: f64) -> (f64, f64) {
        self.inner.world_to_body(x_world_m, y_world_m)
    }
});

/// Velocity of the body, in the body frame (x forward, y left):
/// ``BodyTwist(vx_mps, vy_mps, yaw_rate_radps)``; the thesis's ``R(theta) xi_dot``.
///
/// Immutable, comparable and hashable. Wherever a twist is expected, a sequence of three
/// numbers ``(vx_mps, vy_mps, yaw_rate_radps)`` works too.
#[pyclass(name = "BodyTwist", module = "braitenberg.robot", frozen, eq)]
#[derive(Clone, Copy, PartialEq)]
pub(crate) struct PyBodyTwist {
    inner: BodyTwist,
}

three_number_methods!(PyBodyTwist(BodyTwist) {
    /// Forward speed of the body origin [m/s].
    vx_mps,
    /// Lateral (leftward) speed of the body origin [m/s].
    vy_mps,
    /// Yaw rate, counter-clockwise positive [rad/s].
    yaw_rate_radps,
} {
    /// The twist multiplied by ``k``.
    fn scaled(&self, k: f64) -> Self {
        Self {
            inner: self.inner.scaled(k),
        }
    }

    /// Velocity ``(vx, vy)`` [m/s] of the body point ``(x_m, y_m)``, in the body frame.
    fn point_velocity(&self, x_m: f64, y_m: f64) -> (f64, f64) {
        self.inner.point_velocity(x_m, y_m)
    }

    /// The instantaneous centre of rotation of this twist (body frame).
    fn icr(&self) -> PyIcr {
        PyIcr {
            inner: Icr::of_twist(&self.inner),
        }
    }
});

/// Instantaneous centre of rotation, in the body frame.
///
/// ``kind`` is ``"point"`` (``x_m``, ``y_m`` set), ``"at_infinity"`` (a translation along
/// ``direction_rad``) or ``"undetermined"`` (the steer pair does not fix it, or the robot is
/// at rest). Attributes that do not apply are ``None``.
#[pyclass(name = "Icr", module = "braitenberg.robot", frozen, eq)]
#[derive(Clone, Copy, PartialEq)]
pub(crate) struct PyIcr {
    inner: Icr,
}

#[pymethods]
impl PyIcr {
    /// ``"point"``, ``"at_infinity"`` or ``"undetermined"``.
    #[getter]
    fn kind(&self) -> &'static str {
        match self.inner {
            Icr::Point { .. } => "point",
            Icr::AtInfinity { .. } => "at_infinity",
            Icr::Undetermined => "undetermined",
        }
    }

    /// Body x of the ICR [m] (``None`` unless ``kind == "point"``).
    #[getter]
    fn x_m(&self) -> Option<f64> {
        match self.inner {
            Icr::Point { x_m, .. } => Some(x_m),
            _ => None,
        }
    }

    /// Body y of the ICR [m] (``None`` unless ``kind == "point"``).
    #[getter]
    fn y_m(&self) -> Option<f64> {
        match self.inner {
            Icr::Point { y_m, .. } => Some(y_m),
            _ => None,
        }
    }

    /// Direction of the translation in the body frame [rad] (``None`` unless
    /// ``kind == "at_infinity"``).
    #[getter]
    fn direction_rad(&self) -> Option<f64> {
        match self.inner {
            Icr::AtInfinity { direction_rad } => Some(direction_rad),
            _ => None,
        }
    }

    fn __repr__(&self) -> String {
        match self.inner {
            Icr::Point { x_m, y_m } => {
                format!("Icr(kind='point', x_m={}, y_m={})", fmt_f(x_m), fmt_f(y_m))
            }
            Icr::AtInfinity { direction_rad } => format!(
                "Icr(kind='at_infinity', direction_rad={})",
                fmt_f(direction_rad)
            ),
            Icr::Undetermined => String::from("Icr(kind='undetermined')"),
        }
    }
}

/// Result of :meth:`Chassis.inverse_kinematics`: the four wheels' angles and spin rates
/// (table 5-1 order: front left, rear left, rear right, front right) and what the crate did
/// to get them.
#[pyclass(name = "IkSolution", module = "braitenberg.robot", frozen)]
#[derive(Clone, Copy)]
pub(crate) struct PyIkSolution {
    inner: IkSolution,
}

#[pymethods]
impl PyIkSolution {
    /// Steer angle ``beta_i`` of each wheel [rad], shape ``(4,)``.
    #[getter]
    fn steer_angles_rad<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_iter(py, self.inner.wheels.iter().map(|w| w.steer_angle_rad))
    }

    /// Spin rate ``phi_dot_i`` of each wheel, positive rolling forward [rad/s], shape ``(4,)``.
    #[getter]
    fn wheel_speeds_radps<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_iter(py, self.inner.wheels.iter().map(|w| w.wheel_speed_radps))
    }

    /// The twist the wheels realise (after desaturation; least squares if rate-limited).
    #[getter]
    fn twist(&self) -> PyBodyTwist {
        PyBodyTwist {
            inner: self.inner.twist,
        }
    }

    /// Factor in ``(0, 1]`` applied to every spin rate for the wheel speed limits.
    #[getter]
    fn speed_scale(&self) -> f64 {
        self.inner.speed_scale
    }

    /// Whether a steer-rate limit held some wheel back.
    #[getter]
    fn steer_rate_limited(&self) -> bool {
        self.inner.steer_rate_limited
    }

    /// Whether the command was zero and every wheel kept its angle.
    #[getter]
    fn held(&self) -> bool {
        self.inner.held
    }

    /// Per wheel, whether shortest steering chose the reverse heading (spin negated).
    #[getter]
    fn reversed(&self) -> (bool, bool, bool, bool) {
        let [a, b, c, d] = self.inner.reversed;
        (a, b, c, d)
    }

    fn __repr__(&self) -> String {
        let list = |f: &dyn Fn(&WheelCommand) -> f64| {
            self.inner
                .wheels
                .iter()
                .map(|w| fmt_f(f(w)))
                .collect::<Vec<_>>()
                .join(", ")
        };
        format!(
            "IkSolution(steer_angles_rad=[{}], wheel_speeds_radps=[{}], speed_scale={}, \
             held={})",
            list(&|w| w.steer_angle_rad),
            list(&|w| w.wheel_speed_radps),
            fmt_f(self.inner.speed_scale),
            if self.inner.held { "True" } else { "False" }
        )
    }
}

/// Everything one drive tick produced (what figure 5-15 of the thesis plots, and more).
///
/// Wheel arrays have shape ``(4,)`` in table 5-1 order (front left, rear left, rear right,
/// front right); a :class:`DifferentialDrive` fills ``[left, right, 0, 0]`` and sets
/// ``wheel_count = 2``.
#[pyclass(name = "TickRecord", module = "braitenberg.robot", frozen)]
#[derive(Clone, Copy)]
pub(crate) struct PyTickRecord {
    inner: TickRecord,
}

#[pymethods]
impl PyTickRecord {
    /// Length of the tick [s].
    #[getter]
    fn dt_s(&self) -> f64 {
        self.inner.dt_s
    }

    /// Posture at the end of the tick (heading in ``[-pi, pi)``).
    #[getter]
    fn posture(&self) -> PyPosture {
        PyPosture {
            inner: self.inner.posture,
        }
    }

    /// Body twist during the tick.
    #[getter]
    fn twist(&self) -> PyBodyTwist {
        PyBodyTwist {
            inner: self.inner.twist,
        }
    }

    /// The thesis's ``eta`` (4.11) [1/s]; ``None`` for other drives or where Sigma vanishes.
    #[getter]
    fn eta(&self) -> Option<f64> {
        self.inner.eta
    }

    /// ICR of the twist (body frame).
    #[getter]
    fn icr(&self) -> PyIcr {
        PyIcr {
            inner: self.inner.icr,
        }
    }

    /// Number of meaningful entries in the wheel arrays (4, or 2 for a differential drive).
    #[getter]
    fn wheel_count(&self) -> usize {
        self.inner.wheel_count
    }

    /// Steer angle ``beta_i`` of each wheel [rad], shape ``(4,)``.
    #[getter]
    fn steer_angles_rad<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array4(py, &self.inner.steer_angles_rad)
    }

    /// Spin rate ``phi_dot_i`` of each wheel, positive forward [rad/s], shape ``(4,)``.
    #[getter]
    fn wheel_speeds_radps<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array4(py, &self.inner.wheel_speeds_radps)
    }

    /// Drive torque of each wheel, positive forward [N m], shape ``(4,)``.
    #[getter]
    fn wheel_torques_nm<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array4(py, &self.inner.wheel_torques_nm)
    }

    /// The computed-torque effort ``L = h1 eta_dot + Phi1 zeta eta`` [N m]; ``None`` where
    /// ``eta`` is not defined.
    #[getter]
    fn effort_nm(&self) -> Option<f64> {
        self.inner.effort_nm
    }

    /// Mechanical power of the drive torques, ``sum tau_i phi_dot_i`` [W].
    #[getter]
    fn power_w(&self) -> f64 {
        self.inner.power_w
    }

    /// Factor applied to the command for the wheel speed limits (1 = none).
    #[getter]
    fn speed_scale(&self) -> f64 {
        self.inner.speed_scale
    }

    /// Whether a steer-rate limit held some wheel back this tick.
    #[getter]
    fn steer_rate_limited(&self) -> bool {
        self.inner.steer_rate_limited
    }

    /// Whether a steer-angle limit cut the command (car-like maximum steer).
    #[getter]
    fn steer_saturated(&self) -> bool {
        self.inner.steer_saturated
    }

    /// Whether a wheel torque limit cut the torques.
    #[getter]
    fn torque_saturated(&self) -> bool {
        self.inner.torque_saturated
    }

    /// Largest lateral slip speed of a wheel, ``max |C1 nu|`` [m/s].
    #[getter]
    fn slip_residual_mps(&self) -> f64 {
        self.inner.slip_residual_mps
    }

    /// The record as a dict of plain Python values (the crate's serde form).
    // Python methods take `&self`.
    #[allow(clippy::wrong_self_convention)]
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_python(py, &self.inner)
    }

    fn __repr__(&self) -> String {
        format!(
            "TickRecord(dt_s={}, posture={}, twist={}, power_w={})",
            fmt_f(self.inner.dt_s),
            self.posture().__repr__(),
            self.twist().__repr__(),
            fmt_f(self.inner.power_w)
        )
    }
}

// ---------------------------------------------------------------------------------------------
// Chassis

/// A validated 4-wheel-steered, 4-wheel-driven chassis (``ChassisGeometry``): wheel mounts
/// ``(l_i, gamma_i)``, radii, limits, masses and inertias, with the kinematics and dynamics
/// of thesis chapter 4.
///
/// ``Chassis()`` or :meth:`Chassis.thesis` is the robot of table 5-1; ``Chassis(config)``
/// or :meth:`from_dict` / :meth:`from_toml` / :meth:`from_json` read a configuration in the
/// crate's format (``{"wheels": [4 x {"mount_distance_m", "mount_angle_rad", "radius_m",
/// "mass_kg", optional "spin_inertia_kgm2", "steer": {"min_rad", "max_rad",
/// "max_rate_radps"}, "max_speed_radps", "max_torque_nm", "driven"}], "frame_mass_kg",
/// optional "frame_yaw_inertia_kgm2"}``), wheels in table 5-1 order (front left, rear left,
/// rear right, front right).
///
/// Raises:
///     RobotValueError: a bad wheel field, frame parameter or coincident wheels (attributes
///         ``kind``, ``wheel``, ``field``, ``value``, ``requirement``), or a configuration
///         that does not have the crate's shape (``kind == "invalid_description"``).
#[pyclass(name = "Chassis", module = "braitenberg.robot", frozen, eq)]
#[derive(Clone, PartialEq)]
pub(crate) struct PyChassis {
    inner: ChassisGeometry,
}

impl PyChassis {
    fn build(py: Python<'_>, config: &ChassisConfig) -> PyResult<Self> {
        ChassisGeometry::new(*config)
            .map(|inner| Self { inner })
            .map_err(|e| robot_err(py, &e))
    }

    fn read_dict(config: &Bound<'_, PyAny>) -> PyResult<Self> {
        let py = config.py();
        let cfg: ChassisConfig = depythonize(config).map_err(|e| {
            Raise::robot_description(e.to_string())
                .within("chassis configuration")
                .into_pyerr(py)
        })?;
        Self::build(py, &cfg)
    }

    fn per_wheel<'py>(
        &self,
        py: Python<'py>,
        f: impl Fn(&core_robot::WheelConfig) -> f64,
    ) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_iter(py, self.inner.config().wheels.iter().map(f))
    }

    fn angles(obj: &Bound<'_, PyAny>) -> PyResult<[f64; 4]> {
        let a = numbers::<4>(obj, "angles")?;
        core_robot::check_wheel_angles(&a).map_err(|e| robot_err(obj.py(), &e))?;
        Ok(a)
    }
}

#[pymethods]
impl PyChassis {
    #[new]
    #[pyo3(signature = (config = None))]
    fn new(config: Option<&Bound<'_, PyAny>>) -> PyResult<Self> {
        match config {
            Some(c) if !c.is_none() => Self::read_dict(c),
            _ => Ok(Self {
                inner: ChassisGeometry::thesis(),
            }),
        }
    }

    /// The thesis robot of table 5-1: gamma = (0.69, 2.44, -2.44, -0.69) rad, l = 0.21 m,
    /// r = 0.2 m, frame 25 kg, wheels 2 kg.
    #[staticmethod]
    fn thesis() -> Self {
        Self {
            inner: ChassisGeometry::thesis(),
        }
    }

    /// A chassis from a configuration dict (as :meth:`to_dict` returns it).
    ///
    /// Raises:
    ///     RobotValueError: as the constructor.
    #[staticmethod]
    fn from_dict(config: &Bound<'_, PyAny>) -> PyResult<Self> {
        Self::read_dict(config)
    }

    /// A chassis from TOML text (``[[wheels]]`` tables, as :meth:`to_toml` writes it).
    ///
    /// Raises:
    ///     RobotValueError: the text is not TOML of the configuration's shape
    ///         (``kind == "invalid_description"``), or the configuration is invalid.
    #[staticmethod]
    fn from_toml(py: Python<'_>, text: &str) -> PyResult<Self> {
        let cfg: ChassisConfig = toml::from_str(text).map_err(|e| {
            Raise::robot_description(e.to_string())
                .within("chassis TOML")
                .into_pyerr(py)
        })?;
        Self::build(py, &cfg)
    }

    /// A chassis from JSON text (Python's ``json`` dialect, as :meth:`to_json` writes it).
    ///
    /// Raises:
    ///     json.JSONDecodeError: the text is not JSON.
    ///     RobotValueError: as :meth:`from_dict`.
    #[staticmethod]
    fn from_json(py: Python<'_>, text: &str) -> PyResult<Self> {
        let value = py.import("json")?.call_method1("loads", (text,))?;
        Self::read_dict(&value)
    }

    /// The configuration as a dict of plain Python values (``None`` for defaults).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_python(py, self.inner.config())
    }

    /// The configuration as TOML text.
    fn to_toml(&self, py: Python<'_>) -> PyResult<String> {
        toml::to_string(self.inner.config())
            .map_err(|e| Raise::robot_description(e.to_string()).into_pyerr(py))
    }

    /// The configuration as JSON text (``indent`` as for ``json.dumps``).
    #[pyo3(signature = (indent = None))]
    fn to_json(&self, py: Python<'_>, indent: Option<&Bound<'_, PyAny>>) -> PyResult<String> {
        let d = self.to_dict(py)?;
        crate::dumps_json(py, d.as_any(), indent)
    }

    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, (Bound<'py, PyAny>,))> {
        let py = slf.py();
        let d = slf.get().to_dict(py)?;
        Ok((slf.get_type().getattr("from_dict")?, (d,)))
    }

    fn __repr__(&self) -> String {
        format!(
            "Chassis(total_mass_kg={}, reference_length_m={})",
            fmt_f(self.inner.total_mass_kg()),
            fmt_f(self.inner.reference_length_m())
        )
    }

    // --- properties -------------------------------------------------------------------------

    /// Mount distances ``l_i`` of the steering axes from the body origin [m], shape ``(4,)``.
    #[getter]
    fn mount_distances_m<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.per_wheel(py, |w| w.mount_distance_m)
    }

    /// Mount angles ``gamma_i``, counter-clockwise from body x [rad], shape ``(4,)``.
    #[getter]
    fn mount_angles_rad<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.per_wheel(py, |w| w.mount_angle_rad)
    }

    /// Wheel radii ``r_i`` [m], shape ``(4,)``.
    #[getter]
    fn radii_m<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.per_wheel(py, |w| w.radius_m)
    }

    /// Wheel masses ``m_w,i`` [kg], shape ``(4,)``.
    #[getter]
    fn wheel_masses_kg<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.per_wheel(py, |w| w.mass_kg)
    }

    /// Wheel spin inertias ``I_w,i`` (configured or ``m r^2 / 2``) [kg m^2], shape ``(4,)``.
    #[getter]
    fn spin_inertias_kgm2<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.per_wheel(py, core_robot::WheelConfig::spin_inertia)
    }

    /// Body-frame contact points ``(x_i, y_i)`` [m], shape ``(4, 2)``.
    #[getter]
    fn wheel_positions_m<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let mut v = Vec::with_capacity(8);
        for id in WheelId::ALL {
            let (x, y) = self.inner.wheel_position_m(id);
            v.extend([x, y]);
        }
        matrix(py, v, 4, 2)
    }

    /// Frame mass ``m_f`` [kg].
    #[getter]
    fn frame_mass_kg(&self) -> f64 {
        self.inner.config().frame_mass_kg
    }

    /// Frame yaw inertia ``I_f`` (configured or ``m_f l^2 / 2``) [kg m^2].
    #[getter]
    fn frame_yaw_inertia_kgm2(&self) -> f64 {
        self.inner.frame_yaw_inertia_kgm2()
    }

    /// Frame mass plus the four wheel masses [kg].
    #[getter]
    fn total_mass_kg(&self) -> f64 {
        self.inner.total_mass_kg()
    }

    /// Total yaw inertia ``I_f + sum m_w l_i^2`` about the body origin [kg m^2].
    #[getter]
    fn yaw_inertia_kgm2(&self) -> f64 {
        self.inner.yaw_inertia_kgm2()
    }

    /// Mean mount distance ``l`` [m].
    #[getter]
    fn reference_length_m(&self) -> f64 {
        self.inner.reference_length_m()
    }

    // --- kinematics -------------------------------------------------------------------------

    /// The ICR fixed by the steer pair ``(beta_1, beta_2)`` [rad], from Sigma.
    fn icr(&self, py: Python<'_>, beta_1_rad: f64, beta_2_rad: f64) -> PyResult<PyIcr> {
        pair_arg(py, beta_1_rad, beta_2_rad)?;
        Ok(PyIcr {
            inner: self.inner.icr(beta_1_rad, beta_2_rad),
        })
    }

    /// The ICR as the intersection of the axle lines of wheels 1 and 2.
    fn icr_geometric(&self, py: Python<'_>, beta_1_rad: f64, beta_2_rad: f64) -> PyResult<PyIcr> {
        pair_arg(py, beta_1_rad, beta_2_rad)?;
        Ok(PyIcr {
            inner: self.inner.icr_geometric(beta_1_rad, beta_2_rad),
        })
    }

    /// ``Sigma(beta_c)`` of equation 4.10, shape ``(3,)`` [m, m, 1].
    fn sigma<'py>(
        &self,
        py: Python<'py>,
        beta_1_rad: f64,
        beta_2_rad: f64,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        pair_arg(py, beta_1_rad, beta_2_rad)?;
        Ok(vector3(py, &self.inner.sigma(beta_1_rad, beta_2_rad)))
    }

    /// ``N(beta_c) = dSigma/dbeta_c`` of equations 4.17-4.18, shape ``(3, 2)``.
    fn sigma_derivative<'py>(
        &self,
        py: Python<'py>,
        beta_1_rad: f64,
        beta_2_rad: f64,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        pair_arg(py, beta_1_rad, beta_2_rad)?;
        nalgebra_matrix(py, &self.inner.sigma_derivative(beta_1_rad, beta_2_rad))
    }

    /// The four wheel angles for the pair ``(beta_1, beta_2)``: the pair as given and the
    /// exact ``beta_3``, ``beta_4`` (axles meeting at the ICR, ``atan`` branch
    /// ``[-pi/2, pi/2)``), shape ``(4,)`` [rad].
    fn wheel_angles_from_pair<'py>(
        &self,
        py: Python<'py>,
        beta_1_rad: f64,
        beta_2_rad: f64,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        pair_arg(py, beta_1_rad, beta_2_rad)?;
        Ok(array4(
            py,
            &self.inner.betas_from_pair(beta_1_rad, beta_2_rad),
        ))
    }

    /// Equations 4.5/4.6 as printed (right only for a clockwise-numbered rectangle):
    /// ``(beta_3, beta_4)`` or ``None`` where the printed form is 0/0.
    #[staticmethod]
    #[pyo3(signature = (beta_1_rad, beta_2_rad, *, d14_m, d12_m))]
    fn printed_beta_3_4(
        beta_1_rad: f64,
        beta_2_rad: f64,
        d14_m: f64,
        d12_m: f64,
    ) -> Option<(f64, f64)> {
        ChassisGeometry::printed_beta_3_4(beta_1_rad, beta_2_rad, d14_m, d12_m)
    }

    /// Exact rotation-in-place angles (ICR at the body origin), shape ``(4,)`` [rad].
    fn rotation_in_place_angles<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array4(py, &self.inner.rotation_in_place_angles())
    }

    /// ``J1(beta)`` of equation 4.7 for four wheel angles, shape ``(4, 3)``.
    fn j1<'py>(
        &self,
        py: Python<'py>,
        angles: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        nalgebra_matrix(py, &self.inner.j1(&Self::angles(angles)?))
    }

    /// ``C1(beta)`` of equation 4.9 for four wheel angles, shape ``(4, 3)``.
    fn c1<'py>(
        &self,
        py: Python<'py>,
        angles: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        nalgebra_matrix(py, &self.inner.c1(&Self::angles(angles)?))
    }

    /// ``J2 = diag(r_i)`` of equation 4.8, shape ``(4, 4)`` [m].
    fn j2<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        nalgebra_matrix(py, &self.inner.j2())
    }

    /// Spin rates ``phi_dot = J2^-1 J1(beta) twist`` for four wheel angles, shape ``(4,)``
    /// [rad/s].
    fn spin_rates<'py>(
        &self,
        py: Python<'py>,
        angles: &Bound<'py, PyAny>,
        twist: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let a = Self::angles(angles)?;
        let t = twist_arg(twist, "twist")?;
        Ok(array4(py, &self.inner.spin_rates(&a, &t)))
    }

    /// Largest no-slip residual ``max_i |C1_i(beta) twist|`` [m/s].
    fn slip_residual_mps(
        &self,
        angles: &Bound<'_, PyAny>,
        twist: &Bound<'_, PyAny>,
    ) -> PyResult<f64> {
        let a = Self::angles(angles)?;
        let t = twist_arg(twist, "twist")?;
        Ok(self.inner.slip_residual_mps(&a, &t))
    }

    /// ``(mobility, steerability)`` of Campion et al. at four wheel angles.
    fn robot_type(&self, py: Python<'_>, angles: &Bound<'_, PyAny>) -> PyResult<(u8, u8)> {
        let t = self
            .inner
            .robot_type(&Self::angles(angles)?)
            .map_err(|e| robot_err(py, &e))?;
        Ok((t.mobility, t.steerability))
    }

    /// The motion the pair asks for, normalised so the fastest wheel moves at 1 m/s:
    /// ``(unit_twist, eta_per_mps, degenerate)``.
    fn pair_motion(
        &self,
        py: Python<'_>,
        beta_1_rad: f64,
        beta_2_rad: f64,
    ) -> PyResult<(PyBodyTwist, f64, bool)> {
        pair_arg(py, beta_1_rad, beta_2_rad)?;
        let m = self.inner.pair_motion(beta_1_rad, beta_2_rad);
        Ok((
            PyBodyTwist {
                inner: m.unit_twist,
            },
            m.eta_per_mps,
            m.degenerate,
        ))
    }

    /// The thesis's ``eta`` of ``twist`` for the pair [1/s]: the least-squares coefficient
    /// ``twist . Sigma / |Sigma|^2``; ``None`` near the degeneracy (``|Sigma| <
    /// ETA_SIGMA_MIN d12``).
    #[pyo3(signature = (beta_1_rad, beta_2_rad, *, twist))]
    fn eta_of(
        &self,
        py: Python<'_>,
        beta_1_rad: f64,
        beta_2_rad: f64,
        twist: &Bound<'_, PyAny>,
    ) -> PyResult<Option<f64>> {
        pair_arg(py, beta_1_rad, beta_2_rad)?;
        let t = twist_arg(twist, "twist")?;
        Ok(self.inner.eta_of(beta_1_rad, beta_2_rad, &t))
    }

    /// Heading of wheel ``wheel``'s (0-3) contact-point velocity [rad]; ``None`` on the ICR.
    fn contact_heading(
        &self,
        py: Python<'_>,
        wheel: usize,
        twist: &Bound<'_, PyAny>,
    ) -> PyResult<Option<f64>> {
        let id = wheel_arg(py, wheel)?;
        let t = twist_arg(twist, "twist")?;
        Ok(self.inner.contact_heading(id, &t))
    }

    /// Wheel contact-point velocity vectors of a twist (body frame) [m/s], shape ``(4, 2)``.
    fn wheel_velocities<'py>(
        &self,
        py: Python<'py>,
        twist: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let t = twist_arg(twist, "twist")?;
        let v: Vec<f64> = self
            .inner
            .wheel_velocities(&t)
            .iter()
            .flat_map(|&(x, y)| [x, y])
            .collect();
        matrix(py, v, 4, 2)
    }

    /// The posture rate ``xi_dot = R(theta)^T twist`` (equation 4.11), shape ``(3,)``.
    // A method of the chassis in Python (where 4.11 lives); the rate needs no chassis data.
    #[allow(clippy::unused_self)]
    fn posture_rate<'py>(
        &self,
        py: Python<'py>,
        posture: &Bound<'py, PyAny>,
        twist: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let p = posture_arg(posture, "posture")?;
        let t = twist_arg(twist, "twist")?;
        Ok(vector3(py, &p.world_rate(&t)))
    }

    /// Inverse kinematics: a body twist to four wheel angles and spin rates, with shortest
    /// steering from ``previous_angles`` (default: all wheels at 0 rad), desaturation and,
    /// with ``dt_s``, the steer-rate limits.
    ///
    /// Raises:
    ///     RobotValueError: a NaN/infinite twist or angle, a bad ``dt_s``.
    ///     RobotError: a heading outside narrow steer limits (``kind == "steer_limit"``).
    #[pyo3(signature = (twist, previous_angles = None, *, dt_s = None))]
    fn inverse_kinematics(
        &self,
        py: Python<'_>,
        twist: &Bound<'_, PyAny>,
        previous_angles: Option<&Bound<'_, PyAny>>,
        dt_s: Option<f64>,
    ) -> PyResult<PyIkSolution> {
        let t = twist_arg(twist, "twist")?;
        let current = previous_angles_arg(previous_angles)?;
        self.inner
            .inverse_kinematics(&t, &current, dt_s)
            .map(|inner| PyIkSolution { inner })
            .map_err(|e| robot_err(py, &e))
    }

    /// Forward kinematics (odometry): the least-squares twist from four measured wheel angles
    /// [rad] and spin rates [rad/s]: ``(twist, residual_rms_mps)``.
    ///
    /// Raises:
    ///     RobotValueError: a NaN/infinite measurement.
    fn forward_kinematics(
        &self,
        py: Python<'_>,
        angles: &Bound<'_, PyAny>,
        speeds: &Bound<'_, PyAny>,
    ) -> PyResult<(PyBodyTwist, f64)> {
        let w = wheels_arg(angles, speeds)?;
        let fk = self
            .inner
            .forward_kinematics(&w)
            .map_err(|e| robot_err(py, &e))?;
        Ok((PyBodyTwist { inner: fk.twist }, fk.residual_rms_mps))
    }

    /// :meth:`inverse_kinematics` of every row of ``twists`` (shape ``(n, 3)``: vx_mps,
    /// vy_mps, yaw_rate_radps), each from the same ``previous_angles``, without the GIL:
    /// ``(angles (n, 4), speeds (n, 4))``.
    ///
    /// Raises:
    ///     RobotValueError, RobotError: as :meth:`inverse_kinematics` (attribute ``row``), or a
    ///         wrong shape.
    #[pyo3(signature = (twists, previous_angles = None, *, dt_s = None))]
    fn inverse_kinematics_array<'py>(
        &self,
        py: Python<'py>,
        twists: &Bound<'py, PyAny>,
        previous_angles: Option<&Bound<'py, PyAny>>,
        dt_s: Option<f64>,
    ) -> PyResult<(Matrix<'py>, Matrix<'py>)> {
        let (values, n) = rows(twists, 3, "twists")?;
        let current = previous_angles_arg(previous_angles)?;
        let chassis = &self.inner;
        let mut angles = Vec::with_capacity(4 * n);
        let mut speeds = Vec::with_capacity(4 * n);
        py.detach(|| {
            for (row, chunk) in values.chunks_exact(3).enumerate() {
                let &[vx, vy, w] = chunk else { continue };
                let ik = chassis
                    .inverse_kinematics(&BodyTwist::new(vx, vy, w), &current, dt_s)
                    .map_err(|e| (row, e))?;
                angles.extend(ik.wheels.iter().map(|w| w.steer_angle_rad));
                speeds.extend(ik.wheels.iter().map(|w| w.wheel_speed_radps));
            }
            Ok(())
        })
        .map_err(|(row, e): (usize, RobotCore)| rows_err(py, row, &e))?;
        Ok((matrix(py, angles, n, 4)?, matrix(py, speeds, n, 4)?))
    }

    /// :meth:`forward_kinematics` of every row of ``angles`` and ``speeds`` (both shape
    /// ``(n, 4)``), without the GIL: ``(twists (n, 3), residual_rms_mps (n,))``.
    ///
    /// Raises:
    ///     RobotValueError: a NaN/infinite measurement (attribute ``row``), or wrong shapes.
    fn forward_kinematics_array<'py>(
        &self,
        py: Python<'py>,
        angles: &Bound<'py, PyAny>,
        speeds: &Bound<'py, PyAny>,
    ) -> PyResult<(Matrix<'py>, Vector<'py>)> {
        let (a, n) = rows(angles, 4, "angles")?;
        let (s, m) = rows(speeds, 4, "speeds")?;
        if n != m {
            return Err(robot_argument_err(
                py,
                format!("angles has {n} rows but speeds has {m}"),
            ));
        }
        let chassis = &self.inner;
        let mut twists = Vec::with_capacity(3 * n);
        let mut residuals = Vec::with_capacity(n);
        py.detach(|| {
            for (row, (ra, rs)) in a.chunks_exact(4).zip(s.chunks_exact(4)).enumerate() {
                let mut w = [WheelCommand::default(); 4];
                for ((o, x), y) in w.iter_mut().zip(ra).zip(rs) {
                    *o = WheelCommand::new(*x, *y);
                }
                let fk = chassis.forward_kinematics(&w).map_err(|e| (row, e))?;
                twists.extend([fk.twist.vx_mps, fk.twist.vy_mps, fk.twist.yaw_rate_radps]);
                residuals.push(fk.residual_rms_mps);
            }
            Ok(())
        })
        .map_err(|(row, e): (usize, RobotCore)| rows_err(py, row, &e))?;
        Ok((matrix(py, twists, n, 3)?, PyArray1::from_vec(py, residuals)))
    }

    // --- dynamics ---------------------------------------------------------------------------

    /// The mass matrix ``M = diag(m, m, I)`` of equation 4.12, shape ``(3, 3)``.
    fn mass_matrix<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        nalgebra_matrix(py, &self.inner.mass_matrix())
    }

    /// ``E = J1(beta)^T J2^-1`` of equation 4.16 for four wheel angles, shape ``(3, 4)``.
    fn e_matrix<'py>(
        &self,
        py: Python<'py>,
        angles: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        nalgebra_matrix(py, &self.inner.e_matrix(&Self::angles(angles)?))
    }

    /// ``a = Sigma^T E``, the coefficients of the wheel torques in 4.19, shape ``(4,)``.
    fn effort_coefficients<'py>(
        &self,
        py: Python<'py>,
        beta_1_rad: f64,
        beta_2_rad: f64,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        pair_arg(py, beta_1_rad, beta_2_rad)?;
        Ok(array4(
            py,
            &self.inner.effort_coefficients(beta_1_rad, beta_2_rad),
        ))
    }

    /// ``h1(beta) = Sigma^T (M + E J_phi E^T) Sigma`` of equation 4.14 [kg m^2].
    fn h1(&self, py: Python<'_>, beta_1_rad: f64, beta_2_rad: f64) -> PyResult<f64> {
        pair_arg(py, beta_1_rad, beta_2_rad)?;
        Ok(self.inner.h1(beta_1_rad, beta_2_rad))
    }

    /// ``Phi1(beta) = Sigma^T (M + E J_phi E^T) N(beta_c)`` of equation 4.15, shape ``(2,)``.
    fn phi1<'py>(
        &self,
        py: Python<'py>,
        beta_1_rad: f64,
        beta_2_rad: f64,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        pair_arg(py, beta_1_rad, beta_2_rad)?;
        let p = self.inner.phi1(beta_1_rad, beta_2_rad);
        Ok(PyArray1::from_iter(py, p.iter().copied()))
    }

    /// The effort ``L = h1 eta_dot + Phi1 zeta eta`` of the corrected 4.13/4.19 [N m]:
    /// ``eta`` [1/s], ``eta_dot`` [1/s^2], ``zeta_radps = (beta_1_dot, beta_2_dot)`` [rad/s]
    /// (default ``(0.0, 0.0)``, steering at rest).
    ///
    /// Raises:
    ///     RobotValueError: a NaN/infinite input.
    #[pyo3(signature = (beta_1_rad, beta_2_rad, *, eta, eta_dot, zeta_radps = (0.0, 0.0)))]
    fn drive_effort(
        &self,
        py: Python<'_>,
        beta_1_rad: f64,
        beta_2_rad: f64,
        eta: f64,
        eta_dot: f64,
        zeta_radps: (f64, f64),
    ) -> PyResult<f64> {
        self.inner
            .drive_effort(
                beta_1_rad,
                beta_2_rad,
                eta,
                eta_dot,
                [zeta_radps.0, zeta_radps.1],
            )
            .map_err(|e| robot_err(py, &e))
    }

    /// Computed-torque wheel torques (4.19-4.20, corrected) with this chassis's torque
    /// limits: ``(torques_nm (4,), saturated)``. Arguments as :meth:`drive_effort`
    /// (``zeta_radps`` default ``(0.0, 0.0)``); ``distribution`` is ``"equal_magnitude"``
    /// (the thesis's even split, ``tau_i = sign(a_i) L / sum |a_j|``) or ``"minimum_norm"``
    /// (``tau = a L / |a|^2``).
    ///
    /// Raises:
    ///     RobotValueError: a NaN/infinite input or an unknown distribution.
    #[pyo3(signature = (
        beta_1_rad, beta_2_rad, *, eta, eta_dot, zeta_radps = (0.0, 0.0),
        distribution = "equal_magnitude"
    ))]
    #[allow(clippy::too_many_arguments)]
    fn computed_torques<'py>(
        &self,
        py: Python<'py>,
        beta_1_rad: f64,
        beta_2_rad: f64,
        eta: f64,
        eta_dot: f64,
        zeta_radps: (f64, f64),
        distribution: &str,
    ) -> PyResult<(Bound<'py, PyArray1<f64>>, bool)> {
        let d = enum_arg(py, "distribution", distribution)?;
        let split = self
            .inner
            .computed_torques(
                beta_1_rad,
                beta_2_rad,
                eta,
                eta_dot,
                [zeta_radps.0, zeta_radps.1],
                d,
            )
            .map_err(|e| robot_err(py, &e))?;
        Ok((array4(py, &split.torques_nm), split.saturated))
    }
}

// ---------------------------------------------------------------------------------------------
// Module functions

/// Exact posture after ``dt_s`` at a constant body twist (an arc about the ICR, or a line);
/// heading wrapped into ``[-pi, pi)``.
///
/// Raises:
///     RobotValueError: a bad ``dt_s`` or a NaN/infinite twist.
#[pyfunction]
pub(crate) fn integrate_arc(
    py: Python<'_>,
    posture: &Bound<'_, PyAny>,
    twist: &Bound<'_, PyAny>,
    dt_s: f64,
) -> PyResult<PyPosture> {
    let p = posture_arg(posture, "posture")?;
    let t = twist_arg(twist, "twist")?;
    core_robot::integrate_arc(&p, &t, dt_s)
        .map(|inner| PyPosture { inner })
        .map_err(|e| robot_err(py, &e))
}

/// One classic RK4 step of ``xi_dot = R(theta)^T twist`` over ``dt_s``. ``twist`` is a
/// :class:`BodyTwist` (held over the step) or a callable ``twist_at(t_s, posture)`` returning
/// one, evaluated at ``t_s`` in ``[0, dt_s]``. Heading wrapped into ``[-pi, pi)``.
///
/// Raises:
///     RobotValueError: a bad ``dt_s`` or a NaN/infinite twist.
///     Exception: whatever ``twist_at`` raises.
#[pyfunction]
pub(crate) fn integrate_rk4(
    py: Python<'_>,
    posture: &Bound<'_, PyAny>,
    twist: &Bound<'_, PyAny>,
    dt_s: f64,
) -> PyResult<PyPosture> {
    let p = posture_arg(posture, "posture")?;
    if twist.cast::<PyBodyTwist>().is_err() && twist.is_callable() {
        let mut failure: Option<PyErr> = None;
        // A Python error stops the step: the crate refuses the NaN twist returned after it.
        let stop = BodyTwist::new(f64::NAN, 0.0, 0.0);
        let result = core_robot::integrate_rk4(&p, dt_s, |t_s, q| {
            if failure.is_some() {
                return stop;
            }
            match twist
                .call1((t_s, PyPosture { inner: *q }))
                .and_then(|r| twist_arg(&r, "twist_at(t_s, posture)"))
            {
                Ok(tw) => tw,
                Err(e) => {
                    failure = Some(e);
                    stop
                }
            }
        });
        if let Some(e) = failure {
            return Err(e);
        }
        return result
            .map(|inner| PyPosture { inner })
            .map_err(|e| robot_err(py, &e));
    }
    let t = twist_arg(twist, "twist")?;
    core_robot::integrate_rk4(&p, dt_s, |_, _| t)
        .map(|inner| PyPosture { inner })
        .map_err(|e| robot_err(py, &e))
}

/// Wraps an angle into ``[-pi, pi)`` [rad] (drift-free).
#[pyfunction]
pub(crate) fn wrap_angle(py: Python<'_>, angle_rad: f64) -> PyResult<f64> {
    core_robot::check_finite("angle_rad", angle_rad).map_err(|e| robot_err(py, &e))?;
    Ok(core_robot::wrap_angle(angle_rad))
}

/// Splits the effort ``effort_nm`` (the right side of 4.19) over wheels with coefficients
/// ``a`` (4 values, ``Sigma^T E``), then applies ``max_torque_nm`` (``None``, one limit for
/// all wheels, or 4 values each a limit or ``None``): ``(torques_nm (4,), saturated)``.
///
/// Raises:
///     RobotValueError: wrong argument shapes, an unknown distribution, a non-finite number or
///     a negative limit.
#[pyfunction]
#[pyo3(signature = (a, effort_nm, *, distribution = "equal_magnitude", max_torque_nm = None))]
pub(crate) fn distribute_torque<'py>(
    py: Python<'py>,
    a: &Bound<'py, PyAny>,
    effort_nm: f64,
    distribution: &str,
    max_torque_nm: Option<&Bound<'py, PyAny>>,
) -> PyResult<(Bound<'py, PyArray1<f64>>, bool)> {
    let coeffs = numbers::<4>(a, "a")?;
    let d = enum_arg(py, "distribution", distribution)?;
    let limits: [Option<f64>; 4] = match max_torque_nm {
        None => [None; 4],
        Some(m) if m.is_none() => [None; 4],
        Some(m) => {
            if let Ok(x) = m.extract::<f64>() {
                [Some(x); 4]
            } else {
                let v: Vec<Option<f64>> = m.extract().map_err(|_| {
                    robot_argument_err(
                        py,
                        "max_torque_nm: expected None, a number, or 4 numbers or None",
                    )
                })?;
                <[Option<f64>; 4]>::try_from(v).map_err(|v| {
                    robot_argument_err(
                        py,
                        format!("max_torque_nm: expected 4 values, got {}", v.len()),
                    )
                })?
            }
        }
    };
    let split = core_robot::try_distribute_torque(&coeffs, effort_nm, d, &limits)
        .map_err(|e| robot_err(py, &e))?;
    Ok((array4(py, &split.torques_nm), split.saturated))
}

/// Equations 4.19-4.20 exactly as printed (with ``eta_dot`` for ``eta``): the torques, shape
/// ``(4,)``, or ``None`` where the printed form divides by zero (``sum a_i = 0``).
#[pyfunction]
pub(crate) fn printed_even_distribution<'py>(
    py: Python<'py>,
    a: &Bound<'py, PyAny>,
    effort_nm: f64,
) -> PyResult<Option<Bound<'py, PyArray1<f64>>>> {
    let coeffs = numbers::<4>(a, "a")?;
    Ok(core_robot::printed_even_distribution(&coeffs, effort_nm).map(|t| array4(py, &t)))
}

// ---------------------------------------------------------------------------------------------
// Drives

fn step_drive<D: Drive>(
    py: Python<'_>,
    drive: &mut D,
    command: &Bound<'_, PyAny>,
    dt_s: f64,
) -> PyResult<PyTickRecord> {
    let cmd = command_arg(command)?;
    drive
        .step(&cmd, dt_s)
        .map(|inner| PyTickRecord { inner })
        .map_err(|e| robot_err(py, &e))
}

fn set_drive_posture<D: Drive>(
    py: Python<'_>,
    drive: &mut D,
    posture: &Bound<'_, PyAny>,
) -> PyResult<()> {
    let p = posture_arg(posture, "posture")?;
    drive.set_posture(p).map_err(|e| robot_err(py, &e))
}

fn drive_wheels<'py, D: Drive>(
    py: Python<'py>,
    drive: &D,
) -> (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>) {
    let w = drive.wheels();
    (
        PyArray1::from_iter(py, w.iter().map(|w| w.steer_angle_rad)),
        PyArray1::from_iter(py, w.iter().map(|w| w.wheel_speed_radps)),
    )
}

fn run_drive<'py, D: Drive + Send>(
    py: Python<'py>,
    drive: &mut D,
    commands: &Bound<'py, PyAny>,
    dt_s: f64,
    kind: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let kind = CommandKind::parse(py, kind)?;
    let (values, n) = rows(commands, 3, "commands")?;
    let mut records: Vec<TickRecord> = Vec::with_capacity(n);
    py.detach(|| {
        for (row, chunk) in values.chunks_exact(3).enumerate() {
            let &[a, b, c] = chunk else { continue };
            let rec = drive
                .step(&kind.command(a, b, c), dt_s)
                .map_err(|e| (row, e))?;
            records.push(rec);
        }
        Ok(())
    })
    .map_err(|(row, e): (usize, RobotCore)| rows_err(py, row, &e))?;
    records_to_dict(py, &records)
}

fn records_to_dict<'py>(py: Python<'py>, r: &[TickRecord]) -> PyResult<Bound<'py, PyDict>> {
    let n = r.len();
    let d = PyDict::new(py);
    let col = |f: fn(&TickRecord) -> f64| PyArray1::from_iter(py, r.iter().map(f));
    let flag = |f: fn(&TickRecord) -> bool| PyArray1::from_iter(py, r.iter().map(f));
    let wheels = |f: fn(&TickRecord) -> [f64; 4]| -> PyResult<Bound<'py, PyArray2<f64>>> {
        matrix(py, r.iter().flat_map(f).collect(), n, 4)
    };
    let mut t = 0.0;
    let time: Vec<f64> = r
        .iter()
        .map(|x| {
            t += x.dt_s;
            t
        })
        .collect();
    d.set_item("time_s", PyArray1::from_vec(py, time))?;
    d.set_item("x_m", col(|x| x.posture.x_m))?;
    d.set_item("y_m", col(|x| x.posture.y_m))?;
    d.set_item("heading_rad", col(|x| x.posture.heading_rad))?;
    d.set_item("vx_mps", col(|x| x.twist.vx_mps))?;
    d.set_item("vy_mps", col(|x| x.twist.vy_mps))?;
    d.set_item("yaw_rate_radps", col(|x| x.twist.yaw_rate_radps))?;
    d.set_item("eta", col(|x| x.eta.unwrap_or(f64::NAN)))?;
    d.set_item("steer_angles_rad", wheels(|x| x.steer_angles_rad)?)?;
    d.set_item("wheel_speeds_radps", wheels(|x| x.wheel_speeds_radps)?)?;
    d.set_item("wheel_torques_nm", wheels(|x| x.wheel_torques_nm)?)?;
    d.set_item("effort_nm", col(|x| x.effort_nm.unwrap_or(f64::NAN)))?;
    d.set_item("power_w", col(|x| x.power_w))?;
    d.set_item("speed_scale", col(|x| x.speed_scale))?;
    d.set_item("slip_residual_mps", col(|x| x.slip_residual_mps))?;
    d.set_item("steer_rate_limited", flag(|x| x.steer_rate_limited))?;
    d.set_item("steer_saturated", flag(|x| x.steer_saturated))?;
    d.set_item("torque_saturated", flag(|x| x.torque_saturated))?;
    d.set_item(
        "wheel_count",
        PyArray1::from_iter(py, r.iter().map(|x| x.wheel_count as u64)),
    )?;
    Ok(d)
}

/// The methods every drive class has, plus the class's own (`$extra`).
macro_rules! drive_methods {
    ($ty:ident, { $($extra:tt)* }) => {
        #[pymethods]
        impl $ty {
            $($extra)*

            /// Short name of the drive type.
            #[getter]
            fn name(&self) -> &'static str {
                self.inner.name()
            }

            /// Current posture in the world frame; assign a :class:`Posture` (or 3 numbers)
            /// to teleport the robot (wheel state is kept).
            ///
            /// Raises:
            ///     RobotValueError: a NaN/infinite coordinate (the posture is unchanged).
            #[getter]
            fn posture(&self) -> PyPosture {
                PyPosture {
                    inner: self.inner.posture(),
                }
            }

            #[setter]
            fn set_posture(&mut self, py: Python<'_>, posture: &Bound<'_, PyAny>) -> PyResult<()> {
                set_drive_posture(py, &mut self.inner, posture)
            }

            /// Current wheel angles [rad] and spin rates [rad/s]: two arrays of shape ``(4,)``
            /// (unused entries zero).
            #[getter]
            fn wheels<'py>(
                &self,
                py: Python<'py>,
            ) -> (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>) {
                drive_wheels(py, &self.inner)
            }

            /// Advances one tick of ``dt_s`` seconds under ``command``: a :class:`BodyTwist`,
            /// ``("twist", vx_mps, vy_mps, yaw_rate_radps)``,
            /// ``("steer", speed_mps, beta_1_rad, beta_2_rad)`` or
            /// ``("steer_eta", eta_per_s, beta_1_rad, beta_2_rad)``. The state is unchanged
            /// on error.
            ///
            /// Raises:
            ///     RobotValueError: a bad ``dt_s``, a NaN/infinite command, a malformed command.
            ///     RobotError: a command the drive cannot follow (``unsupported_command``,
            ///         ``non_holonomic``) or a heading outside narrow steer limits.
            fn step(
                &mut self,
                py: Python<'_>,
                command: &Bound<'_, PyAny>,
                dt_s: f64,
            ) -> PyResult<PyTickRecord> {
                step_drive(py, &mut self.inner, command, dt_s)
            }

            /// Steps once per row of ``commands`` (shape ``(n, 3)``) in Rust without the GIL
            /// and returns the time series as a dict of numpy arrays: ``time_s``, ``x_m``,
            /// ``y_m``, ``heading_rad``, ``vx_mps``, ``vy_mps``, ``yaw_rate_radps``, ``eta``
            /// and ``effort_nm`` (NaN where undefined), ``power_w``, ``speed_scale``,
            /// ``slip_residual_mps`` (shape ``(n,)``); ``steer_angles_rad``,
            /// ``wheel_speeds_radps``, ``wheel_torques_nm`` (shape ``(n, 4)``); the flags
            /// ``steer_rate_limited``, ``steer_saturated``, ``torque_saturated`` (bool) and
            /// ``wheel_count`` (int). ``kind`` says what a row is: ``"twist"`` (vx_mps,
            /// vy_mps, yaw_rate_radps), ``"steer"`` (speed_mps, beta_1_rad, beta_2_rad) or
            /// ``"steer_eta"`` (eta_per_s, beta_1_rad, beta_2_rad).
            ///
            /// Raises:
            ///     RobotValueError, RobotError: as :meth:`step`, with attribute ``row``; the
            ///         drive keeps the ticks before that row.
            #[pyo3(signature = (commands, dt_s, *, kind = "twist"))]
            fn run<'py>(
                &mut self,
                py: Python<'py>,
                commands: &Bound<'py, PyAny>,
                dt_s: f64,
                kind: &str,
            ) -> PyResult<Bound<'py, PyDict>> {
                run_drive(py, &mut self.inner, commands, dt_s, kind)
            }

            /// Which posture integrator the drive uses: ``"exact_arc"`` or ``"rk4"``.
            #[getter]
            fn integrator(&self) -> String {
                enum_name(&self.inner.integrator)
            }

            #[setter]
            fn set_integrator(&mut self, py: Python<'_>, integrator: &str) -> PyResult<()> {
                self.inner.integrator = enum_arg(py, "integrator", integrator)?;
                Ok(())
            }

            /// An independent copy of the drive (same state).
            fn copy(&self) -> Self {
                self.clone()
            }

            fn __copy__(&self) -> Self {
                self.clone()
            }

            fn __deepcopy__(&self, _memo: &Bound<'_, PyAny>) -> Self {
                self.clone()
            }

            fn __repr__(&self) -> String {
                format!("{}(posture={})", self.inner.name(), self.posture().__repr__())
            }
        }
    };
}

/// [`drive_methods!`] for a drive built from a configuration dict by `$drive::new(config,
/// posture)`: the constructor ``(config=None, posture=None, *, integrator="exact_arc")`` and
/// the ``config`` getter, plus the class's own methods (`$extra`).
macro_rules! configured_drive_methods {
    ($ty:ident, $drive:ident, { $($extra:tt)* }) => {
        drive_methods!($ty, {
            #[new]
            #[pyo3(signature = (config = None, posture = None, *, integrator = "exact_arc"))]
            fn new(
                py: Python<'_>,
                config: Option<&Bound<'_, PyAny>>,
                posture: Option<&Bound<'_, PyAny>>,
                integrator: &str,
            ) -> PyResult<Self> {
                let mut inner = configured(py, config, posture, $drive::new)?;
                inner.integrator = enum_arg(py, "integrator", integrator)?;
                Ok(Self { inner })
            }

            /// The configuration as a dict.
            #[getter]
            fn config<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
                to_python(py, self.inner.config())
            }

            $($extra)*
        });
    };
}

fn initial_posture(posture: Option<&Bound<'_, PyAny>>) -> PyResult<Posture> {
    match posture {
        Some(p) if !p.is_none() => posture_arg(p, "posture"),
        _ => Ok(Posture::default()),
    }
}

/// Rejects a non-finite starting posture the way ``Drive.set_posture`` does.
fn placed<D: Drive>(py: Python<'_>, mut drive: D, posture: Posture) -> PyResult<D> {
    drive.set_posture(posture).map_err(|e| robot_err(py, &e))?;
    Ok(drive)
}

/// A drive made by `new` from its default configuration with the keys of `config` over it,
/// placed at `posture` (default: the origin).
fn configured<C, D>(
    py: Python<'_>,
    config: Option<&Bound<'_, PyAny>>,
    posture: Option<&Bound<'_, PyAny>>,
    new: fn(C, Posture) -> Result<D, RobotCore>,
) -> PyResult<D>
where
    C: Default + serde::Serialize + serde::de::DeserializeOwned + Clone,
    D: Drive,
{
    let cfg = config_with(py, &C::default(), config)?;
    let drive = new(cfg, Posture::default()).map_err(|e| robot_err(py, &e))?;
    placed(py, drive, initial_posture(posture)?)
}

/// The thesis's 4-wheel-steered, 4-wheel-driven robot on a :class:`Chassis` (default: the
/// thesis chassis) at ``posture`` (default: the origin), wheels straight and at rest.
///
/// ``distribution`` (``"equal_magnitude"`` or ``"minimum_norm"``) splits the drive effort
/// over the wheels; ``integrator`` (``"exact_arc"`` or ``"rk4"``) integrates the posture.
/// Follows ``"steer"``, ``"steer_eta"`` and ``"twist"`` commands.
#[pyclass(name = "FourWheelSteer", module = "braitenberg.robot")]
#[derive(Clone)]
pub(crate) struct PyFourWheelSteer {
    inner: FourWheelSteer,
}

drive_methods!(PyFourWheelSteer, {
    #[new]
    #[pyo3(signature = (
        chassis = None, posture = None, *, distribution = "equal_magnitude",
        integrator = "exact_arc"
    ))]
    fn new(
        py: Python<'_>,
        chassis: Option<&Bound<'_, PyChassis>>,
        posture: Option<&Bound<'_, PyAny>>,
        distribution: &str,
        integrator: &str,
    ) -> PyResult<Self> {
        let c = chassis.map_or_else(ChassisGeometry::thesis, |c| c.get().inner.clone());
        let mut inner = placed(
            py,
            FourWheelSteer::new(c, Posture::default()),
            initial_posture(posture)?,
        )?;
        inner.distribution = enum_arg(py, "distribution", distribution)?;
        inner.integrator = enum_arg(py, "integrator", integrator)?;
        Ok(Self { inner })
    }

    /// The thesis robot (table 5-1) at the origin.
    #[staticmethod]
    fn thesis() -> Self {
        Self {
            inner: FourWheelSteer::thesis(),
        }
    }

    /// The chassis (a copy).
    #[getter]
    fn chassis(&self) -> PyChassis {
        PyChassis {
            inner: self.inner.chassis().clone(),
        }
    }

    /// The body twist of the last tick.
    #[getter]
    fn twist(&self) -> PyBodyTwist {
        PyBodyTwist {
            inner: self.inner.twist(),
        }
    }

    /// How the effort is split over the wheels: ``"equal_magnitude"`` or ``"minimum_norm"``.
    #[getter]
    fn distribution(&self) -> String {
        enum_name(&self.inner.distribution)
    }

    #[setter]
    fn set_distribution(&mut self, py: Python<'_>, distribution: &str) -> PyResult<()> {
        self.inner.distribution = enum_arg(py, "distribution", distribution)?;
        Ok(())
    }

    /// Sets the wheel state from four angles [rad] and spin rates [rad/s] (e.g. measured);
    /// the twist becomes their forward kinematics.
    ///
    /// Raises:
    ///     RobotValueError: a NaN/infinite value.
    fn set_wheels(
        &mut self,
        py: Python<'_>,
        angles: &Bound<'_, PyAny>,
        speeds: &Bound<'_, PyAny>,
    ) -> PyResult<()> {
        let w = wheels_arg(angles, speeds)?;
        self.inner.set_wheels(&w).map_err(|e| robot_err(py, &e))
    }
});

/// A differential drive (two coaxial driven wheels, Type(2,0)) at ``posture``. ``config``
/// overrides keys of the default configuration (``track_m`` 0.42, ``wheel_radius_m`` 0.2,
/// ``frame_mass_kg`` 25, ``wheel_mass_kg`` 2, ``frame_yaw_inertia_kgm2``,
/// ``wheel_spin_inertia_kgm2``, ``max_speed_radps``, ``max_torque_nm``: ``None`` = default
/// or unlimited). Follows ``"twist"`` commands with ``vy_mps = 0``.
///
/// Raises:
///     RobotValueError: an unknown key or a bad value (``kind == "invalid_parameter"``).
#[pyclass(name = "DifferentialDrive", module = "braitenberg.robot")]
#[derive(Clone)]
pub(crate) struct PyDifferentialDrive {
    inner: DifferentialDrive,
}

configured_drive_methods!(PyDifferentialDrive, DifferentialDrive, {});

/// A car-like robot (the bicycle of figure 4-6, Ackermann front wheels, rear wheels driven)
/// at ``posture``; body origin at the rear-axle centre. ``config`` overrides keys of the
/// default configuration (``wheelbase_m`` 0.32, ``track_m`` 0.27, ``wheel_radius_m`` 0.2,
/// ``frame_mass_kg`` 25, ``wheel_mass_kg`` 2, ``max_steer_rad`` 0.6,
/// ``frame_yaw_inertia_kgm2``, ``wheel_spin_inertia_kgm2``, ``max_speed_radps``,
/// ``max_torque_nm``). Follows ``"steer"`` commands (rear-axle speed, bicycle steer angle;
/// ``beta_2_rad`` ignored) and ``"twist"`` commands with ``vy_mps = 0``.
///
/// Raises:
///     RobotValueError: an unknown key or a bad value (``kind == "invalid_parameter"``).
#[pyclass(name = "CarLike", module = "braitenberg.robot")]
#[derive(Clone)]
pub(crate) struct PyCarLike {
    inner: CarLike,
}

configured_drive_methods!(PyCarLike, CarLike, {
    /// Front wheel angles ``(left, right)`` [rad] for the bicycle steer ``delta_rad``
    /// (Ackermann).
    fn ackermann_angles(&self, delta_rad: f64) -> (f64, f64) {
        self.inner.ackermann_angles(delta_rad)
    }
});

/// Adds the classes, functions and constants to the module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyPosture>()?;
    m.add_class::<PyBodyTwist>()?;
    m.add_class::<PyIcr>()?;
    m.add_class::<PyIkSolution>()?;
    m.add_class::<PyTickRecord>()?;
    m.add_class::<PyChassis>()?;
    m.add_class::<PyFourWheelSteer>()?;
    m.add_class::<PyDifferentialDrive>()?;
    m.add_class::<PyCarLike>()?;
    m.add_function(wrap_pyfunction!(integrate_arc, m)?)?;
    m.add_function(wrap_pyfunction!(integrate_rk4, m)?)?;
    m.add_function(wrap_pyfunction!(wrap_angle, m)?)?;
    m.add_function(wrap_pyfunction!(distribute_torque, m)?)?;
    m.add_function(wrap_pyfunction!(printed_even_distribution, m)?)?;
    m.add("MAX_INPUT_MAGNITUDE", core_robot::MAX_INPUT_MAGNITUDE)?;
    m.add("MAX_DT_S", core_robot::MAX_DT_S)?;
    m.add("HOLD_THRESHOLD_MPS", core_robot::HOLD_THRESHOLD_MPS)?;
    m.add("ETA_SIGMA_MIN", core_robot::ETA_SIGMA_MIN)?;
    m.add("MIN_WHEEL_SEPARATION_M", core_robot::MIN_WHEEL_SEPARATION_M)?;
    Ok(())
}
