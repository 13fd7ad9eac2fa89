# Issue 19, item 3: experiment 3 (exp3.yaml) with a walker standing in D1,
# R1's only door, for 25 s, then walking off south through O1 into C1.
# The navigator tracks it (config/navigator_tracking.yaml); standing in the
# next door for obstacle_dwell_s (3 s) it blocks D1 by an obstacle, no
# route avoids D1, so the planner sends the same route again and the robot
# waits before D1 until the walker has gone, then goes on (docs/planner.md,
# "Blocked by an obstacle"): the mission must not fail. The walker stands
# 0.45 m beyond D1's line (in J1), so the robot waiting 1 m in front of the
# door does not touch it and the ring sees past it through the doorway.
# tests/planner/system_test.cpp, Experiments.WalkerStandingInTheOnlyDoorIsWaitedFor.
# The world is world.yaml's, written out here with the walker added.
name: office_d1_walker
description: R1 -> R4/bookcase; a walker stands 25 s in D1, R1's only door; the robot waits, then goes on
world:
  name: office
  resolution_m: 0.05
  wall_thickness_m: 0.1
  wall_height_m: 1.0

  sectors:
    - {id: R1, kind: room, frame: {x: 0, y: 10}, outline: [[0, 0], [8, 0], [8, 6], [0, 6]]}
    - {id: R2, kind: room, frame: {x: 8, y: 9}, outline: [[0, 0], [12, 0], [12, 7], [0, 7]]}
    - {id: R3, kind: room, frame: {x: 8, y: 0}, outline: [[0, 0], [12, 0], [12, 7], [0, 7]]}
    - {id: R4, kind: room, frame: {x: 20, y: 0}, outline: [[0, 0], [6, 0], [6, 16], [0, 16]]}
    - {id: C1, kind: corridor, frame: {x: 8, y: 0, theta_deg: 90}, outline: [[0, 0], [6, 0], [6, 2], [0, 2]]}
    - {id: C2, kind: corridor, frame: {x: 8, y: 7}, outline: [[0, 0], [12, 0], [12, 2], [0, 2]]}
    - {id: J1, kind: junction, frame: {x: 4, y: 6}, outline: [[0, 0], [4, 0], [4, 4], [0, 4]]}

  walls:
    - {id: north, from: [0, 16], to: [26, 16]}
    - {id: south, from: [6, 0], to: [26, 0]}
    - {id: east, from: [26, 0], to: [26, 16]}
    - {id: r1_west, from: [0, 10], to: [0, 16]}
    - {id: r1_south, from: [0, 10], to: [8, 10]}      # D1
    - {id: j1_west, from: [4, 6], to: [4, 10]}
    - {id: j1_south, from: [4, 6], to: [8, 6]}        # O1 (x 6..8)
    - {id: c1_west, from: [6, 0], to: [6, 6]}
    - {id: x8, from: [8, 0], to: [8, 16]}             # D3, O2; R1|R2 above y 10
    - {id: c2_south, from: [8, 7], to: [20, 7]}       # D5
    - {id: c2_north, from: [8, 9], to: [20, 9]}       # D4, D2
    - {id: x20, from: [20, 0], to: [20, 16]}          # D6, D7

  gateways:
    - {id: D1, kind: door, sectors: [R1, J1], centre: [6, 10], width_m: 1.4, wall: horizontal}
    - {id: D2, kind: door, sectors: [C2, R2], centre: [17, 9], width_m: 1.4, wall: horizontal}
    - {id: D3, kind: door, sectors: [C1, R3], centre: [8, 3], width_m: 1.4, wall: vertical}
    - {id: D4, kind: door, sectors: [C2, R2], centre: [12, 9], width_m: 1.4, wall: horizontal}
    - {id: D5, kind: door, sectors: [C2, R3], centre: [16, 7], width_m: 1.4, wall: horizontal}
    - {id: D6, kind: door, sectors: [R3, R4], centre: [20, 3], width_m: 1.4, wall: vertical}
    - {id: D7, kind: door, sectors: [C2, R4], centre: [20, 8], width_m: 1.4, wall: vertical}
    - {id: O1, kind: opening, sectors: [C1, J1], centre: [7, 6], width_m: 2.0, wall: horizontal}
    - {id: O2, kind: opening, sectors: [J1, C2], centre: [8, 8], width_m: 2.0, wall: vertical}

  objects:    # named furniture: a body, and the place a robot goes to
    - {id: desk, sector: R2, shape: box, size: [1.6, 0.8], height_m: 0.75, pose: {x: 12, y: 14},
       place: {x: 12, y: 12.9, theta_deg: 90}}
    - {id: bookcase, sector: R4, shape: box, size: [0.5, 1.6], height_m: 1.8, pose: {x: 25.6, y: 13},
       place: {x: 24.6, y: 13, theta_deg: 0}}

  obstacles:  # furniture the reactive level avoids; not in the topological map
    - {id: table_r1, shape: box, size: [1.2, 1.2], height_m: 0.75, pose: {x: 4, y: 13.5}}
    - {id: cabinet_r2, shape: box, size: [1.0, 0.6], height_m: 1.2, pose: {x: 15, y: 12}}
    - {id: chair_r4a, shape: cylinder, radius_m: 0.25, height_m: 0.9, pose: {x: 22, y: 6}}
    - {id: chair_r4b, shape: cylinder, radius_m: 0.25, height_m: 0.9, pose: {x: 23.5, y: 10.5}}

  places:
    - {id: start_c1, sector: C1, pose: {x: 7, y: 1.0, theta_deg: 90}}
    - {id: start_r1, sector: R1, pose: {x: 2.5, y: 13, theta_deg: 0}}
    - {id: c1_goal, sector: C1, pose: {x: 7, y: 2.5, theta_deg: -90}}

  robots:
    - id: r1                       # Robuter III-like omnidirectional platform
      start: {x: 7, y: 1.0, theta_deg: 90}
      radius_m: 0.35
      height_m: 0.6
      max_speed_mps: 0.6
      kinematics: omni           # the velocity vector moves <= max_accel * dt a step (docs/sim.md)
      max_accel_mps2: 1.0        # Table 3's largest grade, 1 m/s^2, reaches the robot
      sensors: {count: 16, fov_deg: 360, max_range_m: 5.0, min_range_m: 0.02, height_m: 0.3}
  moving_obstacles:
    # Scripted: into the doorway by t = 1.6 s, stands 25 s, then leaves at
    # 0.6 m/s south-east to O1 and down C1, away from the robot's route.
    - {id: walker_d1, shape: cylinder, radius_m: 0.25, height_m: 1.7,
       path: [[6.0, 8.6], [6.0, 9.55], [7.0, 6.5], [7.0, 2.0]], dwell_s: [0, 25, 0, 0], speed_mps: 0.6}
clock: {dt_s: 0.05, mode: lockstep}
end: {step_limit: 24000}
processes:
  - {name: planner, args: ["--map", "map.yaml"]}
  - {name: navigator, args: ["--escape", "off", "--params", "../../config/navigator_tracking.yaml"]}
lockstep: {robots: [r1], participants: [planner, navigator]}
starts:
  - {robot: r1, pose: {x: 2.5, y: 13, theta_deg: 0}}
goals:
  - {robot: r1, place: R4/bookcase, tolerance_m: 0.5}
