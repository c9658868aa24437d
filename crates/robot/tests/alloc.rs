//! The drives' `step` does not allocate (a counting global allocator, per thread).

use braitenberg_robot::{
    BodyTwist, CarLike, DifferentialDrive, Drive, DriveCommand, FourWheelSteer,
};
use braitenberg_test_support::{CountingAllocator, allocations_during};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

#[test]
fn step_never_allocates() {
    let mut four = FourWheelSteer::thesis();
    let mut diff = DifferentialDrive::default();
    let mut car = CarLike::default();
    let n = allocations_during(|| {
        for k in 0..10_000u32 {
            let p = f64::from(k) * 1e-3;
            let steer = DriveCommand::Steer {
                speed_mps: 0.5,
                beta_1_rad: p.sin(),
                beta_2_rad: p.cos() - 0.5,
            };
            let twist = DriveCommand::Twist(BodyTwist::new(0.5, 0.0, p.sin()));
            let eta = DriveCommand::SteerEta {
                eta_per_s: 1.0,
                beta_1_rad: p.sin(),
                beta_2_rad: 0.2,
            };
            four.step(&steer, 0.01).unwrap();
            four.step(&twist, 0.01).unwrap();
            four.step(&eta, 0.01).unwrap();
            diff.step(&twist, 0.01).unwrap();
            car.step(&steer, 0.01).unwrap();
            car.step(&twist, 0.01).unwrap();
        }
    });
    assert_eq!(n, 0);
}
