format_version: 1
id: overtaken
title: Own ship is overtaken by a faster vessel from astern
description: >
  The own ship (Telemetron) follows a straight leg northwards at 8 m/s. A faster Telemetron-size craft
  at 14 m/s comes up from 1600 m astern on a nearly parallel course (000.5), offset 100 m to port and
  converging slightly; held on course, it would pass the own ship on its port side at about 67 m after
  roughly 270 s. The target is the overtaking vessel (COLREG rule 13); the own ship is the stand-on
  vessel (rule 17).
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
    position_m: [-1600.0, -100.0]
    course_deg: 0.5
    speed_mps: 14.0
    length_m: 8.45
    width_m: 2.71
