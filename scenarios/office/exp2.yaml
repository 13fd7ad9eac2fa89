# Experiment 2 of §5.3: from R1 to a position in corridor C1. Expected plan
# (`fzm plan --map map.yaml --from R1/start_r1 --to C1/c1_goal`):
# traverse-room R1, get-close-to D1, cross D1 (into J1), reverse-junction J1,
# follow-corridor C1, get-close-to c1_goal; in the chapter's words: "first
# traverse room R1 up to door D1, get-close-to door D1, then cross it, then
# reverse junction J1, then follow corridor C1, and finally get-close-to
# goal position." (the chapter has no comma before "and finally" here).
name: office_exp2
description: R1 -> C1 (c1_goal) through D1 and J1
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
  - {robot: r1, pose: {x: 2.5, y: 13, theta_deg: 0}}
goals:
  - {robot: r1, place: C1/c1_goal, tolerance_m: 0.5}
