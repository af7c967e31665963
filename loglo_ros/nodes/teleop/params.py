"""teleop_node's parameters (the table the node declares and validates from).

Edit here: msg_config/teleop_node.yaml and the README table are generated from it
(``python tools/gen_params.py --write``).
"""

from __future__ import annotations

from ..common.rules import closed_open, open_closed
from ..common.schema import (
    NON_EMPTY,
    NON_NEGATIVE,
    POSITIVE,
    Check,
    Param,
    Schema,
    When,
    at_least,
    one_of,
    within,
)
from .keys import MAX_SCALE, MIN_SCALE

TELEOP_MODES = ("keys", "joy")
#: A joystick scale: command per unit axis, in (0, 1].
UNIT_SCALE = Check("in (0, 1]", open_closed(0.0, 1.0), 0.0, 1.0)


TELEOP_NODE = Schema("teleop_node", (
    "Parameters of teleop_node (loglo_ros.nodes.teleop.node): keyboard or joystick "
    "teleoperation of the boom, stick and swing valves. ROS 2 params-file layout. Run it in "
    "its own terminal: `ros2 run loglo_ros teleop_node --ros-args --params-file "
    "msg_config/teleop_node.yaml`."), (
    Param("key_timeout", 0.3, "deadman (s): no key for this long returns the command to zero",
          POSITIVE,
          note="Deadman (s): a motion command holds only while its key keeps repeating; "
          "after this long without a key the command returns to zero. 0.3 s is longer than "
          "a terminal's repeat interval (about 33 ms) and short enough to stop the arm "
          "quickly."),
    Param("rate_hz", 20.0, "re-publish rate of a held command (Hz)", POSITIVE, When.FIXED,
          "Rate (Hz) at which a held command is re-published (the sim's command_timeout is "
          "0.25 s, so this must be well above 4 Hz)."),
    Param("boom_scale", 0.5, "initial boom command magnitude",
          within(MIN_SCALE, MAX_SCALE),
          note="Initial spool command magnitude of the boom (q/z change it by 10 %)."),
    Param("stick_scale", 0.5, "initial stick command magnitude",
          within(MIN_SCALE, MAX_SCALE),
          note="Initial spool command magnitude of the stick (e/c change it by 10 %, q/z "
          "all three)."),
    Param("swing_scale", 0.5, "initial swing command magnitude",
          within(MIN_SCALE, MAX_SCALE),
          note="Initial spool command magnitude of the swing (h/; swing left/right, "
          "swing/valve_command; t/b change it by 10 %, q/z all three)."),
    Param("payload_mass", 5000.0, "mass (kg) the pick key publishes", NON_NEGATIVE,
          note="Mass (kg) published on payload_mass by the pick key (p); the drop key (d) "
          "publishes 0."),
    Param("mode", "keys", "`keys` (the keyboard) or `joy` (sensor_msgs/Joy on `joy`, with a "
          "deadman button)", one_of(TELEOP_MODES), When.FIXED),
    Param("status_line", True, "on a terminal, one status line updated in place (scales, "
          "commands, tilt, margins, monitor state, time to tip, guard)", when=When.FIXED),
    Param("status_period", 0.2, "status line refresh period (s)", POSITIVE, When.FIXED),
    Param("monitor_node", "monitor_node", "the monitor whose state the status line shows, "
          "by node name in this namespace", NON_EMPTY, When.FIXED,
          "The monitor whose state the status line shows (node name, resolved in the "
          "teleop's namespace). Its state is latched and changes rarely, so it stays fresh "
          "while that monitor shows it is alive: a margin within 1 s, or one of its "
          "/diagnostics statuses within monitor_timeout."),
    Param("monitor_timeout", 3.0, "seconds without the monitor's /diagnostics (1 Hz) before "
          "its state reads `?`", POSITIVE, When.FIXED),
    Param("enable_button", 4, "joy: the deadman button's index (held to move)", at_least(0),
          When.FIXED, "Joystick deadman button index, as teleop_twist_joy's enable_button: "
          "the arm moves only while it is held; on release one zero command is sent."),
    Param("enable_turbo_button", 5, "joy: the turbo button's index (-1: none); differs from "
          "`enable_button`", at_least(-1), When.FIXED),
    Param("axis_boom", 1, "joy: the boom's axis index (> 0 raises the boom)", at_least(0),
          When.FIXED),
    Param("axis_stick", 4, "joy: the stick's axis index (> 0 moves the stick out)",
          at_least(0), When.FIXED),
    Param("axis_swing", 0, "joy: the swing's axis index (> 0 swings the boom to the left); "
          "the three axes differ", at_least(0), When.FIXED,
          "Joystick axis of the swing (swing/valve_command): > 0 swings the boom to the "
          "left. 0 is the left stick's horizontal axis on the usual pads (joy reports "
          "pushed left as > 0), as the swing on an excavator's ISO pattern. It must differ "
          "from axis_boom and axis_stick."),
    Param("scale_boom", 0.5, "joy: boom command per unit axis", UNIT_SCALE, When.FIXED),
    Param("scale_stick", 0.5, "joy: stick command per unit axis", UNIT_SCALE, When.FIXED),
    Param("scale_swing", 0.5, "joy: swing command per unit axis", UNIT_SCALE, When.FIXED),
    Param("scale_turbo_boom", 1.0, "joy: boom command per unit axis with turbo held",
          UNIT_SCALE, When.FIXED),
    Param("scale_turbo_stick", 1.0, "joy: stick command per unit axis with turbo held",
          UNIT_SCALE, When.FIXED),
    Param("scale_turbo_swing", 1.0, "joy: swing command per unit axis with turbo held",
          UNIT_SCALE, When.FIXED),
    Param("deadzone", 0.05, "joy: an axis value within +-this counts as zero",
          Check("in [0, 1)", closed_open(0.0, 1.0), 0.0, 1.0), When.FIXED),
))
