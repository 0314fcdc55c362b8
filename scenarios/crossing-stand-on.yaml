format_version: 1
id: crossing-stand-on
title: Single-vessel crossing from port (own ship stands on)
description: >
  The own ship (Telemetron) follows a straight leg northwards at 8 m/s; a target of the same type
  crosses from port on course 090 at 8 m/s, so that both would reach the crossing point 2400 m up the
  route at the same time (t = 300 s). The target is on the own ship's port side: the target is the
  give-way vessel (COLREG rule 15) but, as in all scenarios here, it keeps its course and speed, so the
  own ship, as stand-on vessel, may have to act on its own (rule 17).
duration_s: 450
time_step_s: 0.5
own_ship:
  model: telemetron
  position_m: [0.0, 0.0]
  course_deg: 0.0
  speed_mps: 8.0
  route:
    waypoints_m: [[0.0, 0.0], [6000.0, 0.0]]
    speed_mps: 8.0
targets:
  - id: TS1
    position_m: [2400.0, -2400.0]
    course_deg: 90.0
    speed_mps: 8.0
    length_m: 8.45
    width_m: 2.71
