//! Measures of a recorded run: how far a robot went round a point and how near and far from it
//! it stayed ([`orbit`]), how often a signal switched on and off ([`switches_per_s`]), and
//! figure 3-14's loop built on them ([`is_loop`]).
//!
//! The functions take a run's signals as slices (`x_m`, `y_m`, a behaviour's output; see
//! [`Recording::signal`](crate::Recording::signal)), so they work on recordings from files as
//! well as on fresh runs. Inputs are checked: series of different lengths, an empty series, a
//! non-finite sample or centre and a bad duration are [`AnalysisError`]s, never a NaN result.
//!
//! ```
//! use braitenberg_sim::analysis::orbit;
//! // One lap counter-clockwise, 2 m round the origin, sampled every quarter lap.
//! let (x, y) = ([2.0, 0.0, -2.0, 0.0, 2.0], [0.0, 2.0, 0.0, -2.0, 0.0]);
//! let o = orbit(&x, &y, [0.0, 0.0])?;
//! assert!((o.laps - 1.0).abs() < 1e-12);
//! assert_eq!((o.nearest_m, o.farthest_m), (2.0, 2.0));
//! # Ok::<(), braitenberg_sim::analysis::AnalysisError>(())
//! ```

use std::f64::consts::{PI, TAU};

use crate::recording::{EndReason, RunSummary};

/// Why a run's series cannot be analysed. Each variant names the argument and the value.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum AnalysisError {
    /// `x` and `y` have different lengths.
    #[error(
        "x and y have different lengths ({x_len} and {y_len} samples): pass the x_m and y_m \
         signals of one run"
    )]
    LengthMismatch {
        /// Samples in `x`.
        x_len: usize,
        /// Samples in `y`.
        y_len: usize,
    },
    /// A series without samples.
    #[error("{field} has no samples: the measure needs at least one")]
    Empty {
        /// The argument: `"x"`, `"y"` or `"values"`.
        field: &'static str,
    },
    /// A NaN or infinite value where a finite one is needed.
    #[error("{field} is {value}: it must be finite")]
    NonFinite {
        /// The argument and, for a series, the index: `"x[17]"`, `"centre[1]"`.
        field: String,
        /// The value found.
        value: f64,
    },
    /// A duration that is not finite and positive.
    #[error("duration_s is {value}: it must be finite and > 0 (the run's summary duration_s)")]
    BadDuration {
        /// The duration given \[s\].
        value: f64,
    },
}

impl AnalysisError {
    /// The argument the error is about, without an index (`"x"`, `"centre"`, `"duration_s"`;
    /// `"x, y"` for a length mismatch): for bindings that report a field.
    #[must_use]
    pub fn field(&self) -> &str {
        match self {
            Self::LengthMismatch { .. } => "x, y",
            Self::Empty { field } => field,
            Self::NonFinite { field, .. } => field.split('[').next().unwrap_or(field),
            Self::BadDuration { .. } => "duration_s",
        }
    }
}

/// How a run went round a point: see [`orbit`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Orbit {
    /// Turns round the centre over the whole run, signed: positive counter-clockwise
    /// (towards +y from +x), negative clockwise \[laps\].
    pub laps: f64,
    /// Nearest distance from the centre in the second half of the run \[m\].
    pub nearest_m: f64,
    /// Farthest distance from the centre in the second half of the run \[m\].
    pub farthest_m: f64,
}

/// How the path `(x[i], y[i])` went round `centre`: laps over the whole run, and the band of
/// distances from the centre in its second half.
///
/// - `laps`: the bearing of the path from the centre (`atan2(y - cy, x - cx)`), followed from
///   sample to sample, each step taken as the shorter turn (at most half a lap either way:
///   the path is sampled finely enough for that), summed and divided by 2π. Positive is
///   counter-clockwise. This is numpy's `sum(diff(unwrap(arctan2(...)))) / 2π`. A sample
///   exactly at the centre has no bearing and counts as bearing 0, as `atan2(0, 0)` gives.
/// - `nearest_m`, `farthest_m`: the smallest and largest distance from the centre over the
///   samples from index `len / 2` (integer division) to the end, i.e. the last `⌈len / 2⌉`
///   samples: the part of the run after the approach. One sample gives its own distance.
///
/// # Errors
///
/// [`AnalysisError::LengthMismatch`] if `x` and `y` differ in length,
/// [`AnalysisError::Empty`] if they have no samples, [`AnalysisError::NonFinite`] for a NaN
/// or infinite centre coordinate or sample (named with its index).
pub fn orbit(x: &[f64], y: &[f64], centre: [f64; 2]) -> Result<Orbit, AnalysisError> {
    if x.len() != y.len() {
        return Err(AnalysisError::LengthMismatch {
            x_len: x.len(),
            y_len: y.len(),
        });
    }
    if x.is_empty() {
        return Err(AnalysisError::Empty { field: "x" });
    }
    for (i, &c) in centre.iter().enumerate() {
        finite(c, || format!("centre[{i}]"))?;
    }
    for (name, series) in [("x", x), ("y", y)] {
        for (i, &v) in series.iter().enumerate() {
            finite(v, || format!("{name}[{i}]"))?;
        }
    }
    let [cx, cy] = centre;
    let bearing = |i: usize| libm::atan2(y[i] - cy, x[i] - cx);
    let mut turned = 0.0;
    let mut last = bearing(0);
    for i in 1..x.len() {
        let now = bearing(i);
        let mut step = now - last;
        if step > PI {
            step -= TAU;
        } else if step < -PI {
            step += TAU;
        }
        turned += step;
        last = now;
    }
    let (mut nearest_m, mut farthest_m) = (f64::INFINITY, 0.0_f64);
    for i in x.len() / 2..x.len() {
        let d = libm::hypot(x[i] - cx, y[i] - cy);
        nearest_m = nearest_m.min(d);
        farthest_m = farthest_m.max(d);
    }
    Ok(Orbit {
        laps: turned / TAU,
        nearest_m,
        farthest_m,
    })
}

fn finite(value: f64, field: impl FnOnce() -> String) -> Result<(), AnalysisError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(AnalysisError::NonFinite {
            field: field(),
            value,
        })
    }
}

/// How often `values` switched between off (exactly 0) and on (anything else, NaN included):
/// the number of consecutive pairs where one is 0 and the other is not. For a behaviour's
/// output such as `raw.avoid_obstacle.steer_rad`, how often it fell silent or took over.
#[must_use]
pub fn on_off_switches(values: &[f64]) -> usize {
    values
        .windows(2)
        .filter(|w| (w[0] != 0.0) != (w[1] != 0.0))
        .count()
}

/// [`on_off_switches`] per second of a run of `duration_s` seconds (the summary's
/// [`RunSummary::duration_s`]).
///
/// # Errors
///
/// [`AnalysisError::BadDuration`] if `duration_s` is not finite and positive.
pub fn switches_per_s(values: &[f64], duration_s: f64) -> Result<f64, AnalysisError> {
    if !(duration_s.is_finite() && duration_s > 0.0) {
        return Err(AnalysisError::BadDuration { value: duration_s });
    }
    // A count of ticks: far below 2^53, exact as f64.
    #[allow(clippy::cast_precision_loss)]
    let n = on_off_switches(values) as f64;
    Ok(n / duration_s)
}

/// More than this share of a lap round the obstacle for a run to be figure 3-14's loop
/// \[laps\] (either direction).
pub const LOOP_MIN_LAPS: f64 = 1.0 / 3.0;

/// The loop stays closer than this to the obstacle in the second half of the run \[m\]
/// ([`Orbit::farthest_m`]).
pub const LOOP_MAX_FARTHEST_M: f64 = 4.0;

/// Whether a run stalled without an outcome: it ran to the time limit without a collision and
/// without reaching a goal. The loop searches count these as loops; [`is_loop`] asks more.
#[must_use]
pub fn is_loop_candidate(summary: &RunSummary) -> bool {
    summary.end == EndReason::TimeLimit && summary.collisions == 0 && summary.goals_reached == 0
}

/// Whether a run is figure 3-14's loop round the obstacle of `orbit` (taken round its
/// centre): a [loop candidate](is_loop_candidate) that went more than [`LOOP_MIN_LAPS`] round
/// it and stayed closer than [`LOOP_MAX_FARTHEST_M`] to it in the second half.
#[must_use]
pub fn is_loop(summary: &RunSummary, orbit: &Orbit) -> bool {
    is_loop_candidate(summary)
        && orbit.laps.abs() > LOOP_MIN_LAPS
        && orbit.farthest_m < LOOP_MAX_FARTHEST_M
}

#[cfg(test)]
#[allow(clippy::float_cmp)] // exact values: no turn, counts over whole seconds
mod tests {
    use super::*;

    /// `k` laps of a circle of radius `r` round `c`, `n` samples, starting at bearing `a0`
    /// (clockwise when `k < 0`).
    fn circle(c: [f64; 2], r: f64, k: f64, n: usize, a0: f64) -> (Vec<f64>, Vec<f64>) {
        (0..=n)
            .map(|i| {
                let a = a0 + TAU * k * i as f64 / n as f64;
                (c[0] + r * a.cos(), c[1] + r * a.sin())
            })
            .unzip()
    }

    #[test]
    fn analysis_circles_give_their_laps_and_radius() {
        for (k, r, a0) in [
            (1.0, 2.0, 0.0),
            (3.0, 0.5, 1.0),
            (-2.0, 3.0, -2.5),
            (0.25, 1.0, 3.0),
        ] {
            let c = [10.0, -4.0];
            let (x, y) = circle(c, r, k, 4000, a0);
            let o = orbit(&x, &y, c).unwrap();
            assert!((o.laps - k).abs() < 1e-9, "{k} laps: {o:?}");
            assert!((o.nearest_m - r).abs() < 1e-12, "{o:?}");
            assert!((o.farthest_m - r).abs() < 1e-12, "{o:?}");
        }
    }

    #[test]
    fn analysis_direction_sign() {
        // Counter-clockwise half lap above the centre, then the same path reversed.
        let (x, y) = circle([0.0, 0.0], 1.0, 0.5, 100, 0.0);
        let ccw = orbit(&x, &y, [0.0, 0.0]).unwrap();
        let xr: Vec<f64> = x.iter().rev().copied().collect();
        let yr: Vec<f64> = y.iter().rev().copied().collect();
        let cw = orbit(&xr, &yr, [0.0, 0.0]).unwrap();
        assert!((ccw.laps - 0.5).abs() < 1e-12, "{ccw:?}");
        assert!((cw.laps + 0.5).abs() < 1e-12, "{cw:?}");
    }

    #[test]
    fn analysis_straight_lines() {
        // Along a line far to the side of the centre: the bearing barely moves.
        let x: Vec<f64> = (0..=100).map(|i| 0.1 * f64::from(i)).collect();
        let y = vec![0.0; x.len()];
        let o = orbit(&x, &y, [5.0, 1000.0]).unwrap();
        let expected = 2.0 * 5.0_f64.atan2(1000.0) / TAU;
        assert!((o.laps - expected).abs() < 1e-12 && o.laps < 2e-3, "{o:?}");
        // Past a point 1 m off the line, from far left to far right: the bearing goes from
        // left through down to right, almost half a lap counter-clockwise.
        let x: Vec<f64> = (0..=2000).map(|i| -1000.0 + f64::from(i)).collect();
        let y = vec![0.0; x.len()];
        let o = orbit(&x, &y, [0.0, 1.0]).unwrap();
        assert!((o.laps - 0.5).abs() < 1e-3, "{o:?}");
        // Out and back along a ray from the centre turns nothing.
        let x = [1.0, 2.0, 3.0, 2.0, 1.0];
        let o = orbit(&x, &[0.0; 5], [0.0, 0.0]).unwrap();
        assert_eq!(o.laps, 0.0);
        // Second half: indices 2..5, distances 3, 2, 1.
        assert_eq!((o.nearest_m, o.farthest_m), (1.0, 3.0));
    }

    #[test]
    fn analysis_band_is_the_second_half() {
        // 5 samples: the band covers indices 2, 3, 4.
        let x = [9.0, 8.0, 2.0, 3.0, 4.0];
        let o = orbit(&x, &[0.0; 5], [0.0, 0.0]).unwrap();
        assert_eq!((o.nearest_m, o.farthest_m), (2.0, 4.0));
        // One sample: its own distance, no turn.
        let o = orbit(&[3.0], &[4.0], [0.0, 0.0]).unwrap();
        assert_eq!((o.laps, o.nearest_m, o.farthest_m), (0.0, 5.0, 5.0));
    }

    #[test]
    fn analysis_steps_across_the_back_are_the_short_way() {
        // Up across the -x axis (where atan2 jumps between -pi and pi): clockwise.
        let x = [-1.0, -1.0, -1.0];
        let y = [-0.1, 0.0, 0.1];
        let o = orbit(&x, &y, [0.0, 0.0]).unwrap();
        let expected = -2.0 * 0.1_f64.atan2(1.0) / TAU;
        assert!((o.laps - expected).abs() < 1e-15, "{o:?} vs {expected}");
        assert!(o.laps < 0.0);
    }

    #[test]
    fn analysis_refuses_bad_input() {
        let e = orbit(&[1.0, 2.0], &[1.0], [0.0, 0.0]).unwrap_err();
        assert_eq!(e, AnalysisError::LengthMismatch { x_len: 2, y_len: 1 });
        assert_eq!(e.field(), "x, y");
        assert!(e.to_string().contains("2 and 1 samples"), "{e}");
        let e = orbit(&[], &[], [0.0, 0.0]).unwrap_err();
        assert_eq!(e, AnalysisError::Empty { field: "x" });
        assert_eq!(
            e.to_string(),
            "x has no samples: the measure needs at least one"
        );
        let e = orbit(&[1.0], &[1.0], [0.0, f64::NAN]).unwrap_err();
        assert_eq!(e.to_string(), "centre[1] is NaN: it must be finite");
        assert_eq!(e.field(), "centre");
        let e = orbit(&[1.0, 2.0, 3.0], &[0.0, f64::INFINITY, 0.0], [0.0, 0.0]).unwrap_err();
        assert_eq!(e.to_string(), "y[1] is inf: it must be finite");
        assert_eq!(e.field(), "y");
        for d in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let e = switches_per_s(&[0.0, 1.0], d).unwrap_err();
            assert_eq!(e.field(), "duration_s");
            assert!(
                e.to_string().starts_with(&format!("duration_s is {d}")),
                "{e}"
            );
        }
    }

    #[test]
    fn analysis_switches_count_on_off_changes() {
        let v = [0.0, 0.3, -0.2, 0.0, 0.0, f64::NAN, 0.0, 1.0];
        // 0->on, on->0, 0->NaN(on), NaN->0, 0->on.
        assert_eq!(on_off_switches(&v), 5);
        assert_eq!(switches_per_s(&v, 2.5).unwrap(), 2.0);
        assert_eq!(on_off_switches(&[]), 0);
        assert_eq!(on_off_switches(&[0.5]), 0);
        assert_eq!(switches_per_s(&[1.0, 2.0, 3.0], 1.0).unwrap(), 0.0);
    }

    #[test]
    fn analysis_loop_predicate() {
        let mut s: RunSummary = serde_json::from_value(serde_json::json!({
            "ticks": 12000, "duration_s": 120.0, "end": "time_limit", "collisions": 0,
            "first_collision_s": null, "goals_reached": 0, "first_goal_s": null,
            "emotion_activations": {}, "min_clearance_m": 2.0,
            "min_obstacle_clearance_m": 2.0, "mean_wall_clearance_m": 5.0,
            "distance_m": 40.0, "energy_j": 1.0, "peak_wheel_torque_nm": 1.0,
            "steer_reversals_per_s": 90.0, "wheel_reversals_per_s": 0.0,
            "final_posture": {"x_m": 1.0, "y_m": 2.0, "heading_rad": 0.0}
        }))
        .unwrap();
        let round = Orbit {
            laps: -0.5,
            nearest_m: 2.5,
            farthest_m: 3.5,
        };
        assert!(is_loop_candidate(&s) && is_loop(&s, &round));
        assert!(!is_loop(&s, &Orbit { laps: 0.3, ..round }));
        assert!(!is_loop(
            &s,
            &Orbit {
                farthest_m: 4.0,
                ..round
            }
        ));
        s.collisions = 1;
        assert!(!is_loop_candidate(&s) && !is_loop(&s, &round));
        s.collisions = 0;
        s.goals_reached = 1;
        assert!(!is_loop_candidate(&s));
        s.goals_reached = 0;
        s.end = EndReason::GoalsReached;
        assert!(!is_loop_candidate(&s));
    }
}
