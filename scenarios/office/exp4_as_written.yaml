# Experiment 4 of §5.3 as the chapter writes it (issue 18, item 2):
# experiment 3 again, and "an unexpected obstacle occurred in room R4".
# exp4.yaml puts the box there at step 0, before the robot leaves R1; here
# it appears at step 600 (30 s), when the robot is in corridor C2 near
# x 12.5, some 10 m from the box and behind the wall x 20 -- out of its
# sensors' 5 m range, so nothing known to any level before then. The box
# stands where exp4.yaml's does, on the straight line from D7 to the
# bookcase. The test (planner_system_test, Experiment4AsWritten...) asserts
# the reactive level alone went round it: arrival, no collision, 0 replans,
# no step status from the geometric level saying "stuck" (no via point
# skipped, no sub-goals planned again). docs/planner.md, "Experiment 4 as
# written".
name: office_exp4_as_written
description: R1 -> R4/bookcase; a box appears in R4 while the robot is in C2, out of sensor range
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
