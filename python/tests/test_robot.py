"""braitenberg.robot: the thesis robot's kinematics, dynamics and drives, with real values.

Table 5-1: l = 0.21 m, r = 0.2 m, gamma = (0.69, 2.44, -2.44, -0.69) rad, frame 25 kg,
wheels 2 kg, so m = 33 kg and I = 25 * 0.21^2 / 2 + 4 * 2 * 0.21^2 = 0.90405 kg m^2.
"""

from __future__ import annotations

import copy
import math
import pickle

import numpy as np
import pytest

import braitenberg
from braitenberg import BraitenbergError, RobotError, RobotValueError
from braitenberg.robot import (
    BodyTwist,
    CarLike,
    Chassis,
    DifferentialDrive,
    FourWheelSteer,
    Posture,
    TickRecord,
    distribute_torque,
    integrate_arc,
    integrate_rk4,
    printed_even_distribution,
    wrap_angle,
)

L = 0.21
R = 0.2
GAMMA = np.array([0.69, 2.44, -2.44, -0.69])
POS = np.column_stack([L * np.cos(GAMMA), L * np.sin(GAMMA)])


def same_line(a, b, tol=1e-12):
    """Angles equal modulo pi (a wheel and its reverse)."""
    d = np.mod(np.asarray(a) - np.asarray(b), math.pi)
    return np.all((d < tol) | (math.pi - d < tol))


@pytest.fixture
def chassis():
    return Chassis.thesis()


def random_twists(n, seed=1):
    rng = np.random.default_rng(seed)
    return np.column_stack([
        rng.uniform(-1.5, 1.5, n), rng.uniform(-1.5, 1.5, n), rng.uniform(-4.0, 4.0, n)
    ])


# --- values ----------------------------------------------------------------------------------


def test_posture_and_twist_are_values():
    p = Posture(1.0, 2.0, 0.5)
    assert (p.x_m, p.y_m, p.heading_rad) == (1.0, 2.0, 0.5)
    assert p == Posture(1.0, 2.0, 0.5) and p != Posture(1.0, 2.0, 0.6)
    assert hash(p) == hash(Posture(1.0, 2.0, 0.5))
    assert hash(Posture(0.0, 0.0, 0.0)) == hash(Posture(-0.0, 0.0, 0.0))
    assert repr(p) == "Posture(x_m=1.0, y_m=2.0, heading_rad=0.5)"
    assert pickle.loads(pickle.dumps(p)) == p
    assert Posture() == Posture(0.0, 0.0, 0.0)
    t = BodyTwist(0.3, -0.2, 0.7)
    assert repr(t) == "BodyTwist(vx_mps=0.3, vy_mps=-0.2, yaw_rate_radps=0.7)"
    assert pickle.loads(pickle.dumps(t)) == t and copy.copy(t) == t
    assert {t: 1}[BodyTwist(0.3, -0.2, 0.7)] == 1
    assert t.scaled(2.0) == BodyTwist(0.6, -0.4, 1.4)
    np.testing.assert_array_equal(t.to_array(), [0.3, -0.2, 0.7])
    assert t.to_array().dtype == np.float64
    # Turning in place at 1 rad/s, the point 1 m ahead moves left at 1 m/s.
    assert BodyTwist(0, 0, 1).point_velocity(1.0, 0.0) == (0.0, 1.0)
    with pytest.raises(AttributeError):
        p.x_m = 3.0  # type: ignore[misc]


def test_posture_frame_helpers():
    p = Posture(0.0, 0.0, math.pi / 2)
    rate = p.world_rate(BodyTwist(1.0, 0.0, 0.0))
    np.testing.assert_allclose(rate, [0.0, 1.0, 0.0], atol=1e-15)
    r = Posture(0, 0, 0.3).rotation_matrix()
    assert r.shape == (3, 3) and r[2, 2] == 1.0  # printed 4.2 has 0 there
    np.testing.assert_allclose(r @ r.T, np.eye(3), atol=1e-15)
    x, y = Posture(1.0, 0.0, math.pi / 2).world_to_body(1.0, 1.0)
    assert abs(x - 1.0) < 1e-12 and abs(y) < 1e-12
    assert Posture(0, 0, 7.0).wrapped().heading_rad == pytest.approx(7.0 - 2 * math.pi)
    assert wrap_angle(math.pi) == -math.pi and wrap_angle(0.5) == 0.5


def test_icr_of_twist():
    icr = BodyTwist(1.0, 0.0, 1.0).icr()
    assert (icr.kind, icr.x_m, icr.y_m, icr.direction_rad) == ("point", 0.0, 1.0, None)
    icr = BodyTwist(0.0, 1.0, 0.0).icr()
    assert icr.kind == "at_infinity" and icr.direction_rad == pytest.approx(math.pi / 2)
    assert BodyTwist().icr().kind == "undetermined" and BodyTwist().icr().x_m is None
    assert repr(BodyTwist(1.0, -1.0, 1.0).icr()) == "Icr(kind='point', x_m=1.0, y_m=1.0)"


# --- chassis ---------------------------------------------------------------------------------


def test_thesis_chassis_properties(chassis):
    np.testing.assert_array_equal(chassis.mount_distances_m, [L] * 4)
    np.testing.assert_array_equal(chassis.mount_angles_rad, GAMMA)
    np.testing.assert_array_equal(chassis.radii_m, [R] * 4)
    np.testing.assert_array_equal(chassis.wheel_masses_kg, [2.0] * 4)
    np.testing.assert_allclose(chassis.spin_inertias_kgm2, [0.04] * 4, rtol=1e-15)
    np.testing.assert_allclose(chassis.wheel_positions_m, POS, atol=1e-15)
    assert chassis.wheel_positions_m.shape == (4, 2)
    assert chassis.frame_mass_kg == 25.0 and chassis.total_mass_kg == 33.0
    assert chassis.frame_yaw_inertia_kgm2 == pytest.approx(25 * L * L / 2)
    assert chassis.yaw_inertia_kgm2 == pytest.approx(0.90405)
    assert chassis.reference_length_m == L
    np.testing.assert_allclose(np.diag(chassis.mass_matrix()), [33.0, 33.0, 0.90405])
    assert chassis == Chassis() and chassis == Chassis.thesis()


def test_configuration_round_trips(chassis):
    assert Chassis.from_dict(chassis.to_dict()) == chassis
    assert Chassis.from_toml(chassis.to_toml()) == chassis
    assert Chassis.from_json(chassis.to_json(indent=2)) == chassis
    assert Chassis.from_json(chassis.to_json(indent=-1)) == chassis  # as json.dumps takes it
    with pytest.raises(TypeError, match="indent must be an int or a str"):
        chassis.to_json(indent=2.5)
    assert pickle.loads(pickle.dumps(chassis)) == chassis
    cfg = chassis.to_dict()
    cfg["frame_mass_kg"] = 12.0
    assert Chassis(cfg).total_mass_kg == 20.0


RECT_TOML = """
frame_mass_kg = 40.0
frame_yaw_inertia_kgm2 = 1.5

[[wheels]]
mount_distance_m = 0.5
mount_angle_rad = 0.6435011087932844
radius_m = 0.1
mass_kg = 1.0
max_speed_radps = 30.0
[wheels.steer]
min_rad = -3.0
max_rad = 3.0
max_rate_radps = 6.0

[[wheels]]
mount_distance_m = 0.5
mount_angle_rad = 2.498091544796509
radius_m = 0.1
mass_kg = 1.0

[[wheels]]
mount_distance_m = 0.5
mount_angle_rad = -2.498091544796509
radius_m = 0.1
mass_kg = 1.0

[[wheels]]
mount_distance_m = 0.5
mount_angle_rad = -0.6435011087932844
radius_m = 0.1
mass_kg = 1.0
"""


def test_custom_rectangle_from_toml():
    # A 0.8 m x 0.6 m rectangle: l = 0.5 m, gamma = atan2(0.3, 0.4).
    c = Chassis.from_toml(RECT_TOML)
    np.testing.assert_allclose(c.wheel_positions_m[0], [0.4, 0.3], atol=1e-12)
    assert c.frame_yaw_inertia_kgm2 == 1.5
    np.testing.assert_allclose(c.spin_inertias_kgm2, [0.005] * 4)  # m r^2 / 2
    assert c.to_dict()["wheels"][0]["steer"]["max_rate_radps"] == 6.0
    # Rectangle: the printed 4.5/4.6 need clockwise numbering, the exact form does not care.
    b = c.wheel_angles_from_pair(0.0, 0.0)
    np.testing.assert_allclose(b, 0.0, atol=1e-15)


def test_exact_beta_3_4_put_every_axle_through_the_icr(chassis):
    for b1, b2 in [(0.4, -0.2), (0.1, 0.5), (-0.7, 0.2), (1.2, -1.0)]:
        icr = chassis.icr(b1, b2)
        assert icr.kind == "point"
        geo = chassis.icr_geometric(b1, b2)
        assert geo.x_m == pytest.approx(icr.x_m, abs=1e-12)
        assert geo.y_m == pytest.approx(icr.y_m, abs=1e-12)
        betas = chassis.wheel_angles_from_pair(b1, b2)
        assert betas.shape == (4,) and betas[0] == b1 and betas[1] == b2
        assert np.all(betas[2:] >= -math.pi / 2) and np.all(betas[2:] < math.pi / 2)
        u = np.column_stack([np.cos(betas), np.sin(betas)])
        # The ICR lies on every axle line: no component along the rolling direction.
        along = np.einsum("ij,ij->i", np.array([icr.x_m, icr.y_m]) - POS, u)
        np.testing.assert_allclose(along, 0.0, atol=1e-12)
        # Sigma spans the null space of C1 (4.10 is printed correctly).
        np.testing.assert_allclose(chassis.c1(betas) @ chassis.sigma(b1, b2), 0.0, atol=1e-15)
        assert chassis.robot_type(betas) == (1, 2)
    # Parallel pair: translation, all four wheels parallel.
    assert chassis.icr(0.3, 0.3).kind == "at_infinity"
    np.testing.assert_allclose(chassis.wheel_angles_from_pair(0.3, 0.3), 0.3, atol=1e-12)


def test_printed_beta_3_4_and_rotation_angles(chassis):
    assert Chassis.printed_beta_3_4(0.0, 0.0, d14_m=0.3, d12_m=0.4) == (0.0, 0.0)
    assert Chassis.printed_beta_3_4(math.nan, 0.0, d14_m=0.3, d12_m=0.4) is None
    rot = chassis.rotation_in_place_angles()
    np.testing.assert_allclose(rot, [-0.8808, 0.8692, -0.8692, 0.8808], atol=1e-4)
    icr = chassis.icr(rot[0], rot[1])
    assert abs(icr.x_m) < 1e-12 and abs(icr.y_m) < 1e-12
    # The printed rule beta_2 = -beta_1 misses the centre by about 2.5 mm.
    off = chassis.icr(rot[0], -rot[0])
    assert 1e-4 < math.hypot(off.x_m, off.y_m) < 5e-3


def test_matrices_have_the_printed_shapes(chassis):
    a = [0.1, 0.2, -0.3, 0.4]
    assert chassis.j1(a).shape == (4, 3) and chassis.c1(a).shape == (4, 3)
    assert chassis.j1([0.0] * 4)[0, 2] == pytest.approx(L * math.sin(-0.69), abs=1e-15)
    np.testing.assert_array_equal(chassis.j2(), np.diag([R] * 4))
    e = chassis.e_matrix([0.0] * 4)
    assert e.shape == (3, 4) and e[0, 0] == pytest.approx(1 / R)
    n = chassis.sigma_derivative(0.1, 0.2)
    h = 1e-6
    fd = (chassis.sigma(0.1 + h, 0.2) - chassis.sigma(0.1 - h, 0.2)) / (2 * h)
    assert n.shape == (3, 2)
    np.testing.assert_allclose(n[:, 0], fd, atol=1e-9)
    s = chassis.sigma(0.0, 0.0)
    assert s[0] == pytest.approx(L * (math.cos(0.69) - math.cos(2.44)), abs=1e-15)


def test_pure_translation(chassis):
    for bearing in np.linspace(-1.4, 1.4, 15):
        v = 0.8
        ik = chassis.inverse_kinematics(BodyTwist(v * math.cos(bearing), v * math.sin(bearing), 0))
        np.testing.assert_allclose(ik.steer_angles_rad, bearing, atol=1e-12)  # all parallel
        np.testing.assert_allclose(ik.wheel_speeds_radps, v / R, rtol=1e-12)  # v / r
        assert not ik.held and ik.speed_scale == 1.0 and ik.reversed == (False,) * 4
    # Backward from straight wheels: no turn, negative spin.
    ik = chassis.inverse_kinematics((-1.0, 0.0, 0.0), [0.0] * 4)
    np.testing.assert_allclose(ik.steer_angles_rad, 0.0, atol=1e-12)
    np.testing.assert_allclose(ik.wheel_speeds_radps, -5.0, rtol=1e-12)


def test_rotation_in_place(chassis):
    w = 2.0
    ik = chassis.inverse_kinematics(BodyTwist(0.0, 0.0, w))
    assert same_line(ik.steer_angles_rad, chassis.rotation_in_place_angles())
    # Every contact point moves at w l; spin w l / r = 2.1 rad/s.
    np.testing.assert_allclose(np.abs(ik.wheel_speeds_radps), w * L / R, rtol=1e-12)
    robot = FourWheelSteer.thesis()
    rec = robot.step(BodyTwist(0.0, 0.0, 1.0), 0.1)
    assert rec.posture.heading_rad == pytest.approx(0.1, abs=1e-12)
    assert abs(rec.posture.x_m) < 1e-15 and abs(rec.posture.y_m) < 1e-15
    np.testing.assert_allclose(np.abs(rec.wheel_speeds_radps), 1.05, rtol=1e-12)


def test_desaturation_keeps_the_icr():
    cfg = Chassis.thesis().to_dict()
    for w in cfg["wheels"]:
        w["max_speed_radps"] = 2.0
    limited = Chassis(cfg)
    t = BodyTwist(1.0, 0.2, 0.5)
    ik = limited.inverse_kinematics(t)
    free = Chassis.thesis().inverse_kinematics(t)
    assert np.abs(ik.wheel_speeds_radps).max() == pytest.approx(2.0)
    assert 0.0 < ik.speed_scale < 1.0
    np.testing.assert_allclose(ik.twist.to_array(), t.to_array() * ik.speed_scale, rtol=1e-12)
    np.testing.assert_array_equal(ik.steer_angles_rad, free.steer_angles_rad)  # same ICR


def test_steer_rate_limit_moves_gradually():
    cfg = Chassis.thesis().to_dict()
    for w in cfg["wheels"]:
        w["steer"] = {"max_rate_radps": 1.0}
    slow = Chassis(cfg)
    b = math.pi / 4
    t = (math.cos(b), math.sin(b), 0.0)
    ik = slow.inverse_kinematics(t, [0.0] * 4, dt_s=0.1)
    assert ik.steer_rate_limited
    np.testing.assert_allclose(ik.steer_angles_rad, 0.1, rtol=1e-12)  # 1 rad/s for 0.1 s
    # Cosine compensation: each wheel rolls at cos(b - 0.1) of the commanded speed.
    np.testing.assert_allclose(ik.wheel_speeds_radps, math.cos(b - 0.1) / R, rtol=1e-12)
    assert not slow.inverse_kinematics(t, [0.0] * 4).steer_rate_limited  # no dt_s: no limit
    robot = FourWheelSteer(slow)
    angles = [robot.step(BodyTwist(*t), 0.1).steer_angles_rad[0] for _ in range(10)]
    np.testing.assert_allclose(angles[:7], 0.1 * np.arange(1, 8), rtol=1e-12)
    assert angles[-1] == pytest.approx(b)


def test_tick_record_fields():
    rec = FourWheelSteer.thesis().step(("steer", 0.5, 0.3, 0.3), 0.1)
    d = rec.to_dict()
    assert d["dt_s"] == 0.1 and d["wheel_count"] == 4
    assert d["posture"]["x_m"] == rec.posture.x_m
    assert list(d["wheel_speeds_radps"]) == rec.wheel_speeds_radps.tolist()
    assert rec.icr.kind == "at_infinity" and rec.icr.direction_rad == pytest.approx(0.3)
    assert rec.speed_scale == 1.0 and rec.slip_residual_mps < 1e-12
    assert not (rec.steer_rate_limited or rec.steer_saturated or rec.torque_saturated)
    np.testing.assert_allclose(rec.wheel_speeds_radps, 2.5, rtol=1e-12)  # 0.5 m/s / 0.2 m
    assert repr(rec).startswith("TickRecord(dt_s=0.1, posture=Posture(")


def test_zero_twist_holds_the_angles(chassis):
    prev = [0.1, -0.2, 0.3, 0.4]
    ik = chassis.inverse_kinematics(BodyTwist(), prev)
    assert ik.held
    np.testing.assert_array_equal(ik.steer_angles_rad, prev)
    np.testing.assert_array_equal(ik.wheel_speeds_radps, 0.0)


def test_ik_then_fk_returns_the_twist(chassis):
    twists = random_twists(500)
    for t in twists[:50]:
        ik = chassis.inverse_kinematics(BodyTwist(*t))
        back, residual = chassis.forward_kinematics(ik.steer_angles_rad, ik.wheel_speeds_radps)
        np.testing.assert_allclose(back.to_array(), t, atol=1e-12)
        assert residual < 1e-12
        assert chassis.slip_residual_mps(ik.steer_angles_rad, back) < 1e-12
        np.testing.assert_allclose(
            chassis.spin_rates(ik.steer_angles_rad, t), ik.wheel_speeds_radps, atol=1e-12
        )
    angles, speeds = chassis.inverse_kinematics_array(twists)
    assert angles.shape == (500, 4) and speeds.shape == (500, 4)
    assert angles.dtype == np.float64 and speeds.dtype == np.float64
    # Shortest steering from straight wheels: never more than a quarter turn.
    assert np.all(np.abs(angles) <= math.pi / 2 + 1e-12)
    back, residuals = chassis.forward_kinematics_array(angles, speeds)
    assert back.shape == (500, 3) and residuals.shape == (500,)
    np.testing.assert_allclose(back, twists, atol=1e-12)
    assert residuals.max() < 1e-12
    # The array version is the per-sample function, row by row.
    ik = chassis.inverse_kinematics(BodyTwist(*twists[7]))
    np.testing.assert_array_equal(angles[7], ik.steer_angles_rad)
    np.testing.assert_array_equal(speeds[7], ik.wheel_speeds_radps)


def test_arrays_accept_lists_ints_and_strided_views(chassis):
    twists = random_twists(20, seed=5)
    a, s = chassis.inverse_kinematics_array(twists)
    wide = np.zeros((20, 6))
    wide[:, ::2] = twists  # a non-contiguous view
    a2, s2 = chassis.inverse_kinematics_array(wide[:, ::2])
    np.testing.assert_array_equal(a, a2)
    np.testing.assert_array_equal(s, s2)
    a3, _ = chassis.inverse_kinematics_array(twists.tolist())
    np.testing.assert_array_equal(a, a3)
    a4, s4 = chassis.inverse_kinematics_array(np.array([[1, 0, 0]]))
    np.testing.assert_allclose(s4, [[5.0] * 4])
    a5, s5 = chassis.inverse_kinematics_array(np.empty((0, 3)))
    assert a5.shape == (0, 4) and s5.shape == (0, 4)


def test_pair_motion_and_eta(chassis):
    unit, eta_per_mps, degenerate = chassis.pair_motion(0.0, 0.0)
    assert unit.vx_mps == pytest.approx(1.0) and not degenerate
    s = chassis.sigma(0.0, 0.0)
    assert eta_per_mps == pytest.approx(1.0 / s[0])
    assert chassis.eta_of(0.0, 0.0, twist=BodyTwist(2 * s[0], 0, 0)) == pytest.approx(2.0)
    # Sideways translation: Sigma nearly vanishes, the motion does not.
    unit, _, _ = chassis.pair_motion(math.pi / 2, math.pi / 2)
    assert unit.vy_mps == pytest.approx(1.0, abs=1e-9)
    assert chassis.contact_heading(0, BodyTwist(0.0, 1.0, 0.0)) == pytest.approx(math.pi / 2)
    assert chassis.contact_heading(2, BodyTwist()) is None
    v = chassis.wheel_velocities(BodyTwist(1.0, 0.0, 0.0))
    assert v.shape == (4, 2)
    np.testing.assert_array_equal(v, [[1.0, 0.0]] * 4)
    np.testing.assert_allclose(
        chassis.posture_rate(Posture(0, 0, math.pi / 2), BodyTwist(1, 0, 0)), [0, 1, 0],
        atol=1e-15,
    )


# --- dynamics --------------------------------------------------------------------------------


def test_computed_torque_with_the_even_distribution(chassis):
    sx = chassis.sigma(0.0, 0.0)[0]
    # Straight ahead: h1 = (m + 4 I_w / r^2) Sigma_x^2 with I_w / r^2 = 1 kg.
    assert chassis.h1(0.0, 0.0) == pytest.approx(37.0 * sx * sx, rel=1e-12)
    a = chassis.effort_coefficients(0.0, 0.0)
    np.testing.assert_allclose(a, sx / R, rtol=1e-12)
    assert chassis.phi1(0.2, 0.2).shape == (2,)
    effort = chassis.drive_effort(0.0, 0.0, eta=1.0, eta_dot=2.0)
    assert effort == pytest.approx(2.0 * chassis.h1(0.0, 0.0), rel=1e-12)
    torques, saturated = chassis.computed_torques(0.0, 0.0, eta=1.0, eta_dot=1.0)
    assert torques.shape == (4,) and not saturated
    assert a @ torques == pytest.approx(chassis.h1(0.0, 0.0), rel=1e-9)
    np.testing.assert_allclose(torques, torques[0])  # even: equal magnitudes
    moving = chassis.drive_effort(0.3, 0.1, eta=1.0, eta_dot=0.0, zeta_radps=(0.5, -0.5))
    phi = chassis.phi1(0.3, 0.1)
    assert moving == pytest.approx(phi[0] * 0.5 - phi[1] * 0.5, rel=1e-12)
    mn, _ = chassis.computed_torques(0.3, 0.1, eta=1.0, eta_dot=1.0, distribution="minimum_norm")
    a = chassis.effort_coefficients(0.3, 0.1)
    assert a @ mn == pytest.approx(chassis.h1(0.3, 0.1), rel=1e-9)


def test_distribution_where_the_printed_form_is_0_over_0():
    # Rotation in place: front wheels roll backward, sum a = 0.
    a = [-2.0, 2.0, 2.0, -2.0]
    torques, saturated = distribute_torque(a, 8.0)
    np.testing.assert_array_equal(torques, [-1.0, 1.0, 1.0, -1.0])
    assert not saturated
    assert printed_even_distribution(a, 8.0) is None
    np.testing.assert_array_equal(printed_even_distribution([1.0] * 4, 8.0), [2.0] * 4)
    torques, saturated = distribute_torque(a, 8.0, max_torque_nm=0.5)
    np.testing.assert_array_equal(torques, [-0.5, 0.5, 0.5, -0.5])
    assert saturated
    torques, saturated = distribute_torque(a, 8.0, max_torque_nm=[None, 0.25, None, None])
    np.testing.assert_array_equal(torques, [-0.25, 0.25, 0.25, -0.25])
    # Least squares, a L / |a|^2, against equal magnitudes L / sum |a|.
    torques, _ = distribute_torque([1.0, 2.0, 2.0, 1.0], 10.0, distribution="minimum_norm")
    np.testing.assert_allclose(torques, [1.0, 2.0, 2.0, 1.0], rtol=1e-15)
    torques, _ = distribute_torque([1.0, 2.0, 2.0, 1.0], 10.0)
    np.testing.assert_allclose(torques, [10.0 / 6.0] * 4, rtol=1e-15)


def test_tick_torques_and_power():
    robot = FourWheelSteer.thesis()
    # From rest to 0.5 m/s straight ahead in one 0.1 s tick: F = m a plus wheel inertia.
    rec = robot.step(("twist", 0.5, 0.0, 0.0), 0.1)
    acc = 5.0
    # sum tau_i phi_dot_i / v = m a + 4 I_w phi_ddot / r = (33 + 4) a.
    np.testing.assert_allclose(rec.wheel_torques_nm, 37.0 * acc * R / 4, rtol=1e-12)
    assert rec.power_w == pytest.approx(float(rec.wheel_torques_nm @ rec.wheel_speeds_radps))
    assert rec.effort_nm is not None and rec.eta is not None
    rec = robot.step(("twist", 0.5, 0.0, 0.0), 0.1)  # constant speed: no torque
    np.testing.assert_allclose(rec.wheel_torques_nm, 0.0, atol=1e-9)


# --- integration -----------------------------------------------------------------------------


def test_integrators():
    # Half a turn at 1 m/s on a 1 m radius ends 2 m to the left, facing back.
    p = integrate_arc(Posture(), BodyTwist(1.0, 0.0, 1.0), math.pi)
    assert abs(p.x_m) < 1e-12 and p.y_m == pytest.approx(2.0, abs=1e-12)
    assert abs(abs(p.heading_rad) - math.pi) < 1e-12
    q = integrate_rk4((0.0, 0.0, 0.0), BodyTwist(1.0, 0.0, 0.0), 1.0)
    assert q == Posture(1.0, 0.0, 0.0)
    # RK4 of a constant twist follows the arc closely over small steps.
    a = b = Posture(1.0, -2.0, 0.3)
    t = BodyTwist(0.8, 0.2, 0.9)
    for _ in range(100):
        a = integrate_arc(a, t, 0.01)
        b = integrate_rk4(b, t, 0.01)
    assert abs(a.x_m - b.x_m) < 1e-9 and abs(a.heading_rad - b.heading_rad) < 1e-9
    # A twist that depends on time: vx = t over one second moves 1/2 m.
    seen = []

    def twist_at(t_s, posture):
        seen.append((t_s, posture))
        return (t_s, 0.0, 0.0)

    c = integrate_rk4(Posture(), twist_at, 1.0)
    assert c.x_m == pytest.approx(0.5, abs=1e-15)
    assert [s[0] for s in seen] == [0.0, 0.5, 0.5, 1.0]
    assert isinstance(seen[1][1], Posture)


def test_rk4_callable_errors_propagate():
    def boom(t_s, posture):
        raise KeyError("boom")

    with pytest.raises(KeyError):
        integrate_rk4(Posture(), boom, 0.1)
    with pytest.raises(RobotValueError) as e:
        integrate_rk4(Posture(), lambda t, p: BodyTwist(math.nan, 0, 0), 0.1)
    assert e.value.kind == "non_finite"
    with pytest.raises(RobotValueError):
        integrate_rk4(Posture(), lambda t, p: "fast", 0.1)


# --- drives ----------------------------------------------------------------------------------


def test_constant_steering_traces_a_circle_of_the_predicted_radius():
    chassis = Chassis.thesis()
    b1, b2 = 0.4, -0.2
    icr = chassis.icr(b1, b2)
    radius = math.hypot(icr.x_m, icr.y_m)  # of the body origin, about 0.652 m
    robot = FourWheelSteer.thesis()
    n = 400
    out = robot.run(np.tile([0.5, b1, b2], (n, 1)), 0.02, kind="steer")
    # The ICR is fixed in the body and the body starts at the origin facing +x, so the
    # circle's centre in the world is the body-frame ICR.
    r = np.hypot(out["x_m"] - icr.x_m, out["y_m"] - icr.y_m)
    np.testing.assert_allclose(r, radius, atol=1e-10)
    # The predicted radius from the twist, |v| / |w|.
    v = np.hypot(out["vx_mps"], out["vy_mps"])
    np.testing.assert_allclose(v / np.abs(out["yaw_rate_radps"]), radius, rtol=1e-10)
    # Wheels 1 and 2 take the commanded pair, 3 and 4 follow the ICR (up to reversal).
    steer = out["steer_angles_rad"]
    assert same_line(steer[:, 0], b1) and same_line(steer[:, 1], b2)
    assert same_line(steer[-1, 2:], chassis.wheel_angles_from_pair(b1, b2)[2:])
    # The fastest wheel moves at the commanded 0.5 m/s.
    np.testing.assert_allclose(np.abs(out["wheel_speeds_radps"]).max(axis=1) * R, 0.5)
    assert out["slip_residual_mps"].max() < 1e-12
    # The drive's state is the last row.
    p = robot.posture
    assert (p.x_m, p.y_m) == (out["x_m"][-1], out["y_m"][-1])
    np.testing.assert_allclose(out["time_s"], 0.02 * np.arange(1, n + 1))


def test_run_equals_step_by_step():
    cmds = np.column_stack([
        np.full(50, 0.4), np.linspace(-0.5, 0.5, 50), np.linspace(0.3, -0.3, 50)
    ])
    a, b = FourWheelSteer.thesis(), FourWheelSteer.thesis()
    out = a.run(cmds, 0.05, kind="steer")
    for k, (speed, b1, b2) in enumerate(cmds):
        rec = b.step(("steer", speed, b1, b2), 0.05)
        assert isinstance(rec, TickRecord)
        assert rec.posture == Posture(out["x_m"][k], out["y_m"][k], out["heading_rad"][k])
        np.testing.assert_array_equal(rec.steer_angles_rad, out["steer_angles_rad"][k])
        np.testing.assert_array_equal(rec.wheel_speeds_radps, out["wheel_speeds_radps"][k])
        np.testing.assert_array_equal(rec.wheel_torques_nm, out["wheel_torques_nm"][k])
        assert rec.power_w == out["power_w"][k]
        assert (rec.eta if rec.eta is not None else math.nan) == pytest.approx(
            out["eta"][k], nan_ok=True
        )
    assert a.posture == b.posture


def test_run_shapes_and_dtypes():
    out = FourWheelSteer.thesis().run(random_twists(30) * 0.3, 0.01)
    for key in ("time_s", "x_m", "y_m", "heading_rad", "vx_mps", "vy_mps", "yaw_rate_radps",
                "eta", "effort_nm", "power_w", "speed_scale", "slip_residual_mps"):
        assert out[key].shape == (30,) and out[key].dtype == np.float64, key
    for key in ("steer_angles_rad", "wheel_speeds_radps", "wheel_torques_nm"):
        assert out[key].shape == (30, 4) and out[key].dtype == np.float64, key
    for key in ("steer_rate_limited", "steer_saturated", "torque_saturated"):
        assert out[key].shape == (30,) and out[key].dtype == np.bool_, key
    assert np.all(out["wheel_count"] == 4)


def test_steer_eta_is_4_11_verbatim():
    robot = FourWheelSteer.thesis()
    rec = robot.step(("steer_eta", 2.0, 0.0, 0.0), 0.1)
    sx = Chassis.thesis().sigma(0.0, 0.0)[0]
    assert rec.twist.vx_mps == pytest.approx(2.0 * sx, rel=1e-12)
    assert rec.eta == pytest.approx(2.0, rel=1e-12)


def test_differential_drive():
    d = DifferentialDrive()
    rec = d.step(BodyTwist(1.0, 0.0, 1.0), 0.01)
    # left (1 - 0.21) / 0.2, right (1 + 0.21) / 0.2
    assert rec.wheel_count == 2
    np.testing.assert_allclose(rec.wheel_speeds_radps, [3.95, 6.05, 0.0, 0.0], rtol=1e-12)
    assert rec.eta is None and rec.effort_nm is None
    assert d.name == "DifferentialDrive" and d.config["track_m"] == 0.42
    wide = DifferentialDrive({"track_m": 1.0})
    rec = wide.step(("twist", 1.0, 0.0, 1.0), 0.01)
    np.testing.assert_allclose(rec.wheel_speeds_radps[:2], [2.5, 7.5], rtol=1e-12)
    angles, speeds = wide.wheels
    np.testing.assert_allclose(speeds, [2.5, 7.5, 0.0, 0.0], rtol=1e-12)


def test_car_like_circle():
    car = CarLike()
    delta = 0.3
    rec = car.step(("steer", 1.0, delta, 0.0), 0.01)
    assert rec.twist.yaw_rate_radps == pytest.approx(math.tan(delta) / 0.32, rel=1e-12)
    assert rec.steer_angles_rad[0] > delta > rec.steer_angles_rad[3]  # Ackermann
    left, right = car.ackermann_angles(delta)
    np.testing.assert_allclose(rec.steer_angles_rad[[0, 3]], [left, right], rtol=1e-12)
    out = CarLike().run(np.tile([1.0, delta, 0.0], (300, 1)), 0.01, kind="steer")
    radius = 0.32 / math.tan(delta)  # rear-axle centre about (0, radius)
    np.testing.assert_allclose(np.hypot(out["x_m"], out["y_m"] - radius), radius, atol=1e-10)
    sat = CarLike().step(("steer", 1.0, 1.0, 0.0), 0.01)
    assert sat.steer_saturated  # beyond max_steer_rad 0.6: clamped and flagged
    assert CarLike({"wheelbase_m": 0.5}).config["wheelbase_m"] == 0.5


def test_drive_state_posture_and_copies():
    robot = FourWheelSteer(posture=Posture(1.0, 2.0, 7.0))
    assert robot.posture.heading_rad == pytest.approx(7.0 - 2 * math.pi)  # wrapped
    robot.posture = (0.0, 0.0, 0.5)
    assert robot.posture == Posture(0.0, 0.0, 0.5)
    twin = robot.copy()
    robot.step(BodyTwist(1.0, 0.0, 0.0), 1.0)
    assert twin.posture == Posture(0.0, 0.0, 0.5) and robot.posture != twin.posture
    assert copy.deepcopy(robot).posture == robot.posture
    robot.set_wheels([0.5] * 4, [0.0] * 4)
    angles, speeds = robot.wheels
    np.testing.assert_array_equal(angles, [0.5] * 4)
    assert robot.twist == BodyTwist(0.0, 0.0, 0.0)
    assert robot.chassis == Chassis.thesis()
    robot.integrator = "rk4"
    robot.distribution = "minimum_norm"
    assert (robot.integrator, robot.distribution) == ("rk4", "minimum_norm")
    assert repr(FourWheelSteer()).startswith("FourWheelSteer(posture=Posture(")


# --- errors ----------------------------------------------------------------------------------


def test_hierarchy():
    assert issubclass(RobotError, BraitenbergError)
    assert issubclass(RobotValueError, RobotError) and issubclass(RobotValueError, ValueError)
    assert not issubclass(RobotError, ValueError)
    for cls in (RobotError, RobotValueError):
        assert cls.__module__ == "braitenberg" and cls.__doc__
    assert braitenberg.robot.RobotError is RobotError


def wheel_config(**overrides):
    cfg = Chassis.thesis().to_dict()
    cfg["wheels"][0].update(overrides)
    return cfg


@pytest.mark.parametrize(
    "config, kind, attrs, words",
    [
        (wheel_config(radius_m=0.0), "invalid_wheel",
         {"wheel": "FrontLeft", "wheel_index": 0, "field": "radius_m", "value": 0.0},
         ["FrontLeft", "radius_m", "> 0"]),
        (wheel_config(mass_kg=math.nan), "invalid_wheel", {"field": "mass_kg"},
         ["mass_kg", "NaN"]),
        (wheel_config(steer={"min_rad": 1.0, "max_rad": -1.0}), "invalid_wheel",
         {"field": "steer.max_rad", "value": -1.0}, ["steer.max_rad"]),
        ({**Chassis.thesis().to_dict(), "frame_mass_kg": -1.0}, "invalid_parameter",
         {"field": "frame_mass_kg", "value": -1.0}, ["frame_mass_kg"]),
        (wheel_config(mount_angle_rad=-0.69), "coincident_wheels",
         {"first": "FrontLeft", "second": "FrontRight", "distance_m": 0.0,
          "min_distance_m": 1e-6}, ["FrontLeft", "FrontRight"]),
    ],
)
def test_bad_geometry(config, kind, attrs, words):
    with pytest.raises(RobotValueError) as e:
        Chassis(config)
    assert e.value.kind == kind
    for k, v in attrs.items():
        assert getattr(e.value, k) == v, k
    for w in words:
        assert w in str(e.value), w
    with pytest.raises(RobotValueError) as e2:
        Chassis.from_json(__import__("json").dumps(config))
    assert e2.value.kind == kind


def test_bad_configuration_text():
    with pytest.raises(RobotValueError) as e:
        Chassis.from_toml("frame_mass_kg = ")
    assert e.value.kind == "invalid_description"
    with pytest.raises(RobotValueError) as e:
        Chassis.from_dict({"frame_mass_kg": 25.0})
    assert e.value.kind == "invalid_description" and "wheels" in str(e.value)
    bad = RECT_TOML.replace("radius_m = 0.1", "radius_m = 0.0", 1)
    with pytest.raises(RobotValueError) as e:
        Chassis.from_toml(bad)
    assert (e.value.kind, e.value.field, e.value.wheel) == ("invalid_wheel", "radius_m",
                                                            "FrontLeft")
    with pytest.raises(RobotValueError) as e:
        CarLike({"wheelbase_m": math.nan})
    assert (e.value.kind, e.value.field) == ("invalid_parameter", "wheelbase_m")
    with pytest.raises(RobotValueError) as e:
        CarLike({"max_steer_rad": 2.0})
    assert e.value.field == "max_steer_rad"
    with pytest.raises(RobotValueError) as e:
        DifferentialDrive({"track": 1.0})
    assert e.value.kind == "invalid_argument" and "track_m" in str(e.value)


def test_bad_inputs_to_a_drive_leave_it_unchanged():
    robot = FourWheelSteer.thesis()
    robot.step(BodyTwist(0.5, 0.0, 0.2), 0.1)
    before = robot.posture
    cases = [
        (("twist", math.nan, 0.0, 0.0), 0.1, "non_finite", {"what": "twist.vx_mps"}),
        (("steer", 1.0, math.inf, 0.0), 0.1, "non_finite", {"what": "beta_1_rad"}),
        (("steer", 1e7, 0.0, 0.0), 0.1, "out_of_range",
         {"what": "speed_mps", "value": 1e7, "limit": 1e6}),
        (BodyTwist(1.0, 0.0, 0.0), 0.0, "invalid_time_step", {"dt_s": 0.0}),
        (BodyTwist(1.0, 0.0, 0.0), -1.0, "invalid_time_step", {"dt_s": -1.0}),
        (BodyTwist(1.0, 0.0, 0.0), math.nan, "invalid_time_step", {}),
        (BodyTwist(1.0, 0.0, 0.0), 1e4, "invalid_time_step", {"dt_s": 1e4}),
    ]
    for command, dt, kind, attrs in cases:
        with pytest.raises(RobotValueError) as e:
            robot.step(command, dt)
        assert e.value.kind == kind, command
        for k, v in attrs.items():
            assert getattr(e.value, k) == v, (command, k)
        assert robot.posture == before
    with pytest.raises(RobotValueError) as e:
        robot.posture = (math.nan, 0.0, 0.0)
    assert e.value.what == "posture.x_m" and robot.posture == before
    with pytest.raises(RobotValueError) as e:
        robot.set_wheels([0.0] * 4, [math.nan] * 4)
    assert e.value.kind == "non_finite"


def test_commands_a_drive_cannot_follow():
    with pytest.raises(RobotError) as e:
        DifferentialDrive().step(("steer", 1.0, 0.0, 0.0), 0.1)
    assert not isinstance(e.value, ValueError)
    assert (e.value.kind, e.value.drive) == ("unsupported_command", "DifferentialDrive")
    with pytest.raises(RobotError) as e:
        DifferentialDrive().step(BodyTwist(0.0, 1.0, 0.0), 0.1)
    assert (e.value.kind, e.value.vy_mps) == ("non_holonomic", 1.0)
    assert "sideways" in e.value.reason
    with pytest.raises(RobotError) as e:
        CarLike().step(BodyTwist(0.0, 0.0, 1.0), 0.1)
    assert e.value.kind == "non_holonomic" and "in place" in str(e.value)
    with pytest.raises(RobotError) as e:
        CarLike().step(("steer_eta", 1.0, 0.0, 0.0), 0.1)
    assert e.value.kind == "unsupported_command"


def test_steer_limit():
    cfg = Chassis.thesis().to_dict()
    for w in cfg["wheels"]:
        w["steer"] = {"min_rad": -0.5, "max_rad": 0.5}
    narrow = Chassis(cfg)
    with pytest.raises(RobotError) as e:
        narrow.inverse_kinematics(BodyTwist(0.0, 1.0, 0.0))
    assert not isinstance(e.value, ValueError)
    assert (e.value.kind, e.value.wheel, e.value.min_rad, e.value.max_rad) == (
        "steer_limit", "FrontLeft", -0.5, 0.5)
    assert "FrontLeft" in str(e.value)
    with pytest.raises(RobotError) as e:
        FourWheelSteer(narrow).step(BodyTwist(0.0, 1.0, 0.0), 0.1)
    assert e.value.kind == "steer_limit"


def test_array_errors_name_the_row(chassis):
    twists = random_twists(10)
    twists[6, 2] = math.nan
    with pytest.raises(RobotValueError) as e:
        chassis.inverse_kinematics_array(twists)
    assert (e.value.kind, e.value.row) == ("non_finite", 6) and "row 6" in str(e.value)
    angles, speeds = chassis.inverse_kinematics_array(random_twists(5))
    speeds[3, 1] = math.inf
    with pytest.raises(RobotValueError) as e:
        chassis.forward_kinematics_array(angles, speeds)
    assert e.value.row == 3
    robot = FourWheelSteer.thesis()
    cmds = np.tile([0.5, 0.0, 0.0], (10, 1))
    cmds[4, 0] = math.nan
    with pytest.raises(RobotValueError) as e:
        robot.run(cmds, 0.1, kind="steer")
    assert e.value.row == 4
    assert robot.posture.x_m == pytest.approx(4 * 0.05)  # the four ticks before it stand
    with pytest.raises(RobotError) as e:
        DifferentialDrive().run([[0.0, 1.0, 0.0]], 0.1)
    assert (e.value.kind, e.value.row) == ("non_holonomic", 0)


@pytest.mark.parametrize(
    "call",
    [
        lambda c: c.inverse_kinematics_array(np.zeros((5, 4))),
        lambda c: c.inverse_kinematics_array(np.zeros(3)),
        lambda c: c.inverse_kinematics_array("fast"),
        lambda c: c.forward_kinematics_array(np.zeros((5, 4)), np.zeros((4, 4))),
        lambda c: c.inverse_kinematics((1.0, 0.0)),
        lambda c: c.inverse_kinematics("abc"),
        lambda c: c.inverse_kinematics(BodyTwist(), [0.0] * 3),
        lambda c: c.forward_kinematics([0.0] * 4, [0.0] * 5),
        lambda c: c.j1([[0.0] * 4]),
        lambda c: c.contact_heading(4, BodyTwist(1, 0, 0)),
        lambda c: c.computed_torques(0, 0, eta=1, eta_dot=1, distribution="even"),
        lambda c: FourWheelSteer(c).step(("drive", 1.0, 0.0, 0.0), 0.1),
        lambda c: FourWheelSteer(c).step(("steer", 1.0, 0.0), 0.1),
        lambda c: FourWheelSteer(c).step(("steer", "fast", 0.0, 0.0), 0.1),
        lambda c: FourWheelSteer(c).step(1.0, 0.1),
        lambda c: FourWheelSteer(c).run(np.zeros((3, 2)), 0.1),
        lambda c: FourWheelSteer(c).run(np.zeros((3, 3)), 0.1, kind="velocity"),
        lambda c: FourWheelSteer(c, integrator="euler"),
        lambda c: distribute_torque([1.0] * 4, 1.0, max_torque_nm=[1.0, 2.0]),
    ],
)
def test_bad_arguments_are_robot_value_errors(chassis, call):
    with pytest.raises(RobotValueError) as e:
        call(chassis)
    assert e.value.kind == "invalid_argument"
    assert str(e.value)


def test_every_public_name_has_a_docstring():
    import inspect

    for name in braitenberg.robot.__all__:
        obj = getattr(braitenberg.robot, name)
        if isinstance(obj, float):
            continue
        assert obj.__doc__, name
        if inspect.isclass(obj) and not issubclass(obj, BaseException):
            assert obj.__module__ == "braitenberg.robot", name
            for attr, value in vars(obj).items():
                if not attr.startswith("_"):
                    assert getattr(value, "__doc__", None), f"{name}.{attr}"
    assert braitenberg.robot.__doc__ and "RobotValueError" in braitenberg.robot.__doc__


def test_robot_type_refuses_non_finite_angles_instead_of_hanging():
    # NaN or inf angles made the SVD loop forever, holding the GIL.
    chassis = Chassis.thesis()
    for bad in (float("nan"), float("inf"), -float("inf")):
        with pytest.raises(RobotError) as e:
            chassis.robot_type([bad, 0.0, 0.0, 0.0])
        assert "beta_rad[0]" in str(e.value)
    assert chassis.robot_type([0.0] * 4) == (1, 2)


PAIR_HELPERS = ("icr", "icr_geometric", "sigma", "sigma_derivative", "pair_motion", "h1",
                "phi1", "effort_coefficients", "wheel_angles_from_pair")
ANGLE_HELPERS = ("c1", "e_matrix", "j1", "robot_type")


@pytest.mark.parametrize("bad", [float("nan"), float("inf"), -float("inf")])
def test_helpers_refuse_non_finite_inputs_like_step_does(bad):
    """The pure helpers computed NaN from NaN (a 'point' ICR at NaN); they now raise the
    model's own error naming the argument."""
    c = Chassis.thesis()
    for name in PAIR_HELPERS:
        with pytest.raises(RobotValueError, match=r"beta_2_rad = .* is not finite"):
            getattr(c, name)(0.1, bad)
    for name in ANGLE_HELPERS:
        with pytest.raises(RobotValueError, match=r"beta_rad\[2\] = .* is not finite"):
            getattr(c, name)([0.0, 0.0, bad, 0.0])
    twist = BodyTwist(bad, 0.0, 0.0)
    for call in (lambda: c.spin_rates([0.0] * 4, twist),
                 lambda: c.slip_residual_mps([0.0] * 4, twist),
                 lambda: c.wheel_velocities(twist),
                 lambda: c.contact_heading(0, twist),
                 lambda: c.eta_of(0.1, 0.1, twist=twist)):
        with pytest.raises(RobotValueError, match=r"twist.vx_mps"):
            call()
    with pytest.raises(RobotValueError, match=r"posture.heading_rad"):
        c.posture_rate(Posture(0.0, 0.0, bad), BodyTwist(1.0, 0.0, 0.0))
    with pytest.raises(RobotValueError, match="angle_rad"):
        wrap_angle(bad)
    # finite inputs still give the same numbers
    assert np.all(np.isfinite(c.sigma(0.1, 0.3))) and c.h1(0.1, 0.3) > 0
    assert wrap_angle(7.0) == pytest.approx(7.0 - 2 * math.pi, abs=1e-15)


def test_distribute_torque_refuses_negative_and_non_finite_limits():
    a = Chassis.thesis().effort_coefficients(0.1, 0.1)
    with pytest.raises(RobotValueError, match=r"max_torque_nm\[0\] = -1 is invalid; it must be >= 0"):
        distribute_torque(a, 1.0, max_torque_nm=-1)
    with pytest.raises(RobotValueError, match=r"max_torque_nm\[1\] = -2"):
        distribute_torque(a, 1.0, max_torque_nm=[None, -2.0, 1.0, 1.0])
    with pytest.raises(RobotValueError, match=r"max_torque_nm\[0\] = NaN is not finite"):
        distribute_torque(a, 1.0, max_torque_nm=float("nan"))
    with pytest.raises(RobotValueError, match="effort_nm = NaN"):
        distribute_torque(a, float("nan"))
    with pytest.raises(RobotValueError, match=r"a\[0\] = NaN"):
        distribute_torque([float("nan"), 1.0, 1.0, 1.0], 1.0)
    # a zero limit is a valid (stalled) limit; the split itself is unchanged
    t, sat = distribute_torque([1.0, 1.0, 1.0, 1.0], 4.0, max_torque_nm=0.0)
    assert list(t) == [0.0] * 4 and sat
    t, sat = distribute_torque([1.0, 1.0, 1.0, 1.0], 4.0)
    assert list(t) == [1.0] * 4 and not sat
