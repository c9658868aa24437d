name: goal_loop
dt_s: 0.01
duration_s: 120.0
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
    - 10.0
    - 10.2
    collision_radius_m: 0.05
  goals:
  - at_m:
    - 11.0
    - 10.0
    reach_radius_m: 0.5
  targets: []
robot:
  start:
    x_m: 3.0
    y_m: 10.0
    heading_deg: 0.0
  drive:
    kind: four_wheel_steer
    max_steer_rate_radps: 2.0
  footprint:
    kind: circle
    radius_m: 0.35
sensors:
  obstacle: thesis_front
  wall: thesis_wall_following
behaviors:
- type: avoid_obstacle
- type: move_to_goal
  variant: narrow
  speed_scale: 1.0
coordinator:
  type: adder
  limits:
    max_speed_mps: 1.0
    min_speed_mps: 0.0
    steer_limit_rad: 1.5707963267948966
  head_on_gain_per_s: 0.5
  normalization: none
gains:
  avoid_obstacle: 7.0
