# Issue 20, story 3: a fast swing with the load out, braked hard: a dynamic side tip. At the
# pose of side_tip_swing, 2000 kg never tips the base over a side edge at rest, whatever the
# swing angle (the least static moment about the left edge over 360 deg of swing is
# +23 kN m, at about 90 deg). The load starts over the right side (swing -90 deg) and the
# swing spool is opened fully: the upper structure passes over the front at about
# 1.1 rad/s (the pump's 200 L/min over the motor's 3.06e-3 m^3/rad); the spool closes at
# 5.05 s as the load passes over the left side, and the crossover reliefs brake the swing at
# their full torque. The braking and the swing's centrifugal load tip the base over the left
# edge while it still turns; it lands, rocks once and comes back to rest with the load over
# the rear (about 157 deg), where it stands. The same swing made slowly does not tip it
# (tested beside this file).
name: side_tip_braked_swing
description: "2000 kg out at reach, swung fast over the front and braked hard: a dynamic tip over the side"
machine: default
duration: 10.0
slope_deg: 0.0
hydraulics: true
initial:
  boom_angle_deg: 10.0
  stick_angle_deg: -50.0
  swing_deg: -90.0
  payload_mass: 2000.0
commands:
  swing:
    interp: linear
    points: [[0.0, 0.0], [1.0, 0.0], [1.2, 1.0], [5.0, 1.0], [5.05, 0.0]]
