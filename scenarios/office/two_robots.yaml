# Two robots sent to different goals at once, on routes that share C2 (and
# the floor around D1, which opens onto C2 and J1): r1 from R1 to the bookcase in R4 (experiment 3's route), r2 from C1
# to the desk in R2 (experiment 1's). One planner and one navigator serve
# both. The same mission as tests/planner/system_test.cpp
# (Experiments.TwoRobotsToDifferentGoals), as a file. The world is the
# office plus r2 (two_robots/world.yaml says why it is a copy).
name: office_two_robots
description: r1 R1 -> R4/bookcase and r2 C1 -> R2/desk at once, through C2
world: two_robots/world.yaml
clock: {dt_s: 0.05, mode: lockstep}
end: {step_limit: 16000}
processes:
  - {name: planner, args: ["--map", "map.yaml"]}
  # Under the planner the navigator reports `stuck` and the planner replans;
  # its own escape would fight that (docs/navigator.md, choice 10).
  - {name: navigator, args: ["--escape", "off"]}
lockstep: {robots: [r1, r2], participants: [planner, navigator]}
starts:
  - {robot: r1, pose: {x: 2.5, y: 13, theta_deg: 0}}
  - {robot: r2, pose: {x: 7, y: 1.0, theta_deg: 90}}
goals:
  - {robot: r1, place: R4/bookcase, tolerance_m: 0.5}
  - {robot: r2, place: R2/desk, tolerance_m: 0.5}
