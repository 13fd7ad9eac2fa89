# Moving obstacles over DDS (issue 19, item 4): the robot's only way is a
# 1.2 m door, and a walker comes along the wall, stands 8 s in the door and
# walks on. The navigator, with tracking and the guard
# (config/navigator_tracking.yaml), must wait it out -- not push through --
# and arrive with no collision. tests/navigator/movers_dds_test.cpp.
name: movers_door_stopper
description: a walker standing in the only door of a 12 x 8 m hall
world:
  name: movers_door
  resolution_m: 0.05
  walls:
    - {id: south, from: [0, 0], to: [12, 0]}
    - {id: north, from: [0, 8], to: [12, 8]}
    - {id: west, from: [0, 0], to: [0, 8]}
    - {id: east, from: [12, 0], to: [12, 8]}
    # The divider at x = 6 with one door, y = 3.4 .. 4.6.
    - {id: divider_south, from: [6, 0], to: [6, 3.4]}
    - {id: divider_north, from: [6, 4.6], to: [6, 8]}
  robots:
    - id: r1
      start: {x: 3.5, y: 4, theta_deg: 0}
      radius_m: 0.35
      height_m: 0.6
      max_speed_mps: 0.6
      kinematics: omni
      max_accel_mps2: 1.0
      sensors: {count: 16, fov_deg: 360, max_range_m: 5.0, min_range_m: 0.02, height_m: 0.3}
  moving_obstacles:
    # Scripted (a function of time): from beside the door on the west side
    # into it by t = 1.7 s, before the robot gets there; it stands 8 s, then
    # walks out on the east side along the wall.
    - {id: stopper, shape: cylinder, radius_m: 0.25, height_m: 1.7,
       path: [[5.8, 4.8], [6.0, 4.0], [7.0, 1.5]], dwell_s: [0, 8, 0], speed_mps: 0.5}
clock: {dt_s: 0.05, mode: lockstep}
end: {step_limit: 1200}
processes:
  - {name: navigator, args: ["--params", "../../config/navigator_tracking.yaml"]}
lockstep: {robots: [r1], participants: [navigator]}
goals:
  - {robot: r1, position: [9.0, 4], tolerance_m: 0.3, max_speed_mps: 0.6}
