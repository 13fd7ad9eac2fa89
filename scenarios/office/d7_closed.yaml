# Replanning: experiment 3 with door D7 closed after the robot has left R1
# (at 40 s simulated); the planner finds it blocked and replans through
# C2 -> D5 -> R3 -> D6 -> R4 (the first plan is experiment 3's, exp3.yaml).
name: office_d7_closed
description: R1 -> R4/bookcase; D7 closes on the way, forcing a replan through D5, R3, D6
world: world.yaml
clock: {dt_s: 0.05, mode: lockstep}
end: {step_limit: 24000}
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
  - {at_s: 40, close_gateway: D7}
