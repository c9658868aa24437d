//! Fuzzy wall following (section 3.4, table 3-3).

use crate::prelude::*;
use braitenberg_fuzzy::{FuzzySystem, Seq, Universe, thesis};

use super::fuzzy_core::FuzzyCore;
use super::{Ring, check_ring};
use crate::behavior::{Behavior, MotionCommand, Perception};
use crate::error::ControlError;

/// Half-width \[rad\] of the `wallsteer` universe of [`WallFollowing::thesis_whole_hard_turns`]
/// (`3pi/4`: the outer feet of the hard-turn triangles).
pub const WHOLE_HARD_TURNS_RAD: f64 = 3.0 * core::f64::consts::FRAC_PI_4;

/// `system` with every output universe set to `±`[`WHOLE_HARD_TURNS_RAD`] (the thesis's
/// steer systems, whose hard-turn triangles peak at `±pi/2`, then count them whole).
///
/// # Panics
/// Never for the thesis systems (a wider universe keeps every term inside it).
pub(crate) fn with_whole_hard_turns(
    system: FuzzySystem<'static, f64>,
) -> FuzzySystem<'static, f64> {
    let mut def = system.into_definition();
    let mut outputs = def.outputs.as_slice().to_vec();
    for o in &mut outputs {
        o.universe = Universe::new(-WHOLE_HARD_TURNS_RAD, WHOLE_HARD_TURNS_RAD);
    }
    def.outputs = Seq::Owned(outputs);
    FuzzySystem::new(def).expect("a wider universe keeps the system valid")
}

/// Front, left and right wall-sensor ranges to a steer angle (`wallsteer`); steer only.
///
/// Keeps the distance to a side wall about constant and turns to the empty side when a wall
/// is ahead (section 2.1.2.6). Needs exactly three wall readings (front, left, right), else
/// the response is [`MotionCommand::NONE`].
///
/// Two readings of table 3-3 are built in (the membership figure 3-17 is lost, so both are
/// ours): [`WallFollowing::thesis`], the fuzzy crate's system as it is, whose `wallsteer`
/// universe `[-pi/2, pi/2]` cuts the `hard_left`/`hard_right` triangles (peaks at `±pi/2`)
/// in half; and [`WallFollowing::thesis_whole_hard_turns`], the same rules and terms on the
/// universe `[-3pi/4, 3pi/4]`, so the hard turns count whole in the centroid. The difference
/// shows at corners: following a wall on the left 1.66 m out (`far`: rule 3, go left) with a
/// wall 0.36 m ahead and nothing right (rules 8 and 12: keep, hard right), the cut set gives
/// about 0 rad and the robot scrapes along the wall ahead; the whole set turns it right
/// round the corner (figure 3-19).
///
/// ```
/// use braitenberg_control::behaviors::WallFollowing;
/// let mut wall = WallFollowing::thesis();
/// // Too close to a wall on the left: go right (negative).
/// assert!(wall.steer_for([10.0, 0.3, 10.0]).unwrap() < 0.0);
/// ```
#[derive(Debug, Clone)]
pub struct WallFollowing {
    name: String,
    core: FuzzyCore,
}

impl WallFollowing {
    /// The number of wall sensors the behaviour reads (front, left, right).
    pub const SONARS: usize = 3;

    /// The thesis system ([`thesis::wall_following`]).
    ///
    /// # Panics
    /// Never: the thesis definition is checked by the fuzzy crate's tests.
    pub fn thesis() -> Self {
        let system = thesis::wall_following::<f64>().expect("thesis system is valid");
        Self::new(system).expect("thesis system has 3 inputs and 1 output")
    }

    /// Table 3-3 with the `wallsteer` universe widened to `[-3pi/4, 3pi/4]` (the hard turns
    /// whole; see the type's docs). The coordinator's steer limit still applies.
    ///
    /// ```
    /// use braitenberg_control::behaviors::WallFollowing;
    /// // A corner: wall 1.66 m on the left, 0.36 m ahead, nothing right.
    /// let corner = [0.36, 1.66, 10.0];
    /// let cut = WallFollowing::thesis().steer_for(corner).unwrap();
    /// let whole = WallFollowing::thesis_whole_hard_turns().steer_for(corner).unwrap();
    /// assert!(cut > -0.05 && whole < -0.2, "{cut} {whole}");
    /// ```
    ///
    /// # Panics
    /// Never: the thesis definition is checked by the fuzzy crate's tests.
    pub fn thesis_whole_hard_turns() -> Self {
        let system = thesis::wall_following::<f64>().expect("thesis system is valid");
        Self::new(with_whole_hard_turns(system)).expect("thesis system has 3 inputs and 1 output")
    }

    /// Any system with three inputs (front, left, right ranges \[m\]) and one output (steer
    /// \[rad\], CCW positive).
    ///
    /// # Errors
    /// [`ControlError::InvalidField`] naming `wall_following.system` for other counts.
    pub fn new(system: FuzzySystem<'static, f64>) -> Result<Self, ControlError> {
        Ok(Self {
            name: "wall_following".into(),
            core: FuzzyCore::new("wall_following", system, Self::SONARS, 1)?,
        })
    }

    /// Renames the behaviour.
    pub fn with_name(mut self, name: impl Into<String>) -> Self {
        self.name = name.into();
        self
    }

    /// Checks that the wall ring has the three sensors this behaviour reads.
    ///
    /// # Errors
    /// [`ControlError::InvalidField`] naming `wall_following.wall_sonars`.
    pub fn check_ring(sonars: usize) -> Result<(), ControlError> {
        check_ring("wall_following", Ring::Wall, sonars, Self::SONARS)
    }

    /// The fuzzy system.
    pub fn system(&self) -> &FuzzySystem<'static, f64> {
        self.core.system()
    }

    /// The steer for `[front, left, right]` ranges \[m\].
    pub fn steer_for(&mut self, ranges_m: [f64; 3]) -> Option<f64> {
        self.core.eval1(&ranges_m)
    }
}

impl Behavior for WallFollowing {
    fn name(&self) -> &str {
        &self.name
    }

    fn respond(&mut self, perception: &Perception<'_>) -> MotionCommand {
        let [front, left, right] = perception.wall_sonars else {
            return MotionCommand::NONE;
        };
        self.steer_for([front.range_m, left.range_m, right.range_m])
            .map_or(MotionCommand::NONE, MotionCommand::steer)
    }
}
