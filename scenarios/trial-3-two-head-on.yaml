format_version: 1
id: trial-3-two-head-on
title: Two head-on vessels in succession on a ferry route
description: >
  Every ship starts 200 s of sailing earlier than in the paper's trial, so that the decision point, now
  that the planner assesses a risk of collision a full horizon ahead, still comes about 70-100 s after the
  start and can be explained ahead of time.
  Trial 3 of the paper's user study. The own ship (Telemetron) follows a straight ferry leg northwards
  at 8 m/s. Two targets of the same type come the other way at 8 m/s: TS1 starts 3000 m ahead, slightly
  to starboard of the route; TS2 follows 800 m behind it, slightly to port of the route, and reaches the
  own ship about 50 s after TS1. Both are head-on encounters (COLREG rule 14).
duration_s: 600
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
    position_m: [4600.0, 30.0]
    course_deg: 180.0
    speed_mps: 8.0
    length_m: 8.45
    width_m: 2.71
  - id: TS2
    position_m: [5400.0, -20.0]
    course_deg: 180.0
    speed_mps: 8.0
    length_m: 8.45
    width_m: 2.71
