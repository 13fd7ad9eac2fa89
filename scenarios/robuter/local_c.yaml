# Robuter III, local scenario (c): a cluttered field — posts and boxes
# staggered across the straight path, so the robot weaves between them.
name: robuter_c
description: Robuter III, staggered posts and boxes
world:
  name: robuter_c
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
    - {id: post1, shape: cylinder, radius_m: 0.3, height_m: 0.8, pose: {x: 3.5, y: 5.1}}
    - {id: box2, shape: box, size: [0.8, 0.8], height_m: 0.8, pose: {x: 5.5, y: 3.6}}
    - {id: post3, shape: cylinder, radius_m: 0.3, height_m: 0.8, pose: {x: 6.0, y: 6.6}}
    - {id: poly4, shape: polygon, points: [[-0.5, -0.4], [0.5, -0.4], [0.2, 0.5], [-0.3, 0.4]], height_m: 0.8,
       pose: {x: 8.0, y: 4.9, theta_deg: 20}}
clock: {dt_s: 0.05, mode: lockstep}
end: {step_limit: 6000}
processes:
  - {name: navigator}
lockstep: {robots: [r1], participants: [navigator]}
goals:
  - {robot: r1, position: [10.5, 5], tolerance_m: 0.3, max_speed_mps: 0.6}
