<?xml version="1.0"?>
<!--
  Caterpillar 215B excavator-based log-loader: the paper's planar model (Abo-Shanab &
  Sepehri) with the 3D model's swing and track footprint (issue 20), for
  robot_state_publisher and RViz. SI units, radians.

  Conventions (docs/architecture.md): ROS x forward (towards the arm at swing 0, along the
  tracks), z up, y to the left. The paper's frame 3 (x3 forward, y3 up, z3 out of the page,
  to the right) maps to ROS (x, z, -y): a counter-clockwise angle in the paper's view is a
  rotation about ROS -y. Frame 3 is fixed in the upper structure; at swing 0 it is the
  planar model's base frame.

  Tree and joints (the non-fixed joint names equal the names in joint_states):
    base_footprint  on the ground line, directly below the boom pivot (root).
      base_tilt  revolute, axis +y: positive tips the base forward (nose down), as the
                 public base_tilt (> 0 tipping over the front edge). It turns about the
                 footprint origin; the simulator's world -> base_footprint transform
                 (loglo_ros.nodes.common.topics.footprint_pose) shifts the footprint so that the
                 whole turns about the edge the base really stands on (front edge 1.0 m
                 ahead, rear edge 4.0 m behind the footprint origin, reading B of NOTES.md).
                 Passive: no actuator, so effort 0.
    base_link       same origin as base_footprint at rest: the carriage (tracks and car
                    body, which do not swing), on the ground below the boom pivot at swing 0.
                    Its visuals draw the track footprint of the machine file (footprint:):
                    two tracks track_length 5.0 m long, shoe_width 0.6 m wide, their centre
                    lines gauge / 2 = 1.19 m either side of the centre line, between the
                    rear edge (x = -4.0) and the front edge (x = +1.0); and the support
                    polygon's outline on the ground: the front and rear edges and the side
                    edges at half_width = (gauge + shoe_width) / 2 = 1.49 m.
      swing      revolute, axis +z, on the swing axis of the machine file (swing.axis:
                 x3 = -1.5 m, z3 = 0 in frame 3, i.e. 1.5 m behind the boom pivot, in the
                 middle of the footprint): origin (-1.5, 0, d3 = 1.5) in base_link, where
                 the axis crosses frame 3's x3-z3 plane (the model's swing axis point O).
                 psi > 0 turns the boom to the left (counter-clockwise seen from above).
                 Limits +-pi (the scenario files' range of initial.swing) rather than
                 continuous: a JointState swing outside them is a fault worth seeing, not a
                 wrap; effort 71.65 kN m, the swing torque at the relief (0.9 x 3.062e-3
                 m^3/rad x 26 MPa, swing.motor), velocity 1.09 rad/s, a full pump's flow
                 (Q_pump / 3.062e-3 m^3/rad).
    upper_link      the upper structure (frame, engine, cab, counterweight), origin on the
                    swing axis at the boom pivot's height, axes those of base_link at swing 0.
      boom       revolute, axis -y, at the boom pivot (1.5, 0, 0) in upper_link, i.e.
                 d3 = 1.5 m above the ground (Table I) at swing 0; boom_angle = q4 > 0 raises
                 the boom.
    boom_link       origin at the boom pivot, x along the boom.
      stick      revolute, axis -y, a4 = 5.2 m along the boom (Table I); stick_angle = q5
                 relative to the boom, > 0 outwards (folded under the boom < 0).
    stick_link      origin at the stick pivot, x along the stick.
      grapple    fixed, a5 = 1.8 m along the stick (Table I): the stick tip, where the
                 payload (a point mass) hangs.
    grapple_link    the stick tip (origin of the paper's frame 5).

  Inertials: the paper's base (Table II, 12000 kg at (-2.0, -0.6) in frame 3) is split as
  the machine file splits it (swing.upper_structure, swing.carriage; the loader derives the
  carriage): upper_link 7000 kg at (-2.35, -0.3, 0) in frame 3 -> (-2.35, 0, 1.2) in base_link
  -> (-0.85, 0, -0.3) in upper_link, its tensor the machine file's in frame-3 axes mapped to
  ROS (ixx = xx, iyy = zz, izz = yy, ixz = xy); base_link (the carriage) 5000 kg at
  (-1.51, -1.02, 0) in frame 3 -> (-1.51, 0, 0.48), ixx = inertia_xx (roll), iyy = 69853 (the
  planar inertia the loader derives), izz = inertia_yy (yaw). Together they have Table II's
  mass and centre. Arm: mass and iyy (about the axis normal to the arm plane, through the
  centre of mass) from Table II; centres of mass converted to the link frames: boom (-2.9, 0.2) in
  frame 4 (at the distal end) -> (5.2 - 2.9 = 2.3, 0, 0.2) in boom_link; stick (-0.9, 0.1) in
  frame 5 -> (1.8 - 0.9 = 0.9, 0, 0.1) in stick_link. Assumption: for boom and stick the URDF
  keeps ixx = 0.1 iyy and izz = iyy, placeholders that keep the tensor physical (triangle
  inequality), not data (the 3D model's arm tensors are in swing.*_inertia of the loader). test/package/test_package_urdf.py checks these against the machine file.

  Limits: boom and stick ranges from msg_config/machines/cat215b.yaml (limits:). Effort and
  velocity are assumptions (NOTES.md estimates): boom stall torque about 2 x 125 mm bore at
  26 MPa on a 0.7 m lever = 0.45 MN m, stick 140 mm bore at 26 MPa on 0.5 m = 0.2 MN m;
  joint speeds about 1 rad/s. Visuals are simple boxes and cylinders.
-->
<robot name="loglo_loader">

  <material name="cat_yellow">
    <color rgba="0.95 0.75 0.1 1.0"/>
  </material>
  <material name="track_grey">
    <color rgba="0.25 0.25 0.25 1.0"/>
  </material>
  <material name="steel">
    <color rgba="0.55 0.55 0.6 1.0"/>
  </material>
  <material name="support_red">
    <color rgba="0.85 0.15 0.1 1.0"/>
  </material>

  <link name="base_footprint"/>

  <joint name="base_tilt" type="revolute">
    <parent link="base_footprint"/>
    <child link="base_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5708" upper="1.5708" effort="0" velocity="10.0"/>
  </joint>

  <link name="base_link">
    <!-- the carriage: tracks and car body (they do not swing) -->
    <inertial>
      <origin xyz="-1.51 0 0.48" rpy="0 0 0"/>
      <mass value="5000.0"/>
      <inertia ixx="6500.0" ixy="0" ixz="0" iyy="69853.0" iyz="0" izz="75700.0"/>
    </inertial>
    <!-- the two tracks: 5.0 m long (rear edge x = -4.0 to front edge x = +1.0), 0.6 m shoes,
         centre lines at +-gauge/2 = +-1.19 m; 0.9 m high (the machine file's track groups) -->
    <visual name="track_left">
      <origin xyz="-1.5 1.19 0.45" rpy="0 0 0"/>
      <geometry>
        <box size="5.0 0.6 0.9"/>
      </geometry>
      <material name="track_grey"/>
    </visual>
    <visual name="track_right">
      <origin xyz="-1.5 -1.19 0.45" rpy="0 0 0"/>
      <geometry>
        <box size="5.0 0.6 0.9"/>
      </geometry>
      <material name="track_grey"/>
    </visual>
    <!-- the car body between the tracks, under the slewing ring on the swing axis -->
    <visual name="car_body">
      <origin xyz="-1.5 0 0.6" rpy="0 0 0"/>
      <geometry>
        <box size="2.0 1.78 0.6"/>
      </geometry>
      <material name="track_grey"/>
    </visual>
    <!-- the support polygon's outline on the ground: the tipping edges (front x = +1.0, rear
         x = -4.0, left and right y = +-half_width = +-1.49 m), 4 cm wide, 1 cm high -->
    <visual name="support_front">
      <origin xyz="1.0 0 0.005" rpy="0 0 0"/>
      <geometry>
        <box size="0.04 2.98 0.01"/>
      </geometry>
      <material name="support_red"/>
    </visual>
    <visual name="support_rear">
      <origin xyz="-4.0 0 0.005" rpy="0 0 0"/>
      <geometry>
        <box size="0.04 2.98 0.01"/>
      </geometry>
      <material name="support_red"/>
    </visual>
    <visual name="support_left">
      <origin xyz="-1.5 1.49 0.005" rpy="0 0 0"/>
      <geometry>
        <box size="5.0 0.04 0.01"/>
      </geometry>
      <material name="support_red"/>
    </visual>
    <visual name="support_right">
      <origin xyz="-1.5 -1.49 0.005" rpy="0 0 0"/>
      <geometry>
        <box size="5.0 0.04 0.01"/>
      </geometry>
      <material name="support_red"/>
    </visual>
    <collision>
      <origin xyz="-1.5 0 0.45" rpy="0 0 0"/>
      <geometry>
        <box size="5.0 2.98 0.9"/>
      </geometry>
    </collision>
  </link>

  <joint name="swing" type="revolute">
    <parent link="base_link"/>
    <child link="upper_link"/>
    <origin xyz="-1.5 0 1.5" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159265" upper="3.14159265" effort="71650.0" velocity="1.09"/>
  </joint>

  <link name="upper_link">
    <!-- the upper structure: frame, engine, cab, counterweight (it swings) -->
    <inertial>
      <origin xyz="-0.85 0 -0.3" rpy="0 0 0"/>
      <mass value="7000.0"/>
      <inertia ixx="5060.0" ixy="0" ixz="2310.0" iyy="17100.0" iyz="0" izz="19900.0"/>
    </inertial>
    <visual name="upper_structure">
      <origin xyz="-0.5 0 -0.3" rpy="0 0 0"/>
      <geometry>
        <box size="4.0 2.6 0.6"/>
      </geometry>
      <material name="cat_yellow"/>
    </visual>
    <visual name="cab">
      <origin xyz="0.9 0.8 0.45" rpy="0 0 0"/>
      <geometry>
        <box size="1.2 0.9 0.9"/>
      </geometry>
      <material name="cat_yellow"/>
    </visual>
    <collision>
      <origin xyz="-0.5 0 -0.3" rpy="0 0 0"/>
      <geometry>
        <box size="4.0 2.6 0.6"/>
      </geometry>
    </collision>
  </link>

  <joint name="boom" type="revolute">
    <parent link="upper_link"/>
    <child link="boom_link"/>
    <origin xyz="1.5 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.6" upper="1.25" effort="450000.0" velocity="1.0"/>
  </joint>

  <link name="boom_link">
    <inertial>
      <origin xyz="2.3 0 0.2" rpy="0 0 0"/>
      <mass value="1830.0"/>
      <inertia ixx="1550.0" ixy="0" ixz="0" iyy="15500.0" iyz="0" izz="15500.0"/>
    </inertial>
    <visual>
      <origin xyz="2.6 0 0" rpy="0 0 0"/>
      <geometry>
        <box size="5.2 0.45 0.5"/>
      </geometry>
      <material name="cat_yellow"/>
    </visual>
    <visual name="pivot">
      <origin xyz="0 0 0" rpy="1.5708 0 0"/>
      <geometry>
        <cylinder radius="0.2" length="0.6"/>
      </geometry>
      <material name="steel"/>
    </visual>
    <collision>
      <origin xyz="2.6 0 0" rpy="0 0 0"/>
      <geometry>
        <box size="5.2 0.45 0.5"/>
      </geometry>
    </collision>
  </link>

  <joint name="stick" type="revolute">
    <parent link="boom_link"/>
    <child link="stick_link"/>
    <origin xyz="5.2 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.3" upper="0.1" effort="200000.0" velocity="1.5"/>
  </joint>

  <link name="stick_link">
    <inertial>
      <origin xyz="0.9 0 0.1" rpy="0 0 0"/>
      <mass value="688.0"/>
      <inertia ixx="61.0" ixy="0" ixz="0" iyy="610.0" iyz="0" izz="610.0"/>
    </inertial>
    <visual>
      <origin xyz="0.9 0 0" rpy="0 0 0"/>
      <geometry>
        <box size="1.8 0.35 0.35"/>
      </geometry>
      <material name="cat_yellow"/>
    </visual>
    <visual name="pivot">
      <origin xyz="0 0 0" rpy="1.5708 0 0"/>
      <geometry>
        <cylinder radius="0.15" length="0.5"/>
      </geometry>
      <material name="steel"/>
    </visual>
    <collision>
      <origin xyz="0.9 0 0" rpy="0 0 0"/>
      <geometry>
        <box size="1.8 0.35 0.35"/>
      </geometry>
    </collision>
  </link>

  <joint name="grapple" type="fixed">
    <parent link="stick_link"/>
    <child link="grapple_link"/>
    <origin xyz="1.8 0 0" rpy="0 0 0"/>
  </joint>

  <!-- The stick tip. The grapple's mass is part of the stick's in Table II; the payload is a
       point mass here that changes at run time, so this link has no inertial. -->
  <link name="grapple_link">
    <visual>
      <origin xyz="0 0 -0.3" rpy="0 0 0"/>
      <geometry>
        <cylinder radius="0.3" length="0.6"/>
      </geometry>
      <material name="steel"/>
    </visual>
  </link>

</robot>
