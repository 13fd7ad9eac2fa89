# Experiment 4 with exp4.yaml's box (issue 18, item 2), appearing at step
# 600 (30 s) when the robot is in corridor C2 at x 12.9, 9.6 m from it and
# behind the wall x 20 -- out of its sensors' 5 m range. The box at
# (22.6, 10.6) covers one of the geometric level's via points across R4
# (22.886, 10.223): the reactive level cannot reach a point inside a box,
# reports stuck, and the geometric level skips that via point (twice); no
# replan. The test (planner_system_test,
# Experiment4.BoxOnAViaPointIsSkippedNotReplanned) asserts exactly that;
# exp4_as_written.yaml is the case the reactive level handles alone.
# docs/planner.md, "Experiment 4 as written".
name: office_exp4_box_on_via_point
description: R1 -> R4/bookcase; exp4's box appears in R4 while the robot is in C2; a via point inside it is skipped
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
