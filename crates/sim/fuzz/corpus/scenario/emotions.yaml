name: emotions
dt_s: 0.01
duration_s: 150.0
seed: 0
stop_on_collision: false
after_goal: same
target_reach_radius_m: 0.5
world:
  arena:
    width_m: 20.0
    height_m: 20.0
    origin_m:
    - 0.0
    - 0.0
  walls: []
  obstacles:
  - kind: point
    at_m:
    - 6.0
    - 14.0
    collision_radius_m: 0.05
  goals:
  - at_m:
    - 10.0
    - 10.0
    reach_radius_m: 0.5
  targets: []
robot:
  start:
    x_m: 3.0
    y_m: 3.0
    heading_deg: 45.0
  drive:
    kind: four_wheel_steer
  footprint:
    kind: circle
    radius_m: 0.35
sensors:
  obstacle: thesis_front
  wall: thesis_wall_following
behaviors:
- type: move_to_goal
  variant: clear_ahead
  speed_scale: 1.0
- type: avoid_obstacle
- type: head_on
  gain_per_s: 1.0
- type: wall_following
- type: wander
  seed: 3
  period_s: 2.0
  time_constant_s: 1.0
  max_steer_rad: 0.7853981633974483
  min_speed_mps: 0.2
  max_speed_mps: 0.6
coordinator:
  type: adder
  limits:
    max_speed_mps: 1.0
    min_speed_mps: 0.0
    steer_limit_rad: 1.5707963267948966
  head_on_gain_per_s: 1.0
  head_on_behavior: head_on
  normalization: none
gains: {}
motivation:
  type: thesis_timers
  wander_s: 15.0
