"""Keyboard teleoperation of the boom, stick and swing valves, as teleop_twist_keyboard does.

Publishes ``boom/valve_command``, ``stick/valve_command`` and ``swing/valve_command``
(std_msgs/Float64, spool commands in [-1, 1]; the swing's is for the 3D model and follows the
same rules: re-published at ``rate_hz`` while held, one zero on release or deadman),
``payload_mass`` (std_msgs/Float64, kg) on the pick/drop keys and
``sim/reset`` (std_msgs/Empty). The key bindings and the deadman live in
:mod:`loglo_ros.nodes.teleop.keys`; this module only wires them to the topics.

Run it in a terminal of its own (it reads the keyboard)::

    ros2 run loglo_ros teleop_node            # ROS 2
    python -m loglo_ros.nodes.teleop.node     # embedded runtime

``mode`` ``joy`` reads sensor_msgs/Joy on ``joy`` instead, with a deadman button, as
``teleop_twist_joy`` does (:class:`loglo_ros.nodes.teleop.status.JoyMapper`). On a terminal,
``status_line`` keeps one line updated in place with the scales, the commands sent, the tilt,
both margins, the monitor's state, the predicted time to tip and the guard's action, from
their topics (:class:`loglo_ros.nodes.teleop.status.StatusBoard`).

Parameters: :data:`loglo_ros.nodes.teleop.params.TELEOP_NODE` (``msg_config/teleop_node.yaml``).
"""

import shutil
import sys
import time
from collections.abc import Callable
from typing import Any

from loglo_ros import ros
from loglo_ros.nodes.common import topics
from loglo_ros.nodes.common.diagnostics import status_node
from loglo_ros.nodes.common.schema import Values
from loglo_ros.nodes.common.support import run_node
from loglo_ros.nodes.teleop.keys import (
    HELP,
    Command,
    Event,
    KeyReader,
    Teleop,
    TeleopConfig,
    keys_from_text,
)
from loglo_ros.nodes.teleop.params import TELEOP_NODE
from loglo_ros.nodes.teleop.status import (
    JoyConfig,
    JoyMapper,
    StatusBoard,
    in_place,
)
from loglo_ros.ros import std_msgs

NODE_NAME = "teleop_node"


class TeleopNode(ros.Node):
    """Publishes the valve commands the keys ask for (the keys: :mod:`.keys`)."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(NODE_NAME, **kwargs)
        self.params = TELEOP_NODE.declare(self)
        self.config = TELEOP_NODE.config(TeleopConfig, self.params)
        self.rate_hz = float(self.params.rate_hz)
        self.teleop = Teleop(self.config)
        self.mode = str(self.params.mode)
        self.joy = JoyMapper(TELEOP_NODE.config(JoyConfig, self.params),
                             timeout=self.config.key_timeout)
        self.status_line = bool(self.params.status_line)
        self.status_period = float(self.params.status_period)
        self.board = StatusBoard()
        self.sent = Command(0.0, 0.0, 0.0)
        f64 = std_msgs.msg.Float64
        self._boom_pub = self.create_publisher(
            f64, topics.BOOM_COMMAND, topics.qos_for(ros, topics.BOOM_COMMAND))
        self._stick_pub = self.create_publisher(
            f64, topics.STICK_COMMAND, topics.qos_for(ros, topics.STICK_COMMAND))
        self._swing_pub = self.create_publisher(
            f64, topics.SWING_COMMAND, topics.qos_for(ros, topics.SWING_COMMAND))
        self._payload_pub = self.create_publisher(
            f64, topics.PAYLOAD_MASS, topics.qos_for(ros, topics.PAYLOAD_MASS))
        self._reset_pub = self.create_publisher(
            std_msgs.msg.Empty, topics.SIM_RESET, topics.qos_for(ros, topics.SIM_RESET))
        self.add_on_set_parameters_callback(TELEOP_NODE.callback(self, self._apply_params))
        # what the status line shows, from the machine's topics
        for name, field, cls in ((topics.BASE_TILT, "tilt", f64),
                                 (topics.FRONT_MARGIN, "front_margin", f64),
                                 (topics.REAR_MARGIN, "rear_margin", f64),
                                 (topics.STATE, "monitor", std_msgs.msg.String),
                                 (topics.PREDICTED_TIME_TO_TIP, "time_to_tip", f64),
                                 (topics.GUARD_STATE, "guard", std_msgs.msg.String),
                                 (topics.GUARD_SPEED_SCALING, "guard_scaling", f64)):
            self.create_subscription(cls, name, lambda m, f=field: self._on_status(
                f, m.data), topics.qos_for(ros, name))
        # the monitor's heartbeat: its latched state is fresh while it is alive
        ns = self.get_namespace().rstrip("/")
        self.monitor_fqn = f"{ns}/{self.params.monitor_node}"
        self.monitor_timeout = float(self.params.monitor_timeout)
        self.create_subscription(ros.diagnostic_msgs.msg.DiagnosticArray, topics.DIAGNOSTICS,
                                 self._on_diagnostics,
                                 topics.qos_for(ros, topics.DIAGNOSTICS))
        if self.mode == "joy":
            self.create_subscription(ros.sensor_msgs.msg.Joy, topics.JOY, self._on_joy,
                                     topics.qos_for(ros, topics.JOY))

    def _on_status(self, field: str, value: Any) -> None:
        now = time.monotonic()
        self.board.update(field, value, now)
        if field in ("front_margin", "rear_margin"):  # only the monitor publishes them
            self.board.heartbeat("monitor", now)

    def _on_diagnostics(self, msg: Any) -> None:
        if any(status_node(s) == self.monitor_fqn for s in msg.status):
            self.board.heartbeat("monitor", time.monotonic(), self.monitor_timeout)

    def _on_joy(self, msg: Any) -> None:
        self.joy.joy(list(msg.axes), list(msg.buttons), time.monotonic())

    def status(self, now: float) -> str:
        """The status line at ``now`` (monotonic s)."""
        if self.mode == "joy":
            c = self.joy.config
            return self.board.line(now, boom_scale=c.scale_boom, stick_scale=c.scale_stick,
                                   swing_scale=c.scale_swing, boom=self.sent.boom,
                                   stick=self.sent.stick, swing=self.sent.swing, mode="joy",
                                   deadman=self.joy.enabled)
        return self.board.line(now, boom_scale=self.teleop.boom_scale,
                               stick_scale=self.teleop.stick_scale,
                               swing_scale=self.teleop.swing_scale, boom=self.sent.boom,
                               stick=self.sent.stick, swing=self.sent.swing)


    # -- input -------------------------------------------------------------------------------
    def handle_text(self, text: str, now: float) -> bool:
        """Apply the keys in ``text`` (arrived at ``now``, s); True when a key asks to quit."""
        quit_ = False
        for result in self.teleop.press_all(keys_from_text(text), now):
            if result.payload_mass is not None:
                self._payload_pub.publish(std_msgs.msg.Float64(data=result.payload_mass))
                self.get_logger().info(f"payload_mass -> {result.payload_mass:g} kg")
            elif result.event is Event.RESET:
                self._reset_pub.publish(std_msgs.msg.Empty())
                self.get_logger().info("sim/reset sent")
            elif result.event is Event.QUIT:
                quit_ = True
            elif result.event is Event.UNKNOWN:
                self.get_logger().debug(f"unbound key {result.key!r}")
        return quit_

    # -- output ------------------------------------------------------------------------------
    def tick(self, now: float) -> Command | None:
        """Publish the command due at ``now`` (s), if any, and return it."""
        if self.mode == "joy":
            j = self.joy.tick(now)
            cmd = None if j is None else Command(*j)
        else:
            cmd = self.teleop.tick(now)
        if cmd is not None:
            self._boom_pub.publish(std_msgs.msg.Float64(data=cmd.boom))
            self._stick_pub.publish(std_msgs.msg.Float64(data=cmd.stick))
            self._swing_pub.publish(std_msgs.msg.Float64(data=cmd.swing))
            self.sent = cmd
        return cmd

    def stop(self, now: float) -> None:
        """Return to zero now (quit, EOF, Ctrl-C): one zero command if the arm was moving.

        After a shutdown (Ctrl-C) nothing can be published any more; the simulator's own
        ``command_timeout`` then brings its command to neutral.
        """
        self.teleop.input_ended()
        self.joy._release()
        if ros.ok():
            self.tick(now)

    # -- parameters --------------------------------------------------------------------------
    def _apply_params(self, v: Values, _changed: set[str]) -> None:
        config = TELEOP_NODE.config(TeleopConfig, v)
        self.config = config
        self.teleop.config = config
        self.teleop.boom_scale = config.boom_scale
        self.teleop.stick_scale = config.stick_scale
        self.teleop.swing_scale = config.swing_scale


def run(node: TeleopNode, reader: KeyReader, *, clock: Callable[[], float] = time.monotonic,
        echo: Callable[[str], None] | None = None,
        show: Callable[[str], None] | None = None) -> None:
    """Read keys and publish until quit, end of input or shutdown.

    Keys are timed with ``clock`` (wall time: the deadman is about a human's hand, not the
    simulation). The loop waits on the input for at most one publish period, so held
    commands are re-published at ``rate_hz`` and a released key is noticed within
    ``key_timeout`` plus one period. ``show`` (a terminal) receives the status line every
    ``status_period``. In joy mode the end of the keyboard input does not stop the node.
    """
    period = 1.0 / node.rate_hz
    next_tick = clock()
    next_show = clock()
    keys = True
    scales = node.teleop.scales
    while ros.ok():
        text = reader.read(next_tick - clock()) if keys else ""
        if not keys:
            ros.spin_once(node, timeout_sec=max(0.0, next_tick - clock()))
        now = clock()
        if text is None and node.mode == "joy":  # no keyboard: the joystick goes on
            keys = False
            text = ""
        if text is None:  # end of input: zero and leave
            node.stop(now)
            return
        if text and node.handle_text(text, now):
            node.stop(now)
            return
        if echo is not None and node.teleop.scales != scales:
            scales = node.teleop.scales
            echo(f"boom scale {scales[0]:.2f}  stick scale {scales[1]:.2f}  "
                 f"swing scale {scales[2]:.2f}")
        if show is not None and now >= next_show:
            show(node.status(now))
            next_show = now + node.status_period
        if now >= next_tick:
            node.tick(now)
            next_tick += period
            if next_tick <= now:  # fell behind (a stall): restart the rhythm from now
                next_tick = now + period
        ros.spin_once(node, timeout_sec=0.0)


def _read_keys(node: TeleopNode) -> None:
    """The teleop's loop (for :func:`run_node`): keys in, commands out, zero at the end."""
    try:
        with KeyReader() as reader:
            if reader.is_tty:
                print(HELP, flush=True)
            show: Callable[[str], None] | None = None
            if reader.is_tty and node.status_line:
                width = shutil.get_terminal_size((120, 24)).columns

                def show(line: str) -> None:
                    sys.stdout.write(in_place(line, width))
                    sys.stdout.flush()

            run(node, reader, echo=None if show else (lambda line: print(line, flush=True)),
                show=show)
            if show is not None:
                print(flush=True)
    finally:
        node.stop(time.monotonic())


def main(args: list[str] | None = None) -> int:
    """Entry point of ``teleop_node`` (console script and ``python -m``)."""
    return run_node(NODE_NAME, TeleopNode, args, loop=_read_keys)


if __name__ == "__main__":
    sys.exit(main())
