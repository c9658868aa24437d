//! A `#![no_std]` staticlib that runs the thesis's control on a microcontroller's terms:
//!
//! - [`avoid_obstacle_steer`]: table 3-1 alone with braitenberg-fuzzy on fixed scratch (no
//!   allocator needed);
//! - [`thesis_control_tick`]: one full control tick with braitenberg-control and
//!   braitenberg-robot: six sonar ranges and the goal's distance and bearing → avoid obstacle +
//!   move to goal → adder → steering → inverse kinematics → four wheel angles and spin rates.
//!
//! Building it fails (E0152, duplicate `panic_impl`) if anything in the dependency tree links
//! std; on `thumbv7em-none-eabihf` there is no std to link.
#![no_std]

extern crate alloc;

use alloc::boxed::Box;
use alloc::vec;
use core::alloc::{GlobalAlloc, Layout};
use core::cell::UnsafeCell;
use core::panic::PanicInfo;
use core::sync::atomic::{AtomicUsize, Ordering};

use braitenberg_control::behaviors::{AvoidObstacle, MoveToGoal};
use braitenberg_control::coordination::Adder;
use braitenberg_control::robot::{ChassisGeometry, DriveCommand, Posture};
use braitenberg_control::{
    ControlStack, FixedGains, GoalView, Perception, SonarReading, Steering, TickEvents,
};
use braitenberg_fuzzy::{FixedScratch, FuzzySystem, thesis};

#[panic_handler]
fn panic(_info: &PanicInfo<'_>) -> ! {
    loop {}
}

/// A bump allocator over a static arena that starts again when every block is freed (the
/// control stack is built, ticked and dropped inside one call).
struct Arena {
    next: AtomicUsize,
    live: AtomicUsize,
    memory: UnsafeCell<[u8; ARENA_BYTES]>,
}

const ARENA_BYTES: usize = 256 * 1024;

// SAFETY: blocks are handed out by atomic bumps; no two callers get overlapping blocks.
unsafe impl Sync for Arena {}

// SAFETY: every block is inside the arena, aligned as asked, and never handed out twice while
// live (the bump pointer goes back to 0 only when no block is live).
unsafe impl GlobalAlloc for Arena {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let base = self.memory.get() as usize;
        let mut start = 0;
        let claimed = self
            .next
            .fetch_update(Ordering::AcqRel, Ordering::Acquire, |next| {
                start = (base + next).next_multiple_of(layout.align()) - base;
                let end = start.checked_add(layout.size())?;
                (end <= ARENA_BYTES).then_some(end)
            });
        if claimed.is_err() {
            return core::ptr::null_mut();
        }
        self.live.fetch_add(1, Ordering::AcqRel);
        (base + start) as *mut u8
    }

    unsafe fn dealloc(&self, _ptr: *mut u8, _layout: Layout) {
        if self.live.fetch_sub(1, Ordering::AcqRel) == 1 {
            self.next.store(0, Ordering::Release);
        }
    }
}

#[global_allocator]
static ALLOCATOR: Arena = Arena {
    next: AtomicUsize::new(0),
    live: AtomicUsize::new(0),
    memory: UnsafeCell::new([0; ARENA_BYTES]),
};

/// Steer angle [rad] for six sonar ranges [m] (left to right), or NaN on error.
///
/// # Safety
/// `ranges` must point to six readable `f32`s.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn avoid_obstacle_steer(ranges: *const f32) -> f32 {
    // SAFETY: the caller promises six readable floats.
    let inputs = unsafe { core::slice::from_raw_parts(ranges, 6) };
    let Ok(system) = FuzzySystem::new(thesis::f32::DEFINITIONS.obstacle_avoidance.clone()) else {
        return f32::NAN;
    };
    let mut scratch = FixedScratch::<f32, 96, 32, 8, 1>::new();
    let mut out = [0.0f32];
    match system.evaluate(inputs, &mut scratch, &mut out) {
        Ok(()) => out[0],
        Err(_) => f32::NAN,
    }
}

/// One thesis control tick: six sonar ranges [m] (left to right; 10 m = no echo), the goal's
/// distance [m] and bearing [rad, counter-clockwise], the tick length [s] → `wheels[0..4]`
/// steer angles [rad] and `wheels[4..8]` spin rates [rad/s] of the table 5-1 robot. Returns 0,
/// or -1 on an error (then `wheels` is untouched).
///
/// # Safety
/// `ranges` must point to six readable, aligned `f64`s and `wheels` to eight writable ones.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn thesis_control_tick(
    ranges: *const f64,
    goal_distance_m: f64,
    goal_bearing_rad: f64,
    dt_s: f64,
    wheels: *mut f64,
) -> i32 {
    // SAFETY: the caller promises six readable floats.
    let ranges = unsafe { &*ranges.cast::<[f64; 6]>() };
    let readings = ranges.map(|r| {
        if r >= 10.0 {
            SonarReading::none(10.0)
        } else {
            SonarReading::echo(r)
        }
    });
    let Ok(mut stack) = ControlStack::with_fixed_gains(
        vec![
            Box::new(AvoidObstacle::thesis()),
            Box::new(MoveToGoal::thesis_clear_ahead()),
        ],
        Box::new(Adder::thesis()),
        FixedGains::new(vec![2.0, 1.0]),
        Steering::BodyTwist,
    ) else {
        return -1;
    };
    let perception = Perception {
        t_s: 0.0,
        dt_s,
        posture: Posture::default(),
        speed_mps: 0.0,
        obstacle_sonars: &readings,
        obstacle_mounts: &[],
        wall_sonars: &[],
        wall_mounts: &[],
        goal: Some(GoalView {
            position_m: [0.0, 0.0],
            distance_m: goal_distance_m,
            bearing_rad: goal_bearing_rad,
        }),
        nearest_obstacle_body_m: None,
        previous_steer_rad: 0.0,
    };
    let out = stack.tick(perception, TickEvents::default());
    let DriveCommand::Twist(twist) = out.drive_command else {
        return -1;
    };
    let chassis = ChassisGeometry::thesis();
    let Ok(ik) = chassis.inverse_kinematics(&twist, &[0.0; 4], Some(dt_s)) else {
        return -1;
    };
    // SAFETY: the caller promises eight writable floats.
    let wheels = unsafe { core::slice::from_raw_parts_mut(wheels, 8) };
    for (i, w) in ik.wheels.iter().enumerate() {
        wheels[i] = w.steer_angle_rad;
        wheels[4 + i] = w.wheel_speed_radps;
    }
    0
}
