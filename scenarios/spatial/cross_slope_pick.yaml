# Issue 20, story 2: a pick on a 10 deg cross slope (the left track higher). 2000 kg at the
# pose of side_tip_swing is stable over the side on level ground (+26 kN m about the left
# edge at 90 deg); on the slope, swung toward the lower (right) side at half spool, gravity
# drives the swing on (it turns at up to 0.8 rad/s against 0.33 rad/s uphill), the crossover
# reliefs cannot stop it before the load is well out over the lower track and the base tips
# over the right edge, rocks and comes back to rest. The same swing uphill (the spool the
# other way) does not tip it: tested beside this file.
name: cross_slope_pick
description: "2000 kg at reach on a 10 deg cross slope, swung downhill: tips over the lower track"
machine: default
duration: 12.0
slope_deg: 0.0
cross_slope_deg: 10.0
hydraulics: true
initial:
  boom_angle_deg: 10.0
  stick_angle_deg: -50.0
  swing_deg: 0.0
  payload_mass: 2000.0
commands:
  swing:
    interp: linear
    points: [[0.0, 0.0], [1.0, 0.0], [1.3, -0.5], [4.0, -0.5], [4.3, 0.0]]
