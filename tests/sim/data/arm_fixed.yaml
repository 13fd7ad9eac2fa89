# Test scenario: a 3-link arm turning its first joint at a fixed motor
# command, a box on its left.
name: arm_fixed
world:
  arms:
    - id: adept
      links_m: [0.425, 0.375, 0.1]
      link_radius_m: 0.03
      scan_horizon_m: 0.25
      max_joint_speed_dps: [60, 90, 120]
      motor_time_constant_s: 0
      start_deg: [0, 0, 0]
  obstacles:
    - {id: box, shape: box, size: [0.2, 0.2], height_m: 0.6, pose: {x: 0.6, y: 0.2}}
clock: {dt_s: 0.02, step_timeout_s: 5}
end: {step_limit: 50}
processes:
  - {name: test-controller, args: ["--tau", "0.5,0,0"]}
lockstep: {arms: [adept]}
goals:
  - {arm: adept, joints_deg: [90, 0, 0]}
