//! Behaviours, coordinators and motivations on real values (thesis chapters 2, 3 and 5).
#![allow(clippy::float_cmp, clippy::unwrap_used, missing_docs)]

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

use braitenberg_sim::TextFormat;
use braitenberg_sim::behavior::{Behavior, Coordinator, GoalView, MotionCommand, Perception};
use braitenberg_sim::behaviors::{
    AvoidObstacle, BackUp, BehaviorSpec, HeadOn, MoveToGoal, ObstacleSource,
    PotentialAvoidObstacle, PotentialMoveToGoal, Track, WallFollowing, Wander, WanderParams,
};
use braitenberg_sim::coordination::{
    ActionSelection, Adder, CoordinatorSpec, FuzzyFusion, Layer, Limits, Normalization,
    PriorityArbiter, PriorityLevel, Subsumption, Trigger, Urgency, VectorSum, Voting,
};
use braitenberg_sim::emotions::{
    Combine, Emotion, EmotionGainer, EmotionRule, FuzzyEmotions, MotivationSpec,
};
use braitenberg_sim::motivation::{Motivation, MotivationInput};
use braitenberg_sim::robot::Posture;
use braitenberg_sim::sonar::SonarRing;
use braitenberg_sim::world::{Obstacle, World, WorldSpec};
use braitenberg_sim::{ControlError, SonarReading};
use braitenberg_sim::{Footprint, SonarEcho};
use braitenberg_test_support::{CountingAllocator, allocations};

// ---- a per-thread counting allocator -------------------------------------------------------

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

// ---- perception helpers --------------------------------------------------------------------

/// Reads `ring` exactly and keeps what the robot measures (the control stack's view).
fn read_exact(ring: &SonarRing, world: &World, posture: &Posture, out: &mut [SonarReading]) {
    let mut echoes = vec![SonarEcho::default(); out.len()];
    ring.read_exact(world, posture, &mut echoes).unwrap();
    for (r, e) in out.iter_mut().zip(&echoes) {
        *r = e.reading();
    }
}

const MAX: f64 = 10.0;

fn readings(ranges: &[f64]) -> Vec<SonarReading> {
    ranges
        .iter()
        .map(|&r| SonarReading {
            range_m: r,
            no_echo: r >= MAX,
        })
        .collect()
}

fn perception<'a>(obstacle: &'a [SonarReading], wall: &'a [SonarReading]) -> Perception<'a> {
    Perception {
        t_s: 0.0,
        dt_s: 0.01,
        posture: Posture::new(0.0, 0.0, 0.0),
        speed_mps: 0.0,
        obstacle_sonars: obstacle,
        obstacle_mounts: &[],
        wall_sonars: wall,
        wall_mounts: &[],
        goal: None,
        nearest_obstacle_body_m: None,
        previous_steer_rad: 0.0,
    }
}

fn goal_at(distance_m: f64, bearing_rad: f64) -> GoalView {
    GoalView {
        position_m: [
            distance_m * bearing_rad.cos(),
            distance_m * bearing_rad.sin(),
        ],
        distance_m,
        bearing_rad,
    }
}

fn far6() -> Vec<SonarReading> {
    readings(&[MAX; 6])
}

fn far3() -> Vec<SonarReading> {
    readings(&[MAX; 3])
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-9
}

// ---- behaviours ----------------------------------------------------------------------------

#[test]
fn avoid_obstacle_steers_away_and_is_zero_when_clear() {
    let mut avoid = AvoidObstacle::thesis();
    let wall = far3();
    let left = readings(&[1.0, 1.0, 1.0, MAX, MAX, MAX]);
    let right = readings(&[MAX, MAX, MAX, 1.0, 1.0, 1.0]);
    let clear = far6();
    let s_left = avoid.respond(&perception(&left, &wall)).steer_rad.unwrap();
    let s_right = avoid.respond(&perception(&right, &wall)).steer_rad.unwrap();
    let s_clear = avoid.respond(&perception(&clear, &wall));
    assert!(
        s_left < -0.2,
        "obstacle on the left: steer right, got {s_left}"
    );
    assert!(
        s_right > 0.2,
        "obstacle on the right: steer left, got {s_right}"
    );
    assert!(close(s_left, -s_right), "mirror symmetry");
    assert_eq!(s_clear.speed_mps, None);
    assert!(s_clear.steer_rad.unwrap().abs() < 1e-12);
    // A single front-left echo at 1 m (the fuzzy crate's example).
    let fl = readings(&[MAX, MAX, 1.0, MAX, MAX, MAX]);
    assert!(avoid.respond(&perception(&fl, &wall)).steer_rad.unwrap() < -0.2);
    // Wrong ring size: no command, and the spec check names the field.
    let five = readings(&[1.0; 5]);
    assert_eq!(
        avoid.respond(&perception(&five, &wall)),
        MotionCommand::NONE
    );
    let err = AvoidObstacle::check_ring(5).unwrap_err().to_string();
    assert!(err.contains("avoid_obstacle.obstacle_sonars"), "{err}");
}

#[test]
fn fuzzy_behaviours_reject_systems_with_wrong_shapes() {
    let wall_system = braitenberg_sim::fuzzy::thesis::wall_following::<f64>().unwrap();
    let err = AvoidObstacle::new(wall_system).unwrap_err().to_string();
    assert!(err.starts_with("avoid_obstacle.system"), "{err}");
    assert!(err.contains("3 inputs"), "{err}");
    let avoid_system = braitenberg_sim::fuzzy::thesis::obstacle_avoidance::<f64>().unwrap();
    let err = MoveToGoal::new(avoid_system.clone())
        .unwrap_err()
        .to_string();
    assert!(err.starts_with("move_to_goal.system"), "{err}");
    let err = WallFollowing::new(avoid_system).unwrap_err().to_string();
    assert!(err.starts_with("wall_following.system"), "{err}");
}

#[test]
fn move_to_goal_slow_near_fast_far_and_steers_with_the_bearing() {
    let mut goal = MoveToGoal::thesis_narrow();
    let (o, w) = (far6(), far3());
    let mut p = perception(&o, &w);
    assert_eq!(goal.respond(&p), MotionCommand::NONE, "no goal, no command");
    p.goal = Some(goal_at(0.3, 0.0));
    let near = goal.respond(&p);
    p.goal = Some(goal_at(10.0, 0.0));
    let far = goal.respond(&p);
    let (vn, vf) = (near.speed_mps.unwrap(), far.speed_mps.unwrap());
    assert!(vn < 0.2 && vf > 0.7 && vn < vf, "near {vn}, far {vf}");
    assert!(far.steer_rad.unwrap().abs() < 1e-9);
    p.goal = Some(goal_at(5.0, 0.8));
    assert!(goal.respond(&p).steer_rad.unwrap() > 0.3);
    p.goal = Some(goal_at(5.0, -0.8));
    assert!(goal.respond(&p).steer_rad.unwrap() < -0.3);
    // Figure 3-15: with the clear "ahead", a 0.4 rad bearing is still "ahead".
    let mut clear = MoveToGoal::thesis_clear_ahead();
    let narrow_steer = goal.command_for(5.0, 0.4).unwrap().1;
    let clear_steer = clear.command_for(5.0, 0.4).unwrap().1;
    assert!(narrow_steer > 0.5, "{narrow_steer}");
    assert!(clear_steer.abs() < 1e-9, "{clear_steer}");
}

#[test]
fn wall_following_steers_away_when_too_close() {
    let mut wall = WallFollowing::thesis();
    let o = far6();
    let left_close = readings(&[MAX, 0.3, 4.0]);
    let right_close = readings(&[MAX, 4.0, 0.3]);
    let s = wall
        .respond(&perception(&o, &left_close))
        .steer_rad
        .unwrap();
    assert!(s < -0.2, "too close on the left: go right, got {s}");
    let s = wall
        .respond(&perception(&o, &right_close))
        .steer_rad
        .unwrap();
    assert!(s > 0.2, "too close on the right: go left, got {s}");
    // At the normal distance (1 m) on the left, nothing on the right: keep.
    let normal = readings(&[MAX, 1.0, MAX]);
    assert!(
        wall.respond(&perception(&o, &normal))
            .steer_rad
            .unwrap()
            .abs()
            < 1e-9
    );
    // Only two sensors: no command.
    let two = readings(&[MAX, 1.0]);
    assert_eq!(wall.respond(&perception(&o, &two)), MotionCommand::NONE);
}

#[test]
fn head_on_yaw_has_the_sign_of_the_steer() {
    let mut h = HeadOn::new(2.0);
    let (o, w) = (far6(), far3());
    let mut p = perception(&o, &w);
    for steer in [-0.7, -0.1, 0.0, 0.2, 1.1] {
        p.previous_steer_rad = steer;
        let c = h.respond(&p);
        assert_eq!((c.speed_mps, c.steer_rad), (None, None));
        assert!(close(c.yaw_rate_radps.unwrap(), 2.0 * steer));
    }
}

fn wander_run(seed: u64) -> Vec<(f64, f64)> {
    let mut w = Wander::new(WanderParams {
        seed,
        ..WanderParams::default()
    });
    let (o, ws) = (far6(), far3());
    let mut p = perception(&o, &ws);
    (0..1000)
        .map(|k| {
            p.t_s = f64::from(k) * 0.01;
            let c = w.respond(&p);
            (c.speed_mps.unwrap(), c.steer_rad.unwrap())
        })
        .collect()
}

#[test]
fn wander_is_deterministic_per_seed_smooth_and_positive() {
    let a = wander_run(1);
    assert_eq!(a, wander_run(1));
    let b = wander_run(2);
    assert_ne!(a, b);
    let limit = WanderParams::default().max_steer_rad;
    for w in a.windows(2) {
        assert!(w[0].0 > 0.0 && w[0].1.abs() <= limit);
        // First-order filter with tau = 1 s at dt = 10 ms: no jumps.
        assert!((w[1].1 - w[0].1).abs() < 0.02 && (w[1].0 - w[0].0).abs() < 0.01);
    }
    // Not constant: the steer moves by more than 0.05 rad over 10 s.
    let (lo, hi) = a
        .iter()
        .fold((f64::MAX, f64::MIN), |(l, h), &(_, s)| (l.min(s), h.max(s)));
    assert!(hi - lo > 0.05);
    // reset restarts the stream.
    let mut w = Wander::new(WanderParams::default());
    let (o, ws) = (far6(), far3());
    let p = perception(&o, &ws);
    let first = w.respond(&p);
    w.respond(&p);
    w.reset();
    assert_eq!(w.respond(&p), first);
}

#[test]
fn track_estimates_the_target_velocity_and_leads_it() {
    let mut track = Track::thesis(1.0, 5.0, 0.0);
    let (o, w) = (far6(), far3());
    let mut p = perception(&o, &w);
    let mut last = MotionCommand::NONE;
    // A target 5 m ahead moving left (+y) at 0.5 m/s; the robot stays at the origin.
    for k in 0..50 {
        p.t_s = f64::from(k) * 0.1;
        let target = [5.0, 0.5 * p.t_s];
        p.goal = Some(GoalView::from_posture(&p.posture, target));
        last = track.respond(&p);
    }
    let v = track.estimated_velocity_mps();
    assert!(close(v[0], 0.0) && (v[1] - 0.5).abs() < 1e-9, "{v:?}");
    let target = [5.0, 0.5 * p.t_s];
    assert_eq!(track.predicted_position_m(target), [5.0, target[1] + 0.5]);
    // It steers further left than plain move-to-goal on the current position.
    let plain = MoveToGoal::thesis_clear_ahead()
        .respond_to_goal(&GoalView::from_posture(&p.posture, target))
        .steer_rad
        .unwrap();
    assert!(last.steer_rad.unwrap() > plain, "{last:?} vs {plain}");
    p.goal = None;
    assert_eq!(track.respond(&p), MotionCommand::NONE);
    assert_eq!(track.estimated_velocity_mps(), [0.0, 0.0]);
}

#[test]
fn potential_fields_point_at_the_goal_and_away_from_obstacles() {
    let (o, w) = (far6(), far3());
    let mut p = perception(&o, &w);
    let mut attract = PotentialMoveToGoal::new(0.5, 1.0, 0.2);
    assert_eq!(attract.respond(&p), MotionCommand::NONE);
    p.goal = Some(goal_at(1.2, 0.6));
    let c = attract.respond(&p);
    assert!(close(c.speed_mps.unwrap(), 0.5) && close(c.steer_rad.unwrap(), 0.6));
    p.goal = Some(goal_at(8.0, -0.6));
    assert!(close(attract.respond(&p).speed_mps.unwrap(), 1.0), "capped");

    // Nearest obstacle 0.5 m ahead-left at 45 degrees: push back-right (-135 degrees).
    let mut repel = PotentialAvoidObstacle::new(2.0, 1.0, ObstacleSource::Nearest);
    p.nearest_obstacle_body_m = Some([0.5 * FRAC_PI_4.cos(), 0.5 * FRAC_PI_4.sin()]);
    let c = repel.respond(&p);
    assert!(close(c.speed_mps.unwrap(), 0.75));
    assert!(close(c.steer_rad.unwrap(), -3.0 * FRAC_PI_4));
    p.nearest_obstacle_body_m = Some([3.0, 0.0]);
    assert_eq!(repel.respond(&p), MotionCommand::NONE, "beyond influence");

    // Sonar echoes at 1 m on front_left (+8 deg) and front_right (-8 deg): straight back.
    let echoes = readings(&[MAX, MAX, 1.0, 1.0, MAX, MAX]);
    let mut sonar = PotentialAvoidObstacle::new(2.0, 1.0, ObstacleSource::Sonar);
    let c = sonar.respond(&perception(&echoes, &w));
    let expected = 2.0 * 0.5 * 8f64.to_radians().cos();
    assert!(close(c.speed_mps.unwrap(), expected.min(1.0)));
    assert!(close(c.steer_rad.unwrap().abs(), PI));
}

#[test]
fn back_up_reverses() {
    let (o, w) = (far6(), far3());
    let c = BackUp::new(0.3).respond(&perception(&o, &w));
    assert_eq!(c, MotionCommand::speed_steer(-0.3, 0.0));
}

// ---- coordinators --------------------------------------------------------------------------

fn yaw(r: f64) -> MotionCommand {
    MotionCommand {
        yaw_rate_radps: Some(r),
        ..MotionCommand::NONE
    }
}

#[test]
fn adder_sums_gained_speeds_and_steers_then_limits_and_heads_on() {
    let (o, w) = (far6(), far3());
    let p = perception(&o, &w);
    // avoid (steer only), goal, wander, head-on behaviour (ignored when built in).
    let r = [
        MotionCommand::steer(-0.6),
        MotionCommand::speed_steer(0.8, 0.4),
        MotionCommand::speed_steer(0.4, 0.3),
        yaw(5.0),
    ];
    let g = [0.5, 1.0, 0.5, 1.0];
    // speed = 0.8 + 0.2 = 1.0, steer = -0.3 + 0.4 + 0.15 = 0.25.
    let mut plain = Adder::new(Limits::with_max_speed(2.0));
    let c = plain.coordinate(&p, &r, &g);
    assert!(close(c.speed_mps, 1.0) && close(c.steer_rad, 0.25) && close(c.yaw_rate_radps, 5.0));
    // Built-in head-on with the head-on behaviour's gain, rate 2/s: yaw = 2 * 1 * 0.25.
    let mut thesis = Adder::new(Limits::with_max_speed(0.9)).with_head_on(2.0, Some(3));
    let c = thesis.coordinate(&p, &r, &g);
    assert!(close(c.speed_mps, 0.9), "speed limited to 0.9");
    assert!(close(c.steer_rad, 0.25) && close(c.yaw_rate_radps, 0.5));
    // The motivation switches head-on off through its gain.
    let c = thesis.coordinate(&p, &r, &[0.5, 1.0, 0.5, 0.0]);
    assert!(close(c.yaw_rate_radps, 0.0));
    // Steer limit: 2 * 1.0 rad -> pi/2, and head-on acts on the limited steer.
    let mut lim = Adder::thesis();
    let c = lim.coordinate(&p, &[MotionCommand::speed_steer(0.5, 1.0)], &[2.0]);
    assert!(close(c.steer_rad, FRAC_PI_2) && close(c.yaw_rate_radps, FRAC_PI_2));
    assert!(close(c.speed_mps, 1.0));
    // Negative sums are clamped to min speed 0.
    let c = lim.coordinate(&p, &[MotionCommand::speed_steer(-0.5, 0.0)], &[1.0]);
    assert_eq!(c.speed_mps, 0.0);
    // Gain-sum normalisation: speeds (0.8*1 + 0.4*0.5) / 1.5, steers 0.25 / 2.
    let mut norm = Adder::new(Limits::default()).with_normalization(Normalization::GainSum);
    let c = norm.coordinate(&p, &r[..3], &g[..3]);
    assert!(close(c.speed_mps, 1.0 / 1.5) && close(c.steer_rad, 0.125));
}

#[test]
fn vector_sum_adds_vectors() {
    let (o, w) = (far6(), far3());
    let p = perception(&o, &w);
    let mut v = VectorSum::new(Limits::with_max_speed(5.0), 0.5);
    // (1, 0) + 0.5 * (0.5 at +90 deg) = (1, 0.25).
    let r = [
        MotionCommand::speed_steer(1.0, 0.0),
        MotionCommand::steer(FRAC_PI_2),
    ];
    let c = v.coordinate(&p, &r, &[1.0, 0.5]);
    assert!(close(c.speed_mps, (1.0f64 + 0.0625).sqrt()));
    assert!(close(c.steer_rad, 0.25f64.atan2(1.0)));
    // Opposite equal vectors cancel.
    let r = [
        MotionCommand::speed_steer(1.0, 0.3),
        MotionCommand::speed_steer(-1.0, 0.3),
    ];
    let c = v.coordinate(&p, &r, &[1.0, 1.0]);
    assert!(c.speed_mps < 1e-12 && c.steer_rad == 0.0);
    // Goal attraction + obstacle repulsion from the potential behaviours: the sum turns away.
    let r = [
        MotionCommand::speed_steer(1.0, 0.0),
        MotionCommand::speed_steer(0.5, -3.0 * FRAC_PI_4),
    ];
    let c = v.coordinate(&p, &r, &[1.0, 1.0]);
    let (x, y) = (1.0 - 0.5 * FRAC_PI_4.cos(), -0.5 * FRAC_PI_4.sin());
    assert!(close(c.steer_rad, y.atan2(x)) && close(c.speed_mps, x.hypot(y)));
}

#[test]
fn fuzzy_fusion_defuzzifies_the_union_of_triangles() {
    let (o, w) = (far6(), far3());
    let p = perception(&o, &w);
    let mut f = FuzzyFusion::new(Limits::default(), 0.3, 3001);
    // Disjoint triangles at -0.5 (height 1) and +0.5 (height 0.5): centroid -1/6.
    let r = [
        MotionCommand::speed_steer(0.6, -0.5),
        MotionCommand::speed_steer(0.3, 0.5),
    ];
    let c = f.coordinate(&p, &r, &[2.0, 1.0]);
    assert!((c.steer_rad + 1.0 / 6.0).abs() < 1e-4, "{}", c.steer_rad);
    // Speed: gain-weighted mean (2 * 0.6 + 1 * 0.3) / 3 = 0.5.
    assert!(close(c.speed_mps, 0.5));
    // One behaviour alone: its own steer, whatever its gain.
    let c = f.coordinate(&p, &r[1..], &[0.2]);
    assert!((c.steer_rad - 0.5).abs() < 1e-4);
    // Zero gain takes no part.
    let c = f.coordinate(&p, &r, &[0.0, 1.0]);
    assert!((c.steer_rad - 0.5).abs() < 1e-4);
}

#[test]
fn priority_arbiter_lets_the_highest_active_behaviour_win() {
    let (o, w) = (far6(), far3());
    let p = perception(&o, &w);
    let levels = vec![
        PriorityLevel::new(0).with_min_abs_steer(0.05), // avoid
        PriorityLevel::new(1),                          // goal
        PriorityLevel::new(2),                          // wander
    ];
    let mut arb = PriorityArbiter::new(levels, Limits::default());
    let goal = MotionCommand::speed_steer(0.8, 0.3);
    let wander = MotionCommand::speed_steer(0.4, -0.2);
    // Avoid says "ahead" (0.01 rad): inactive, goal wins.
    let c = arb.coordinate(&p, &[MotionCommand::steer(0.01), goal, wander], &[1.0; 3]);
    assert_eq!(arb.winner(), Some(1));
    assert_eq!((c.speed_mps, c.steer_rad), (0.8, 0.3));
    // Avoid active: its steer, the goal's speed.
    let c = arb.coordinate(&p, &[MotionCommand::steer(-0.7), goal, wander], &[1.0; 3]);
    assert_eq!(arb.winner(), Some(0));
    assert_eq!((c.speed_mps, c.steer_rad), (0.8, -0.7));
    // Goal shut down by a zero gain and no goal: wander wins, gained.
    let c = arb.coordinate(
        &p,
        &[MotionCommand::steer(0.0), MotionCommand::NONE, wander],
        &[1.0, 1.0, 0.5],
    );
    assert_eq!(arb.winner(), Some(2));
    assert!(close(c.speed_mps, 0.2) && close(c.steer_rad, -0.1));
}

#[test]
fn action_selection_picks_by_situation() {
    let o_near = readings(&[MAX, MAX, 0.5, MAX, MAX, MAX]);
    let o_far = readings(&[MAX, MAX, 4.5, MAX, MAX, MAX]);
    let w = far3();
    let mut sel = ActionSelection::new(
        vec![
            Urgency::ObstacleProximity { influence_m: 5.0 },
            Urgency::GoalDistance { full_at_m: 10.0 },
        ],
        Limits::default(),
    );
    let r = [
        MotionCommand::steer(-0.8),
        MotionCommand::speed_steer(0.7, 0.2),
    ];
    let mut p = perception(&o_near, &w);
    p.goal = Some(goal_at(4.0, 0.2));
    // Activations: avoid 1 * (1 - 0.5 / 5) = 0.9, goal 1 * 0.4 = 0.4.
    let c = sel.coordinate(&p, &r, &[1.0, 1.0]);
    assert_eq!(sel.winner(), Some(0));
    assert!(close(sel.activations()[0], 0.9) && close(sel.activations()[1], 0.4));
    assert_eq!((c.speed_mps, c.steer_rad), (0.7, -0.8));
    // Obstacle far: avoid 0.1 < goal 0.4.
    let mut p = perception(&o_far, &w);
    p.goal = Some(goal_at(4.0, 0.2));
    let c = sel.coordinate(&p, &r, &[1.0, 1.0]);
    assert_eq!(sel.winner(), Some(1));
    assert_eq!((c.speed_mps, c.steer_rad), (0.7, 0.2));
    // The motivation tips it: goal gain 0.2 -> 0.08 < 0.1.
    sel.coordinate(&p, &r, &[1.0, 0.2]);
    assert_eq!(sel.winner(), Some(0));
}

#[test]
fn voting_picks_the_angle_with_most_votes() {
    let (o, w) = (far6(), far3());
    let p = perception(&o, &w);
    let mut v = Voting::new(Limits::default(), 31, 0.2);
    let r = [
        MotionCommand::speed_steer(0.4, 0.5),
        MotionCommand::speed_steer(1.0, -0.5),
    ];
    let c = v.coordinate(&p, &r, &[1.0, 2.0]);
    // Grid step pi/30; -0.5 is nearest to -pi/6 (k = 10).
    assert!(close(c.steer_rad, -PI / 6.0));
    assert!(close(c.speed_mps, (0.4 + 2.0) / 3.0));
    let votes = v.votes();
    assert_eq!(votes.len(), 31);
    let z = (-PI / 6.0 + 0.5) / 0.2;
    let z2 = (-PI / 6.0 - 0.5) / 0.2;
    assert!(close(
        votes[10],
        2.0 * (-0.5 * z * z).exp() + (-0.5 * z2 * z2).exp()
    ));
    // Flip the gains: the other side wins.
    let c = v.coordinate(&p, &r, &[2.0, 1.0]);
    assert!(close(c.steer_rad, PI / 6.0));
    // A selected *response*, not a blend: two equal votes at +-0.5 do not give 0.
    let c = v.coordinate(&p, &r, &[1.0, 1.0]);
    assert!(c.steer_rad.abs() > 0.4);
}

#[test]
fn subsumption_inhibition_blocks_and_suppression_replaces() {
    let o = readings(&[MAX, MAX, 1.0, MAX, MAX, MAX]);
    let w = far3();
    let p = perception(&o, &w);
    let r = [
        MotionCommand::speed_steer(0.5, 0.2), // 0: wander (bottom)
        MotionCommand::steer(-0.6),           // 1: avoid
    ];
    let trig = Trigger::ObstacleWithin { range_m: 2.0 };
    let mut sup = Subsumption::new(
        vec![
            Layer::suppress(0, Trigger::Always {}),
            Layer::suppress(1, trig),
        ],
        Limits::default(),
    );
    let c = sup.coordinate(&p, &r, &[1.0, 1.0]);
    // Suppression: the steer is replaced, the speed passes from below.
    assert_eq!((c.speed_mps, c.steer_rad), (0.5, -0.6));
    assert_eq!(sup.channel_sources(), [Some(0), Some(1), None]);
    let mut inh = Subsumption::new(
        vec![
            Layer::suppress(0, Trigger::Always {}),
            Layer::inhibit(1, trig),
        ],
        Limits::default(),
    );
    let c = inh.coordinate(&p, &r, &[1.0, 1.0]);
    // Inhibition: everything below is blocked; only avoid's steer goes on, speed 0.
    assert_eq!((c.speed_mps, c.steer_rad), (0.0, -0.6));
    assert_eq!(inh.channel_sources(), [None, Some(1), None]);
    // Not triggered: the lower layer passes unchanged.
    let clear = far6();
    let c = inh.coordinate(&perception(&clear, &w), &r, &[1.0, 1.0]);
    assert_eq!((c.speed_mps, c.steer_rad), (0.5, 0.2));
    assert!(!inh.states()[1].active);
}

#[test]
fn subsumption_timer_holds_a_layer() {
    let w = far3();
    let o = far6();
    let r = [
        MotionCommand::speed_steer(0.5, 0.0),
        MotionCommand::speed_steer(-0.3, 0.0),
    ];
    let mut s = Subsumption::new(
        vec![
            Layer::suppress(0, Trigger::Always {}),
            Layer::inhibit(1, Trigger::NearestWithin { distance_m: 0.4 }).with_hold(1.0),
        ],
        Limits {
            min_speed_mps: -1.0,
            ..Limits::default()
        },
    );
    let mut p = perception(&o, &w);
    p.nearest_obstacle_body_m = Some([0.2, 0.0]);
    p.t_s = 2.0;
    assert_eq!(s.coordinate(&p, &r, &[1.0, 1.0]).speed_mps, -0.3);
    p.nearest_obstacle_body_m = None;
    p.t_s = 2.5;
    assert_eq!(s.coordinate(&p, &r, &[1.0, 1.0]).speed_mps, -0.3, "held");
    p.t_s = 3.01;
    assert_eq!(
        s.coordinate(&p, &r, &[1.0, 1.0]).speed_mps,
        0.5,
        "timer ran out"
    );
    s.reset();
    assert!(!s.states()[1].active);
}

// ---- figure 2-29 in a test world -----------------------------------------------------------

struct Robot {
    behaviors: Vec<Box<dyn Behavior>>,
    names: Vec<String>,
}

impl Robot {
    fn figure_2_29() -> Self {
        let specs: Vec<BehaviorSpec> = toml::from_str::<toml::Table>(
            r#"
            [[b]]
            type = "wander"
            seed = 3
            min_speed_mps = 0.4
            max_speed_mps = 0.5
            max_steer_rad = 0.0
            [[b]]
            type = "avoid_obstacle"
            [[b]]
            type = "wall_following"
            [[b]]
            type = "move_to_goal"
            [[b]]
            type = "back_up"
            "#,
        )
        .unwrap()["b"]
            .clone()
            .try_into()
            .unwrap();
        Self {
            behaviors: specs.iter().map(|s| s.build().unwrap()).collect(),
            names: specs.iter().map(|s| s.name().to_owned()).collect(),
        }
    }
}

struct Outcome {
    collided: bool,
    reached: bool,
    final_posture: Posture,
    steer_sources: Vec<Option<usize>>,
    goal_distance_min: f64,
}

/// A small kinematic loop (holonomic 4WS translation, no head-on): travel at `steer` relative
/// to the body, speed `v`.
fn rollout(
    world: &World,
    layers: Vec<Layer>,
    start: Posture,
    goal_m: [f64; 2],
    seconds: f64,
) -> Outcome {
    let mut robot = Robot::figure_2_29();
    assert_eq!(
        robot.names,
        [
            "wander",
            "avoid_obstacle",
            "wall_following",
            "move_to_goal",
            "back_up"
        ]
    );
    let mut coordinator = Subsumption::new(
        layers,
        Limits {
            min_speed_mps: -0.5,
            ..Limits::default()
        },
    );
    let front = SonarRing::thesis_front();
    let side = SonarRing::thesis_wall_following();
    let footprint = Footprint::circle(0.3).unwrap();
    let mut o = vec![SonarReading::default(); front.len()];
    let mut w = vec![SonarReading::default(); side.len()];
    let mut responses = vec![MotionCommand::NONE; robot.behaviors.len()];
    let gains = vec![1.0; robot.behaviors.len()];
    let dt = 0.05;
    let mut posture = start;
    let mut out = Outcome {
        collided: false,
        reached: false,
        final_posture: start,
        steer_sources: Vec::new(),
        goal_distance_min: f64::MAX,
    };
    let steps = (seconds / dt) as usize;
    for k in 0..steps {
        read_exact(&front, world, &posture, &mut o);
        read_exact(&side, world, &posture, &mut w);
        let goal = GoalView::from_posture(&posture, goal_m);
        let mut p = perception(&o, &w);
        p.t_s = k as f64 * dt;
        p.dt_s = dt;
        p.posture = posture;
        p.goal = Some(goal);
        for (r, b) in responses.iter_mut().zip(robot.behaviors.iter_mut()) {
            *r = b.respond(&p);
        }
        let c = coordinator.coordinate(&p, &responses, &gains);
        out.steer_sources.push(coordinator.channel_sources()[1]);
        if std::env::var_os("TRACE_2_29").is_some() && k % 10 == 0 {
            eprintln!(
                "t {:5.2} x {:6.2} y {:6.2} v {:5.2} steer {:6.2} src {:?} o {:?} w {:?}",
                p.t_s,
                posture.x_m,
                posture.y_m,
                c.speed_mps,
                c.steer_rad,
                coordinator.channel_sources(),
                o.iter()
                    .map(|r| (r.range_m * 10.0).round() / 10.0)
                    .collect::<Vec<_>>(),
                w.iter()
                    .map(|r| (r.range_m * 10.0).round() / 10.0)
                    .collect::<Vec<_>>(),
            );
        }
        let dir = posture.heading_rad + c.steer_rad;
        posture = Posture::new(
            posture.x_m + c.speed_mps * dir.cos() * dt,
            posture.y_m + c.speed_mps * dir.sin() * dt,
            posture.heading_rad + c.yaw_rate_radps * dt,
        );
        out.goal_distance_min = out.goal_distance_min.min(goal.distance_m);
        if goal.distance_m < 0.5 {
            out.reached = true;
            break;
        }
        if world.collides(&footprint, &posture).is_some() {
            out.collided = true;
            break;
        }
    }
    out.final_posture = posture;
    out
}

/// Brooks's layers, lowest first: wander (0), obstacle avoidance (1), wall following (2),
/// back-up (4) (figure 2-29), with go-to-goal (3) inserted above wall following or just above
/// wander.
fn layers(goal_above: &str) -> Vec<Layer> {
    let wander = Layer::suppress(0, Trigger::Always {});
    let avoid = Layer::suppress(1, Trigger::ObstacleWithin { range_m: 2.0 });
    let wall = Layer::suppress(2, Trigger::WallWithin { range_m: 2.5 });
    let goal = Layer::suppress(3, Trigger::GoalPresent {});
    let back = Layer::inhibit(4, Trigger::NearestWithin { distance_m: 0.35 }).with_hold(1.0);
    match goal_above {
        "wall_following" => vec![wander, avoid, wall, goal, back],
        "wander" => vec![wander, goal, avoid, wall, back],
        // Control: no wall following (whose front sensor also sees the obstacle).
        "wander_without_wall_following" => vec![wander, goal, avoid, back],
        _ => unreachable!(),
    }
}

/// An obstacle between the robot and the goal, in an open 20 x 10 m arena: the world, the
/// start and the goal.
fn obstacle_before_goal() -> (World, Posture, [f64; 2]) {
    let world = World::new(
        WorldSpec::rectangular_arena(20.0, 10.0, [0.0, 0.0]).with_obstacle(Obstacle::Circle {
            center_m: [6.0, 5.6],
            radius_m: 0.5,
        }),
    )
    .unwrap();
    (world, Posture::new(2.0, 5.0, 0.0), [12.0, 5.0])
}

#[test]
fn figure_2_29_goal_above_wall_following_subsumes_obstacle_avoidance() {
    let (world, start, goal) = obstacle_before_goal();
    let above = rollout(&world, layers("wall_following"), start, goal, 40.0);
    assert!(above.collided, "go-to-goal on top drives into the obstacle");
    assert!(!above.reached);
    // Obstacle avoidance is suppressed all the way: move_to_goal (3) always steers.
    assert!(above.steer_sources.iter().all(|s| *s == Some(3)));

    // Control: with go-to-goal below obstacle avoidance (and no wall following) the robot
    // avoids the obstacle.
    let below = rollout(
        &world,
        layers("wander_without_wall_following"),
        start,
        goal,
        60.0,
    );
    assert!(
        !below.collided,
        "avoidance on top of go-to-goal keeps it clear"
    );
    assert!(
        below.steer_sources.contains(&Some(1)),
        "avoidance steered at some point"
    );
}

#[test]
fn figure_2_29_goal_below_avoidance_cannot_leave_a_wall() {
    // The robot follows the bottom wall (1 m away); the goal is up in the open.
    let world = World::rectangular_arena(20.0, 10.0, [0.0, 0.0]).unwrap();
    let start = Posture::new(2.0, 1.0, 0.0);
    let goal = [10.0, 7.0];
    let below = rollout(&world, layers("wander"), start, goal, 20.0);
    assert!(!below.reached, "never leaves the wall");
    assert!(!below.collided);
    let wall_steered = below
        .steer_sources
        .iter()
        .filter(|s| **s == Some(2))
        .count();
    assert!(
        wall_steered * 10 >= below.steer_sources.len() * 9,
        "wall following steered {wall_steered} of {} ticks",
        below.steer_sources.len()
    );
    assert!(below.goal_distance_min > 4.0, "{}", below.goal_distance_min);
    // With go-to-goal on top it leaves the wall and reaches the goal.
    let above = rollout(&world, layers("wall_following"), start, goal, 30.0);
    assert!(above.reached);
}

// ---- figure 2-20 / 3-16: avoid + move-to-goal (+ head-on) through the adder -----------------

/// A kinematic loop for any behaviours and coordinator: translation at `steer` relative to
/// the body plus the coordinated yaw rate; returns (collided, reached, time \[s\]).
fn cooperative_rollout(
    world: &World,
    behaviors: &mut [Box<dyn Behavior>],
    coordinator: &mut dyn Coordinator,
    start: Posture,
    goal_m: [f64; 2],
    seconds: f64,
) -> (bool, bool, f64) {
    let front = SonarRing::thesis_front();
    let side = SonarRing::thesis_wall_following();
    let footprint = Footprint::circle(0.3).unwrap();
    let mut o = vec![SonarReading::default(); front.len()];
    let mut w = vec![SonarReading::default(); side.len()];
    let mut responses = vec![MotionCommand::NONE; behaviors.len()];
    let gains = vec![1.0; behaviors.len()];
    let dt = 0.02;
    let mut posture = start;
    let mut previous_steer = 0.0;
    for k in 0..(seconds / dt) as usize {
        let t = k as f64 * dt;
        read_exact(&front, world, &posture, &mut o);
        read_exact(&side, world, &posture, &mut w);
        let goal = GoalView::from_posture(&posture, goal_m);
        if goal.distance_m < 0.5 {
            return (false, true, t);
        }
        let mut p = perception(&o, &w);
        p.t_s = t;
        p.dt_s = dt;
        p.posture = posture;
        p.goal = Some(goal);
        p.previous_steer_rad = previous_steer;
        for (r, b) in responses.iter_mut().zip(behaviors.iter_mut()) {
            *r = b.respond(&p);
        }
        let c = coordinator.coordinate(&p, &responses, &gains);
        previous_steer = c.steer_rad;
        let dir = posture.heading_rad + c.steer_rad;
        posture = Posture::new(
            posture.x_m + c.speed_mps * dir.cos() * dt,
            posture.y_m + c.speed_mps * dir.sin() * dt,
            posture.heading_rad + c.yaw_rate_radps * dt,
        );
        if world.collides(&footprint, &posture).is_some() {
            return (true, false, t);
        }
    }
    (false, false, seconds)
}

#[test]
fn adder_with_head_on_and_clear_ahead_reaches_the_goal_around_an_obstacle() {
    let (world, start, goal) = obstacle_before_goal();
    // Figure 3-16: avoid-obstacle + move-to-goal (clear ahead) + head-on built into the adder.
    let mut behaviors: Vec<Box<dyn Behavior>> = vec![
        Box::new(AvoidObstacle::thesis()),
        Box::new(MoveToGoal::thesis_clear_ahead()),
    ];
    let (collided, reached, t) = cooperative_rollout(
        &world,
        &mut behaviors,
        &mut Adder::thesis(),
        start,
        goal,
        60.0,
    );
    assert!(
        !collided && reached,
        "collided {collided}, reached {reached} at {t} s"
    );
    // Without avoidance the robot drives into the obstacle (the gain-0 case of figure 2-17).
    let mut behaviors: Vec<Box<dyn Behavior>> = vec![Box::new(MoveToGoal::thesis_clear_ahead())];
    let (collided, ..) = cooperative_rollout(
        &world,
        &mut behaviors,
        &mut Adder::thesis(),
        start,
        goal,
        60.0,
    );
    assert!(collided);
    // Potential fields through the vector sum also get there.
    let mut behaviors: Vec<Box<dyn Behavior>> = vec![
        Box::new(PotentialAvoidObstacle::new(2.0, 1.0, ObstacleSource::Sonar)),
        Box::new(PotentialMoveToGoal::new(0.5, 0.8, 0.0)),
    ];
    let (collided, reached, t) = cooperative_rollout(
        &world,
        &mut behaviors,
        &mut VectorSum::new(Limits::default(), 0.5),
        start,
        goal,
        60.0,
    );
    assert!(
        !collided && reached,
        "potential: collided {collided}, reached {reached} at {t} s"
    );
}

// ---- motivations ---------------------------------------------------------------------------

const NAMES: [&str; 5] = [
    "move_to_goal",
    "avoid_obstacle",
    "head_on",
    "wall_following",
    "wander",
];

fn minput<'a>(p: &'a Perception<'a>, t_s: f64, goal: bool) -> MotivationInput<'a> {
    MotivationInput {
        t_s,
        dt_s: 0.01,
        goal_reached: goal,
        collided: false,
        perception: p,
    }
}

#[test]
fn thesis_timers_wander_15_s_then_hunger_until_the_goal() {
    let mut m = EmotionGainer::thesis_timers(&NAMES, 15.0).unwrap();
    assert_eq!(m.emotion_names(), ["hunger", "wander"]);
    let (o, w) = (far6(), far3());
    let p = perception(&o, &w);
    let mut gains = [0.0; 5];
    let mut levels = [0.0; 2];
    let hunger_gains = [1.0, 1.0, 1.0, 0.0, 0.0];
    let wander_gains = [0.0, 1.0, 1.0, 1.0, 1.0];
    let mut switches = Vec::new();
    // 10 ms ticks for 60 s; the goal is reached at t = 22 s (during hunger) and at
    // t = 30 s (during wander: not counted).
    for k in 0..6000 {
        let t = f64::from(k) * 0.01;
        let goal = k == 2200 || k == 3000;
        if let Some(e) = m.update(&minput(&p, t, goal), &mut gains, &mut levels) {
            switches.push((k, e));
        }
        let expect_hunger = (1500..2200).contains(&k) || k >= 3700;
        if expect_hunger {
            assert_eq!((levels, gains), ([1.0, 0.0], hunger_gains), "tick {k}");
        } else {
            assert_eq!((levels, gains), ([0.0, 1.0], wander_gains), "tick {k}");
        }
    }
    assert_eq!(switches, vec![(1500, 0), (2200, 1), (3700, 0)]);
    m.reset();
    assert_eq!(m.levels(), &[0.0, 1.0]);
    assert_eq!(m.dominant(), Some(1));
}

#[test]
fn thesis_tables_skip_missing_behaviours_and_keep_the_order() {
    // A scenario without wall following: the preset still works.
    let names = ["avoid_obstacle", "wander", "move_to_goal"];
    let mut m = EmotionGainer::thesis_timers(&names, 15.0).unwrap();
    let (o, w) = (far6(), far3());
    let p = perception(&o, &w);
    let mut gains = [9.0; 3];
    let mut levels = [0.0; 2];
    m.update(&minput(&p, 0.0, false), &mut gains, &mut levels);
    assert_eq!(gains, [1.0, 1.0, 0.0]);
    m.update(&minput(&p, 15.0, false), &mut gains, &mut levels);
    assert_eq!(gains, [1.0, 0.0, 1.0]);
    assert_eq!(m.table_gain(0, 2), 1.0);
}

#[test]
fn thesis_gradual_ramps_and_resets_at_the_goal() {
    let mut m = EmotionGainer::thesis_gradual(&NAMES, 0.1, 0.05).unwrap();
    let (o, w) = (far6(), far3());
    let p = perception(&o, &w);
    let mut gains = [0.0; 5];
    let mut levels = [0.0; 2];
    let mut switch_at = None;
    let mut t = 0.0;
    for k in 1..=1000 {
        t = f64::from(k) * 0.01;
        if let Some(e) = m.update(&minput(&p, t, false), &mut gains, &mut levels) {
            switch_at.get_or_insert((k, e));
        }
    }
    // t = 10 s: hunger 0.1 * 10 = 1.0, wander 1 - 0.05 * 10 = 0.5.
    assert!(
        (levels[0] - 1.0).abs() < 1e-9 && (levels[1] - 0.5).abs() < 1e-9,
        "{levels:?}"
    );
    // Sum: move_to_goal 1.0, avoid 1.5, head_on 1.5, wall 0.5, wander 0.5.
    let expected = [1.0, 1.5, 1.5, 0.5, 0.5];
    for (g, e) in gains.iter().zip(expected) {
        assert!((g - e).abs() < 1e-9, "{gains:?}");
    }
    // hunger overtakes wander when 0.1 t > 1 - 0.05 t, t = 6.67 s: tick 667.
    assert_eq!(switch_at, Some((667, 0)));
    // Goal: hunger 0, wander 1 at once.
    let e = m.update(&minput(&p, t + 0.01, true), &mut gains, &mut levels);
    assert_eq!(levels, [0.0, 1.0]);
    assert_eq!(e, Some(1));
    assert_eq!(gains, [0.0, 1.0, 1.0, 1.0, 1.0]);
    // Clamped at 1 and 0.
    for k in 0..4000 {
        m.update(
            &minput(&p, t + f64::from(k) * 0.01, false),
            &mut gains,
            &mut levels,
        );
    }
    assert_eq!(levels, [1.0, 0.0]);
}

#[test]
fn emotion_gainer_from_data_combines_by_sum_or_max() {
    let emotions = vec![
        Emotion::new("calm", 0.5, EmotionRule::Constant {}).enabling([("wander", 1.0)]),
        Emotion::new("fear", 0.8, EmotionRule::Constant {})
            .enabling([("wander", 0.5), ("avoid_obstacle", 2.0)]),
    ];
    let (o, w) = (far6(), far3());
    let p = perception(&o, &w);
    let mut levels = [0.0; 2];
    let mut gains = [0.0; 5];
    let mut sum = EmotionGainer::new(emotions.clone(), &NAMES, Combine::Sum, 0.0).unwrap();
    sum.update(&minput(&p, 0.0, false), &mut gains, &mut levels);
    assert!(close(gains[4], 0.5 + 0.4) && close(gains[1], 1.6) && gains[0] == 0.0);
    let mut max = EmotionGainer::new(emotions.clone(), &NAMES, Combine::Max, 0.0).unwrap();
    max.update(&minput(&p, 0.0, false), &mut gains, &mut levels);
    assert!(close(gains[4], 0.5) && close(gains[1], 1.6));
    assert_eq!(max.dominant(), Some(1));
    // Unknown behaviour: the error names it.
    let bad = vec![Emotion::new("calm", 0.5, EmotionRule::Constant {}).enabling([("wandr", 1.0)])];
    let err = EmotionGainer::new(bad, &NAMES, Combine::Sum, 0.0)
        .unwrap_err()
        .to_string();
    assert!(err.starts_with("emotions[0].gains.wandr"), "{err}");
    assert!(err.contains("unknown behaviour \"wandr\""), "{err}");
    let bad = vec![Emotion::new("calm", 1.5, EmotionRule::Constant {})];
    let err = EmotionGainer::new(bad, &NAMES, Combine::Sum, 0.0).unwrap_err();
    assert!(err.to_string().starts_with("emotions[0].initial"), "{err}");
}

#[test]
fn fuzzy_emotions_grow_hungry_with_time_and_shy_after_collisions() {
    let mut m = FuzzyEmotions::thesis(&NAMES).unwrap();
    assert_eq!(m.emotion_names(), ["hunger", "wander"]);
    let (o, w) = (far6(), far3());
    let p = perception(&o, &w);
    let mut gains = [0.0; 5];
    let mut levels = [0.0; 2];
    m.update(&minput(&p, 0.0, false), &mut gains, &mut levels);
    assert!(
        levels[1] > 0.7 && levels[0] < 0.3,
        "start: wander {levels:?}"
    );
    let mut switch = None;
    for k in 1..=3000 {
        let t = f64::from(k) * 0.01;
        if let Some(e) = m.update(&minput(&p, t, false), &mut gains, &mut levels) {
            switch.get_or_insert((t, e));
        }
    }
    assert!(
        levels[0] > 0.7 && levels[1] < 0.3,
        "30 s: hunger {levels:?}"
    );
    let (t_switch, e) = switch.unwrap();
    assert_eq!(e, 0);
    assert!((10.0..20.0).contains(&t_switch), "{t_switch}");
    // Gains follow the thesis table with the fuzzy levels.
    assert!(close(gains[0], levels[0]) && close(gains[1], levels[0] + levels[1]));
    // Two quick collisions: wander again.
    let mut input = minput(&p, 30.01, false);
    input.collided = true;
    m.update(&input, &mut gains, &mut levels);
    input.t_s = 30.02;
    m.update(&input, &mut gains, &mut levels);
    assert!(m.collisions() > 1.9);
    assert!(levels[1] > levels[0], "{levels:?}");
}

// ---- specs ---------------------------------------------------------------------------------

#[derive(Debug, PartialEq, serde::Deserialize, serde::Serialize)]
struct File {
    behaviors: Vec<BehaviorSpec>,
}

/// `spec` written as `format` reads back as the same spec.
fn assert_round_trips<S>(spec: &S, format: TextFormat)
where
    S: serde::Serialize + serde::de::DeserializeOwned + PartialEq + std::fmt::Debug,
{
    let text = format.write(spec).unwrap();
    assert_eq!(&format.parse::<S>(&text).unwrap(), spec, "{format}");
}

/// Each `(toml, field)` parses as a spec `S` whose `build` fails with
/// `ControlError::InvalidField` naming `field`.
fn assert_bad_fields<S: serde::de::DeserializeOwned, T>(
    cases: &[(&str, &str)],
    build: impl Fn(&S) -> Result<T, ControlError>,
) {
    for &(text, field) in cases {
        let spec: S = toml::from_str(text).unwrap();
        match build(&spec) {
            Err(ControlError::InvalidField { field: f, .. }) => assert_eq!(f, field, "{text}"),
            Err(e) => panic!("{text}: {e}"),
            Ok(_) => panic!("{text}: built without an error"),
        }
    }
}

/// The coordinator a TOML spec describes, over the behaviours `names`.
fn coordinator_from(text: &str, names: &[impl AsRef<str>]) -> Box<dyn Coordinator> {
    toml::from_str::<CoordinatorSpec>(text)
        .unwrap()
        .build(names)
        .unwrap()
}

#[test]
fn behavior_specs_round_trip_and_name_bad_fields() {
    let text = r#"
        [[behaviors]]
        type = "avoid_obstacle"
        [[behaviors]]
        type = "move_to_goal"
        variant = "clear_ahead"
        [[behaviors]]
        type = "wall_following"
        name = "wall_left"
        [[behaviors]]
        type = "head_on"
        gain_per_s = 1.5
        [[behaviors]]
        type = "wander"
        seed = 7
        [[behaviors]]
        type = "track"
        lead_time_s = 0.5
        [[behaviors]]
        type = "back_up"
        [[behaviors]]
        type = "potential_move_to_goal"
        [[behaviors]]
        type = "potential_avoid_obstacle"
        source = "nearest"
        [[behaviors]]
        type = "braitenberg_vehicle"
        kind = "3b"
        half_distance_m = 1.5
    "#;
    let file: File = toml::from_str(text).unwrap();
    let names: Vec<&str> = file.behaviors.iter().map(BehaviorSpec::name).collect();
    assert_eq!(
        names,
        [
            "avoid_obstacle",
            "move_to_goal",
            "wall_left",
            "head_on",
            "wander",
            "track",
            "back_up",
            "potential_move_to_goal",
            "potential_avoid_obstacle",
            "braitenberg_vehicle"
        ]
    );
    for s in &file.behaviors {
        assert_eq!(s.build().unwrap().name(), s.name());
    }
    for format in [TextFormat::Toml, TextFormat::Json, TextFormat::Yaml] {
        assert_round_trips(&file, format);
    }
    // Bad values name their field.
    let cases = [
        ("type = \"wander\"\nperiod_s = -1.0", "wander.period_s"),
        (
            "type = \"wander\"\nmin_speed_mps = 0.5\nmax_speed_mps = 0.1",
            "wander.max_speed_mps",
        ),
        ("type = \"head_on\"\ngain_per_s = nan", "head_on.gain_per_s"),
        ("type = \"track\"\nlead_time_s = -2.0", "track.lead_time_s"),
        (
            "type = \"potential_avoid_obstacle\"\ninfluence_m = 0.0",
            "potential_avoid_obstacle.influence_m",
        ),
        (
            "type = \"move_to_goal\"\nspeed_scale = -1.0",
            "move_to_goal.speed_scale",
        ),
        (
            "type = \"braitenberg_vehicle\"\nrear_sensitivity = 2.0",
            "braitenberg_vehicle.rear_sensitivity",
        ),
    ];
    assert_bad_fields(&cases, BehaviorSpec::build);
    // Unknown keys are refused.
    assert!(toml::from_str::<BehaviorSpec>("type = \"wander\"\nperiod = 1.0").is_err());
    // Sonar counts.
    let avoid: BehaviorSpec = toml::from_str("type = \"avoid_obstacle\"").unwrap();
    assert!(avoid.check_sonars(6, 0).is_ok());
    let err = avoid.check_sonars(8, 3).unwrap_err().to_string();
    assert!(err.starts_with("avoid_obstacle.obstacle_sonars"), "{err}");
    let wall: BehaviorSpec = toml::from_str("type = \"wall_following\"").unwrap();
    assert!(wall.check_sonars(0, 2).is_err());
}

#[test]
fn fuzzy_behaviours_load_user_systems_from_files() {
    let dir =
        std::env::temp_dir().join(format!("braitenberg-sim-behaviors-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let system = braitenberg_sim::fuzzy::thesis::obstacle_avoidance::<f64>().unwrap();
    let path = dir.join("avoid.json");
    std::fs::write(&path, TextFormat::Json.write(&system).unwrap()).unwrap();
    let spec: BehaviorSpec = toml::from_str(&format!(
        "type = \"avoid_obstacle\"\nsystem_file = {:?}",
        path.to_str().unwrap()
    ))
    .unwrap();
    let mut from_file = braitenberg_sim::build_behavior(&spec).unwrap();
    let mut thesis = AvoidObstacle::thesis();
    let o = readings(&[MAX, 2.0, 1.5, MAX, 4.0, MAX]);
    let w = far3();
    let p = perception(&o, &w);
    assert_eq!(from_file.respond(&p), thesis.respond(&p));
    // A goal system where an avoid system is expected: the error names the behaviour.
    let goal_path = dir.join("goal.json");
    let goal = braitenberg_sim::fuzzy::thesis::move_to_goal::<f64>().unwrap();
    std::fs::write(&goal_path, TextFormat::Json.write(&goal).unwrap()).unwrap();
    let spec: BehaviorSpec = toml::from_str(&format!(
        "type = \"avoid_obstacle\"\nsystem_file = {:?}",
        goal_path.to_str().unwrap()
    ))
    .unwrap();
    let err = braitenberg_sim::build_behavior(&spec)
        .err()
        .unwrap()
        .to_string();
    assert!(err.starts_with("avoid_obstacle.system"), "{err}");
    // Missing file: an I/O error naming the path.
    let spec: BehaviorSpec =
        toml::from_str("type = \"wall_following\"\nsystem_file = \"/nonexistent/w.toml\"").unwrap();
    assert!(
        braitenberg_sim::build_behavior(&spec)
            .err()
            .unwrap()
            .to_string()
            .contains("/nonexistent/w.toml")
    );
    // The control crate itself reads no files: its build says so and names the field.
    let err = spec.build().err().unwrap().to_string();
    assert!(
        err.starts_with("wall_following.system_file: \"/nonexistent/w.toml\" was not loaded"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn coordinator_specs_build_every_method_and_name_bad_fields() {
    let names = ["avoid_obstacle", "move_to_goal", "wander", "head_on"];
    let texts = [
        "type = \"adder\"\nhead_on_gain_per_s = 1.0\nhead_on_behavior = \"head_on\"",
        "type = \"vector_sum\"\nsteer_only_speed_mps = 0.3",
        "type = \"fuzzy_fusion\"\nhalf_width_rad = 0.3",
        "type = \"priority\"\nlevels = [{ behavior = \"avoid_obstacle\", min_abs_steer_rad = 0.05 }, { behavior = \"move_to_goal\" }]",
        "type = \"action_selection\"\nurgencies = [{ behavior = \"avoid_obstacle\", urgency = { kind = \"obstacle_proximity\", influence_m = 2.0 } }]",
        "type = \"voting\"\nangles = 21",
        "type = \"subsumption\"\nlayers = [{ behavior = \"wander\" }, { behavior = \"avoid_obstacle\", trigger = { kind = \"obstacle_within\", range_m = 2.0 } }]",
    ];
    let expected = [
        "adder",
        "vector_sum",
        "fuzzy_fusion",
        "priority",
        "action_selection",
        "voting",
        "subsumption",
    ];
    for (text, name) in texts.iter().zip(expected) {
        let spec: CoordinatorSpec = toml::from_str(text).unwrap();
        assert_eq!(spec.type_name(), name);
        assert_eq!(spec.build(&names).unwrap().name(), name);
        assert_round_trips(&spec, TextFormat::Json);
    }
    let bad = [
        (
            "type = \"adder\"\n[limits]\nmax_speed_mps = 0.0",
            "adder.limits.max_speed_mps",
        ),
        (
            "type = \"adder\"\nhead_on_behavior = \"head_on\"",
            "adder.head_on_gain_per_s",
        ),
        (
            "type = \"adder\"\nhead_on_gain_per_s = 1.0\nhead_on_behavior = \"headon\"",
            "adder.head_on_behavior",
        ),
        ("type = \"voting\"\nspread_rad = -0.1", "voting.spread_rad"),
        ("type = \"voting\"\nangles = 1", "voting.angles"),
        (
            "type = \"priority\"\nlevels = [{ behavior = \"nope\" }]",
            "priority.levels[0].behavior",
        ),
        ("type = \"subsumption\"", "subsumption.layers"),
        (
            "type = \"subsumption\"\nlayers = [{ behavior = \"wander\", hold_s = -1.0 }]",
            "subsumption.layers[0].hold_s",
        ),
        (
            "type = \"subsumption\"\nlayers = [{ behavior = \"wander\", trigger = { kind = \"wall_within\", range_m = 0.0 } }]",
            "subsumption.layers[0].trigger.range_m",
        ),
        (
            "type = \"action_selection\"\nurgencies = [{ behavior = \"wander\", urgency = { kind = \"goal_distance\", full_at_m = 0.0 } }]",
            "action_selection.urgencies[0].urgency.full_at_m",
        ),
        (
            "type = \"fuzzy_fusion\"\nresolution = 2",
            "fuzzy_fusion.resolution",
        ),
        (
            "type = \"vector_sum\"\n[limits]\nsteer_limit_rad = 4.0",
            "vector_sum.limits.steer_limit_rad",
        ),
    ];
    assert_bad_fields(&bad, |spec: &CoordinatorSpec| spec.build(&names));
}

#[test]
fn motivation_specs_build_and_name_bad_fields() {
    let texts = [
        (
            "type = \"fixed\"\ngains = { avoid_obstacle = 2.0 }",
            "fixed",
        ),
        ("type = \"thesis_timers\"", "emotions"),
        (
            "type = \"thesis_gradual\"\nhunger_rate_per_s = 0.1",
            "emotions",
        ),
        ("type = \"fuzzy_emotions\"", "fuzzy_emotions"),
        (
            "type = \"emotions\"\n[[emotions]]\nname = \"hunger\"\nrule = { kind = \"ramp\", rate_per_s = 0.1, on_goal = 0.0 }\ngains = { move_to_goal = 1.0 }",
            "emotions",
        ),
    ];
    let (o, w) = (far6(), far3());
    let p = perception(&o, &w);
    for (text, name) in texts {
        let spec: MotivationSpec = toml::from_str(text).unwrap();
        let mut m = spec.build(&NAMES).unwrap();
        assert_eq!(m.name(), name, "{text}");
        let mut gains = [0.0; 5];
        let mut levels = vec![0.0; m.emotion_names().len()];
        m.update(&minput(&p, 0.0, false), &mut gains, &mut levels);
        if name == "fixed" {
            assert_eq!(gains, [1.0, 2.0, 1.0, 1.0, 1.0]);
        }
        assert_round_trips(&spec, TextFormat::Yaml);
    }
    let bad = [
        (
            "type = \"fixed\"\ngains = { wandr = 1.0 }",
            "fixed.gains.wandr",
        ),
        (
            "type = \"thesis_timers\"\nwander_s = 0.0",
            "thesis_timers.wander_s",
        ),
        (
            "type = \"thesis_gradual\"\nwander_rate_per_s = -1.0",
            "thesis_gradual.wander_rate_per_s",
        ),
        (
            "type = \"fuzzy_emotions\"\ncollision_memory_s = 0.0",
            "fuzzy_emotions.collision_memory_s",
        ),
        (
            "type = \"fuzzy_emotions\"\ngains = { fear = { wander = 1.0 } }",
            "fuzzy_emotions.gains.fear",
        ),
        ("type = \"emotions\"", "emotions.emotions"),
        (
            "type = \"emotions\"\n[[emotions]]\nname = \"h\"\nrule = { kind = \"window\", from_s = 5.0, until_s = 2.0 }",
            "emotions.emotions[0].rule.until_s",
        ),
    ];
    assert_bad_fields(&bad, |spec: &MotivationSpec| spec.build(&NAMES));
}

#[test]
fn documented_toml_examples_parse_and_build() {
    #[derive(serde::Deserialize)]
    struct Scenario {
        behaviors: Vec<BehaviorSpec>,
        coordinator: CoordinatorSpec,
        motivation: MotivationSpec,
    }
    let text = r#"
[[behaviors]]
type = "avoid_obstacle"
[[behaviors]]
type = "move_to_goal"
variant = "clear_ahead"
[[behaviors]]
type = "head_on"
gain_per_s = 1.5
[[behaviors]]
type = "wander"
seed = 7
period_s = 2.0
[[behaviors]]
type = "back_up"
[[behaviors]]
type = "wall_following"

[coordinator]
type = "subsumption"
limits = { max_speed_mps = 0.8, min_speed_mps = -0.3 }
layers = [
  { behavior = "wander" },
  { behavior = "avoid_obstacle", trigger = { kind = "obstacle_within", range_m = 2.0 } },
  { behavior = "back_up", wire = "inhibit", hold_s = 1.0, trigger = { kind = "nearest_within", distance_m = 0.4 } },
]

[motivation]
type = "emotions"
[[motivation.emotions]]
name = "hunger"
rule = { kind = "ramp", rate_per_s = 0.1, on_goal = 0.0 }
gains = { move_to_goal = 1.0, avoid_obstacle = 1.0 }
"#;
    let s: Scenario = toml::from_str(text).unwrap();
    let names: Vec<&str> = s.behaviors.iter().map(BehaviorSpec::name).collect();
    assert_eq!(s.coordinator.build(&names).unwrap().name(), "subsumption");
    assert_eq!(
        s.motivation.build(&names).unwrap().emotion_names(),
        ["hunger"]
    );
    for text in [
        "type = \"thesis_timers\"\nwander_s = 15.0",
        "type = \"fixed\"\ngains = { avoid_obstacle = 1.0, move_to_goal = 0.8 }",
    ] {
        let m: MotivationSpec = toml::from_str(text).unwrap();
        m.build(&names).unwrap();
    }
    let c: CoordinatorSpec =
        toml::from_str("type = \"adder\"\nhead_on_gain_per_s = 1.0\n[limits]\nmax_speed_mps = 0.8")
            .unwrap();
    c.build(&names).unwrap();
}

// ---- no allocation per tick ----------------------------------------------------------------

#[test]
fn respond_coordinate_and_update_do_not_allocate() {
    let names = [
        "avoid_obstacle",
        "move_to_goal",
        "wall_following",
        "head_on",
        "wander",
        "track",
        "back_up",
        "potential_move_to_goal",
        "potential_avoid_obstacle",
        "braitenberg_vehicle",
    ];
    let mut behaviors: Vec<Box<dyn Behavior>> = names
        .iter()
        .map(|n| {
            toml::from_str::<BehaviorSpec>(&format!("type = \"{n}\""))
                .unwrap()
                .build()
                .unwrap()
        })
        .collect();
    let coordinator_texts = [
        "type = \"adder\"\nhead_on_gain_per_s = 1.0\nhead_on_behavior = \"head_on\"",
        "type = \"vector_sum\"",
        "type = \"fuzzy_fusion\"",
        "type = \"priority\"",
        "type = \"action_selection\"\nurgencies = [{ behavior = \"avoid_obstacle\", urgency = { kind = \"obstacle_proximity\", influence_m = 2.0 } }]",
        "type = \"voting\"",
        "type = \"subsumption\"\nlayers = [{ behavior = \"wander\" }, { behavior = \"avoid_obstacle\", trigger = { kind = \"obstacle_within\", range_m = 2.0 } }, { behavior = \"back_up\", wire = \"inhibit\", hold_s = 0.5, trigger = { kind = \"nearest_within\", distance_m = 0.5 } }]",
    ];
    let mut coordinators: Vec<Box<dyn Coordinator>> = coordinator_texts
        .iter()
        .map(|t| coordinator_from(t, &names))
        .collect();
    let mut motivations: Vec<Box<dyn Motivation>> = [
        "type = \"fixed\"",
        "type = \"thesis_timers\"",
        "type = \"thesis_gradual\"",
        "type = \"fuzzy_emotions\"",
    ]
    .iter()
    .map(|t| {
        toml::from_str::<MotivationSpec>(t)
            .unwrap()
            .build(&names)
            .unwrap()
    })
    .collect();
    let o = readings(&[3.0, 2.0, 1.2, 4.0, MAX, 0.8]);
    let w = readings(&[2.5, 0.9, MAX]);
    let mut responses = vec![MotionCommand::NONE; behaviors.len()];
    let mut gains = vec![1.0; behaviors.len()];
    let mut levels = [0.0; 4];
    let before = allocations();
    for k in 0..2000 {
        let t = f64::from(k) * 0.01;
        let mut p = perception(&o, &w);
        p.t_s = t;
        p.goal = Some(goal_at(5.0 - t * 0.001, 0.3));
        p.nearest_obstacle_body_m = Some([0.4 + t * 0.01, 0.1]);
        p.previous_steer_rad = 0.2;
        for (r, b) in responses.iter_mut().zip(behaviors.iter_mut()) {
            *r = b.respond(&p);
        }
        let input = MotivationInput {
            t_s: t,
            dt_s: 0.01,
            goal_reached: k % 700 == 0,
            collided: k % 900 == 0,
            perception: &p,
        };
        for m in &mut motivations {
            let n = m.emotion_names().len();
            m.update(&input, &mut gains, &mut levels[..n]);
        }
        for c in &mut coordinators {
            let out = c.coordinate(&p, &responses, &gains);
            assert!(out.speed_mps.is_finite() && out.steer_rad.is_finite());
        }
    }
    assert_eq!(allocations() - before, 0, "allocations in the tick loop");
    // The counter does count.
    let before = allocations();
    drop(std::hint::black_box(vec![1u8; 16]));
    assert!(allocations() > before);
}

// ---- invariants ----------------------------------------------------------------------------

mod invariants {
    use super::*;
    use proptest::prelude::*;

    fn command() -> impl Strategy<Value = MotionCommand> {
        let c = || proptest::option::of(-5.0f64..5.0);
        (c(), c(), c()).prop_map(|(speed_mps, steer_rad, yaw_rate_radps)| MotionCommand {
            speed_mps,
            steer_rad,
            yaw_rate_radps,
        })
    }

    fn all_coordinators(n: usize) -> Vec<Box<dyn Coordinator>> {
        let names: Vec<String> = (0..n).map(|i| format!("b{i}")).collect();
        let layers: Vec<String> = (0..n)
            .map(|i| {
                format!(
                    "{{ behavior = \"b{i}\", wire = \"{}\" }}",
                    if i % 2 == 0 { "suppress" } else { "inhibit" }
                )
            })
            .collect();
        [
            "type = \"adder\"\nhead_on_gain_per_s = 1.0".to_owned(),
            "type = \"adder\"\nnormalization = \"gain_sum\"".to_owned(),
            "type = \"vector_sum\"".to_owned(),
            "type = \"fuzzy_fusion\"".to_owned(),
            "type = \"priority\"".to_owned(),
            "type = \"action_selection\"".to_owned(),
            "type = \"voting\"".to_owned(),
            format!("type = \"subsumption\"\nlayers = [{}]", layers.join(", ")),
        ]
        .iter()
        .map(|t| coordinator_from(t, &names))
        .collect()
    }

    proptest! {
        #[test]
        fn coordinated_commands_stay_within_limits(
            responses in proptest::collection::vec(command(), 1..6),
            gains in proptest::collection::vec(-1.0f64..3.0, 6),
        ) {
            let (o, w) = (far6(), far3());
            let p = perception(&o, &w);
            let gains = &gains[..responses.len()];
            for mut c in all_coordinators(responses.len()) {
                let out = c.coordinate(&p, &responses, gains);
                prop_assert!((0.0..=1.0).contains(&out.speed_mps), "{}: {out:?}", c.name());
                prop_assert!(out.steer_rad.abs() <= FRAC_PI_2, "{}: {out:?}", c.name());
                prop_assert!(out.yaw_rate_radps.is_finite(), "{}: {out:?}", c.name());
            }
        }

        #[test]
        fn avoid_obstacle_is_bounded_and_mirror_symmetric(r in proptest::array::uniform6(0.0f64..10.0)) {
            let mut avoid = AvoidObstacle::thesis();
            let s = avoid.steer_for(r).unwrap();
            let mut m = r;
            m.reverse();
            let t = avoid.steer_for(m).unwrap();
            prop_assert!(s.abs() <= FRAC_PI_2);
            prop_assert!((s + t).abs() < 1e-9, "{s} vs {t}");
        }

        #[test]
        fn move_to_goal_steer_follows_the_bearing(d in 0.0f64..20.0, b in -PI..PI) {
            let mut goal = MoveToGoal::thesis_narrow();
            let (v, s) = goal.command_for(d, b).unwrap();
            prop_assert!((0.0..=1.0).contains(&v));
            prop_assert!(s * b >= -1e-12, "bearing {b}, steer {s}");
        }

        #[test]
        fn emotion_levels_and_gains_stay_in_range(
            events in proptest::collection::vec((any::<bool>(), any::<bool>()), 1..300),
        ) {
            let (o, w) = (far6(), far3());
            let p = perception(&o, &w);
            let mut ms: Vec<Box<dyn Motivation>> = vec![
                Box::new(EmotionGainer::thesis_timers(&NAMES, 1.0).unwrap()),
                Box::new(EmotionGainer::thesis_gradual(&NAMES, 0.3, 0.2).unwrap()),
                Box::new(FuzzyEmotions::thesis(&NAMES).unwrap()),
            ];
            let mut gains = [0.0; 5];
            let mut levels = [0.0; 2];
            for (k, &(goal, collided)) in events.iter().enumerate() {
                let input = MotivationInput {
                    t_s: k as f64 * 0.1,
                    dt_s: 0.1,
                    goal_reached: goal,
                    collided,
                    perception: &p,
                };
                for m in &mut ms {
                    m.update(&input, &mut gains, &mut levels);
                    prop_assert!(levels.iter().all(|l| (0.0..=1.0).contains(l)));
                    prop_assert!(gains.iter().all(|g| (0.0..=2.0).contains(g)));
                }
            }
        }
    }
}

#[test]
fn wall_following_hard_turns_switch() {
    use braitenberg_sim::behavior::Perception;
    use braitenberg_sim::behaviors::{BehaviorSpec, FuzzyBehaviorSpec, HardTurns, WallFollowing};
    // A corner: wall 1.66 m on the left, 0.36 m ahead, nothing right.
    let corner = [0.36, 1.66, 10.0];
    let cut = WallFollowing::thesis().steer_for(corner).unwrap();
    let whole = WallFollowing::thesis_whole_hard_turns()
        .steer_for(corner)
        .unwrap();
    assert!(cut.abs() < 0.05, "{cut}");
    assert!(whole < -0.2, "{whole}");
    // Off the corner the two agree in sign and are close.
    for r in [[10.0, 0.3, 10.0], [10.0, 1.0, 10.0], [10.0, 10.0, 0.4]] {
        let a = WallFollowing::thesis().steer_for(r).unwrap();
        let b = WallFollowing::thesis_whole_hard_turns()
            .steer_for(r)
            .unwrap();
        assert!(a * b >= 0.0 && (a - b).abs() < 0.15, "{r:?}: {a} {b}");
    }
    // The spec: whole by default, `cut` gives the fuzzy crate's system back.
    let spec = |hard_turns| {
        BehaviorSpec::WallFollowing(FuzzyBehaviorSpec {
            hard_turns,
            ..FuzzyBehaviorSpec::default()
        })
    };
    let steer = |b: &mut Box<dyn braitenberg_sim::Behavior>| {
        let readings = corner.map(|r| braitenberg_sim::SonarReading {
            range_m: r,
            ..braitenberg_sim::SonarReading::default()
        });
        let p = Perception {
            t_s: 0.0,
            dt_s: 0.01,
            posture: braitenberg_sim::robot::Posture::default(),
            speed_mps: 0.5,
            obstacle_sonars: &[],
            obstacle_mounts: &[],
            wall_sonars: &readings,
            wall_mounts: &[],
            goal: None,
            nearest_obstacle_body_m: None,
            previous_steer_rad: 0.0,
        };
        b.respond(&p).steer_rad.unwrap()
    };
    assert_eq!(steer(&mut spec(None).build().unwrap()), whole);
    assert_eq!(
        steer(&mut spec(Some(HardTurns::Whole)).build().unwrap()),
        whole
    );
    assert_eq!(steer(&mut spec(Some(HardTurns::Cut)).build().unwrap()), cut);
    // Only for the built-in system.
    let own = BehaviorSpec::WallFollowing(FuzzyBehaviorSpec {
        system: Some(WallFollowing::thesis().system().clone()),
        hard_turns: Some(HardTurns::Cut),
        ..FuzzyBehaviorSpec::default()
    });
    let Err(e) = own.build() else {
        panic!("hard_turns with an own system should be refused")
    };
    assert!(
        matches!(&e, ControlError::InvalidField { field, .. } if field == "wall_following.hard_turns"),
        "{e}"
    );
}
