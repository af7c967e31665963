# Caterpillar 215B excavator-based log-loader, planar model (swing locked).
# Source: Abo-Shanab & Sepehri, "On dynamic stability of manipulators mounted on mobile
# platforms" (Table I: link coordinates, Table II: dynamic parameters) and
# /work/shared/paper/NOTES.md (errata, geometry "reading B"). SI units, radians.
# Frame 3 ("base frame") sits at the boom pivot, x3 forward towards the arm, y3 up.
# Loaded and validated by loglo_ros.model.params.load_machine.

name: cat215b

# Gravitational acceleration (m/s^2). Source: Table II context / standard gravity 9.81 as in
# docs/architecture.md.
gravity: 9.81

geometry:
  # Table I row 3: d3 = 1.5 m, height of the boom pivot above the line through the edges.
  d3: 1.5
  # Table I row 4: a4 = 5.2 m, boom length (boom pivot to stick pivot).
  a4: 5.2
  # Table I row 5: a5 = 1.8 m, stick length (stick pivot to stick tip, where the load hangs).
  a5: 1.8
  # Tipping edges (x3, y3) in frame 3, m. NOTES.md reading B: Table I's a_f = -1 m is the DH
  # offset from the front edge to the pivot column, so the front edge is 1 m AHEAD of the
  # pivot; a_r = 4 m puts the rear edge 4 m behind it; both d3 = 1.5 m below the pivot.
  # l1 = 5 m between the edges (Fig. 3, eq. (7)).
  front_edge: [1.0, -1.5]
  rear_edge: [-4.0, -1.5]

# Links: mass (kg), inertia (kg m^2, about the link's centre of mass, about z), cg (x, y) in m.
links:
  base:
    mass: 12000.0         # Table II
    inertia: 90523.0      # Table II
    cg: [-2.0, -0.6]      # Table II, frame 3 (3 m behind the front edge, 0.9 m above ground)
  boom:
    mass: 1830.0          # Table II
    inertia: 15500.0      # Table II
    cg: [-2.9, 0.2]       # Table II, frame 4 (DH: origin at the distal end, x along the boom)
    # 3D inertia tensor (kg m^2) about the centre of mass in frame-4 axes (x4 along the boom,
    # y4 in the arm's plane, z4 the joint axis), read with the swing section below (issue
    # 20). Table II gives only zz. Assumption: the boom is a bent box beam lying in the arm's
    # plane, about 0.6 m wide (z4): its mass spreads about 0.3 m (rms) across x4 in the plane
    # (the bend) and 0.6 m / sqrt(12) out of it, so sum m y^2 = 1830 * 0.3^2 = 165 and
    # sum m z^2 = 1830 * 0.6^2 / 12 = 55; with zz = sum m (x^2 + y^2) = 15500 (Table II),
    # xx = sum m (y^2 + z^2) = 220 and yy = sum m (x^2 + z^2) = 15500 - 165 + 55 = 15390.
    # Products zero: the boom is symmetric about the arm's plane (xz, yz) and the bend's xy
    # product is not known (assumed 0).
    inertia_tensor: [[220.0, 0.0, 0.0], [0.0, 15390.0, 0.0], [0.0, 0.0, 15500.0]]
  stick:
    mass: 688.0           # Table II
    inertia: 610.0        # Table II
    cg: [-0.9, 0.1]       # Table II, frame 5 (DH: origin at the stick tip, x along the stick)
    # 3D inertia tensor (kg m^2), frame-5 axes, as for the boom. Assumption: a straight box
    # beam about 0.45 m wide: sum m y^2 = 688 * 0.2^2 = 27.5, sum m z^2 = 688 * 0.45^2 / 12 =
    # 11.6, so xx = 39 and yy = 610 - 27.5 + 11.6 = 594 with zz = 610 (Table II).
    inertia_tensor: [[39.0, 0.0, 0.0], [0.0, 594.0, 0.0], [0.0, 0.0, 610.0]]

# Joint limits (rad): [min, max]. The paper gives none. Assumption: ranges of a 20 t
# excavator-class boom/stick, chosen to admit both case studies with margin:
# boom_angle (q4, from x3, raised > 0): case 1 starts at 50 deg (0.87 rad) and reaches 0;
#   case 2 picks the load "low and far out", boom down to about -0.5 rad. So -0.6 .. 1.25 rad
#   (-34 .. 72 deg).
# stick_angle (q5, relative to the boom, folded under < 0): case 1 starts tucked at -130 deg
#   (-2.27 rad) and goes out to 0 (full reach). A geometric range of about -2.6 .. 0.2 rad
#   would do for the links, but the stick cylinder of the hydraulics section below (1.5 m
#   stroke, NOTES.md) covers only -2.3 .. 0.1 rad (-132 .. 5.7 deg) with a useful moment
#   arm, and its end stops are the real limits. So -2.3 .. 0.1 rad: still admits case 1.
#   The loader checks that each cylinder's stroke covers its joint's range.
limits:
  boom_angle: [-0.6, 1.25]
  stick_angle: [-2.3, 0.1]

# Payload: a point mass at the stick tip (origin of frame 5), changes at run time.
payload:
  # Case study 1 of the paper carries 5000 kg; used when nothing else is given.
  default_mass: 5000.0
  # Assumption: 8000 kg, above the paper's heaviest load (5000 kg) with margin; a roughly
  # 20 t machine cannot hold much more than this anywhere but close in (reading B: 5000 kg
  # is at the static tipping limit at full horizontal reach, 7 m, where the limit is 5019 kg).
  max_mass: 8000.0

# On-board weighing: the payload estimated from the boom cylinder pressures and the pose
# (loglo_ros/capacity/payload.py, issue 13; the monitor's tipover/estimated_payload). The
# paper weighs nothing; each value is an assumption.
weighing:
  # Assumption: 0.1 MPa one sigma per pressure transducer, 0.25 % of a 40 MPa full scale
  # (a common industrial transducer class; the relief pressure here is 26 MPa).
  pressure_sigma: 1.0e+5
  # Assumption: 50 % of the modelled viscous friction force c_f X_dot: the lumped friction of
  # hydraulics.boom.cylinder below is itself a fitted damping term.
  friction_fraction: 0.5
  # Assumption: 0.02 rad/s^2 of unmodelled joint acceleration (a boom at 0.1 rad/s changing
  # speed over 5 s); the monitor's tracker replaces it with its fitted bound (0.05 rad/s^2).
  acceleration_sigma: 0.02
  # Assumption: "slow motion" ends at 0.15 rad/s on either joint (the corpus' slow motions
  # move at 0.01-0.15 rad/s); faster, no estimate is vouched for.
  max_rate: 0.15
  # Assumption: with the load within 0.3 m of the boom pivot (horizontally) the pressures
  # carry too little payload information to weigh.
  min_lever: 0.3

# Base-ground impact (section 3.2, algorithm step 5).
impact:
  # Assumption: after the plastic impact of the free edge, a base rate below 0.01 rad/s
  # (0.57 deg/s) counts as "negligible" (step 5): the machine then rests on both edges.
  # Small enough not to hide a real rock (in case 1 the base lands at 0.2-0.3 rad/s, rigid
  # bodies), large enough to stop numerical chatter of tiny bounces.
  rest_rate_tolerance: 0.01
  # Assumption: epsilon of step 4 (rad): the impact is declared when |base tilt| returns
  # below it. 1e-6 rad is far below anything that changes the dynamics.
  tilt_epsilon: 1.0e-6

# The track footprint (issue 20: the support polygon, tip-over about any edge of the tracks;
# loglo_ros/model/footprint.py). The paper's model is planar and gives none of this. Public
# data of the class: the Cat 320, the current 20-22 t successor of the 215 in Caterpillar's
# line, "320 Hydraulic Excavator Technical Specifications" (Caterpillar spec sheet, the
# editions of 2017-2023 agree on these): track length 4450 mm, length to centre of rollers
# 3650 mm, track gauge 2380 mm, standard shoe 600 mm (700 and 790 mm optional; undercarriage
# width 3170 mm with 790 mm shoes = gauge + shoe), tail swing radius 2830 mm, swing speed
# 11.3 rpm, maximum swing torque 74 kN m, swing relief 26.8 MPa.
# Carriage frame (footprint.py): origin on the swing axis at ground level, x forward along
# the tracks, y normal to the ground (up), z = x * y to the right, as frame 3 at swing 0.
footprint:
  # Derived, not sourced: the distance between the planar model's front and rear edges
  # (geometry.front_edge, geometry.rear_edge: NOTES.md reading B, 5 m), so that at swing 0
  # the along-track edges are the planar ones (the loader checks they agree). It is longer
  # than the Cat 320's 3.65 m between the end rollers (the usual tipping line over the end of
  # the tracks) or its 4.45 m track: reading B's l1 is kept over the spec sheet.
  track_length: 5.0
  # Cat 320 spec sheet: track gauge 2380 mm, centre to centre of the tracks.
  gauge: 2.38
  # Cat 320 spec sheet: standard track shoe 600 mm. The side tipping edges are the outer
  # edges of the shoes (rigid ground): (2.38 + 0.6) / 2 = 1.49 m either side of the centre
  # line, a 2.98 m wide footprint, 5 m long.
  shoe_width: 0.6

# The swing joint: the upper structure turns on the carriage about a vertical axis (the
# paper's section 2 and Fig. 1: a hydraulic swing motor through a gear train). Swing angle
# psi about the carriage's y axis (up), 0 with the boom plane along the tracks facing forward,
# > 0 counter-clockwise seen from above (the boom turns to the left). Frame 3 (the planar
# base frame) is fixed in the upper structure.
swing:
  # (x3, z3) m where the vertical swing axis crosses frame 3's x3-z3 plane. Assumption: the
  # swing axis through the middle of the footprint (the slewing ring sits on the centre of the
  # car body, between the tracks and midway along them, as on every excavator of the class),
  # i.e. midway between reading B's edges: x3 = (1.0 + (-4.0)) / 2 = -1.5 m, the boom pivot
  # 1.5 m ahead of the swing axis, the along-track edges 2.5 m either side of it. Real 20 t
  # excavators carry the boom foot about 0.2-0.6 m ahead of the swing centre, but reading B's
  # 5 m between the edges is the paper's, and an off-centre footprint is not an excavator.
  # z3 = 0: the boom's plane contains the swing axis (the machine is taken laterally
  # symmetric: cab and engine side balanced), so +90 and -90 deg mirror each other.
  axis: [-1.5, 0.0]
  upper_structure:
    # The rotating upper structure (frame, engine, pumps, cab, counterweight), part of the
    # paper's 12000 kg base (Table II); the rest is the carriage (tracks, rollers, car body),
    # which the loader derives so that together they have Table II's mass, centre and planar
    # inertia: here 5000 kg at (-1.51, -1.02, 0) m in frame 3 (on the swing axis within
    # 0.01 m, 0.48 m above the ground), planar inertia 69853 kg m^2 about its centre.
    # Assumption: 7000 kg, 58 % of the base: the undercarriage of a 20 t class excavator is
    # about 40-45 % of the machine without its front (two 49-shoe chains with 600 mm shoes,
    # 8 track rollers a side, track frames and car body).
    mass: 7000.0
    # Assumption, frame 3 (m): 0.85 m behind the swing axis, 1.2 m above the ground, on the
    # centre line. Built from two blocks: a 2800 kg counterweight (0.6 x 0.9 x 2.6 m, its
    # centre 2.5 m behind the axis, inside the Cat 320's 2.83 m tail radius, 1.5 m up: the
    # spec sheet's 1.05 m counterweight clearance plus half its height) and 4200 kg of frame,
    # engine and cab (3.0 x 1.2 x 2.6 m, centre 0.25 m ahead of the axis, 1.0 m up; 2.6 m
    # wide, inside the Cat 320's 2.78 m upper frame width).
    cg: [-2.35, -0.3, 0.0]
    # Inertia tensor (kg m^2) about that centre, frame-3 axes (x3 forward, y3 up, z3 right):
    # the two blocks' own box inertias plus their parallel-axis terms (rounded). yy is about
    # the vertical: 19900 + 7000 * 0.85^2 = 24960 kg m^2 about the swing axis. The xy product
    # (-sum m x y about the centre) is positive because the counterweight is behind and above.
    inertia: [[5060.0, 2310.0, 0.0], [2310.0, 19900.0, 0.0], [0.0, 0.0, 17100.0]]
  motor:
    # The swing dynamics (spatial.py, hydraulics.motor_rates). Assumption: a 130 cm^3/rev
    # swash-plate swing motor (1.30e-4 m^3/rev), the size fitted to 20 t excavators (the
    # "M5X130" class), with the Cat 320's swing figures below.
    displacement: 1.30e-4
    # Derived from the Cat 320 spec sheet: 74 kN m of maximum swing torque at 26.8 MPa of
    # swing relief. The motor gives 26.8e6 * 1.30e-4 / (2 pi) = 554 N m; with 90 % mechanical
    # efficiency (assumption) the whole reduction (two planetary stages and the pinion on the
    # slewing ring) is 74000 / (0.9 * 554) = 148. Check: one 214.5 L/min pump of the 320
    # turns the motor at 1650 rpm, the upper structure at 11.15 rpm (spec sheet: 11.3 rpm);
    # the 200 L/min circuits of this file would give 10.4 rpm.
    gear_ratio: 148.0
    # Assumption: the spring-applied, hydraulically released multi-disc swing brake on the
    # motor shaft holds 720 N m, 1.3 times the motor's torque at the swing relief, i.e.
    # 107 kN m about the swing axis: it holds the upper structure against the full drive and
    # against gravity with 5000 kg at 7 m reach on a 10 deg cross slope (about 93 kN m). It is
    # a parking brake (it engages when the swing stops); a moving swing is braked by the
    # motor's crossover reliefs (the port reliefs of motor_rates, at hydraulics.P_relief).
    brake_torque: 720.0
    # Assumption: 90 % mechanical efficiency of motor and gears together, the figure the gear
    # ratio above is derived with; it scales the motor's torque (the swing torque is
    # 0.9 * 1.30e-4 * 148 / (2 pi) = 2.76e-3 N m per Pa of pressure difference: 71.7 kN m at
    # this file's 26 MPa relief, the Cat 320's 74 kN m at its 26.8 MPa).
    efficiency: 0.9
    # Assumption: 2.0 L of oil on each side (the motor's own ~0.3 L and about 5 m of 1"
    # hose to the valve). With the 3.06e-3 m^3/rad of the drive at the axis the swing's
    # hydraulic stiffness is 2 beta D^2 / V = 9.4e6 N m/rad: about 1.3 Hz against the
    # ~1.5e5 kg m^2 of a loaded upper structure about the axis, the swing oscillation
    # excavator operators know (1-2 Hz).
    line_volume: 2.0e-3
    # Assumption: 5e-12 m^3/(s Pa) across the motor, about 5 % of its full flow at the relief
    # pressure (an axial-piston motor's volumetric efficiency of ~95 %): the reason a parked
    # swing needs its brake.
    leakage: 5.0e-12
  valve:
    # The swing spool of the open-centre valve bank, a third circuit as for boom and stick
    # (the paper's section 2 and Fig. 1). Assumption: the stick spool's numbers, with the
    # return metering opened as far as the supply side (a motor's two sides are equal, so the
    # spool is symmetric: a_o_max = a_i_max). Full flow (200 L/min) turns the upper structure
    # at 3.333e-3 / 3.06e-3 = 1.09 rad/s, 10.4 rpm (the Cat 320: 11.3 rpm).
    a_i_max: 2.5e-4
    a_o_max: 2.5e-4
    a_e_neutral: 4.0e-4
    bypass_closed: 0.75
    bypass_exponent: 3.0
    overlap: 0.25
    tau_spool: 0.05
    a_makeup: 5.0e-4
  carriage:
    # The carriage's inertia about its centre (kg m^2) for the roll over a side edge (x, along
    # the tracks) and the yaw (y, vertical); its z (pitch) inertia is derived above from the
    # paper's base: 69853 kg m^2. Assumption, from blocks of the 5000 kg the upper structure
    # leaves: 3500 kg in the two track groups (chains, rollers, frames), each 5.0 x 0.9 x 0.6 m
    # (length, height, width) at 1.19 m (half the gauge) from the centre line, and 1500 kg of
    # car body, 2.0 x 1.0 x 3.0 m, between them. Roll, x: sum m (y^2 + z^2) =
    # 3500 (1.19^2 + (0.9^2 + 0.6^2) / 12) + 1500 (1.0^2 + 3.0^2) / 12 = 5297 + 1250, rounded
    # 6500. Yaw, y: sum m (x^2 + z^2) is the pitch's sum m (x^2 + y^2) with the heights traded
    # for the widths: 69853 + [3500 (1.19^2 + 0.6^2 / 12) + 1500 * 3.0^2 / 12]
    # - [3500 * 0.9^2 / 12 + 1500 * 1.0^2 / 12] = 69853 + 6186 - 361, rounded 75700. (Such
    # blocks alone would give a pitch inertia near 11000: the paper's base inertia is kept and
    # the yaw follows it, so the tensor stays one of a rigid body, which the loader checks.)
    inertia_xx: 6500.0
    inertia_yy: 75700.0

# Hydraulics, eqs. (10)-(16), owned by loglo_ros/model/hydraulics.py (helper M2). SI units:
# Pa (gauge), m, m^2, m^3, m^3/s, s, rad. The paper gives no hydraulic parameter (NOTES.md
# "What the paper leaves out"); every value below is an assumption, with its reason.
# State per circuit: head-chamber pressure P_i, rod-chamber pressure P_o, spool s in [-1, 1].
# A positive spool feeds the head side: boom up (q4 increases), stick out (q5 increases).
# The supply pressure is algebraic (flow balance (12) solved at every evaluation).
hydraulics:
  # Assumption: 1.0 GPa effective bulk modulus incl. hoses (NOTES.md: 0.7-1.2 GPa).
  beta: 1.0e+9
  # Assumption: 0.25 MPa return-line back pressure (NOTES.md: 0.2-0.3 MPa).
  P_tank: 2.5e+5
  # Assumption: 26 MPa main relief (NOTES.md: 25-28 MPa; machines of this family warn above
  # 275 bar). The stall pressure: the whole pump flow passes the relief at P_relief. Port
  # reliefs (chamber -> tank) open at the same pressure.
  P_relief: 2.6e+7
  # Assumption: the main relief cracks at 24 MPa and opens linearly to pass the full pump
  # flow at P_relief (a 2 MPa override, typical of a pilot-operated relief valve).
  relief_crack: 2.4e+7
  # Assumption: port relief gain 5e-9 m^3/(s Pa) = 300 L/min per MPa above P_relief, so the
  # loaded boom caught by a closing spool while falling at 0.3 m/s of cylinder speed
  # (440 L/min out of the head side) overrides P_relief by under 1.5 MPa.
  port_relief_gain: 5.0e-9
  # Assumption: each circuit has its own pump section (tandem pump) of 200 L/min
  # (3.333e-3 m^3/s, the top of NOTES.md's 150-200 L/min), sized for the stick recovery:
  # curling the stick in feeds the rod side (A_o = 83 cm^2), 0.40 m/s of cylinder speed,
  # i.e. 0.53 rad/s at q5 = -1.57 up to 1.2 rad/s at q5 = 0 (moment arm 0.76 .. 0.33 m),
  # 0 -> -90 deg in 2.5 s with no load. With the load outward the stick load overruns
  # (gravity helps the curl): the rod side is then filled by the pump plus the
  # anti-cavitation make-up valve and the speed is set by meter-out through the head -> tank
  # edge (stick a_o_max below), faster than the pump alone: with 5000 kg at full reach (boom
  # level) the stick curls 0 -> -90 deg in about 1.8 s (0.86 rad/s on average, with the
  # cylinder friction below; 1.45 s without it and the old 2 cm^2 return edge), checked
  # >= 0.6 rad/s by test_stick_curls_in_loaded_fast_enough_for_the_case1_recovery.
  # No regeneration, no flow combining and no counterbalance valve.
  Q_pump: 3.333e-3
  # Orifice coefficient Cd sqrt(2 / rho) = 0.6 sqrt(2 / 870) (NOTES.md), m^1.5 kg^-0.5.
  orifice_coefficient: 0.028768
  # Numerical: laminar band of the regularised square root, 0.05 MPa, below the working
  # drops (neutral bypass about 0.1 MPa, full metering edges 0.2 MPa and up); it keeps the
  # right-hand side Lipschitz (bounded slope dp_laminar^-1/2) near zero drop.
  dp_laminar: 5.0e+4
  # Cavitation floor: -0.1 MPa gauge, about absolute zero (the vapour pressure of mineral oil
  # is far below 1 kPa). An emptying chamber's bulk modulus fades over a 20 kPa band above it,
  # so pressures cannot fall below P_vapour; above P_tank (0.35 MPa over the floor) the fade
  # is below 1e-7 (assumption; the usual air-release model reduced to one smooth factor).
  P_vapour: -1.0e+5
  cavitation_band: 2.0e+4
  boom:
    cylinder:
      # NOTES.md: 2 x bore 125 mm, rod 85 mm. A_i = 245 cm^2, A_o = 132 cm^2 (totals).
      count: 2
      bore: 0.125
      rod: 0.085
      # Assumption: 1.30 m stroke (NOTES.md says about 1.2 m): needed to cover the boom limits
      # [-0.6, 1.25] rad (1.85 rad) with a 0.6-0.8 m moment arm where the load is heaviest.
      stroke: 1.30
      # Assumption: 3 L of hose and dead volume per side for the pair (NOTES.md: 1-3 L each).
      dead_volume: 3.0e-3
      # Mounting triangle: a = joint to the cylinder's base pin, b = joint to its rod pin,
      # pin-to-pin length L = sqrt(a^2 + b^2 - 2ab cos(q4 + phi)), X = L - retracted_length.
      # Assumption, chosen by a search (maximise the smallest moment arm for q4 in
      # [-0.6, 0.6] rad, where the boom carries the load out, while X stays inside
      # [0, stroke] over the whole range [-0.6, 1.25] rad with a retracted length of
      # stroke + 0.35 m, the gland and piston length of a real cylinder): moment arm
      # 0.69 m at q4 = -0.6, 0.83 m at 0, 0.57 m at 0.87 (50 deg), 0.37 m at 1.25 rad;
      # X = 5 mm at q4 = -0.6 and 1.291 m at 1.25 rad; the end stops engage at q4 = -0.607
      # and 1.274 rad, just outside limits.boom_angle. Holding 5000 kg at full horizontal
      # reach (q4 = q5 = 0: 426 kN m with the boom and stick weights, Table II) needs 21 MPa;
      # lifting it there needs the spool beyond about 0.45, where the closing bypass holds
      # 21 MPa (valve.bypass_closed below; 0.95 with the linear bypass before issue 12).
      a: 0.83
      b: 2.23
      phi: 1.2607
      retracted_length: 1.65
      # Assumption: end stops (X < 0, X > stroke) as a Hunt-Crossley contact
      # F = delta (k + c delta_dot): k = 2e+8 N/m (a 640 kN stall force penetrates 3 mm),
      # c = 1e+9 N s/m^2 (restitution about 0.3 at 0.2 m/s).
      stop_stiffness: 2.0e+8
      stop_damping: 1.0e+9
      # Damping (the paper models none). Oil-column stiffness with closed ports
      # k_h = beta (A_i^2/V_i + A_o^2/V_o) = 4.5e7 .. 8.8e7 N/m over case 1's poses; the
      # effective mass of the boom joint at the piston with 5000 kg, D11 / (dX/dq)^2, is
      # 2.9e5 .. 4.5e5 kg, so w_h = sqrt(k_h / m_eff) = 10 .. 15 rad/s (1.6 .. 2.2 Hz) for the
      # boom-dominated mode of the coupled arm (4000 kg: 1.6 .. 2.3 Hz, empty: 3.2 .. 5.1 Hz).
      # Assumption: equivalent viscous friction 1.2e6 N s/m for the pair, chosen for a damping
      # ratio of 0.08 .. 0.16 of that mode with the paper's loads (0.22 .. 0.32 empty). It is
      # far above the seals' own viscous friction (a few kN s/m for a 125 mm cylinder, which
      # alone gives a damping ratio below 0.001): it lumps seal friction, hose-wall losses, the
      # valve's flow-pressure gain and the structure into one term, the usual reduced-order
      # practice; it resists the working motion too (96 kN at the 0.08 m/s of case 1's boom).
      friction: 1.2e+6
      # Assumption: laminar leakage across the pistons 5e-15 m^3/(s Pa): 6 cm^3/min at
      # 20 MPa, the usual acceptance limit of a cylinder of this size. A load held at 21 MPa
      # creeps by about 5 um/s (hydraulics.leak_drift_speed); no measurable damping.
      leakage: 5.0e-15
    valve:
      # Assumption: metering edges open linearly from the overlap to their full area at full
      # command. Supply -> port a_i = 2.5 cm^2 (NOTES.md: 1.5-3 cm^2; 200 L/min drops
      # 0.21 MPa). Port -> tank a_o = 0.6 cm^2: the overrunning-load metering assumption. The
      # boom load always overruns when lowering, and with the return edge as large as the
      # inlet the loaded boom fell at 1.4 rad/s (head side emptied, rod side cavitating);
      # 0.6 cm^2 meters it to about 0.4 rad/s with 5000 kg at 7 m (0.32 m/s of cylinder, the
      # rod side filled by the pump) and costs 1.1 MPa of back pressure when lifting.
      a_i_max: 2.5e-4
      a_o_max: 0.6e-4
      # Assumption: open-centre bypass 4 cm^2 at neutral (NOTES.md: 3-5 cm^2); the neutral
      # pump pressure is then about 0.35 MPa.
      a_e_neutral: 4.0e-4
      # Shape of the centre bypass (issue 12; NOTES.md, correction of 2026-12-15). The pump
      # pressure is set by the bypass, P_s - P_tank = (Q_e / (k a_e))^2, so a bypass that
      # closes linearly over the whole stroke builds the 4 MPa the empty boom needs at the
      # pose of benchmarks/bench_valve_metering.py only past 0.9 of the lever, and 18 MPa
      # (5000 kg) only at full stroke: the lever was a switch. Mobile open-centre spools are
      # notched so that the bypass land restricts the centre passage progressively as the
      # spool shifts, pump pressure rising with the lever, and the bypass is closed before
      # the extreme position while the metering notches keep opening (Hydraulic Open Centre
      # Valve, hydraulic-design.com: "when the valve is moved to an extreme position ... the
      # central bypass will be closed", "machining a notch in an overlapped valve land often
      # forms the valve metering area"; Power & Motion, "Open center valves in mobile
      # equipment, part 2": "if the spool is shifted ... the bypass flow path becomes
      # partially restricted, causing supply pressure to rise"); NOTES.md: closed by roughly
      # two thirds to three quarters of the stroke. Assumption, the law
      # a_e = a_e_neutral (1 - |s| / bypass_closed)^bypass_exponent (zero beyond): closed at
      # 0.75 of the stroke; the exponent 3 gives the concave bypass curve of a notched land
      # (a steep fall off neutral, a long notch tail). With the whole pump flow in the bypass
      # it holds P_s = 0.5 MPa at |s| = 0.2, 1.8 MPa at 0.3, 8 MPa at 0.4, 20 MPa at 0.45
      # (a_e = 0.26 cm^2) and the relief from 0.5 on, while the metering edges (overlap
      # 0.25) are 20-33 % open: the empty boom lifts from about 0.4 of the lever, with
      # 5000 kg from 0.45, and the speed rises with the lever to full pump flow near 0.7
      # (the table printed by benchmarks/bench_valve_metering.py).
      bypass_closed: 0.75
      bypass_exponent: 3.0
      # Assumption: 25 % overlap (NOTES.md: 20-30 % of the full command).
      overlap: 0.25
      # Assumption: 50 ms first-order spool (NOTES.md: 30-80 ms).
      tau_spool: 0.05
      # Assumption: anti-cavitation make-up check valve tank -> chamber, 5 cm^2.
      a_makeup: 5.0e-4
  stick:
    cylinder:
      # NOTES.md: 1 x bore 140 mm, rod 95 mm, stroke about 1.5 m. A_i = 154 cm^2,
      # A_o = 83 cm^2.
      count: 1
      bore: 0.140
      rod: 0.095
      stroke: 1.50
      # Assumption: 2 L of hose and dead volume per side (NOTES.md: 1-3 L).
      dead_volume: 2.0e-3
      # Mounting triangle as for the boom (q5 in place of q4). Assumption, by the same search
      # (largest smallest moment arm for q5 in [-1.3, 0] rad, where the stick holds the load
      # outward; retracted length stroke + 0.4 m, kept 3 cm above |a - b| so that the lower
      # end stop engages before the moment arm changes sign). One cylinder on a pin triangle
      # cannot sweep the 2.8 rad of the joint limits [-2.6, 0.2] with a useful arm at full
      # reach (at q5 = 0 the arm would be 0.25 m or less and 5000 kg could not be held below
      # the relief), so the stroke covers q5 in [-2.3, 0.19] rad (-132 .. 11 deg), which still
      # admits case 1 (-130 .. 0 deg): the end stops engage at q5 = -2.317 and 0.193 rad and
      # act as the joint limits (the lower one is above the -2.6 rad of limits.stick_angle).
      # Moment arm 0.31 m at -2.3, 0.34 m at -2.27, 0.76 m at -1.57, 0.75 m at -1.0,
      # 0.58 m at -0.5, 0.33 m at 0, 0.22 m at 0.19 rad.
      # Holding 5000 kg at full reach (94 kN m at q5 = 0, boom level) needs about 19 MPa.
      a: 0.79
      b: 2.65
      phi: 2.5854
      retracted_length: 1.90
      # Assumption: end stops as for the boom.
      stop_stiffness: 2.0e+8
      stop_damping: 1.0e+9
      # Damping. k_h = 2.6e7 .. 1.1e8 N/m, m_eff = D22 / (dX/dq)^2 = 2.9e4 .. 1.5e5 kg with
      # 5000 kg, so the stick-dominated mode of the coupled arm is at 4.6 .. 8.9 Hz.
      # Assumption: equivalent viscous friction 1.2e5 N s/m (same reasoning as the boom's):
      # damping ratio 0.07 .. 0.26 of that mode over case 1's poses with the paper's loads
      # (0.06 .. 0.30 empty), except with the stick folded under (q5 = -130 deg: 0.02), where
      # the stick barely moves in that mode. More friction (2.5e5 was tried) slows the loaded
      # stick's curl-in below what the case-1 recovery needs (the paper's peak near 6 deg
      # became 13-14 deg): 1.2e5 is the compromise.
      friction: 1.2e+5
      # Assumption: as for the boom, 5e-15 m^3/(s Pa).
      leakage: 5.0e-15
    valve:
      # Assumptions as for the boom valve, except the return edge a_o = 4.0 cm^2: the stick
      # recovery (curl in under an overrunning load) is meter-out limited. 2.0 cm^2 curled the
      # loaded stick at about 1.1 rad/s on average without cylinder friction; with the
      # friction above, 4.0 cm^2 is needed for the case-1 recovery (NOTES.md: 0.6-1 rad/s),
      # while still metering the stick thrown outward by gravity without cavitating the head.
      a_i_max: 2.5e-4
      a_o_max: 4.0e-4
      a_e_neutral: 4.0e-4
      bypass_closed: 0.75
      bypass_exponent: 3.0
      overlap: 0.25
      tau_spool: 0.05
      a_makeup: 5.0e-4
