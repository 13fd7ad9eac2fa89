# Issue 14 item 6, the d7_closed run that did not arrive (2): d7_closed.yaml
# with D7 closing at 47.70 s (step 954) instead of 40 s, on the robot in the
# doorway (one collision). (It was 47.20 s, step 944, before issue 18 item 1
# changed experiment 3's route, D1 now opening straight into C2: the robot
# reaches D7 ten steps later, and at step 944 it was no longer in the doorway,
# so the run went round through D5, R3, D6 in 2826 steps.) The
# plan is blocked and replanned from C2, but the leaf pushes the robot
# through into R4. The geometric level reports it off the route there and the
# topological level replans from R4, straight to the bookcase. Before that
# fix the executor kept heading for C2 from R4, wandered round through R3
# and C2 into R2 (the U-turn of d7_closed_at_d5.yaml), failed the mission,
# and the run went to its step limit. Closing times 47.20-47.25 s both did.
name: office_d7_closed_in_doorway
description: R1 -> R4/bookcase; D7 closes on the robot crossing it, which ends up in R4; replanned from there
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
  - {at_step: 954, close_gateway: D7}   # 47.70 s
