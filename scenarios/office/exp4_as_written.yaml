# Experiment 4 of §5.3 as the chapter writes it (issue 18, item 2):
# experiment 3 again, and "an unexpected obstacle occurred in room R4".
# exp4.yaml puts its box there at step 0, before the robot leaves R1; here
# the same box (0.8 x 0.8 at (22.6, 10.6)) appears at step 600 (30 s),
# when the robot is in corridor C2 at x 12.9, 9.6 m from it and behind the
# wall x 20 -- out of its sensors' 5 m range, so no level knows of it
# before then. It stands on the geometric level's local path across R4
# (the segment between the via points (22.041, 10.083) and
# (22.536, 11.009), the latter 0.01 m from its edge). Measured
# (planner_system_test, Experiment4.AsWrittenGoneRoundWithoutReplan, the
# omni Robuter): arrival, no collision, 0 replans, one plan revision and
# 0 via points skipped: the reactive level goes round it alone, and the
# geometric level counts the via points beside the box as passed once the
# robot has gone by them.
# docs/planner.md, "Experiment 4 as written".
name: office_exp4_as_written
description: R1 -> R4/bookcase; exp4's box appears in R4 on the robot's path while it is in C2, out of sensor range
world: world.yaml
clock: {dt_s: 0.05, mode: lockstep}
end: {step_limit: 16000}
processes:
  - {name: planner, args: ["--map", "map.yaml"]}
  # Under the planner the navigator reports `stuck` and the planner replans;
  # its own escape would fight that (docs/navigator.md, choice 10).
  - {name: navigator, args: ["--escape", "off"]}
lockstep: {robots: [r1], participants: [planner, navigator]}
starts:
  - {robot: r1, pose: {x: 2.5, y: 13, theta_deg: 0}}
goals:
  - {robot: r1, place: R4/bookcase, tolerance_m: 0.5}
events:
  - {at_step: 600, add_obstacle: {id: unexpected_box, shape: box, size: [0.8, 0.8], height_m: 0.8,
                                  pose: {x: 22.6, y: 10.6}}}
