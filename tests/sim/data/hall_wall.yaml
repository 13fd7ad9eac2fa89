# Test scenario: a robot heading at a wall 1 m ahead at a fixed speed.
name: hall_wall
world:
  walls:
    - {id: east, from: [1.5, -2], to: [1.5, 2]}
  robots:
    - {id: r1, start: {x: 0, y: 0}, radius_m: 0.3, max_speed_mps: 0.5, max_accel_mps2: 1.0,
       sensors: {count: 4, max_range_m: 4}}
clock: {dt_s: 0.05, step_timeout_s: 5}
end: {step_limit: 100}
processes:
  - {name: test-controller, args: ["--delta-speed", "0.05"]}
lockstep: {robots: [r1]}
goals:
  - {robot: r1, position: [3, 0]}
