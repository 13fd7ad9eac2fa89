# Adept One, constellation (a) of Fig. 8: a post stands where the
# stretched-out arm passes on the straight joint-space path from start
# (-90, 90, 0) to target (90, -90, 0); the arm must fold its outer links
# to pass it. Format: docs/sim.md.
name: adept_a
description: Adept One, one post on the straight path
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
    - {id: post, shape: cylinder, radius_m: 0.06, height_m: 0.6, pose: {x: 0.72, y: 0.02}}
clock: {dt_s: 0.02, mode: lockstep}
end: {step_limit: 3000}
processes:
  - {name: arm}
lockstep: {arms: [adept]}
goals:
  - {arm: adept, joints_deg: [90, -90, 0], tolerance_deg: 2}
