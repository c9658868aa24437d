//! The robot loop example's controller (`examples/robot_loop.rs`) on its sample log
//! (`examples/data/sonar_log.txt`) and on hand-written lines.

#![allow(clippy::float_cmp)]

#[path = "../examples/robot_loop.rs"]
#[allow(dead_code, unreachable_pub)]
mod robot_loop;

use robot_loop::{LineError, Problem, RobotLoop, WheelTick, parse_line, run_log, run_log_on};

const SAMPLE: &str = include_str!("../examples/data/sonar_log.txt");

fn ticks(text: &str) -> Result<Vec<WheelTick>, LineError> {
    let mut out = Vec::new();
    run_log(text, |t| out.push(*t))?;
    Ok(out)
}

fn one(line: &str) -> WheelTick {
    RobotLoop::thesis()
        .unwrap()
        .line(1, line)
        .unwrap()
        .expect("a data line")
}

fn error(text: &str) -> LineError {
    ticks(text).expect_err("a bad line")
}

#[test]
fn the_sample_runs_300_finite_ticks() {
    let t = ticks(SAMPLE).unwrap();
    assert_eq!(t.len(), 300);
    assert_eq!(t[0].t_s, 0.0);
    assert!((t[299].t_s - 11.96).abs() < 1e-12);
    assert!(t.iter().all(|w| {
        w.steer_rad
            .iter()
            .chain(&w.spin_radps)
            .all(|x| x.is_finite())
    }));
    // 38 ticks turn right, 195 left, 67 straight (measured on the sample).
    let all = |w: &WheelTick, f: fn(f64) -> bool| w.steer_rad.iter().all(|&b| f(b));
    assert_eq!(t.iter().filter(|w| all(w, |b| b < 0.0)).count(), 38);
    assert_eq!(t.iter().filter(|w| all(w, |b| b > 0.0)).count(), 195);
    assert_eq!(t.iter().filter(|w| all(w, |b| b == 0.0)).count(), 67);
}

#[test]
fn clear_front_drives_straight_with_equal_spins() {
    // Sample, 0 to 0.36 s: the drum is beyond 5 m (far for the front sonars), the goal 9 m
    // straight ahead: move to goal's "fast" alone, 0.86 m/s = 4.3 rad/s on 0.2 m wheels.
    let t = ticks(SAMPLE).unwrap();
    for w in &t[..10] {
        assert!(w.steer_rad.iter().all(|b| b.abs() < 1e-12), "{w}");
        for s in w.spin_radps {
            assert!((s - 4.3).abs() < 1e-9, "{w}");
        }
    }
    // The thesis's cruising speed, goal 2 to 4 m ahead ("middle" and "fast"): 0.6613 m/s.
    for d in ["2.0", "3.0", "4.0"] {
        let w = one(&format!("0 - - - - - - {d} 0"));
        assert!(w.steer_rad.iter().all(|b| b.abs() < 1e-12), "{w}");
        assert!(w.spin_radps.iter().all(|&s| s == w.spin_radps[0]), "{w}");
        assert!((w.spin_radps[0] - 3.306_452).abs() < 1e-6, "{w}");
    }
    assert_eq!(
        one("0 - - - - - - 3 0").to_string(),
        "0 0.000000 0.000000 0.000000 0.000000 3.306452 3.306452 3.306452 3.306452"
    );
}

#[test]
fn obstacle_ahead_left_turns_every_wheel_right() {
    let t = ticks(SAMPLE).unwrap();
    // 1.04 s: the drum in the mid_left and front_left beams at 4.5 m.
    let w = &t[26];
    assert!((w.t_s - 1.04).abs() < 1e-12);
    let expected = [-0.473_742, -0.333_398, -0.382_626, -0.536_398];
    for (b, e) in w.steer_rad.iter().zip(expected) {
        assert!((b - e).abs() < 1e-6, "{w}");
    }
    // The body turns right too (head-on): the right-hand wheels spin slower.
    assert!(w.spin_radps[0] > w.spin_radps[3] && w.spin_radps[1] > w.spin_radps[2]);
    // Every tick from 0.40 to 1.16 s sees the drum on the left only, and turns right.
    for w in &t[10..30] {
        assert!(w.steer_rad.iter().all(|&b| b < 0.0), "{w}");
    }
    // Hand-written: something 1 m away ahead-left, nothing on the right.
    let w = one("0 - 1.2 1.0 - - - 3 0");
    assert!(w.steer_rad.iter().all(|&b| b < -0.5), "{w}");
    // Mirrored: ahead-right turns left, by the same angles mirrored.
    let m = one("0 - - - 1.0 1.2 - 3 0");
    for (l, r) in w.steer_rad.iter().zip(m.steer_rad.iter().rev()) {
        assert!((l + r).abs() < 1e-9, "{w} / {m}");
    }
}

#[test]
fn wheel_angles_are_carried_between_ticks() {
    let mut robot = RobotLoop::thesis().unwrap();
    assert_eq!(robot.steer_rad(), [0.0; 4]);
    let turn = robot.line(1, "0 - 1.2 1.0 - - - 3 0").unwrap().unwrap();
    assert_eq!(robot.steer_rad(), turn.steer_rad);
    let straight = robot.line(2, "0.01 - - - - - - 3 0").unwrap().unwrap();
    assert_eq!(robot.steer_rad(), straight.steer_rad);
    assert!(straight.steer_rad.iter().all(|b| b.abs() < 1e-12));
}

#[test]
fn no_echo_is_dash_inf_or_beyond_the_range() {
    let base = one("0 - - 2.0 - - - 3 0.2");
    for r in ["inf", "+inf", "10", "10.0", "12.5", "1e3"] {
        assert_eq!(one(&format!("0 {r} - 2.0 - - - 3 0.2")), base, "{r}");
    }
    let s = parse_line("0 - inf 10 9.5 0 - 3 0").unwrap().unwrap();
    assert!(s.sonars[..3].iter().all(|r| r.no_echo && r.range_m == 10.0));
    assert!(!s.sonars[3].no_echo && s.sonars[3].range_m == 9.5);
    assert!(!s.sonars[4].no_echo && s.sonars[4].range_m == 0.0);
}

#[test]
fn comments_blank_lines_and_bearing_wrap() {
    assert_eq!(parse_line("").unwrap(), None);
    assert_eq!(parse_line("   \t ").unwrap(), None);
    assert_eq!(parse_line("# t_s r1 ...").unwrap(), None);
    let a = parse_line("1.5 - - 2 - - - 3 0.25 # trailing comment")
        .unwrap()
        .unwrap();
    assert_eq!(a.goal_bearing_rad, 0.25);
    let b = parse_line("1.5 - - 2 - - - 3 6.5").unwrap().unwrap();
    assert!((b.goal_bearing_rad - (6.5 - 2.0 * core::f64::consts::PI)).abs() < 1e-12);
    // Line numbers count comments and blank lines.
    let e = error("# header\n\n0 - - - - - - 3 0\n0.01 - - - - - 3 0\n");
    assert_eq!(e.line, 4);
    // The first tick is 0.01 s long; later ones the difference of the times.
    let t = ticks("5 - - - - - - 3 0\n5.5 - - - - - - 3 0\n").unwrap();
    assert_eq!(t.len(), 2);
}

#[test]
fn a_malformed_line_is_named_by_its_number() {
    // The sample with its 100th data line cut short: the error names its line in the file.
    let mut lines: Vec<&str> = SAMPLE.lines().collect();
    let header = lines.iter().take_while(|l| l.starts_with('#')).count();
    let n = header + 100;
    lines[n - 1] = "3.96 - - - - -";
    let bad = lines.join("\n");
    let e = error(&bad);
    assert_eq!(
        e,
        LineError {
            line: n,
            problem: Problem::FieldCount { got: 6 }
        }
    );
    let msg = e.to_string();
    assert!(
        msg.starts_with(&format!("line {n}: 6 fields, expected 9")),
        "{msg}"
    );
    assert!(
        msg.contains("t_s r1 r2 r3 r4 r5 r6 goal_distance_m goal_bearing_rad"),
        "{msg}"
    );
    // The ticks before it were emitted.
    let mut seen = 0;
    assert!(run_log(&bad, |_| seen += 1).is_err());
    assert_eq!(seen, 99);
}

#[test]
fn every_kind_of_bad_value_is_refused_with_a_fix() {
    let cases: [(&str, &str); 12] = [
        (
            "0 - - x - - - 3 0",
            "r3 = \"x\" is not a number; write a decimal number such as 1.25 (or `-` / `inf` for no echo)",
        ),
        ("0 - - nan - - - 3 0", "r3 = \"nan\" is not finite"),
        ("0 - - NaN - - - 3 0", "r3 = \"NaN\" is not finite"),
        (
            "0 - - -1 - - - 3 0",
            "r3 = -1 is negative; distances are >= 0 m (write `-` for no echo)",
        ),
        ("0 - - -inf - - - 3 0", "r3 = -inf is negative"),
        (
            "inf - - - - - - 3 0",
            "t_s = \"inf\" is not finite; write a finite number",
        ),
        ("nan - - - - - - 3 0", "t_s = \"nan\" is not finite"),
        (
            "0 - - - - - - inf 0",
            "goal_distance_m = \"inf\" is not finite",
        ),
        ("0 - - - - - - -2 0", "goal_distance_m = -2 is negative"),
        (
            "0 - - - - - - 3 nan",
            "goal_bearing_rad = \"nan\" is not finite",
        ),
        ("0 - - - - - - 3 0 7", "10 fields, expected 9"),
        ("0,1 - - - - - - 3 0", "t_s = \"0,1\" is not a number"),
    ];
    for (line, want) in cases {
        let e = error(&format!("# header\n{line}\n"));
        assert_eq!(e.line, 2, "{line}");
        let msg = e.to_string();
        assert!(msg.starts_with(&format!("line 2: {want}")), "{line}: {msg}");
    }
    // Time must increase; a tick the drive refuses (longer than 1000 s) is named too.
    let e = error("1 - - - - - - 3 0\n1 - - - - - - 3 0\n");
    assert_eq!(
        e.to_string(),
        "line 2: t_s = 1 is not after the previous line's 1; times must increase strictly \
         (remove the repeated or out-of-order line)"
    );
    let e = error("0 - - - - - - 3 0\n0.5 - - - - - - 3 0\n0.2 - - - - - - 3 0\n");
    assert_eq!(e.line, 3);
    let e = error("0 - - - - - - 3 0\n5000 - - - - - - 3 0\n");
    assert!(matches!(e.problem, Problem::Drive(_)), "{e}");
    assert!(
        e.to_string()
            .starts_with("line 2: the drive refused the tick: dt_s = 5000"),
        "{e}"
    );
}

#[test]
fn a_refused_line_changes_nothing() {
    let mut robot = RobotLoop::thesis().unwrap();
    let first = robot.line(1, "0 - 1.2 1.0 - - - 3 0").unwrap().unwrap();
    assert!(robot.line(2, "0 - - - - - - 3 0").is_err());
    assert!(robot.line(3, "0.01 - - nan - - - 3 0").is_err());
    assert_eq!(robot.steer_rad(), first.steer_rad);
    // The next good line continues from the first one's time and wheel angles.
    let next = robot.line(4, "0.01 - 1.2 1.0 - - - 3 0").unwrap().unwrap();
    assert_eq!(next, WheelTick { t_s: 0.01, ..first });
}

/// The largest wheel-angle rate of a run \[rad/s\].
fn peak_steer_rate(t: &[WheelTick]) -> f64 {
    t.windows(2)
        .flat_map(|w| {
            let dt = w[1].t_s - w[0].t_s;
            (0..4).map(move |i| (w[1].steer_rad[i] - w[0].steer_rad[i]).abs() / dt)
        })
        .fold(0.0, f64::max)
}

#[test]
fn the_physical_loop_ramps_the_speed_and_turns_the_wheels_at_the_motors_rate() {
    let mut physical = Vec::new();
    run_log_on(RobotLoop::physical().unwrap(), SAMPLE, |t| {
        physical.push(*t);
    })
    .unwrap();
    let idealised = ticks(SAMPLE).unwrap();
    assert_eq!(physical.len(), 300);
    // 1 m/s^2: 0.01 m/s after the first 10 ms tick, 0.05 m/s after the next 40 ms one, on
    // 0.2 m wheels (the idealised loop: move to goal's 0.86 m/s at once).
    for (k, spin) in [(0, 0.05), (1, 0.25), (2, 0.45)] {
        assert!(
            physical[k]
                .spin_radps
                .iter()
                .all(|w| (w - spin).abs() < 1e-12),
            "{}",
            physical[k]
        );
    }
    assert!((idealised[0].spin_radps[0] - 4.3).abs() < 1e-9);
    // Steering motors of 3 rad/s: no wheel turns faster (measured 1.52 rad/s with the command
    // filter); the idealised loop turns them at up to 8.7 rad/s.
    let (p, i) = (peak_steer_rate(&physical), peak_steer_rate(&idealised));
    assert!(p <= 3.0 + 1e-9 && p > 1.0, "physical {p} rad/s");
    assert!(i > 8.0, "idealised {i} rad/s");
    // Both turn away from the obstacle ahead-left: every wheel right on some ticks.
    assert!(
        physical
            .iter()
            .any(|w| w.steer_rad.iter().all(|&b| b < -0.1))
    );
}
