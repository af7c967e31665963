# A fast swing-up stopped hard at the end of the boom's stroke tips the base over the rear
# edge: the boom is raised at full command while the stick curls in, and the arm is brought
# up against the top of the boom cylinder's stroke (its end stop). Stopping the rising arm
# pulls the boom pivot up and back (the arm's momentum), which lifts the front edge.
# Why a load and an uphill slope: the boom cannot swing up faster than its pump section
# allows (200 L/min: about 0.2 rad/s), so on level ground with no load the stop lifts the
# front edge by only 0.04 deg; 3000 kg in the grapple (more momentum at the same speed) on a
# 30 deg slope facing uphill (the rear edge downhill, less margin over it) make it a clear
# rear tip of about 0.7 deg (measured: level ground with 3000 kg 0.14 deg; 30 deg with no
# load 0.23 deg, 38 deg with no load 0.34 deg).
# Assumptions: commands, load and slope chosen to show the rear tip; not from the paper.
name: rear_tip_swing_up
description: "3000 kg, 30 deg uphill: fast boom swing-up into its end stop tips the base rearward"
machine: default
duration: 10.0
slope_deg: 30.0
hydraulics: true
initial:
  boom_angle_deg: 20.0
  stick_angle_deg: -60.0
  payload_mass: 3000.0
commands:
  boom:
    interp: linear
    points: [[0.0, 0.0], [0.5, 0.0], [0.6, 1.0]]
  stick:
    interp: linear
    points: [[0.0, 0.0], [0.5, 0.0], [0.6, -1.0]]
triggers:
  # Let go of both levers once the base has tipped back 2 degrees.
  - name: release
    when: {base_tilt_deg: {below: -2.0}}
    commands:
      boom: {interp: linear, points: [[0.0, 1.0], [0.2, 0.0]]}
      stick: {interp: linear, points: [[0.0, -1.0], [0.2, 0.0]]}
