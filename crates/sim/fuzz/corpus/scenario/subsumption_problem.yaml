name: subsumption_problem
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
    - 9.0
    - 3.3
    collision_radius_m: 0.05
  goals:
  - at_m:
    - 14.0
    - 10.0
    reach_radius_m: 0.5
  targets: []
robot:
  start:
    x_m: 2.0
    y_m: 1.0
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
- type: head_on
  gain_per_s: 1.0
- type: wander
  seed: 3
  period_s: 2.0
  time_constant_s: 1.0
  max_steer_rad: 0.7853981633974483
  min_speed_mps: 0.2
  max_speed_mps: 0.6
- type: avoid_obstacle
- type: wall_following
- type: move_to_goal
  variant: clear_ahead
  speed_scale: 1.0
- type: back_up
  speed_mps: 0.3
coordinator:
  type: subsumption
  limits:
    max_speed_mps: 0.5
    min_speed_mps: -0.3
    steer_limit_rad: 1.5707963267948966
  layers:
  - behavior: head_on
    trigger:
      kind: always
    wire: suppress
    hold_s: 0.0
  - behavior: wander
    trigger:
      kind: always
    wire: suppress
    hold_s: 0.0
  - behavior: avoid_obstacle
    trigger:
      kind: obstacle_within
      range_m: 3.0
    wire: suppress
    hold_s: 0.0
  - behavior: wall_following
    trigger:
      kind: wall_within
      range_m: 1.5
    wire: suppress
    hold_s: 0.0
  - behavior: move_to_goal
    trigger:
      kind: goal_present
    wire: suppress
    hold_s: 0.0
  - behavior: back_up
    trigger:
      kind: nearest_within
      distance_m: 0.45
    wire: inhibit
    hold_s: 0.5
gains: {}
