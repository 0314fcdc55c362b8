format_version: 1
id: trial-1-head-on
title: Single-vessel head-on encounter on a ferry route
description: >
  Every ship starts 200 s of sailing earlier than in the paper's trial, so that the decision point, now
  that the planner assesses a risk of collision a full horizon ahead, still comes about 70-100 s after the
  start and can be explained ahead of time.
  Trial 1 of the paper's user study. The own ship (Telemetron) follows a straight ferry leg northwards
  at 8 m/s; a target of the same type comes the other way, slightly to starboard of the route.
duration_s: 600
time_step_s: 0.5
own_ship:
  model: telemetron
  position_m: [-1600.0, 0.0]
  course_deg: 0.0
  speed_mps: 8.0
  route:
    waypoints_m: [[-1600.0, 0.0], [0.0, 0.0], [5000.0, 0.0]]
    speed_mps: 8.0
targets:
  - id: TS1
    position_m: [4600.0, 30.0]
    course_deg: 180.0
    speed_mps: 8.0
    length_m: 8.45
    width_m: 2.71
