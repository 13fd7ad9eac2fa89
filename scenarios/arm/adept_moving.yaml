# Adept One with a moving obstacle: a post crosses the workspace back and
# forth across the arm's straight path, at 0.08 m/s.
name: adept_moving
description: Adept One, a post moving across the path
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
  moving_obstacles:
    - {id: crossing_post, shape: cylinder, radius_m: 0.05, height_m: 0.6,
       path: [[0.7, -0.7], [0.7, 0.7]], speed_mps: 0.08, loop: true}
clock: {dt_s: 0.02, mode: lockstep}
end: {step_limit: 4000}
processes:
  - {name: arm}
lockstep: {arms: [adept]}
goals:
  - {arm: adept, joints_deg: [90, -90, 0], tolerance_deg: 2}
