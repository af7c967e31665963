# Parameters of scenario_player (loglo_ros.nodes.player.node): plays a scenario file's valve
# schedule, triggered actions and payload events on the command topics. ROS 2 params-file
# layout.
# Generated from loglo_ros/nodes/player/params.py by `python
# tools/gen_params.py --write`: edit the schema there, not this file.
/**:
  ros__parameters:
    # A shipped scenario name (scenarios/<name>.yaml) or a path to a scenario file. Rule:
    # not empty. Run-time change: when the node restarts.
    scenario: paper_case1_horizontal
    # Playback speed: scenario seconds per second of the clock the player follows (a change
    # keeps scenario time continuous). Rule: finite, > 0.
    speed: 1.0
    # Follow /clock (the simulator's time) instead of the wall clock. The simulator
    # publishes /clock only when its real_time_factor is not 1, so this is false by default;
    # launch/loglo_sim.launch.py sets it to true when speed != 1. Run-time change: when the
    # node restarts.
    use_sim_time: false
    # Wall-clock mode: command publish rate (Hz); with use_sim_time the commands go out on
    # every /clock message instead. Rule: finite, > 0. Run-time change: when the node
    # restarts.
    publish_rate_hz: 100.0
    # Wall-clock mode: wait up to this long (s) for a subscriber on the command topics.
    # Rule: finite, > 0.
    wait_for_sim: 10.0
    # At the end send neutral commands and exit (false: idle). Run-time change: when the
    # node restarts.
    exit_at_end: true
    # Play a scenario that swings or stands on a cross slope (commands.swing, triggers'
    # commands.swing, initial.swing_deg, cross_slope_deg): sim_node must run the 3D model.
    # By default such a scenario is refused, because the planar sim_node ignores
    # swing/valve_command and would play a different machine. The player publishes
    # swing/valve_command in every case (neutral without a schedule); the initial swing and
    # cross slope are the simulator's to set. Run-time change: when the node restarts.
    allow_swing: false
