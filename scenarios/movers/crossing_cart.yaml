# Moving obstacles over DDS (issue 19, item 4): a cart crosses the robot's
# route at right angles, back and forth, ignoring the robot (scripted: its
# position is a function of time, so the test's clearance oracle knows it).
# The navigator, with tracking and the guard
# (config/navigator_tracking.yaml), must pass with no collision.
# tests/navigator/movers_dds_test.cpp.
name: movers_crossing_cart
description: a cart crossing the robot's route back and forth in a 12 x 10 m hall
world:
  name: movers_crossing
  resolution_m: 0.05
  walls:
    - {id: south, from: [0, 0], to: [12, 0]}
    - {id: north, from: [0, 10], to: [12, 10]}
    - {id: west, from: [0, 0], to: [0, 10]}
    - {id: east, from: [12, 0], to: [12, 10]}
  robots:
    - id: r1
      start: {x: 1.5, y: 5, theta_deg: 0}
      radius_m: 0.35
      height_m: 0.6
      max_speed_mps: 0.6
      kinematics: omni
      max_accel_mps2: 1.0
      sensors: {count: 16, fov_deg: 360, max_range_m: 5.0, min_range_m: 0.02, height_m: 0.3}
  moving_obstacles:
    # A 0.8 x 0.6 m cart across the middle of the hall, 0.5 m/s, timed to
    # reach the robot's line about when the robot does.
    - {id: cart, shape: box, size: [0.6, 0.8], height_m: 1.0,
       path: [[6, 1.0], [6, 9.0]], speed_mps: 0.5, loop: true, start_delay_s: 2}
clock: {dt_s: 0.05, mode: lockstep}
end: {step_limit: 1600}
processes:
  - {name: navigator, args: ["--params", "../../config/navigator_tracking.yaml"]}
lockstep: {robots: [r1], participants: [navigator]}
goals:
  - {robot: r1, position: [10.5, 5], tolerance_m: 0.3, max_speed_mps: 0.6}
