# Steering controller of the mobile robot, chapter section 4.2: zero-order
# Sugeno, product AND (Eq. 10), weighted average (Eq. 11); 4 distance x
# 9 goal-angle x 7 obstacle-angle sets = 252 rules.
#
# Inputs, in this order (SI units, radians, counter-clockwise positive):
#   1. distance       d >= 0 [m], robot to the nearest obstacle; pass the
#                     scan range (3.0) when nothing is in range ("very_far").
#   2. goal_angle     theta = alpha - beta [rad] in [-pi, pi], the chapter's
#                     definition: alpha the robot heading, beta the direction
#                     of the line robot -> goal. theta > 0 ("..._left" sets)
#                     means the heading points left (CCW) of the goal line,
#                     i.e. the goal lies to the right.
#   3. obstacle_angle gamma [rad] in [-pi, pi], bearing of the nearest
#                     obstacle from the heading; > 0 ("..._left") = on the left.
# Output:
#   steering          Delta theta [rad], the change of heading to command in
#                     this control step; > 0 turns left (CCW). Magnitudes:
#                     very small 0.05, small 0.15, big 0.35, very big 0.6.
#
# Table 2 of the chapter (gamma = far_left) is the last table, verbatim. Its
# header reads "v_j / mu_j": rows are the goal-angle sets v, columns the
# distance sets mu (very close, close, far, very far). The note under the
# table says the opposite, but the row labels (far right ... far left) are
# angle terms, so the note is taken to be a slip. Reading the cells, "right"
# rows mean the heading is right of the goal (goal on the left): with the
# obstacle far away the robot turns left towards the goal, with it close on
# the left it turns right, away; with the goal on the right ("left" rows)
# turning right does both, at every distance.
#
# The other six gamma slices are ours, derived from Table 2 by symmetry and
# the same common sense (docs/fuzzy.md explains each):
#   far_right, right, close_right: mirror images of far_left, left,
#     close_left (swap left/right in rows and in the output).
#   left (obstacle ahead-left, ~45 deg): very close -> right big, close ->
#     right small; far -> the goal turn one step weaker when the goal is on
#     the left (towards the obstacle), the goal turn otherwise; very far ->
#     the goal turn (Table 2's very-far column).
#   close_left (obstacle almost ahead): very close -> right very big, close ->
#     right big, far -> right very small (goal left) or at least right small
#     (goal right); very far -> the goal turn.
#   forward (obstacle dead ahead): go round it on the goal's side, with the
#     strength of close_left; goal straight ahead too -> turn right (the
#     tie-break; the only asymmetric cells of the rule base).
name: steering
description: Mobile robot steering controller (Tzafestas & Zavlangas, section 4.2, Table 2)
type: sugeno
conjunction: product

inputs:
  - name: distance
    description: distance from the robot to the nearest obstacle
    units: m
    range: [0.0, 3.0]
    terms:
      - {name: very_close, left_shoulder: [0.3, 0.6]}
      - {name: close, triangle: [0.3, 0.6, 1.2]}
      - {name: far, triangle: [0.6, 1.2, 2.0]}
      - {name: very_far, right_shoulder: [1.2, 2.0]}
  - name: goal_angle
    description: theta = heading - direction to goal (positive = heading left of goal, goal on the right)
    units: rad
    range: [-3.141592653589793, 3.141592653589793]
    terms:
      - {name: far_right, left_shoulder: [-1.4, -0.8]}
      - {name: right, triangle: [-1.4, -0.8, -0.4]}
      - {name: quite_right, triangle: [-0.8, -0.4, -0.15]}
      - {name: close_right, triangle: [-0.4, -0.15, 0.0]}
      - {name: forward, triangle: [-0.15, 0.0, 0.15]}
      - {name: close_left, triangle: [0.0, 0.15, 0.4]}
      - {name: quite_left, triangle: [0.15, 0.4, 0.8]}
      - {name: left, triangle: [0.4, 0.8, 1.4]}
      - {name: far_left, right_shoulder: [0.8, 1.4]}
  - name: obstacle_angle
    description: bearing of the nearest obstacle from the heading (positive = on the left)
    units: rad
    range: [-3.141592653589793, 3.141592653589793]
    terms:
      - {name: far_right, left_shoulder: [-1.4, -0.8]}
      - {name: right, triangle: [-1.4, -0.8, -0.3]}
      - {name: close_right, triangle: [-0.8, -0.3, 0.0]}
      - {name: forward, triangle: [-0.3, 0.0, 0.3]}
      - {name: close_left, triangle: [0.0, 0.3, 0.8]}
      - {name: left, triangle: [0.3, 0.8, 1.4]}
      - {name: far_left, right_shoulder: [0.8, 1.4]}

outputs:
  - name: steering
    description: change of heading for this step (positive = turn left, CCW)
    units: rad
    range: [-0.6, 0.6]
    defuzzifier: weighted_average
    default: 0.0            # unreachable: the input sets cover every value
    terms:
      - {name: right_very_big, constant: -0.6}
      - {name: right_big, constant: -0.35}
      - {name: right_small, constant: -0.15}
      - {name: right_very_small, constant: -0.05}
      - {name: "null", constant: 0.0}
      - {name: left_very_small, constant: 0.05}
      - {name: left_small, constant: 0.15}
      - {name: left_big, constant: 0.35}
      - {name: left_very_big, constant: 0.6}

# One table per obstacle-angle set; columns: very_close, close, far, very_far.
rules:
  # gamma = far_right: mirror image of Table 2 (gamma = far_left).
  - table:
      where: {obstacle_angle: far_right}
      rows: goal_angle
      columns: distance
      output: steering
      cells:
        far_right:    [left_very_big,    left_very_big,    left_very_big,    left_very_big]
        right:        [left_big,         left_big,         left_big,         left_big]
        quite_right:  [left_small,       left_small,       left_small,       left_small]
        close_right:  [left_very_small,  left_very_small,  left_very_small,  left_very_small]
        forward:      ["null",           "null",           "null",           "null"]
        close_left:   [left_big,         left_small,       right_very_small, right_very_small]
        quite_left:   [left_big,         left_small,       right_small,      right_small]
        left:         [left_big,         left_small,       right_big,        right_big]
        far_left:     [left_big,         left_small,       right_very_big,   right_very_big]
  # gamma = right: mirror image of the gamma = left slice.
  - table:
      where: {obstacle_angle: right}
      rows: goal_angle
      columns: distance
      output: steering
      cells:
        far_right:    [left_very_big,    left_very_big,    left_very_big,    left_very_big]
        right:        [left_big,         left_big,         left_big,         left_big]
        quite_right:  [left_big,         left_small,       left_small,       left_small]
        close_right:  [left_big,         left_small,       left_very_small,  left_very_small]
        forward:      [left_big,         left_small,       "null",           "null"]
        close_left:   [left_big,         left_small,       "null",           right_very_small]
        quite_left:   [left_big,         left_small,       right_very_small, right_small]
        left:         [left_big,         left_small,       right_small,      right_big]
        far_left:     [left_big,         left_small,       right_big,        right_very_big]
  # gamma = close_right: mirror image of the gamma = close_left slice.
  - table:
      where: {obstacle_angle: close_right}
      rows: goal_angle
      columns: distance
      output: steering
      cells:
        far_right:    [left_very_big,    left_very_big,    left_very_big,    left_very_big]
        right:        [left_very_big,    left_big,         left_big,         left_big]
        quite_right:  [left_very_big,    left_big,         left_small,       left_small]
        close_right:  [left_very_big,    left_big,         left_small,       left_very_small]
        forward:      [left_very_big,    left_big,         left_small,       "null"]
        close_left:   [left_very_big,    left_big,         left_very_small,  right_very_small]
        quite_left:   [left_very_big,    left_big,         left_very_small,  right_small]
        left:         [left_very_big,    left_big,         left_very_small,  right_big]
        far_left:     [left_very_big,    left_big,         left_very_small,  right_very_big]
  # gamma = forward: obstacle dead ahead; pass it on the goal's side, goal ahead -> right.
  - table:
      where: {obstacle_angle: forward}
      rows: goal_angle
      columns: distance
      output: steering
      cells:
        far_right:    [left_very_big,    left_very_big,    left_very_big,    left_very_big]
        right:        [left_very_big,    left_big,         left_big,         left_big]
        quite_right:  [left_very_big,    left_big,         left_small,       left_small]
        close_right:  [left_very_big,    left_big,         left_small,       left_very_small]
        forward:      [right_very_big,   right_big,        right_small,      "null"]
        close_left:   [right_very_big,   right_big,        right_small,      right_very_small]
        quite_left:   [right_very_big,   right_big,        right_small,      right_small]
        left:         [right_very_big,   right_big,        right_big,        right_big]
        far_left:     [right_very_big,   right_very_big,   right_very_big,   right_very_big]
  # gamma = close_left: obstacle almost ahead on the left; turn right firmly unless very far.
  - table:
      where: {obstacle_angle: close_left}
      rows: goal_angle
      columns: distance
      output: steering
      cells:
        far_right:    [right_very_big,   right_big,        right_very_small, left_very_big]
        right:        [right_very_big,   right_big,        right_very_small, left_big]
        quite_right:  [right_very_big,   right_big,        right_very_small, left_small]
        close_right:  [right_very_big,   right_big,        right_very_small, left_very_small]
        forward:      [right_very_big,   right_big,        right_small,      "null"]
        close_left:   [right_very_big,   right_big,        right_small,      right_very_small]
        quite_left:   [right_very_big,   right_big,        right_small,      right_small]
        left:         [right_very_big,   right_big,        right_big,        right_big]
        far_left:     [right_very_big,   right_very_big,   right_very_big,   right_very_big]
  # gamma = left: obstacle ahead-left; Table 2 plus a weaker goal turn towards it when far.
  - table:
      where: {obstacle_angle: left}
      rows: goal_angle
      columns: distance
      output: steering
      cells:
        far_right:    [right_big,        right_small,      left_big,         left_very_big]
        right:        [right_big,        right_small,      left_small,       left_big]
        quite_right:  [right_big,        right_small,      left_very_small,  left_small]
        close_right:  [right_big,        right_small,      "null",           left_very_small]
        forward:      [right_big,        right_small,      "null",           "null"]
        close_left:   [right_big,        right_small,      right_very_small, right_very_small]
        quite_left:   [right_big,        right_small,      right_small,      right_small]
        left:         [right_big,        right_big,        right_big,        right_big]
        far_left:     [right_very_big,   right_very_big,   right_very_big,   right_very_big]
  # gamma = far_left: Table 2 of the chapter, verbatim.
  - table:
      where: {obstacle_angle: far_left}
      rows: goal_angle
      columns: distance
      output: steering
      cells:
        far_right:    [right_big,        right_small,      left_very_big,    left_very_big]
        right:        [right_big,        right_small,      left_big,         left_big]
        quite_right:  [right_big,        right_small,      left_small,       left_small]
        close_right:  [right_big,        right_small,      left_very_small,  left_very_small]
        forward:      ["null",           "null",           "null",           "null"]
        close_left:   [right_very_small, right_very_small, right_very_small, right_very_small]
        quite_left:   [right_small,      right_small,      right_small,      right_small]
        left:         [right_big,        right_big,        right_big,        right_big]
        far_left:     [right_very_big,   right_very_big,   right_very_big,   right_very_big]
