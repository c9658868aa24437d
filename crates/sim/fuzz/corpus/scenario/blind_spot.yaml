name: blind_spot
dt_s: 0.01
duration_s: 40.0
seed: 0
stop_on_collision: true
after_goal: stop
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
    - 7.0
    - 10.7
    collision_radius_m: 0.05
  goals:
  - at_m:
    - 11.0
    - 16.0
    reach_radius_m: 0.5
  targets: []
robot:
  start:
    x_m: 3.0
    y_m: 5.0
    heading_deg: 0.0
  drive:
    kind: four_wheel_steer
  footprint:
    kind: circle
    radius_m: 0.35
sensors:
  obstacle: thesis_front
  wall: thesis_wall_following
behaviors:
- type: avoid_obstacle
- type: move_to_goal
  variant: clear_ahead
  speed_scale: 1.0
coordinator:
  type: adder
  limits:
    max_speed_mps: 1.0
    min_speed_mps: 0.0
    steer_limit_rad: 1.5707963267948966
  head_on_gain_per_s: 0.0
  normalization: none
gains: {}
