format_version: 1
id: ferry-head-on
title: Head-on encounter of a 100 m ferry with another ferry (high inertia)
description: >
  The own ship is the high-inertia ferry model (100 m, 1 deg/s turn rate, 60 s speed time constant) on a
  straight 9 km leg at 7 m/s; another 100 m ferry comes the other way, 40 m to starboard of the route. The
  planner's defaults follow the ship (docs/planner.md, "Defaults from the vessel": d_safe 400 m, horizon
  780 s), so it looks further ahead and keeps a larger distance than for the Telemetron, and its slow
  response is visible: the decision point comes early and the turn takes about a minute and a half.
duration_s: 900
time_step_s: 0.5
own_ship:
  model: ferry
  position_m: [0.0, 0.0]
  course_deg: 0.0
  speed_mps: 7.0
  route:
    waypoints_m: [[0.0, 0.0], [9000.0, 0.0]]
    speed_mps: 7.0
targets:
  - id: FERRY2
    position_m: [5400.0, 40.0]
    course_deg: 180.0
    speed_mps: 7.0
    length_m: 100.0
    width_m: 16.0
