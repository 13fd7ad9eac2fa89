# Experiment 3 with the planner's two levels (chapter Fig. 6) as two
# processes: they talk only through topics, and the lockstep protocol hands
# a level the other's outputs one step later whether they share a process or
# not, so this run takes exactly as many steps as exp3.yaml (the hash
# differs: the samples carry the levels' own writer names).
name: office_exp3_split_levels
description: exp3 with fzm-planner --level topological and --level geometric as separate processes
world: world.yaml
clock: {dt_s: 0.05, mode: lockstep}
end: {step_limit: 16000}
processes:
  - {name: planner, args: ["--map", "map.yaml", "--level", "topological"]}
  - {name: planner, args: ["--map", "map.yaml", "--level", "geometric"]}
  - {name: navigator, args: ["--escape", "off"]}
lockstep: {robots: [r1], participants: [planner/topological, planner/geometric, navigator]}
starts:
  - {robot: r1, pose: {x: 2.5, y: 13, theta_deg: 0}}
goals:
  - {robot: r1, place: R4/bookcase, tolerance_m: 0.5}
