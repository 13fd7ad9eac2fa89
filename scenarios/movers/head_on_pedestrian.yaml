# Moving obstacles over DDS (issue 19, item 4): a pedestrian walks head-on
# along the robot's straight route. The walker (social force, docs/sim.md
# "Moving obstacles") bends round the robot; the navigator, with tracking
# and the guard (config/navigator_tracking.yaml), must let it pass and
# arrive with no collision. tests/navigator/movers_dds_test.cpp.
name: movers_head_on_pedestrian
description: a pedestrian head-on along the robot's route in a 12 x 6 m hall
world:
  name: movers_head_on
  resolution_m: 0.05
  walls:
    - {id: south, from: [0, 0], to: [12, 0]}
    - {id: north, from: [0, 6], to: [12, 6]}
    - {id: west, from: [0, 0], to: [0, 6]}
    - {id: east, from: [12, 0], to: [12, 6]}
  robots:
    - id: r1
      start: {x: 1.5, y: 3, theta_deg: 0}
      radius_m: 0.35
      height_m: 0.6
      max_speed_mps: 0.6
      kinematics: omni
      max_accel_mps2: 1.0
      sensors: {count: 16, fov_deg: 360, max_range_m: 5.0, min_range_m: 0.02, height_m: 0.3}
  moving_obstacles:
    # On the robot's line, 0.05 m off it (a walker exactly on it would be a
    # knife-edge for both), at a walking pace; it sets off at once.
    - {id: walker, shape: cylinder, radius_m: 0.25, height_m: 1.7, behavior: pedestrian,
       path: [[10.5, 3.05], [1.0, 3.05]], speed_mps: 0.8}
clock: {dt_s: 0.05, mode: lockstep}
end: {step_limit: 1200}
processes:
  - {name: navigator, args: ["--params", "../../config/navigator_tracking.yaml"]}
lockstep: {robots: [r1], participants: [navigator]}
goals:
  - {robot: r1, position: [10.5, 3], tolerance_m: 0.3, max_speed_mps: 0.6}
