# Topological map of the office world of the chapter's Fig. 7, written from
# docs/office.md. Format: docs/planner.md.
#
# Every sector has its own frame; everything inside a sector (outline,
# obstacles, gateway poses, places) is given in that frame. `frame` is the
# frame's pose in the simulator's global frame: the planner uses only the
# start sector's, as the robot's initial localisation, and places every other
# sector by chaining gateway poses (docs/planner.md, "Frames"). C1's frame is turned +90 deg (x runs north along the
# corridor, y points west), so global (gx, gy) is C1 (gy, 8 - gx).
# A gateway side's heading points into its sector; the two sides of one
# gateway are the same physical place, which is how frames are chained.
name: office

sectors:
  - id: R1                       # global x 0..8, y 10..16
    kind: room
    frame: {x: 0, y: 10, theta_deg: 0}
    outline: [[0, 0], [8, 0], [8, 6], [0, 6]]

  - id: R2                       # global x 8..20, y 9..16
    kind: room
    frame: {x: 8, y: 9, theta_deg: 0}
    outline: [[0, 0], [12, 0], [12, 7], [0, 7]]
    obstacles:
      - {id: desk, shape: box, x: 4, y: 5, size: [1.6, 0.8]}
    default_place: desk

  - id: R3                       # global x 8..20, y 0..7
    kind: room
    frame: {x: 8, y: 0, theta_deg: 0}
    outline: [[0, 0], [12, 0], [12, 7], [0, 7]]

  - id: R4                       # global x 20..26, y 0..16
    kind: room
    frame: {x: 20, y: 0, theta_deg: 0}
    outline: [[0, 0], [6, 0], [6, 16], [0, 16]]
    obstacles:
      - {id: bookcase, shape: box, x: 5.6, y: 13, size: [0.5, 1.6]}
    default_place: bookcase

  - id: C1                       # global x 6..8, y 0..6; frame turned on purpose
    kind: corridor
    frame: {x: 8, y: 0, theta_deg: 90}
    outline: [[0, 0], [6, 0], [6, 2], [0, 2]]

  # The floor x 4..8, y 6..10 (walls: world.yaml) is shared by J1 and C2's
  # west end, split along the diagonal O2 from D1's centre (6, 10) to C2's
  # south-west corner (8, 7), so that D1 opens onto both (docs/planner.md,
  # "A door onto two sectors"; docs/office.md).
  - id: C2                       # global x 8..20, y 7..9, and the triangle (6, 10), (8, 7), (8, 10)
    kind: corridor
    frame: {x: 8, y: 7, theta_deg: 0}
    outline: [[0, 0], [12, 0], [12, 2], [0, 2], [0, 3], [-2, 3]]

  - id: J1                       # global x 4..8, y 6..10 west of the diagonal (6, 10)-(8, 7)
    kind: junction
    frame: {x: 4, y: 6, theta_deg: 0}
    outline: [[0, 0], [4, 0], [4, 1], [2, 4], [0, 4]]

gateways:
  - id: D1                       # global (6, 10), R1's south wall: R1 on one face; J1 and C2 meet on the other
    kind: door
    width: 1.4
    sides:
      - {sector: R1, x: 6, y: 0, theta_deg: 90}
      - {sector: J1, x: 2, y: 4, theta_deg: -90}
      - {sector: C2, x: -2, y: 3, theta_deg: -90}

  - id: D2                       # global (17, 9)
    kind: door
    width: 1.4
    sides:
      - {sector: C2, x: 9, y: 2, theta_deg: -90}
      - {sector: R2, x: 9, y: 0, theta_deg: 90}

  - id: D3                       # global (8, 3), C1's east wall
    kind: door
    width: 1.4
    sides:
      - {sector: C1, x: 3, y: 0, theta_deg: 90}
      - {sector: R3, x: 0, y: 3, theta_deg: 0}

  - id: D4                       # global (12, 9)
    kind: door
    width: 1.4
    sides:
      - {sector: C2, x: 4, y: 2, theta_deg: -90}
      - {sector: R2, x: 4, y: 0, theta_deg: 90}

  - id: D5                       # global (16, 7)
    kind: door
    width: 1.4
    sides:
      - {sector: C2, x: 8, y: 0, theta_deg: 90}
      - {sector: R3, x: 8, y: 7, theta_deg: -90}

  - id: D6                       # global (20, 3)
    kind: door
    width: 1.4
    sides:
      - {sector: R3, x: 12, y: 3, theta_deg: 180}
      - {sector: R4, x: 0, y: 3, theta_deg: 0}

  - id: D7                       # global (20, 8)
    kind: door
    width: 1.4
    sides:
      - {sector: C2, x: 12, y: 1, theta_deg: 180}
      - {sector: R4, x: 0, y: 8, theta_deg: 0}

  - id: O1                       # global (7, 6): C1's north end
    kind: opening
    width: 2.0
    sides:
      - {sector: C1, x: 6, y: 1, theta_deg: 180}
      - {sector: J1, x: 3, y: 0, theta_deg: 90}

  - id: O2                       # global (6, 10)-(8, 7), centre (7, 8.5): the diagonal between J1 and C2
    kind: opening
    width: 3.606                 # the diagonal's length, sqrt(13)
    sides:
      - {sector: J1, x: 3, y: 2.5, theta_deg: -146.31}
      - {sector: C2, x: -1, y: 1.5, theta_deg: 33.69}

places:
  - {id: desk, sector: R2, x: 4, y: 3.9, theta_deg: 90}          # global (12, 12.9), facing north
  - {id: bookcase, sector: R4, x: 4.6, y: 13, theta_deg: 0}      # global (24.6, 13), facing east
  - {id: start_c1, sector: C1, x: 1, y: 1, theta_deg: 0}         # global (7, 1), facing north
  - {id: start_r1, sector: R1, x: 2.5, y: 3, theta_deg: 0}       # global (2.5, 13), facing east
  - {id: c1_goal, sector: C1, x: 2.5, y: 1, theta_deg: 0}        # global (7, 2.5)
