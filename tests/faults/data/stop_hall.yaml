# Fault tests (tests/faults/stop_test.cpp): a robot driving down a long
# empty hall at 0.5 m/s towards a goal 40 m ahead, and an Adept-like arm in
# its own cell sweeping towards a target 300 degrees away on its first
# joint, both in real time. fzm-navigator and fzm-arm drive them; the tests
# SIGKILL one of the three processes mid-run. The chapter's platform
# limits; the safe stop's own (docs/sim.md, "Safe stop") are the defaults.
name: stop_hall
world:
  walls:
    - {id: south, from: [-2, -2], to: [60, -2]}
    - {id: north, from: [-2, 2], to: [60, 2]}
    - {id: west, from: [-2, -2], to: [-2, 2]}
    - {id: east, from: [60, -2], to: [60, 2]}
  robots:
    - {id: r1, start: {x: 0, y: 0}, radius_m: 0.3, max_speed_mps: 0.5, max_accel_mps2: 0.5,
       sensors: {count: 16, max_range_m: 5}}
  arms:
    - id: adept
      base: {x: 0, y: 20}
      links_m: [0.425, 0.375, 0.1]
      joint_limits_deg: [[-160, 160], [-145, 145], [-170, 170]]
      max_joint_speed_dps: [60, 90, 120]
      motor_time_constant_s: 0.05
      start_deg: [-150, 0, 0]
clock: {dt_s: 0.05, mode: realtime}
end: {time_limit_s: 300}
goals:
  - {robot: r1, position: [45, 0], tolerance_m: 0.2, max_speed_mps: 0.5}
  - {arm: adept, joints_deg: [150, 0, 0], tolerance_deg: 1}
