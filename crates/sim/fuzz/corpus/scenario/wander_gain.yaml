name: wander_gain
dt_s: 0.01
duration_s: 150.0
seed: 0
stop_on_collision: false
after_goal: next
target_reach_radius_m: 0.5
world:
  arena:
    width_m: 20.0
    height_m: 20.0
    origin_m:
    - 0.0
    - 0.0
  walls: []
  obstacles: []
  goals: []
  targets: []
robot:
  start:
    x_m: 1.5
    y_m: 3.0
    heading_deg: 90.0
  drive:
    kind: four_wheel_steer
  footprint:
    kind: circle
    radius_m: 0.35
sensors:
  obstacle: thesis_front
  wall: thesis_wall_following
behaviors:
- type: wall_following
- type: wander
  seed: 5
  period_s: 2.0
  time_constant_s: 1.0
  max_steer_rad: 1.5707963267948966
  min_speed_mps: 0.2
  max_speed_mps: 0.6
coordinator:
  type: adder
  limits:
    max_speed_mps: 0.5
    min_speed_mps: 0.5
    steer_limit_rad: 1.5707963267948966
  head_on_gain_per_s: 1.0
  normalization: none
gains:
  wall_following: 1.0
  wander: 0.2
