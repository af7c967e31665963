# A fast swing-up with no load tips the base over the rear edge: the boom is raised at full
# command from low and far out while the stick curls in, and the arm is brought up hard
# against the top of its stroke. Decelerating the arm at the top pushes the base back
# (the reaction of the boom actuator and the arm's inertia act about the rear edge), and the
# folded, raised arm has moved the centre of gravity back towards the rear edge.
# Assumptions: commands chosen to show the rear tip; not from the paper.
name: rear_tip_swing_up
description: "no load: fast boom swing-up and stick curl, the base tips over the rear edge"
machine: default
duration: 10.0
slope_deg: 0.0
hydraulics: true
initial:
  boom_angle_deg: 20.0
  stick_angle_deg: -60.0
  payload_mass: 0.0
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
