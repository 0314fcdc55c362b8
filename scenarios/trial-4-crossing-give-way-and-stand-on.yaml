format_version: 1
id: trial-4-crossing-give-way-and-stand-on
title: Two crossing vessels, one from starboard (give way) and one from port (stand on)
description: >
  Every ship starts 200 s of sailing earlier than in the paper's trial, so that the decision point, now
  that the planner assesses a risk of collision a full horizon ahead, still comes about 70-100 s after the
  start and can be explained ahead of time.
  Trial 4 of the paper's user study. The own ship (Telemetron) follows a ferry route northwards at
  8 m/s, with a gentle bend to starboard (about 13 deg) 2840 m up the route, well after the encounter.
  TS1 crosses from starboard on course 270 at 8 m/s towards the point 1840 m up the route, reaching it
  with the own ship (t = 430 s): the own ship gives way (COLREG rule 15). TS2 crosses from port on
  course 080 at 7 m/s towards a point 2000 m up the route, reaching it 20 s after the own ship would:
  the own ship is the stand-on vessel for TS2 (rule 17). Both targets are Telemetron-size craft.
duration_s: 630
time_step_s: 0.5
own_ship:
  model: telemetron
  position_m: [-1600.0, 0.0]
  course_deg: 0.0
  speed_mps: 8.0
  route:
    waypoints_m: [[-1600.0, 0.0], [0.0, 0.0], [2840.0, 0.0], [4840.0, 450.0]]
    speed_mps: 8.0
targets:
  - id: TS1
    position_m: [1840.0, 3440.0]
    course_deg: 270.0
    speed_mps: 8.0
    length_m: 8.45
    width_m: 2.71
  - id: TS2
    position_m: [1453.0, -3102.1]
    course_deg: 80.0
    speed_mps: 7.0
    length_m: 8.45
    width_m: 2.71
