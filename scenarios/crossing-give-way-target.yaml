format_version: 1
id: crossing-give-way-target
title: Crossing from port where the other vessel gives way (own ship stands on)
description: >
  The geometry of crossing-stand-on (Telemetron own ship northwards at 8 m/s; a Telemetron-size target
  crossing from port on course 090 at 8 m/s, both reaching the crossing point 2400 m up the route at
  t = 300 s), but the target follows COLREG (behaviour give-way): 180 s before the closest approach it
  alters 40 degrees to starboard and passes astern of the own ship. The own ship, as stand-on vessel, keeps
  its course and speed throughout (Rule 17(a)(i)): the give-way vessel's action removes the risk before the
  own ship's Rule 17(a)(ii) point (90 s before the closest approach) is reached.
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
    behaviour: give-way
