format_version: 1
id: trial-4-crossing-give-way-and-stand-on
title: Two crossing vessels, one from starboard (give way) and one from port (stand on)
description: >
  Trial 4 of the paper's user study. The own ship (Telemetron) follows a ferry route northwards at
  8 m/s, with a gentle bend to starboard (about 13 deg) 3400 m up the route, well after the encounter.
  TS1 crosses from starboard on course 270 at 8 m/s towards the point 2400 m up the route, reaching it
  with the own ship (t = 300 s): the own ship gives way (COLREG rule 15). TS2 crosses from port on
  course 080 at 7 m/s towards a point 2560 m up the route, reaching it 20 s after the own ship would:
  the own ship is the stand-on vessel for TS2 (rule 17). Both targets are Telemetron-size craft.
duration_s: 500
time_step_s: 0.5
own_ship:
  model: telemetron
  position_m: [0.0, 0.0]
  course_deg: 0.0
  speed_mps: 8.0
  route:
    waypoints_m: [[0.0, 0.0], [3400.0, 0.0], [5400.0, 450.0]]
    speed_mps: 8.0
targets:
  - id: TS1
    position_m: [2400.0, 2400.0]
    course_deg: 270.0
    speed_mps: 8.0
    length_m: 8.45
    width_m: 2.71
  - id: TS2
    position_m: [2171.0, -2206.0]
    course_deg: 80.0
    speed_mps: 7.0
    length_m: 8.45
    width_m: 2.71
