# Parameters of foxglove_node (loglo_ros.nodes.foxglove.node): every loglo_ros topic served
# live to the Foxglove app over foxglove-sdk's WebSocket server (ros2msg schemas, CDR bytes
# as DDS carried them). ROS 2 params-file layout. `ros2 run loglo_ros foxglove_node
# --ros-args --params-file msg_config/foxglove_node.yaml`, or `loglo-ros demo --foxglove`.
# Generated from loglo_ros/nodes/foxglove/params.py by `python
# tools/gen_params.py --write`: edit the schema there, not this file.
/**:
  ros__parameters:
    # Address the WebSocket server binds to. 127.0.0.1 (the default) serves this machine
    # only; 0.0.0.0 serves every network the machine is on, without authentication
    # (docs/security.md, "foxglove_node"). Rule: not empty. Run-time change: refused: fixed
    # at start.
    host: "127.0.0.1"
    # TCP port of the WebSocket server (foxglove_bridge's default 8765). Rule: in [1,
    # 65535]. Run-time change: refused: fixed at start.
    port: 8765
    # Let Foxglove clients publish std_msgs/Float64 valve commands on boom/valve_command and
    # stick/valve_command (in [-1, 1]); each accepted command is logged. Off: the server
    # does not offer publishing and refuses a client's advertisement with a reason the
    # client sees. Other topics are always refused. Run-time change: refused: fixed at
    # start.
    client_publish: false
    # Client valve commands go to operator/<valve>/valve_command, so guard_node filters them
    # (set when the guard runs). Run-time change: refused: fixed at start.
    via_guard: false
