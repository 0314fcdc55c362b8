format_version: 1
id: trial-1-head-on
title: Single-vessel head-on encounter on a ferry route
description: >
  Trial 1 of the paper's user study. The own ship (Telemetron) follows a straight ferry leg northwards
  at 8 m/s; a target of the same type comes the other way, slightly to starboard of the route.
duration_s: 400
time_step_s: 0.5
own_ship:
  model: telemetron
  position_m: [0.0, 0.0]
  course_deg: 0.0
  speed_mps: 8.0
  route:
    waypoints_m: [[0.0, 0.0], [5000.0, 0.0]]
    speed_mps: 8.0
targets:
  - id: TS1
    position_m: [3000.0, 30.0]
    course_deg: 180.0
    speed_mps: 8.0
    length_m: 8.45
    width_m: 2.71
