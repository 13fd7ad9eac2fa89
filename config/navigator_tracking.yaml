# fzm-navigator parameters (docs/navigator.md). Units: SI, angles as named.
# Paths are relative to this file.
#
# config/navigator.yaml (the shipped configuration) with tracking of moving
# obstacles and the guard on (issue 19; docs/navigator.md, "Tracking moving
# obstacles" and "The guard"): everything above the `tracking:` section is
# that file's, unchanged.

# The chapter's steering controller (section 4.2, Table 2): inputs d, theta, gamma.
steering:
  file: controllers/steering.yaml
  inputs: {distance: distance, goal_angle: goal_angle, obstacle_angle: obstacle_angle}
  output: steering
  angle_unit: rad            # of theta, gamma and the output in that file

# The chapter's velocity controller (Table 3): inputs d, d_g.
velocity:
  file: controllers/velocity.yaml
  inputs: {distance: obstacle_distance, goal_distance: goal_distance}
  output: acceleration
  output_unit: per_second    # the file's output is m/s^2: delta_v = output * dt
  output_scale: 1.0
  # d for the velocity controller is the nearest obstacle in this frontal
  # sector (full width); 360 = the whole scan cylinder, as the chapter.
  obstacle_sector_deg: 120

behaviors:
  seek: fuzzy                # the chapter's two fuzzy controllers
  escape: plan               # used only when escape.enabled: plan or wall_follow

# steering_velocity: both controllers (Fig. 9 (b)); steering_only: constant
# speed (Fig. 9 (a)).
speed_mode: steering_velocity
constant_speed_mps: 0.3

# Radius of the sensor ring around the robot's centre (= the footprint's,
# the simulator's default ring); the escape's free-space checks use it.
footprint_radius_m: 0.35
# Radius of the scan cylinder, as clearance from the sensor ring. Beyond
# 2.0 m the controllers' distance sets are all "very_far".
scan_radius_m: 2.0
# d_j fed to both controllers = measured clearance + this offset. The
# chapter does not say from where d is measured; its sets are tuned "by
# trial and error". 0.2 m was chosen on the four Robuter scenarios: with 0
# the sets make a 1.3 m doorway look "very close" on both sides (scenario (b)
# never gets through); with the full footprint radius (0.35) clearances drop
# to 0.18 m. docs/navigator.md has the table.
distance_offset_m: 0.2
# Fed when nothing is inside the cylinder: distance "auto" = the top of the
# controllers' distance universe (3.0 m, "very_far"); angle far_left, the
# slice of Table 2.
no_obstacle: {distance_m: auto, angle_deg: 90}

arrival_tolerance_m: 0.2     # when the goal gives none
default_max_speed_mps: 0.5   # when the goal gives none
creep_speed_mps: 0.05        # floor on speed while not arrived and the front is clear
creep_clearance_m: 0.4
max_delta_heading_deg: 35    # per step (the controller's largest output is 0.6 rad)
max_delta_speed_mps: 0.1     # per step
default_dt_s: 0.05           # until fzm/sim/clock says

input_deadline_s: 0.5        # wall clock: a step's state + scan must both arrive within this
command_valid_for_s: 0.5

# Turn commitment (docs/navigator.md): while an obstacle this close is in the
# frontal sector (or anywhere, while halted), keep the first turn direction
# the steering controller chose.
commit: {enabled: true, distance_m: 1.2, sector_deg: 90, min_turn_deg: 3, halted_speed_mps: 0.02}

stuck:
  window_s: 8.0              # simulated time without progress -> stuck
  min_progress_m: 0.25
  halted_s: 2.0              # halted (below halted_speed_mps) this long short of the goal -> stuck at once
  halted_speed_mps: 0.02

# Escape from local minima (docs/navigator.md, choices), entered when stuck.
# Off (`--escape off`): no escape; the other additions stay on. The
# chapter's navigator, every addition off, is config/navigator_chapter.yaml.
escape:
  enabled: true
  # Both escapes:
  speed_mps: 0.25
  leave_margin_m: 0.3        # leave only when this much closer to the goal than where the escape began
  max_duration_s: 90.0       # give up (stuck) after this long ...
  stall_s: 10.0              # ... or when not stall_distance_m from where it was stall_s ago
  stall_distance_m: 0.5
  # plan: every scan goes into a rolling occupancy grid (OctoMap's sensor
  # model); when stuck, A* on it (unknown cells free) to the goal, followed
  # through a look-ahead point and searched again as the ring sees more.
  plan:
    resolution_m: 0.05
    window_m: 16.0           # the grid's edge, centred on the robot
    max_range_m: 3.0         # readings beyond this are not mapped
    inscribed_margin_m: 0.07 # cells nearer an obstacle than footprint + this cannot hold the robot
    inflation_m: 0.4         # paths pay extra within this beyond that ...
    cost_weight: 4.0         # ... up to (1 + this) times the length
    replan_s: 0.5            # and whenever a newly seen obstacle is on the way
    carrot_m: 0.3            # steer at the path point this far ahead
    leave_clearance_m: 0.2   # leave when the map's straight line to the goal keeps inscribed + this
    background: false        # true: search on a worker thread, the next step takes the path up
  # wall_follow: boundary following, left by a Bug-like rule.
  side: auto                 # auto: the side the free space towards the goal says; left; right
  pass_clearance_m: 0.1      # passable = the footprint grown by this is free (gaps >= 0.9 m)
  wall_distance_m: 0.4       # clearance kept from the boundary where there is room
  look_ahead_m: 0.5          # a direction is followed when it is free this far
  follow_radius_m: 1.5       # boundary searched within this clearance; the goal's direction must be free this far to leave
  hit_memory_m: 0            # > 0: stuck this near where a recent escape began: the other side
  loop_radius_m: 0.4         # back within this of the start after 2 m: follow the other side

# Moving obstacles (issue 19): the tracker every step; movers' trails
# forgotten by the plan escape's map; the nearest mover's predicted
# clearance as the velocity controller's d; yield (move aside) when a mover
# is on a collision course with a slow robot.
tracking:
  enabled: true
  predicted_distance: true
  yield_ttc_s: 3.0           # yield to a mover this soon to collide ...
  yield_below_speed_mps: 0.2 # ... while slower than this
  yield_speed_mps: 0.5       # forward speed of the move aside
  yield_reverse_mps: 0       # > 0: back off when the way aside is behind (the rooms' robots cannot reverse)
  clear_radius_m: 0.6        # map cells this near a mover's trail (not where it is) are forgotten
  clear_trail_s: 1.0
  # The approach cue (docs/navigator.md, "The guard"): a body closing on the
  # robot before its track is classified moving caps the robot's speed
  # toward it, as a mover does; only a track whose measured centroid has
  # come toward the robot at tracking.tracker.approach_mean_speed_mps
  # (0.2 m/s, the default) since its birth (a door jamb's sliding return
  # has not). Measured on the quality benchmark, it takes distracted
  # walkers 78 -> 85 % and 21 -> 13 at-fault collisions in 100 rooms, the
  # doorway 94 % and 0 at fault as without it, the other rows within a
  # room (docs/navigator.md, "With the approach cue").
  approach_cue: true
  tracker:
    horizon_s: 3.0           # predicted clearance / time to collision looked for this far ahead

# The guard: every behaviour's speed capped so that braking at brake_mps2
# stops short of the ring's returns along the direction of travel, and of
# the returns it saw in the last memory_s (between its beams); a tracked
# mover's own approach counted in.
guard:
  enabled: true
  margin_m: 0.03
  brake_mps2: 0.5
  stop_margin_m: 0.05
  look_m: 3.0
  join_m: 0.7
  memory_s: 1.0
  # What is ahead may itself close at 0.75 m/s (a walker that does not see
  # the robot: 0.5-1.0 m/s on the quality benchmark): the robot keeps a
  # speed it can shed before they meet, not only before it reaches the
  # return. Measured (docs/navigator.md, "The guard"): distracted walkers
  # 84 -> 95 % and 12 -> 1 at-fault collisions in 100 rooms; 1.0 m/s gave
  # 96 % and 1 but cost the doorway (88 %) and the high static rooms (98 %).
  ahead_closing_mps: 0.75
  # Opt-in, off here (docs/navigator.md, "A return that closes by
  # itself"): a return that comes nearer between scans by more than the
  # robot's own motion explains caps the robot's speed toward it wherever
  # it is, and closing_turn_m withholds turns toward it (or a tracked
  # mover) within that clearance. Measured with 0.2 and 0.5 (200 rooms,
  # docs/measured.md): pedestrians 3 -> 0 and distracted walkers 2 -> 0
  # at-fault collisions, but the doorway 94.5 -> 89.5 % and the
  # high-density static rooms 100 -> 96 %.
  measured_closing_min_mps: 0
  measured_closing_max_mps: 1.5
  closing_turn_m: 0
