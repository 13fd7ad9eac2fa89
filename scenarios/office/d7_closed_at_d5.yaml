# Issue 14 item 6, the d7_closed run that did not arrive (1): d7_closed.yaml
# with D7 closing at 38.30 s (step 766) instead of 40 s, as the robot passes
# D5's mouth at 0.5 m/s. The replan's first goal (1 m in front of D5) is then
# 0.7 m behind it; the reactive level's U-turn carries it north through D2
# into R2 (grazing D2's jamb: one collision; none since issue 18 item 1's
# map, on which step 766 still carries it into R2 through D2). The geometric level reports it
# off the route there and the topological level replans from R2 (through D2,
# C2, D5, R3, D6). Before that fix the executor kept planning in C2's local
# map from R2, drove into the wall, failed the mission, and the run went to
# its step limit. Closing times 38.20-38.55 s all did (docs/planner.md,
# "Off the route").
name: office_d7_closed_at_d5
description: R1 -> R4/bookcase; D7 closes as the robot passes D5, which carries it into R2; replanned from there
world: world.yaml
clock: {dt_s: 0.05, mode: lockstep}
end: {step_limit: 24000}
processes:
  - {name: planner, args: ["--map", "map.yaml"]}
  - {name: navigator, args: ["--escape", "off"]}
lockstep: {robots: [r1], participants: [planner, navigator]}
starts:
  - {robot: r1, pose: {x: 2.5, y: 13, theta_deg: 0}}
goals:
  - {robot: r1, place: R4/bookcase, tolerance_m: 0.5}
events:
  - {at_step: 766, close_gateway: D7}   # 38.30 s
