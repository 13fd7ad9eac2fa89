# Experiment 3 of §5.3: from R1 to the bookcase in R4. Expected plan
# (`fzm plan --map map.yaml --from start_r1 --to R4/bookcase`), 8 steps:
# traverse-room R1, get-close-to D1, cross D1 (into C2: D1 opens onto J1
# and C2), traverse-corridor C2, get-close-to D7, cross D7, traverse-room R4,
# get-close-to bookcase; in the chapter's words: "first traverse room R1 up
# to door D1, get-close-to door D1, then cross it, then traverse corridor C2
# up to door D7, then get-close-to door D7, then cross it, then traverse
# room R4, and finally get-close-to the bookcase."
name: office_exp3
description: R1 -> R4/bookcase through D1, C2 and D7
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
