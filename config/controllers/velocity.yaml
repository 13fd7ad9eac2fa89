# Velocity controller of the mobile robot, chapter section 4.2: zero-order
# Sugeno, product AND (Eq. 16), weighted average (Eq. 17). Table 3 verbatim.
#
# Inputs, in this order (SI units):
#   1. obstacle_distance d >= 0 [m], robot to the nearest obstacle; pass the
#                        scan range (3.0) when nothing is in range. Same four
#                        sets as the steering controller's distance.
#   2. goal_distance     d_g >= 0 [m], robot to the goal configuration.
# Output:
#   acceleration         Delta v [m/s^2], acceleration command for the drive;
#                        the navigator integrates it and keeps the speed in
#                        [0, v_max] (the table brakes hard at the goal).
#
# Reading of Table 3: its header is "v(d_g) / mu(d)", the same rows/columns
# pattern as Table 2's "v_j / mu_j", so rows are the goal-distance sets
# (contact, very close, close, far, very far) and columns the obstacle-distance
# sets (very close, close, far, very far) -- exactly the four distance sets of
# the steering controller. The note under the table (copied from Table 2's)
# says rows are obstacle distances; the cells read better our way: with the
# goal very close the robot brakes hard if an obstacle is very close and only
# gently ("negative low") if the way is clear. "contact" = goal reached.
name: velocity
description: Mobile robot velocity controller (Tzafestas & Zavlangas, section 4.2, Table 3)
type: sugeno
conjunction: product

inputs:
  - name: obstacle_distance
    description: distance from the robot to the nearest obstacle
    units: m
    range: [0.0, 3.0]
    terms:
      - {name: very_close, left_shoulder: [0.3, 0.6]}
      - {name: close, triangle: [0.3, 0.6, 1.2]}
      - {name: far, triangle: [0.6, 1.2, 2.0]}
      - {name: very_far, right_shoulder: [1.2, 2.0]}
  - name: goal_distance
    description: distance from the robot to the goal
    units: m
    range: [0.0, 10.0]
    terms:
      - {name: contact, left_shoulder: [0.05, 0.2]}
      - {name: very_close, triangle: [0.05, 0.2, 0.5]}
      - {name: close, triangle: [0.2, 0.5, 1.0]}
      - {name: far, triangle: [0.5, 1.0, 2.0]}
      - {name: very_far, right_shoulder: [1.0, 2.0]}

outputs:
  - name: acceleration
    description: acceleration command for the drive motors
    units: m/s^2
    range: [-1.0, 1.0]
    defuzzifier: weighted_average
    default: 0.0            # unreachable: the input sets cover every value
    terms:
      - {name: negative_high, constant: -1.0}
      - {name: negative, constant: -0.5}
      - {name: negative_low, constant: -0.2}
      - {name: nil, constant: 0.0}
      - {name: positive_low, constant: 0.2}
      - {name: positive, constant: 0.5}
      - {name: positive_high, constant: 1.0}

rules:
  # Table 3: rows goal_distance, columns obstacle_distance
  # (very_close, close, far, very_far).
  - table:
      rows: goal_distance
      columns: obstacle_distance
      output: acceleration
      cells:
        contact:    [negative_high, negative_high, negative_high, negative_high]
        very_close: [negative_high, negative_high, negative,      negative_low]
        close:      [negative_high, negative,      nil,           nil]
        far:        [negative_high, negative,      positive_low,  positive]
        very_far:   [negative_high, negative,      positive,      positive_high]
