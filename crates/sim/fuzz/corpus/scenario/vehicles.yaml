name: vehicles
dt_s: 0.01
duration_s: 60.0
seed: 0
stop_on_collision: false
after_goal: stop
target_reach_radius_m: 0.5
world:
  walls: []
  obstacles: []
  goals:
  - at_m:
    - 10.0
    - 10.0
    reach_radius_m: 0.35
  targets: []
robot:
  start:
    x_m: 5.67
    y_m: 7.5
    heading_deg: 0.0
  drive:
    kind: differential
  footprint:
    kind: circle
    radius_m: 0.35
sensors:
  obstacle: none
  wall: none
behaviors:
- type: braitenberg_vehicle
  kind: 2a
  sensor_x_m: 0.3
  sensor_y_m: 0.1
  sensor_yaw_rad: 0.35
  half_distance_m: 0.7
  directivity: 1.0
  rear_sensitivity: 0.1
  base_speed_mps: 0.2
  excitation_mps: 3.0
  max_speed_mps: 0.6
  inhibition_mps: 1.2
  track_m: 0.42
coordinator:
  type: adder
  limits:
    max_speed_mps: 1.0
    min_speed_mps: 0.0
    steer_limit_rad: 1.5707963267948966
  head_on_gain_per_s: 0.0
  normalization: none
gains: {}
