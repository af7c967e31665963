# Parameters of teleop_node (loglo_ros.nodes.teleop.node): keyboard or joystick
# teleoperation of the boom, stick and swing valves. ROS 2 params-file layout. Run it in its
# own terminal: `ros2 run loglo_ros teleop_node --ros-args --params-file
# msg_config/teleop_node.yaml`.
# Generated from loglo_ros/nodes/teleop/params.py by `python
# tools/gen_params.py --write`: edit the schema there, not this file.
/**:
  ros__parameters:
    # Deadman (s): a motion command holds only while its key keeps repeating; after this
    # long without a key the command returns to zero. 0.3 s is longer than a terminal's
    # repeat interval (about 33 ms) and short enough to stop the arm quickly. Rule: finite,
    # > 0.
    key_timeout: 0.3
    # Rate (Hz) at which a held command is re-published (the sim's command_timeout is 0.25
    # s, so this must be well above 4 Hz). Rule: finite, > 0. Run-time change: refused:
    # fixed at start.
    rate_hz: 20.0
    # Initial spool command magnitude of the boom (q/z change it by 10 %). Rule: in [0.05,
    # 1].
    boom_scale: 0.5
    # Initial spool command magnitude of the stick (e/c change it by 10 %, q/z all three).
    # Rule: in [0.05, 1].
    stick_scale: 0.5
    # Initial spool command magnitude of the swing (h/; swing left/right,
    # swing/valve_command; t/b change it by 10 %, q/z all three). Rule: in [0.05, 1].
    swing_scale: 0.5
    # Mass (kg) published on payload_mass by the pick key (p); the drop key (d) publishes 0.
    # Rule: finite, >= 0.
    payload_mass: 5000.0
    # `keys` (the keyboard) or `joy` (sensor_msgs/Joy on `joy`, with a deadman button).
    # Rule: one of keys, joy. Run-time change: refused: fixed at start.
    mode: keys
    # On a terminal, one status line updated in place (scales, commands, tilt, margins,
    # monitor state, time to tip, guard). Run-time change: refused: fixed at start.
    status_line: true
    # Status line refresh period (s). Rule: finite, > 0. Run-time change: refused: fixed at
    # start.
    status_period: 0.2
    # The monitor whose state the status line shows (node name, resolved in the teleop's
    # namespace). Its state is latched and changes rarely, so it stays fresh while that
    # monitor shows it is alive: a margin within 1 s, or one of its /diagnostics statuses
    # within monitor_timeout. Rule: not empty. Run-time change: refused: fixed at start.
    monitor_node: monitor_node
    # Seconds without the monitor's /diagnostics (1 Hz) before its state reads `?`. Rule:
    # finite, > 0. Run-time change: refused: fixed at start.
    monitor_timeout: 3.0
    # Joystick deadman button index, as teleop_twist_joy's enable_button: the arm moves only
    # while it is held; on release one zero command is sent. Rule: >= 0. Run-time change:
    # refused: fixed at start.
    enable_button: 4
    # Joy: the turbo button's index (-1: none); differs from `enable_button`. Rule: >= -1.
    # Run-time change: refused: fixed at start.
    enable_turbo_button: 5
    # Joy: the boom's axis index (> 0 raises the boom). Rule: >= 0. Run-time change:
    # refused: fixed at start.
    axis_boom: 1
    # Joy: the stick's axis index (> 0 moves the stick out). Rule: >= 0. Run-time change:
    # refused: fixed at start.
    axis_stick: 4
    # Joystick axis of the swing (swing/valve_command): > 0 swings the boom to the left. 0
    # is the left stick's horizontal axis on the usual pads (joy reports pushed left as >
    # 0), as the swing on an excavator's ISO pattern. It must differ from axis_boom and
    # axis_stick. Rule: >= 0. Run-time change: refused: fixed at start.
    axis_swing: 0
    # Joy: boom command per unit axis. Rule: in (0, 1]. Run-time change: refused: fixed at
    # start.
    scale_boom: 0.5
    # Joy: stick command per unit axis. Rule: in (0, 1]. Run-time change: refused: fixed at
    # start.
    scale_stick: 0.5
    # Joy: swing command per unit axis. Rule: in (0, 1]. Run-time change: refused: fixed at
    # start.
    scale_swing: 0.5
    # Joy: boom command per unit axis with turbo held. Rule: in (0, 1]. Run-time change:
    # refused: fixed at start.
    scale_turbo_boom: 1.0
    # Joy: stick command per unit axis with turbo held. Rule: in (0, 1]. Run-time change:
    # refused: fixed at start.
    scale_turbo_stick: 1.0
    # Joy: swing command per unit axis with turbo held. Rule: in (0, 1]. Run-time change:
    # refused: fixed at start.
    scale_turbo_swing: 1.0
    # Joy: an axis value within +-this counts as zero. Rule: in [0, 1). Run-time change:
    # refused: fixed at start.
    deadzone: 0.05
