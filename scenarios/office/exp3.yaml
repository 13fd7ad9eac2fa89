# Experiment 3 of §5.3: from R1 to the bookcase in R4. Expected plan:
# traverse-room R1, get-close-to D1, cross D1, (J1), follow C2 to D7,
# get-close-to D7, cross D7, traverse-room R4, get-close-to bookcase.
name: office_exp3
description: R1 -> R4/bookcase through D1, J1, C2 and D7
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
