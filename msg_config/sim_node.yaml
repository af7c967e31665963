# Parameters of sim_node (loglo_ros.nodes.sim_node): the hybrid simulator of the Cat 215B
# log-loader, published live. ROS 2 params-file layout; pass with
#   ros2 run loglo_ros sim_node --ros-args --params-file msg_config/sim_node.yaml
# SI units and radians throughout (docs/architecture.md).
/**:
  ros__parameters:
    # Machine description; "" = the shipped msg_config/machines/cat215b.yaml
    # (loglo_ros.paths.default_machine_file()).
    machine_file: ""
    # Rate of joint_states, base_tilt, imu/data, hydraulics/pressures, /tf (Hz). The simulator
    # integrates with its own adaptive step and events; advance_to(t) is called at this rate.
    publish_rate_hz: 100.0
    # Simulated seconds per wall-clock second. 1.0 = real time; > 1 runs faster, and then
    # the node publishes /clock and stamps messages with simulated time.
    real_time_factor: 1.0
    # Ground slope (rad), > 0 facing uphill (front edge higher). Paper case 2: -0.349 (-20 deg).
    slope: 0.0
    # Initial arm pose (rad) and payload (kg): the start of the paper's case 1 (boom 50 deg,
    # stick -130 deg folded under the boom, 5000 kg), stable on level ground.
    initial_boom_angle: 0.8727
    initial_stick_angle: -2.2689
    initial_payload_mass: 5000.0
    # true: valve commands drive the hydraulic circuits (eqs. 10-16); false: the arm holds
    # still (no hydraulics), useful to look at a static pose.
    hydraulics: true
    # A valve command older than this (s) is treated as neutral (deadman on the sim side).
    command_timeout: 0.25
    # Valve commands arriving faster than this per circuit (Hz, per simulated second; a burst
    # of 50 is accepted at once) are rejected and counted: a runaway publisher cannot flood
    # the simulator. Assumption: 1 kHz, the fastest control loop that would plausibly drive
    # a valve; teleop sends 20 Hz and the scenario player 100 Hz.
    max_command_rate_hz: 1000.0
    # Frames: world -> <frame_prefix>base_footprint is broadcast on /tf by this node;
    # robot_state_publisher (same frame_prefix) adds base_link and the arm from joint_states.
    frame_prefix: ""
    world_frame: world
    base_frame: base_footprint
    imu_frame: base_link
    # Resting position of base_footprint in the world frame (m): place two machines apart.
    origin: [0.0, 0.0, 0.0]
    # A scenario name or file whose initial pose, payload, slope, hydraulics flag and machine
    # override the parameters above ("" = none; launch/loglo_sim.launch.py passes them as
    # parameters instead).
    scenario: ""
    # true: hold the initial state until the first valve command arrives.
    start_on_command: false
    # /diagnostics: hardware_id and period (s).
    hardware_id: loglo_sim
    diagnostic_period: 1.0
    # publish_clock (bool) is not set here on purpose: it defaults to real_time_factor != 1.
