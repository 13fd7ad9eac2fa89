# fzm-arm parameters (docs/arm.md). Paths are relative to this file.
# One fuzzy unit per link, base outwards (chapter §3.1); each file names its
# inputs delta_theta, distance and distal_distance_<k> for the distal links.
controllers:
  - controllers/arm_link1.yaml
  - controllers/arm_link2.yaml
  - controllers/arm_link3.yaml
# Distal links' distances fed to proximal units (chapter §3.1). false: a
# proximal unit is told "far" for every distal link.
propagation: true
# A distal link's distance is passed on only while that link is "about to
# collide" (chapter 3.2): |d_k| <= this [m]; farther, "far". 0: always.
# 0.06 m = two link radii: wider ranges make the shipped distal rules
# (don't-care on delta_theta) hold links 1-2 in local minima in Fig. 8 (b)
# and (c) (docs/arm.md, "Propagation range").
propagation_range_m: 0.06
# The proximal units' rule form (docs/arm.md, "The two distal rule forms"):
# one_input = the controller files' rules as written (Table 1 plus one-input
# "IF distal_distance_k is close_left THEN Rb" rules); conjunctive = the
# chapter's form "IF d_j is A AND ... AND d_n is A AND delta_theta is B THEN
# tau", built from the same files (their Table 1 and distal rules);
# conjunctive_as_own = that form with a close distal link read as the unit's
# own distance. The range above applies to every form. one_input: the
# measurements of docs/arm.md favour it.
distal_rules: one_input
# Arrival tolerance [rad] when an ArmTarget's tolerance_rad is 0.
arrival_tolerance_rad: 0.035
# ARM_STUCK after this much simulated time [s] without the distance to the
# target falling by stuck_progress_rad.
stuck_time_s: 4.0
stuck_progress_rad: 0.01
# Wall-clock deadline [s] on ArmState/LinkProximity: past it, zero motion
# and ARM_STOPPED.
input_deadline_s: 1.0
# JointCommand.valid_for_s [s]: how long the simulator may hold a command.
command_validity_s: 0.2
# Scale of the superposed command (sum of the left and right passes) before
# it is clamped to [-1, 1].
output_gain: 1.0
