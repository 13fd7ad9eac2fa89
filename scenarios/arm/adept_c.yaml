# Adept One, constellation (c): obstacles on both sides of the path near
# the start and the target, so links see obstacles left and right at once
# and the distal links' proximity must slow the proximal joint.
name: adept_c
description: Adept One, obstacles left and right near start and target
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
    - {id: block_start, shape: box, size: [0.12, 0.12], height_m: 0.6, pose: {x: 0.25, y: -0.62}}
    - {id: block_mid, shape: box, size: [0.1, 0.1], height_m: 0.6, pose: {x: 0.82, y: -0.1}}
    - {id: post_target, shape: cylinder, radius_m: 0.05, height_m: 0.6, pose: {x: 0.3, y: 0.62}}
clock: {dt_s: 0.02, mode: lockstep}
end: {step_limit: 3000}
processes:
  - {name: arm}
lockstep: {arms: [adept]}
goals:
  - {arm: adept, joints_deg: [90, -90, 0], tolerance_deg: 2}
