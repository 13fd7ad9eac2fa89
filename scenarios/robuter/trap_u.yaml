# Robuter III in a U-shaped trap (beyond the chapter, issue 6): a U open
# towards the robot stands on the straight line from start (1.5, 5) to goal
# (10.5, 5). Goal seeking leads into the cup; its back wall hides the goal.
# The plain reactive navigator is caught there (a local minimum, as the
# chapter admits); with escape on (wall following) it gets out and round.
# Format: docs/sim.md. Used by tests/navigator (escape on and off) and
# tests/determinism (its sibling trap_u_background.yaml: the same with the
# plan escape's searches on its worker thread).
name: robuter_trap_u
description: Robuter III, U-shaped trap between start and goal
world:
  name: robuter_trap_u
  resolution_m: 0.05
  walls:                         # a 12 x 10 m hall
    - {id: south, from: [0, 0], to: [12, 0]}
    - {id: north, from: [0, 10], to: [12, 10]}
    - {id: west, from: [0, 0], to: [0, 10]}
    - {id: east, from: [12, 0], to: [12, 10]}
  robots:
    - id: r1                     # Robuter III-like omnidirectional platform
      start: {x: 1.5, y: 5, theta_deg: 0}
      radius_m: 0.35
      height_m: 0.6
      max_speed_mps: 0.6
      kinematics: omni           # the velocity vector moves <= max_accel * dt a step (docs/sim.md)
      max_accel_mps2: 1.0        # Table 3's largest grade, 1 m/s^2, reaches the robot
      sensors: {count: 16, fov_deg: 360, max_range_m: 5.0, min_range_m: 0.02, height_m: 0.3}
  obstacles:                     # the cup: 2.4 m deep, 3 m wide inside, open to the west
    - {id: cup_back, shape: box, size: [0.2, 3.4], height_m: 0.8, pose: {x: 7.0, y: 5.0}}
    - {id: cup_south, shape: box, size: [2.6, 0.2], height_m: 0.8, pose: {x: 5.8, y: 3.4}}
    - {id: cup_north, shape: box, size: [2.6, 0.2], height_m: 0.8, pose: {x: 5.8, y: 6.6}}
clock: {dt_s: 0.05, mode: lockstep}
end: {step_limit: 6000}
processes:
  - {name: navigator}
lockstep: {robots: [r1], participants: [navigator]}
goals:
  - {robot: r1, position: [10.5, 5], tolerance_m: 0.3, max_speed_mps: 0.6}
