"""foxglove_node's parameters (the table the node declares and validates from).

Edit here: msg_config/foxglove_node.yaml and the README table are generated from it
(``python tools/gen_params.py --write``).
"""

from __future__ import annotations

from ..common.schema import NON_EMPTY, Param, Schema, When, within

FOXGLOVE_NODE = Schema("foxglove_node", (
    "Parameters of foxglove_node (loglo_ros.nodes.foxglove.node): every loglo_ros topic "
    "served live to the Foxglove app over foxglove-sdk's WebSocket server (ros2msg schemas, "
    "CDR bytes as DDS carried them). ROS 2 params-file layout. `ros2 run loglo_ros "
    "foxglove_node --ros-args --params-file msg_config/foxglove_node.yaml`, or `loglo-ros "
    "demo --foxglove`."), (
    Param("host", "127.0.0.1", "address the server binds to; loopback unless told otherwise "
          "(docs/security.md, \"foxglove_node\")", NON_EMPTY, When.FIXED,
          "Address the WebSocket server binds to. 127.0.0.1 (the default) serves this "
          "machine only; 0.0.0.0 serves every network the machine is on, without "
          "authentication (docs/security.md, \"foxglove_node\")."),
    Param("port", 8765, "TCP port of the WebSocket server (foxglove_bridge's default 8765)",
          within(1, 65535), When.FIXED),
    Param("client_publish", False, "let clients publish valve commands (boom/stick "
          "valve_command only; every other client publish is refused)", when=When.FIXED,
          note="Let Foxglove clients publish std_msgs/Float64 valve commands on "
          "boom/valve_command and stick/valve_command (in [-1, 1]); each accepted command is "
          "logged. Off: the server does not offer publishing and refuses a client's "
          "advertisement with a reason the client sees. Other topics are always refused."),
    Param("via_guard", False, "client valve commands go to operator/<valve>/valve_command, "
          "so guard_node filters them (set when the guard runs)", when=When.FIXED),
))
