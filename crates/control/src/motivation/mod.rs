//! Motivation: the upper-level supervisor that sets behaviour gains (the thesis's "Gainer",
//! sections 2.3.3, 5.1.7 and 5.4.3).
//!
//! A [`Motivation`] sees the time, this tick's perception and events, keeps internal state
//! (emotions such as Hunger and Wander), and writes one gain per behaviour. Emotions are data:
//! each has a name and a level in `[0, 1]`, recorded every tick.

use crate::perception::Perception;
use crate::prelude::*;

pub mod emotions;

/// What a motivation may read this tick.
#[derive(Debug, Clone, Copy)]
pub struct MotivationInput<'a> {
    /// Time since the start \[s\].
    pub t_s: f64,
    /// Length of this tick \[s\].
    pub dt_s: f64,
    /// The goal was reached this tick.
    pub goal_reached: bool,
    /// The robot collided this tick.
    pub collided: bool,
    /// This tick's perception.
    pub perception: &'a Perception<'a>,
}

/// Sets behaviour gains from internal state.
pub trait Motivation: Send {
    /// A short name (`"fixed"`, `"emotions"`, ...).
    fn name(&self) -> &str;
    /// The names of the emotions this motivation keeps, in the order of
    /// [`update`](Motivation::update)'s `emotions` slice (empty for fixed gains).
    fn emotion_names(&self) -> &[String];
    /// Advances the internal state and writes `gains` (one per behaviour, in registration
    /// order) and `emotions` (one per [`emotion_names`](Motivation::emotion_names) entry).
    /// Returns the index of the emotion that became dominant this tick, if one did (an
    /// "emotion switch" event). Must not allocate.
    fn update(
        &mut self,
        input: &MotivationInput<'_>,
        gains: &mut [f64],
        emotions: &mut [f64],
    ) -> Option<usize>;
    /// Back to the initial state.
    fn reset(&mut self) {}
}

/// Constant gains: the motivation of a scenario without emotions.
#[derive(Debug, Clone, PartialEq)]
pub struct FixedGains {
    gains: Vec<f64>,
}

impl FixedGains {
    /// One gain per behaviour, in registration order.
    pub fn new(gains: Vec<f64>) -> Self {
        Self { gains }
    }

    /// The gains.
    pub fn gains(&self) -> &[f64] {
        &self.gains
    }

    /// Changes one gain (the viewer's sliders); ignored if `index` is out of range.
    pub fn set_gain(&mut self, index: usize, gain: f64) {
        if let Some(g) = self.gains.get_mut(index) {
            *g = gain;
        }
    }
}

impl Motivation for FixedGains {
    fn name(&self) -> &str {
        "fixed"
    }
    fn emotion_names(&self) -> &[String] {
        &[]
    }
    fn update(
        &mut self,
        _input: &MotivationInput<'_>,
        gains: &mut [f64],
        _emotions: &mut [f64],
    ) -> Option<usize> {
        for (g, &v) in gains.iter_mut().zip(&self.gains) {
            *g = v;
        }
        None
    }
}
