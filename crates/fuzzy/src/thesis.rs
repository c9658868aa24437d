//! The fuzzy systems of Şirin (2005), ready to use, in `static` memory.
//!
//! The thesis gives the rule bases (tables 3-1, 3-2, 3-3) but its membership-function figures
//! (3-6, 3-9, 3-10, 3-12, 3-15, 3-17) are lost; the shapes below are our choice, kept in this one
//! file so they can be changed. Conventions (project-wide): distances in metres, angles in
//! radians, **counter-clockwise positive** (left positive). The thesis draws angles with the
//! left side negative (its sonars at "-38 deg (most-left)"), so its "0.87 rad to the right" is
//! `-0.87` here.
//!
//! | system | inputs | outputs | rules |
//! |---|---|---|---|
//! | [`two_sensor_example`] (section 3.2, figure 3-7) | `left`, `right` sonar, `[0, 20]` m | `steer` | 3 |
//! | [`obstacle_avoidance`] (table 3-1) | six sonars, `[0, 10]` m | `steer` | 18 |
//! | [`move_to_goal`] (table 3-2, narrow "ahead") | `del_xy` `[0, 20]` m, `del_theta` `[-pi, pi]` | `speed` `[0, 1]` m/s, `steer` | 6 |
//! | [`move_to_goal_clear_ahead`] (figure 3-15) | as above, wide "ahead" | as above | 6 |
//! | [`wall_following`] (table 3-3) | `front`, `left`, `right` sonar, `[0, 10]` m | `wallsteer` | 12 |
//!
//! Obstacle-avoidance sonars are ordered left to right: `left` (+38 deg), `mid_left` (+23),
//! `front_left` (+8), `front_right` (-8), `mid_right` (-23), `right` (-38). Table 3-1 names them
//! "left", "midleft", "front-left", ...; hyphens become underscores here. Symmetric sonars share
//! their shapes, and the steer terms are symmetric about 0, so mirrored readings give a negated
//! steer.
//!
//! Shapes (`Trap(a, b, c, d)` with infinite ends = open shoulder, `Tri(l, p, r)`):
//!
//! | variable | terms |
//! |---|---|
//! | `front_left`, `front_right` | near `Trap(-inf, -inf, 1, 3)`, normal `Tri(1, 3, 5)`, far `Trap(3, 5, inf, inf)` |
//! | `mid_left`, `mid_right` | near `Trap(-inf, -inf, 0.8, 2.2)`, normal `Tri(0.8, 2.2, 3.6)`, far `Trap(2.2, 3.6, inf, inf)` |
//! | `left`, `right` (avoid) | near `Trap(-inf, -inf, 0.5, 1.5)`, normal `Tri(0.5, 1.5, 2.5)`, far `Trap(1.5, 2.5, inf, inf)` |
//! | `steer` (avoid, wall) | hard_right `Tri(-3pi/4, -pi/2, -pi/4)`, right `Tri(-pi/2, -pi/4, 0)`, ahead `Tri(-pi/4, 0, pi/4)`, left, hard_left mirrored |
//! | `left`, `right` (two-sensor) | close `Ramp(20 -> 0)`, far `Ramp(0 -> 20)` |
//! | `steer` (two-sensor) | right `Tri(-pi, -pi/2, 0)`, straight `Tri(-0.15, 0, 0.15)`, left `Tri(0, pi/2, pi)`: with `close(8 m) = 0.6`, `far(8 m) = 0.4` the exact centroid is `-0.8686` rad |
//! | `del_xy` | close `Trap(-inf, -inf, 0.5, 2)`, normal `Trap(0.5, 2, 4, 8)` |
//! | `del_theta` narrow | right `Trap(-inf, -inf, -0.3, 0)`, ahead `Tri(-0.3, 0, 0.3)`, left `Trap(0, 0.3, inf, inf)` |
//! | `del_theta` clear ahead | right `Trap(-inf, -inf, -1, -0.5)`, ahead `Trap(-1, -0.5, 0.5, 1)`, left `Trap(0.5, 1, inf, inf)` |
//! | `speed` | slow `Trap(-inf, -inf, 0.1, 0.3)`, middle `Tri(0.2, 0.5, 0.8)`, fast `Trap(0.6, 0.9, inf, inf)` |
//! | `steer` (goal) | right `Tri(-pi, -pi/2, 0)`, straight `Tri(-pi/4, 0, pi/4)`, left `Tri(0, pi/2, pi)` |
//! | `front` (wall) | close `Trap(-inf, -inf, 1, 2)`, normal `Tri(1, 2, 3)`, far `Trap(2, 3, inf, inf)` |
//! | `left`, `right` (wall) | close `Trap(-inf, -inf, 0.5, 1)`, normal `Tri(0.5, 1, 1.5)`, far `Tri(1, 1.75, 2.5)`, toofar `Trap(2, 3, inf, inf)` |
//! | `wallsteer` | hard_right, go_right, keep, go_left, hard_left as the avoid `steer` |
//!
//! All outputs use the exact centroid. When no rule fires (the two-sensor example at
//! `left = right = 0`, where `close` fires but no rule pairs two `close` readings) the output
//! is 0 ([`NoRuleFired::Default`](crate::NoRuleFired::Default)).

// The tables above name terms (`hard_right`, ...) in running text.
#![allow(clippy::doc_markdown)]

use crate::error::FuzzyError;
use crate::real::Real;
use crate::system::{Definition, FuzzySystem};

/// The thesis's definitions of one precision (see the module docs).
#[derive(Debug)]
pub struct Definitions<T: 'static> {
    /// Section 3.2's two-sensor example.
    pub two_sensor_example: Definition<'static, T>,
    /// Table 3-1.
    pub obstacle_avoidance: Definition<'static, T>,
    /// Table 3-2, narrow "ahead".
    pub move_to_goal: Definition<'static, T>,
    /// Table 3-2, wide ("clear") "ahead" (figure 3-15).
    pub move_to_goal_clear_ahead: Definition<'static, T>,
    /// Table 3-3.
    pub wall_following: Definition<'static, T>,
}

macro_rules! thesis_definitions {
    ($t:ident) => {
        use crate::membership::MembershipFunction as Mf;
        use crate::rule::{Consequent, Node, Rule};
        use crate::system::Definition;
        use crate::variable::{InputVariable, NoRuleFired, OutputVariable, Term, Universe};
        use core::$t::consts::{FRAC_PI_2, FRAC_PI_4, PI};

        const INF: $t = $t::INFINITY;
        const NINF: $t = $t::NEG_INFINITY;
        const ZERO_DEFAULT: NoRuleFired<$t> = NoRuleFired::Default(0.0);

        const fn trap(a: $t, b: $t, c: $t, d: $t) -> Mf<'static, $t> {
            Mf::Trapezoid { a, b, c, d }
        }
        const fn tri(left: $t, peak: $t, right: $t) -> Mf<'static, $t> {
            Mf::Triangle { left, peak, right }
        }
        // ---- steer sets shared by avoid-obstacle and wall-following -------------------
        const STEER5: [Term<'static, $t>; 5] = [
            Term::borrowed("hard_right", tri(-3.0 * FRAC_PI_4, -FRAC_PI_2, -FRAC_PI_4)),
            Term::borrowed("right", tri(-FRAC_PI_2, -FRAC_PI_4, 0.0)),
            Term::borrowed("ahead", tri(-FRAC_PI_4, 0.0, FRAC_PI_4)),
            Term::borrowed("left", tri(0.0, FRAC_PI_4, FRAC_PI_2)),
            Term::borrowed("hard_left", tri(FRAC_PI_4, FRAC_PI_2, 3.0 * FRAC_PI_4)),
        ];
        const WALLSTEER: [Term<'static, $t>; 5] = [
            Term::borrowed("hard_right", tri(-3.0 * FRAC_PI_4, -FRAC_PI_2, -FRAC_PI_4)),
            Term::borrowed("go_right", tri(-FRAC_PI_2, -FRAC_PI_4, 0.0)),
            Term::borrowed("keep", tri(-FRAC_PI_4, 0.0, FRAC_PI_4)),
            Term::borrowed("go_left", tri(0.0, FRAC_PI_4, FRAC_PI_2)),
            Term::borrowed("hard_left", tri(FRAC_PI_4, FRAC_PI_2, 3.0 * FRAC_PI_4)),
        ];
        const STEER_UNIVERSE: Universe<$t> = Universe::new(-FRAC_PI_2, FRAC_PI_2);

        // ---- two-sensor example (section 3.2) --------------------------------------------
        static TWO_TERMS: [Term<'static, $t>; 2] = [
            Term::borrowed(
                "close",
                Mf::Ramp {
                    start: 20.0,
                    end: 0.0,
                },
            ),
            Term::borrowed(
                "far",
                Mf::Ramp {
                    start: 0.0,
                    end: 20.0,
                },
            ),
        ];
        static TWO_INPUTS: [InputVariable<'static, $t>; 2] = [
            InputVariable::borrowed("left", Universe::new(0.0, 20.0), &TWO_TERMS),
            InputVariable::borrowed("right", Universe::new(0.0, 20.0), &TWO_TERMS),
        ];
        static TWO_STEER: [Term<'static, $t>; 3] = [
            Term::borrowed("right", tri(-PI, -FRAC_PI_2, 0.0)),
            Term::borrowed("straight", tri(-0.15, 0.0, 0.15)),
            Term::borrowed("left", tri(0.0, FRAC_PI_2, PI)),
        ];
        static TWO_OUTPUTS: [OutputVariable<'static, $t>; 1] =
            [
                OutputVariable::borrowed("steer", STEER_UNIVERSE, &TWO_STEER)
                    .with_no_rule_fired(ZERO_DEFAULT),
            ];
        // left=0, right=1 inputs; close=0, far=1; steer: right=0, straight=1, left=2.
        static TWO_RULES: [Rule<'static, $t>; 3] = [
            Rule::borrowed(
                &[Node::is(1, 0), Node::is(0, 1), Node::And],
                &[Consequent::new(0, 2)],
                1.0,
            ),
            Rule::borrowed(
                &[Node::is(0, 0), Node::is(1, 1), Node::And],
                &[Consequent::new(0, 0)],
                1.0,
            ),
            Rule::borrowed(
                &[Node::is(1, 1), Node::is(0, 1), Node::And],
                &[Consequent::new(0, 1)],
                1.0,
            ),
        ];

        // ---- obstacle avoidance (table 3-1) ----------------------------------------------
        static FRONT_TERMS: [Term<'static, $t>; 3] = [
            Term::borrowed("near", trap(NINF, NINF, 1.0, 3.0)),
            Term::borrowed("normal", tri(1.0, 3.0, 5.0)),
            Term::borrowed("far", trap(3.0, 5.0, INF, INF)),
        ];
        static MID_TERMS: [Term<'static, $t>; 3] = [
            Term::borrowed("near", trap(NINF, NINF, 0.8, 2.2)),
            Term::borrowed("normal", tri(0.8, 2.2, 3.6)),
            Term::borrowed("far", trap(2.2, 3.6, INF, INF)),
        ];
        static SIDE_TERMS: [Term<'static, $t>; 3] = [
            Term::borrowed("near", trap(NINF, NINF, 0.5, 1.5)),
            Term::borrowed("normal", tri(0.5, 1.5, 2.5)),
            Term::borrowed("far", trap(1.5, 2.5, INF, INF)),
        ];
        const SONAR: Universe<$t> = Universe::new(0.0, 10.0);
        static AVOID_INPUTS: [InputVariable<'static, $t>; 6] = [
            InputVariable::borrowed("left", SONAR, &SIDE_TERMS),
            InputVariable::borrowed("mid_left", SONAR, &MID_TERMS),
            InputVariable::borrowed("front_left", SONAR, &FRONT_TERMS),
            InputVariable::borrowed("front_right", SONAR, &FRONT_TERMS),
            InputVariable::borrowed("mid_right", SONAR, &MID_TERMS),
            InputVariable::borrowed("right", SONAR, &SIDE_TERMS),
        ];
        static AVOID_STEER: [Term<'static, $t>; 5] = STEER5;
        static AVOID_OUTPUTS: [OutputVariable<'static, $t>; 1] =
            [
                OutputVariable::borrowed("steer", STEER_UNIVERSE, &AVOID_STEER)
                    .with_no_rule_fired(ZERO_DEFAULT),
            ];
        // near=0, normal=1, far=2; steer hard_right=0, right=1, ahead=2, left=3, hard_left=4.
        // Left-side sonars (0, 1, 2) push right; right-side sonars (3, 4, 5) push left.
        static AVOID_RULES: [Rule<'static, $t>; 18] = [
            Rule::borrowed(&[Node::is(2, 0)], &[Consequent::new(0, 0)], 1.0),
            Rule::borrowed(&[Node::is(2, 1)], &[Consequent::new(0, 1)], 1.0),
            Rule::borrowed(&[Node::is(2, 2)], &[Consequent::new(0, 2)], 1.0),
            Rule::borrowed(&[Node::is(1, 2)], &[Consequent::new(0, 2)], 1.0),
            Rule::borrowed(&[Node::is(1, 1)], &[Consequent::new(0, 1)], 1.0),
            Rule::borrowed(&[Node::is(1, 0)], &[Consequent::new(0, 0)], 1.0),
            Rule::borrowed(&[Node::is(0, 0)], &[Consequent::new(0, 0)], 1.0),
            Rule::borrowed(&[Node::is(0, 1)], &[Consequent::new(0, 1)], 1.0),
            Rule::borrowed(&[Node::is(0, 2)], &[Consequent::new(0, 2)], 1.0),
            Rule::borrowed(&[Node::is(5, 0)], &[Consequent::new(0, 4)], 1.0),
            Rule::borrowed(&[Node::is(5, 1)], &[Consequent::new(0, 3)], 1.0),
            Rule::borrowed(&[Node::is(5, 2)], &[Consequent::new(0, 2)], 1.0),
            Rule::borrowed(&[Node::is(4, 0)], &[Consequent::new(0, 4)], 1.0),
            Rule::borrowed(&[Node::is(4, 1)], &[Consequent::new(0, 3)], 1.0),
            Rule::borrowed(&[Node::is(4, 2)], &[Consequent::new(0, 2)], 1.0),
            Rule::borrowed(&[Node::is(3, 0)], &[Consequent::new(0, 4)], 1.0),
            Rule::borrowed(&[Node::is(3, 1)], &[Consequent::new(0, 3)], 1.0),
            Rule::borrowed(&[Node::is(3, 2)], &[Consequent::new(0, 2)], 1.0),
        ];

        // ---- move to goal (table 3-2) ----------------------------------------------------
        static DXY_TERMS: [Term<'static, $t>; 2] = [
            Term::borrowed("close", trap(NINF, NINF, 0.5, 2.0)),
            Term::borrowed("normal", trap(0.5, 2.0, 4.0, 8.0)),
        ];
        static DTH_NARROW: [Term<'static, $t>; 3] = [
            Term::borrowed("right", trap(NINF, NINF, -0.3, 0.0)),
            Term::borrowed("ahead", tri(-0.3, 0.0, 0.3)),
            Term::borrowed("left", trap(0.0, 0.3, INF, INF)),
        ];
        static DTH_CLEAR: [Term<'static, $t>; 3] = [
            Term::borrowed("right", trap(NINF, NINF, -1.0, -0.5)),
            Term::borrowed("ahead", trap(-1.0, -0.5, 0.5, 1.0)),
            Term::borrowed("left", trap(0.5, 1.0, INF, INF)),
        ];
        static GOAL_NARROW_INPUTS: [InputVariable<'static, $t>; 2] = [
            InputVariable::borrowed("del_xy", Universe::new(0.0, 20.0), &DXY_TERMS),
            InputVariable::borrowed("del_theta", Universe::new(-PI, PI), &DTH_NARROW),
        ];
        static GOAL_CLEAR_INPUTS: [InputVariable<'static, $t>; 2] = [
            InputVariable::borrowed("del_xy", Universe::new(0.0, 20.0), &DXY_TERMS),
            InputVariable::borrowed("del_theta", Universe::new(-PI, PI), &DTH_CLEAR),
        ];
        static SPEED_TERMS: [Term<'static, $t>; 3] = [
            Term::borrowed("slow", trap(NINF, NINF, 0.1, 0.3)),
            Term::borrowed("middle", tri(0.2, 0.5, 0.8)),
            Term::borrowed("fast", trap(0.6, 0.9, INF, INF)),
        ];
        static GOAL_STEER: [Term<'static, $t>; 3] = [
            Term::borrowed("right", tri(-PI, -FRAC_PI_2, 0.0)),
            Term::borrowed("straight", tri(-FRAC_PI_4, 0.0, FRAC_PI_4)),
            Term::borrowed("left", tri(0.0, FRAC_PI_2, PI)),
        ];
        static GOAL_OUTPUTS: [OutputVariable<'static, $t>; 2] = [
            OutputVariable::borrowed("speed", Universe::new(0.0, 1.0), &SPEED_TERMS)
                .with_no_rule_fired(ZERO_DEFAULT),
            OutputVariable::borrowed("steer", STEER_UNIVERSE, &GOAL_STEER)
                .with_no_rule_fired(ZERO_DEFAULT),
        ];
        // del_xy close=0, normal=1; del_theta right=0, ahead=1, left=2;
        // speed slow=0, middle=1, fast=2; steer right=0, straight=1, left=2.
        static GOAL_RULES: [Rule<'static, $t>; 6] = [
            Rule::borrowed(&[Node::is(0, 0)], &[Consequent::new(0, 0)], 1.0),
            Rule::borrowed(&[Node::is(0, 1)], &[Consequent::new(0, 1)], 1.0),
            Rule::borrowed(&[Node::is(1, 2)], &[Consequent::new(1, 2)], 1.0),
            Rule::borrowed(&[Node::is(1, 1)], &[Consequent::new(1, 1)], 1.0),
            Rule::borrowed(&[Node::is(1, 0)], &[Consequent::new(1, 0)], 1.0),
            Rule::borrowed(&[Node::is(0, 0), Node::Not], &[Consequent::new(0, 2)], 1.0),
        ];

        // ---- wall following (table 3-3) --------------------------------------------------
        static WALL_FRONT: [Term<'static, $t>; 3] = [
            Term::borrowed("close", trap(NINF, NINF, 1.0, 2.0)),
            Term::borrowed("normal", tri(1.0, 2.0, 3.0)),
            Term::borrowed("far", trap(2.0, 3.0, INF, INF)),
        ];
        static WALL_SIDE: [Term<'static, $t>; 4] = [
            Term::borrowed("close", trap(NINF, NINF, 0.5, 1.0)),
            Term::borrowed("normal", tri(0.5, 1.0, 1.5)),
            Term::borrowed("far", tri(1.0, 1.75, 2.5)),
            Term::borrowed("toofar", trap(2.0, 3.0, INF, INF)),
        ];
        static WALL_INPUTS: [InputVariable<'static, $t>; 3] = [
            InputVariable::borrowed("front", SONAR, &WALL_FRONT),
            InputVariable::borrowed("left", SONAR, &WALL_SIDE),
            InputVariable::borrowed("right", SONAR, &WALL_SIDE),
        ];
        static WALL_STEER: [Term<'static, $t>; 5] = WALLSTEER;
        static WALL_OUTPUTS: [OutputVariable<'static, $t>; 1] =
            [
                OutputVariable::borrowed("wallsteer", STEER_UNIVERSE, &WALL_STEER)
                    .with_no_rule_fired(ZERO_DEFAULT),
            ];
        // front=0 (close=0, normal=1, far=2), left=1, right=2 (close=0, normal=1, far=2,
        // toofar=3); wallsteer hard_right=0, go_right=1, keep=2, go_left=3, hard_left=4.
        static WALL_RULES: [Rule<'static, $t>; 12] = [
            Rule::borrowed(&[Node::is(1, 0)], &[Consequent::new(0, 1)], 1.0),
            Rule::borrowed(&[Node::is(1, 1)], &[Consequent::new(0, 2)], 1.0),
            Rule::borrowed(&[Node::is(1, 2)], &[Consequent::new(0, 3)], 1.0),
            Rule::borrowed(&[Node::is(2, 0)], &[Consequent::new(0, 3)], 1.0),
            Rule::borrowed(&[Node::is(2, 1)], &[Consequent::new(0, 2)], 1.0),
            Rule::borrowed(&[Node::is(2, 2)], &[Consequent::new(0, 1)], 1.0),
            Rule::borrowed(&[Node::is(1, 3)], &[Consequent::new(0, 2)], 1.0),
            Rule::borrowed(&[Node::is(2, 3)], &[Consequent::new(0, 2)], 1.0),
            Rule::borrowed(
                &[Node::is(2, 3), Node::is(0, 1), Node::And],
                &[Consequent::new(0, 0)],
                1.0,
            ),
            Rule::borrowed(
                &[Node::is(1, 3), Node::is(0, 1), Node::And],
                &[Consequent::new(0, 4)],
                1.0,
            ),
            Rule::borrowed(
                &[Node::is(1, 3), Node::is(0, 0), Node::And],
                &[Consequent::new(0, 4)],
                1.0,
            ),
            Rule::borrowed(
                &[Node::is(2, 3), Node::is(0, 0), Node::And],
                &[Consequent::new(0, 0)],
                1.0,
            ),
        ];

        /// The thesis's definitions in this precision.
        pub static DEFINITIONS: super::Definitions<$t> = super::Definitions {
            two_sensor_example: Definition::borrowed(
                "two_sensor_example",
                &TWO_INPUTS,
                &TWO_OUTPUTS,
                &TWO_RULES,
            ),
            obstacle_avoidance: Definition::borrowed(
                "obstacle_avoidance",
                &AVOID_INPUTS,
                &AVOID_OUTPUTS,
                &AVOID_RULES,
            ),
            move_to_goal: Definition::borrowed(
                "move_to_goal",
                &GOAL_NARROW_INPUTS,
                &GOAL_OUTPUTS,
                &GOAL_RULES,
            ),
            move_to_goal_clear_ahead: Definition::borrowed(
                "move_to_goal_clear_ahead",
                &GOAL_CLEAR_INPUTS,
                &GOAL_OUTPUTS,
                &GOAL_RULES,
            ),
            wall_following: Definition::borrowed(
                "wall_following",
                &WALL_INPUTS,
                &WALL_OUTPUTS,
                &WALL_RULES,
            ),
        };
    };
}

/// The thesis systems in `f32` (`static` definitions: no heap, fit for firmware).
pub mod f32 {
    thesis_definitions!(f32);
}

/// The thesis systems in `f64`.
pub mod f64 {
    thesis_definitions!(f64);
}

mod sealed {
    pub trait Sealed {}
    impl Sealed for f32 {}
    impl Sealed for f64 {}
}

/// A precision the thesis systems come in: `f32` and `f64`, every [`Real`]. (The built-in
/// systems are `static` definitions, one set per precision; this trait hands them out, so
/// the float trait knows nothing of them.)
pub trait Precision: Real + sealed::Sealed {
    /// The thesis definitions of this precision.
    fn definitions() -> &'static Definitions<Self>;
}

impl Precision for f32 {
    fn definitions() -> &'static Definitions<Self> {
        &f32::DEFINITIONS
    }
}

impl Precision for f64 {
    fn definitions() -> &'static Definitions<Self> {
        &f64::DEFINITIONS
    }
}

fn defs<T: Precision>() -> &'static Definitions<T> {
    T::definitions()
}

/// Section 3.2's two-sensor example (figure 3-7): `left = 8 m, right = 20 m` gives `-0.87` rad.
///
/// # Errors
/// Never in practice; the definition is checked like any other.
pub fn two_sensor_example<T: Precision>() -> Result<FuzzySystem<'static, T>, FuzzyError> {
    FuzzySystem::new(defs::<T>().two_sensor_example.clone())
}

/// Table 3-1: six sonar ranges (left to right) to a steer angle.
///
/// # Errors
/// Never in practice; the definition is checked like any other.
pub fn obstacle_avoidance<T: Precision>() -> Result<FuzzySystem<'static, T>, FuzzyError> {
    FuzzySystem::new(defs::<T>().obstacle_avoidance.clone())
}

/// Table 3-2 with a narrow "ahead": goal distance and bearing to speed and steer.
///
/// # Errors
/// Never in practice; the definition is checked like any other.
pub fn move_to_goal<T: Precision>() -> Result<FuzzySystem<'static, T>, FuzzyError> {
    FuzzySystem::new(defs::<T>().move_to_goal.clone())
}

/// Table 3-2 with the wide "clear ahead" of figure 3-15.
///
/// # Errors
/// Never in practice; the definition is checked like any other.
pub fn move_to_goal_clear_ahead<T: Precision>() -> Result<FuzzySystem<'static, T>, FuzzyError> {
    FuzzySystem::new(defs::<T>().move_to_goal_clear_ahead.clone())
}

/// Table 3-3: front, left and right sonar ranges to a wall-following steer angle.
///
/// # Errors
/// Never in practice; the definition is checked like any other.
pub fn wall_following<T: Precision>() -> Result<FuzzySystem<'static, T>, FuzzyError> {
    FuzzySystem::new(defs::<T>().wall_following.clone())
}
