# Experiment 4's variant the reactive level cannot pass (issue 18, item 2):
# at step 600 (30 s), with the robot in corridor C2 near x 12.5 and out of
# its 5 m sensor range, a box 0.4 m deep appears across C2 at x 18.6,
# between D5 and D7, leaving 0.02 m at each wall for a robot of radius
# 0.35 m. The navigator stops before it and reports stuck within
# blocked_radius_m (3 m) of D7; the geometric level approaches D7 again,
# then reports D7 blocked and the topological level replans through D5,
# R3 and D6 (as in d7_closed.yaml). The test (planner_system_test,
# Experiment4CorridorBlocked...) asserts the replan and the arrival.
name: office_exp4_corridor_blocked
description: R1 -> R4/bookcase; a box blocks C2 between D5 and D7 while the robot is in C2; replanned through D5, R3, D6
world: world.yaml
clock: {dt_s: 0.05, mode: lockstep}
end: {step_limit: 16000}
processes:
  - {name: planner, args: ["--map", "map.yaml"]}
  - {name: navigator, args: ["--escape", "off"]}
lockstep: {robots: [r1], participants: [planner, navigator]}
starts:
  - {robot: r1, pose: {x: 2.5, y: 13, theta_deg: 0}}
goals:
  - {robot: r1, place: R4/bookcase, tolerance_m: 0.5}
events:
  - {at_step: 600, add_obstacle: {id: corridor_box, shape: box, size: [0.4, 1.86], height_m: 0.8,
                                  pose: {x: 18.6, y: 8}}}
