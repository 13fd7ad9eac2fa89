# fzm-planner parameters (docs/planner.md): `fzm-planner --params config/planner.yaml`.
# Every value here is the built-in default (fzm-planner --list-params); the
# command-line options (--via-tolerance, --max-speed, ...) override the file.

# The geometric level: executing a plan's steps.
via_tolerance_m: 0.5       # a via point (sub-goal, step end) counts as passed this close
goal_tolerance_m: 0.4      # the mission's goal counts as reached this close
max_speed_mps: 0.5         # LocalGoal.max_speed_mps inside sectors
door_speed_mps: 0.3        # ... on get-close-to and cross steps
blocked_radius_m: 3.0      # the navigator stuck this close to the next door: that door is blocked
max_retries: 6             # stuck elsewhere: skip a via point or re-plan, this often per step
door_tolerance_m: 0.2      # get-close-to a door: this close (lined up before crossing)
door_retries: 1            # stuck before a door: approach it again this often before it counts as blocked
opening_approach_m: 0.8    # a step ending at an opening lines up this far in front of it
# A tracked obstacle (fzm/nav/tracks) standing in the next door (docs/planner.md, "Blocked").
obstacle_dwell_s: 3.0      # standing in it this long (simulated time) blocks the door
obstacle_clear_s: 1.0      # waiting before such a door: held once a track stood in it this long, on once none has
obstacle_speed_mps: 0.35   # standing: not flagged moving and slower than this (a standing walker's estimate: up to 0.26)
obstacle_depth_m: 0.6      # in the door: within this of its line, on either side
obstacle_radius_m: 0.2     # a track's body spans at least this about its position
passage_margin_m: 0.1      # obstructed: less than 2 x robot radius + this of the width free

# The topological level.
max_replans: 10            # replans per mission before it fails
arrival_tolerance_m: 0.5   # arrived only with the robot's own pose this close to the goal
sim_silence_s: 1.5         # no clock or state from fzm-sim this long (wall clock): missions paused
sim_exit_after_s: 5.0      # ... this long: --exit-on-clock-end exits with status 3

# Sub-goals inside a sector: descent on an attractive/repulsive potential.
potential_field:
  attraction: 1.0
  repulsion: 0.4
  influence_m: 1.0         # d0: obstacles farther than this do not repel
  robot_radius_m: 0.35     # distances are measured from the robot's rim
  step_m: 0.05
  subgoal_spacing_m: 1.0
  goal_tolerance_m: 0.1
  stall_steps: 40
  stall_progress_m: 0.15
  grid_m: 0.1
  max_steps: 5000
