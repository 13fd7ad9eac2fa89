# Adept One, constellation (b): two posts leave a narrow passage that the
# outer links must thread between, with a box closing the outside.
name: adept_b
description: Adept One, narrow passage between two posts
world:
  name: adept_cell
  arms:
    - id: adept                    # Adept One-like SCARA: inner 0.425 m, outer 0.375 m, tool 0.1 m
      base: {x: 0, y: 0}
      links_m: [0.425, 0.375, 0.1]
      link_radius_m: 0.03
      link_z_m: 0.3
      joint_limits_deg: [[-150, 150], [-145, 145], [-170, 170]]
      max_joint_speed_dps: [60, 90, 120]
      motor_time_constant_s: 0.05
      scan_horizon_m: 0.5
      start_deg: [-90, 90, 0]
  obstacles:
    - {id: post_low, shape: cylinder, radius_m: 0.05, height_m: 0.6, pose: {x: 0.62, y: -0.18}}
    - {id: post_high, shape: cylinder, radius_m: 0.05, height_m: 0.6, pose: {x: 0.62, y: 0.2}}
    - {id: fence, shape: box, size: [0.08, 0.5], height_m: 0.6, pose: {x: 0.98, y: 0.0}}
clock: {dt_s: 0.02, mode: lockstep}
end: {step_limit: 3000}
processes:
  - {name: arm}
lockstep: {arms: [adept]}
goals:
  - {arm: adept, joints_deg: [90, -90, 0], tolerance_deg: 2}
