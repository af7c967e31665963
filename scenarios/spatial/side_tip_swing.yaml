# Issue 20, story 1: a heavy load at reach, stable over the front, swung to the side on level
# ground. The machine file's footprint holds 5019 kg over the front at full reach but 2197 kg
# over the side (test_model_footprint.py, statics by hand); at this pose 3000 kg leaves
# +136 kN m about the front edge and -38 kN m about the left edge at 90 deg of swing. The
# swing spool is opened to half (the upper structure turns at up to 0.54 rad/s) and closed at
# 4.3 s; the base tips over the left edge at about 50 deg of swing, the swing coasts on to
# about 87 deg against the crossover reliefs, and with the load still out over the side the
# base goes over: the grid of arm poses can no longer bring it back.
name: side_tip_swing
description: "3000 kg at reach, stable over the front, swung to the side: tips over the left edge"
machine: default
duration: 12.0
slope_deg: 0.0
hydraulics: true
initial:
  boom_angle_deg: 10.0
  stick_angle_deg: -50.0
  swing_deg: 0.0
  payload_mass: 3000.0
commands:
  swing:
    interp: linear
    points: [[0.0, 0.0], [1.0, 0.0], [1.3, 0.5], [4.0, 0.5], [4.3, 0.0]]
