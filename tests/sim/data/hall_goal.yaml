# Test scenario: a robot in an empty hall with a goal 2 m ahead, driven by
# the scripted controller in goal mode.
name: hall_goal
world:
  walls:
    - {id: south, from: [-1, -2], to: [5, -2]}
    - {id: north, from: [-1, 2], to: [5, 2]}
    - {id: east, from: [5, -2], to: [5, 2]}
  gateways:
    - {id: D, kind: door, centre: [5, 0], width_m: 1.0, wall: vertical}
  robots:
    - {id: r1, start: {x: 0, y: 0}, radius_m: 0.3, max_speed_mps: 0.5, max_accel_mps2: 1.0,
       sensors: {count: 8, max_range_m: 6}}
clock: {dt_s: 0.05, step_timeout_s: 5}
end: {step_limit: 400}
processes:
  - {name: test-controller, args: ["--mode", "goal"]}
lockstep: {robots: [r1]}
goals:
  - {robot: r1, position: [2, 0], tolerance_m: 0.1, max_speed_mps: 0.4}
