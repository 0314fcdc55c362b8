format_version: 1
id: trial-2-crossing
title: Single-vessel crossing from starboard on a ferry route (own ship gives way)
description: >
  Every ship starts 200 s of sailing earlier than in the paper's trial, so that the decision point, now
  that the planner assesses a risk of collision a full horizon ahead, still comes about 70-100 s after the
  start and can be explained ahead of time.
  Trial 2 of the paper's user study. The own ship (Telemetron) follows a straight ferry leg northwards
  at 8 m/s; a target of the same type crosses from starboard on course 270 at 8 m/s, so that both would
  reach the crossing point 1840 m up the route at the same time (t = 430 s). The target is on the own
  ship's starboard side, so the own ship is the give-way vessel (COLREG rule 15).
duration_s: 580
time_step_s: 0.5
own_ship:
  model: telemetron
  position_m: [-1600.0, 0.0]
  course_deg: 0.0
  speed_mps: 8.0
  route:
    waypoints_m: [[-1600.0, 0.0], [0.0, 0.0], [6000.0, 0.0]]
    speed_mps: 8.0
targets:
  - id: TS1
    position_m: [1840.0, 3440.0]
    course_deg: 270.0
    speed_mps: 8.0
    length_m: 8.45
    width_m: 2.71
