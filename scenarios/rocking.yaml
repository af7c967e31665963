# The base rocks: with 5000 kg far out on level ground the stick is opened until the base
# tips over the front edge; at 5 degrees the load is let go, the base falls back hard onto
# its rear edge, and the plastic impacts (eq. (A13)) leave it turning over the other edge a
# few times (phase 3 of the paper: "the base rocks back-and-forth") before it comes to rest.
# Assumptions: commands chosen to show the rocking; not from the paper.
name: rocking
description: "5000 kg far out: tip forward, drop the load, the base rocks between its edges"
machine: default
duration: 10.0
slope_deg: 0.0
hydraulics: true
initial:
  boom_angle_deg: 0.0
  stick_angle_deg: -40.0
  payload_mass: 5000.0
commands:
  stick:
    interp: linear
    points: [[0.0, 0.0], [0.5, 0.0], [1.5, 1.0]]
triggers:
  - name: let_go
    when: {base_tilt_deg: {above: 5.0}}
    payload_mass: 0.0
    commands:
      stick: {interp: linear, points: [[0.0, 1.0], [0.2, 0.0]]}
