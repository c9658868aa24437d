name: navigate
description: Free-direction fuzzy navigation with fuzzy speed control, lidar, 4WS robot
dt_s: 0.02
duration_s: 100.0
seed: 0
stop_on_collision: true
after_goal: stop
target_reach_radius_m: 0.5
steering: !turn_toward
  turn_rate_per_s: 2.0
world:
  arena:
    width_m: 10.0
    height_m: 10.0
    origin_m:
    - 0.0
    - 0.0
  walls: []
  obstacles:
  - kind: circle
    center_m:
    - 3.0
    - 3.2
    radius_m: 0.3
  - kind: circle
    center_m:
    - 4.5
    - 5.5
    radius_m: 0.3
  - kind: circle
    center_m:
    - 6.0
    - 4.0
    radius_m: 0.3
  - kind: circle
    center_m:
    - 2.2
    - 6.0
    radius_m: 0.3
  - kind: circle
    center_m:
    - 7.0
    - 7.2
    radius_m: 0.3
  - kind: circle
    center_m:
    - 5.5
    - 8.0
    radius_m: 0.3
  - kind: circle
    center_m:
    - 8.0
    - 2.5
    radius_m: 0.3
  - kind: polygon
    points_m:
    - - 4.0
      - 1.5
    - - 5.0
      - 1.6
    - - 4.6
      - 2.4
  - kind: polygon
    points_m:
    - - 7.5
      - 5.0
    - - 8.3
      - 5.2
    - - 8.1
      - 6.0
    - - 7.4
      - 5.8
  - kind: polygon
    points_m:
    - - 1.5
      - 8.0
    - - 2.5
      - 8.2
    - - 2.0
      - 8.9
  goals:
  - at_m:
    - 8.5
    - 8.5
    reach_radius_m: 1.0
  targets: []
robot:
  start:
    x_m: 1.0
    y_m: 1.0
    heading_deg: 40.0
  drive:
    kind: four_wheel_steer
  footprint:
    kind: circle
    radius_m: 0.3
sensors:
  obstacle: lidar
  wall: thesis_wall_following
behaviors:
- type: free_direction
  robot_radius_m: 0.3
  hard_margin_m: 0.05
  soft_margin_m: 0.2
  stop_m: 0.1
  clear_m: 0.7
  soft_weight: 0.7
  goal_weight: 0.8
  steady_weight: 0.5
  max_speed_mps: 1.0
  brake_mps2: 0.8
  memory_s: 3.0
  progress_m: 0.25
  patience_s: 4.0
  follow_max_s: 30.0
coordinator:
  type: adder
  limits:
    max_speed_mps: 1.0
    min_speed_mps: 0.0
    steer_limit_rad: 3.141592653589793
  head_on_gain_per_s: 0.0
  normalization: none
gains: {}
