# Experiment 1 of §5.3: from corridor C1 to the desk in R2. Expected plan
# (`fzm plan --map map.yaml --from start_c1 --to R2/desk`, docs/planner.md):
# follow-corridor C1, traverse-junction J1, follow-corridor C2,
# get-close-to D4, cross D4, traverse-room R2, get-close-to desk; in the
# chapter's words (--prose): "first follow corridor C1 up to junction J1,
# then traverse junction J1, then follow corridor C2 up to door D4,
# get-close-to door D4, then cross it, then traverse room R2, and finally
# get-close-to the desk."
name: office_exp1
description: C1 -> R2/desk through J1, C2 and D4
world: world.yaml
clock: {dt_s: 0.05, mode: lockstep}
end: {step_limit: 12000}
processes:
  - {name: planner, args: ["--map", "map.yaml"]}
  # Under the planner the navigator reports `stuck` and the planner replans;
  # its own escape would fight that (docs/navigator.md, choice 10).
  - {name: navigator, args: ["--escape", "off"]}
lockstep: {robots: [r1], participants: [planner, navigator]}
starts:
  - {robot: r1, pose: {x: 7, y: 1.0, theta_deg: 90}}
goals:
  - {robot: r1, place: R2/desk, tolerance_m: 0.5}
