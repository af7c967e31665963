# Parameters of scenario_player (loglo_ros.nodes.scenario_player): plays a scenario file's
# valve schedule, triggered actions and payload events on the command topics.
# ROS 2 params-file layout.
/**:
  ros__parameters:
    # A shipped scenario name (scenarios/<name>.yaml) or a path to a scenario file.
    scenario: paper_case1_horizontal
    # Playback speed: scenario seconds per second of the clock the player follows.
    speed: 1.0
    # Follow /clock (the simulator's time) instead of the wall clock. The simulator publishes
    # /clock only when its real_time_factor is not 1, so this is false by default;
    # launch/loglo_sim.launch.py sets it to true when speed != 1.
    use_sim_time: false
    # Wall-clock mode: command publish rate (Hz); with use_sim_time the commands go out on
    # every /clock message instead.
    publish_rate_hz: 100.0
    # Wall-clock mode: wait up to this long (s) for a subscriber on the command topics.
    wait_for_sim: 10.0
    # At the end send neutral commands and exit (false: idle).
    exit_at_end: true
