format_version: 1
id: overtaking
title: Own ship overtakes a slower vessel ahead on the same course
description: >
  The own ship (Telemetron) follows a straight leg northwards at 8 m/s and comes up on a 40 m vessel
  1200 m ahead, 30 m to port of the route line, on the same course at 3 m/s. The own ship is the
  overtaking vessel and must keep out of the way (COLREG rule 13); it closes at 5 m/s and would draw
  level with the target after about 240 s.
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
    position_m: [1200.0, -30.0]
    course_deg: 0.0
    speed_mps: 3.0
    length_m: 40.0
    width_m: 9.0
