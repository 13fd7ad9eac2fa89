# Arm fuzzy unit for link 3 of the 3-link SCARA arm, chapter section 3:
# Mamdani, product AND (the sigma of section 3.2), Eq. (5) weighted average of
# the output sets' representative values (their centroids; the sets are
# symmetric triangles, so the peaks). Switch `defuzzifier` to `centroid` for
# the sampled centroid (implication minimum, resolution 100).
#
# Sign convention: the chapter's, which is counter-clockwise-positive as the
# project's: an obstacle on the left (CCW side) of a link gives a NEGATIVE
# distance, on the right a positive one; delta_theta = theta - theta_target is
# positive when the target lies to the right (clockwise); a positive command
# moves the link to the left (counter-clockwise).
#
# Inputs, in this order:
#   1. distance (d3)
#   2. delta_theta (dtheta3)
#   distance: signed distance [m] from link 3 to the nearest obstacle on one
#     side, in [-0.4, 0.4] (the universe; the scenario's scan_horizon_m, 0.5 m
#     shipped, may reach past it: there the far set is full); nothing in range: pass -0.4
#     (far_left) in the left pass, +0.4 (far_right) in the right pass.
#   delta_theta: theta3 - theta3_target [rad], not wrapped: joint limits are below pi, and the short way round could cross one (docs/arm.md).
# Output:
#   tau: motor command, dimensionless fraction of the joint's rated speed,
#     in [-1, 1] (> 0 = move left, CCW); the arm service scales it.
#
# Use (chapter section 3.1): each step, evaluate once with the left-side
# distances (all inputs' nearest obstacles on the left) and once with the
# right-side distances, and add the two commands.
#
# Rules: Table 1 of the chapter (the FAM of link 2). Its garbled header is
# read as: columns = distance sets far left, left, close left, close right,
# right, far right; rows = delta_theta sets far left, left, contact (at the
# target), right, far right. The table is mirror-symmetric (swap left/right
# in rows, columns and cells), which supports this reading.
# Link 3 uses the same FAM: the chapter gives only link 2's and builds the
# others "by the same common sense". Its distance sets are link 2's scaled by
# 0.8 (the short distal link sweeps less, so it reacts later).
name: arm_link3
description: Arm fuzzy unit for link 3 (Tzafestas & Zavlangas, section 3, Table 1)
type: mamdani
conjunction: product
implication: minimum

inputs:
  - name: distance
    description: signed distance from link 3 to the nearest obstacle (left < 0 < right)
    units: m
    range: [-0.4, 0.4]
    terms:
      - {name: far_left, left_shoulder: [-0.28, -0.2]}
      - {name: left, trapezoid: [-0.28, -0.2, -0.16, -0.08]}
      - {name: close_left, trapezoid: [-0.16, -0.08, 0.0, 0.0]}
      - {name: close_right, trapezoid: [0.0, 0.0, 0.08, 0.16]}
      - {name: right, trapezoid: [0.08, 0.16, 0.2, 0.28]}
      - {name: far_right, right_shoulder: [0.2, 0.28]}
  - name: delta_theta
    description: theta - theta_target (positive = target on the right, clockwise)
    units: rad
    range: [-3.141592653589793, 3.141592653589793]
    terms:
      - {name: far_left, left_shoulder: [-0.6, -0.3]}
      - {name: left, trapezoid: [-0.6, -0.3, -0.15, -0.02]}
      - {name: contact, trapezoid: [-0.15, -0.02, 0.02, 0.15]}
      - {name: right, trapezoid: [0.02, 0.15, 0.3, 0.6]}
      - {name: far_right, right_shoulder: [0.3, 0.6]}

outputs:
  - name: tau
    description: motor command (positive = move left, counter-clockwise)
    units: "1"
    range: [-1.4, 1.4]
    defuzzifier: weighted_average
    resolution: 100
    default: 0.0            # unreachable: the input sets cover every value
    terms:
      - {name: Rbb, triangle: [-1.4, -1.0, -0.6]}   # very big to the right
      - {name: Rb, triangle: [-0.9, -0.6, -0.3]}    # big to the right
      - {name: Rs, triangle: [-0.5, -0.3, -0.1]}    # small to the right
      - {name: Rss, triangle: [-0.2, -0.1, 0.0]}    # very small to the right
      - {name: nil, triangle: [-0.1, 0.0, 0.1]}
      - {name: Lss, triangle: [0.0, 0.1, 0.2]}      # very small to the left
      - {name: Ls, triangle: [0.1, 0.3, 0.5]}       # small to the left
      - {name: Lb, triangle: [0.3, 0.6, 0.9]}       # big to the left
      - {name: Lbb, triangle: [0.6, 1.0, 1.4]}      # very big to the left

rules:
  # Table 1: rows delta_theta, columns distance
  # (far_left, left, close_left, close_right, right, far_right).
  - table:
      rows: delta_theta
      columns: distance
      output: tau
      cells:
        far_left:  [Ls,  Rs,  Rbb, Lb,  Ls,  Ls]
        left:      [Lss, Rs,  Rbb, Ls,  Lss, Lss]
        contact:   [nil, nil, nil, nil, nil, nil]
        right:     [Rss, Rss, Rs,  Lbb, Ls,  Rss]
        far_right: [Rs,  Rs,  Rb,  Lbb, Ls,  Rs]
