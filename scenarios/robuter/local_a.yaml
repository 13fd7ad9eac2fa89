# Robuter III, local scenario (a) of Fig. 9: one box squarely on the
# straight line from start (1.5, 5) to goal (10.5, 5). Format: docs/sim.md.
name: robuter_a
description: Robuter III, one box on the straight path
world:
  name: robuter_a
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
  obstacles:
    - {id: box, shape: box, size: [1.2, 1.2], height_m: 0.8, pose: {x: 6, y: 5}}
clock: {dt_s: 0.05, mode: lockstep}
end: {step_limit: 6000}
processes:
  - {name: navigator}
lockstep: {robots: [r1], participants: [navigator]}
goals:
  - {robot: r1, position: [10.5, 5], tolerance_m: 0.3, max_speed_mps: 0.6}
