<?xml version="1.0"?>
<!--
  Caterpillar 215B excavator-based log-loader, planar model of the paper (Abo-Shanab &
  Sepehri), for robot_state_publisher and RViz. SI units, radians.

  Conventions (docs/architecture.md): ROS x forward (towards the arm), z up, the arm moves in
  the x-z plane. The paper's frame 3 (x3 forward, y3 up, z3 out of the page) maps to ROS
  (x, z, -y): a counter-clockwise angle in the paper's view is a rotation about ROS -y.

  Tree and joints (the non-fixed joint names equal the names in joint_states):
    base_footprint  on the ground line, directly below the boom pivot (root).
      base_tilt  revolute, axis +y: positive tips the base forward (nose down), as the
                 public base_tilt (> 0 tipping over the front edge). It turns about the
                 footprint origin; the simulator's world -> base_footprint transform
                 (loglo_ros.nodes.common.topics.footprint_pose) shifts the footprint so that the
                 whole turns about the edge the base really stands on (front edge 1.0 m
                 ahead, rear edge 4.0 m behind the footprint origin, reading B of NOTES.md).
                 Passive: no actuator, so effort 0.
    base_link       same origin as base_footprint at rest (tracked base + upper structure).
      boom       revolute, axis -y, at the boom pivot d3 = 1.5 m above the ground (Table I);
                 boom_angle = q4 > 0 raises the boom.
    boom_link       origin at the boom pivot, x along the boom.
      stick      revolute, axis -y, a4 = 5.2 m along the boom (Table I); stick_angle = q5
                 relative to the boom, > 0 outwards (folded under the boom < 0).
    stick_link      origin at the stick pivot, x along the stick.
      grapple    fixed, a5 = 1.8 m along the stick (Table I): the stick tip, where the
                 payload (a point mass) hangs.
    grapple_link    the stick tip (origin of the paper's frame 5).

  Inertials: mass and iyy (about the axis normal to the arm plane, through the centre of
  mass) from Table II; centres of mass from Table II converted to the link frames above:
  base (-2.0, -0.6) in frame 3 -> (-2.0, 0, 1.5 - 0.6 = 0.9) in base_link; boom (-2.9, 0.2) in
  frame 4 (at the distal end) -> (5.2 - 2.9 = 2.3, 0, 0.2) in boom_link; stick (-0.9, 0.1) in
  frame 5 -> (1.8 - 0.9 = 0.9, 0, 0.1) in stick_link. Assumption: the planar model uses only
  iyy; ixx = 0.1 iyy and izz = iyy are placeholders that keep the tensor physical (triangle
  inequality), not data. test/package/test_package_urdf.py checks these against the machine file.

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

  <link name="base_footprint"/>

  <joint name="base_tilt" type="revolute">
    <parent link="base_footprint"/>
    <child link="base_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5708" upper="1.5708" effort="0" velocity="10.0"/>
  </joint>

  <link name="base_link">
    <inertial>
      <origin xyz="-2.0 0 0.9" rpy="0 0 0"/>
      <mass value="12000.0"/>
      <inertia ixx="9052.3" ixy="0" ixz="0" iyy="90523.0" iyz="0" izz="90523.0"/>
    </inertial>
    <!-- undercarriage: the tracks span the rear edge (x = -4.0) to the front edge (x = +1.0) -->
    <visual name="tracks">
      <origin xyz="-1.5 0 0.45" rpy="0 0 0"/>
      <geometry>
        <box size="5.0 2.8 0.9"/>
      </geometry>
      <material name="track_grey"/>
    </visual>
    <!-- upper structure (counterweight, engine, cab) -->
    <visual name="upper_structure">
      <origin xyz="-2.0 0 1.2" rpy="0 0 0"/>
      <geometry>
        <box size="4.0 2.6 0.6"/>
      </geometry>
      <material name="cat_yellow"/>
    </visual>
    <visual name="cab">
      <origin xyz="-0.6 0.8 1.95" rpy="0 0 0"/>
      <geometry>
        <box size="1.2 0.9 0.9"/>
      </geometry>
      <material name="cat_yellow"/>
    </visual>
    <collision>
      <origin xyz="-1.5 0 0.75" rpy="0 0 0"/>
      <geometry>
        <box size="5.0 2.8 1.5"/>
      </geometry>
    </collision>
  </link>

  <joint name="boom" type="revolute">
    <parent link="base_link"/>
    <child link="boom_link"/>
    <origin xyz="0 0 1.5" rpy="0 0 0"/>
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
