# Experiment 4 of §5.3: experiment 3 again, but an unexpected box (not in
# the topological map) stands in R4 on the straight line from D7 to the
# bookcase; the reactive level must go round it. Expected plan: experiment
# 3's (exp3.yaml), as the chapter says.
name: office_exp4
description: R1 -> R4/bookcase with an unexpected obstacle in R4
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
  - {at_step: 0, add_obstacle: {id: unexpected_box, shape: box, size: [0.8, 0.8], height_m: 0.8,
                                pose: {x: 22.6, y: 10.6}}}
