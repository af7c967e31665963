"""scenario_player: plays a scenario file on the command topics.

Publishes the scenario's valve command schedule on ``boom/valve_command``,
``stick/valve_command`` and ``swing/valve_command`` (neutral when the scenario has no swing
schedule; a scenario of the 3D model is refused unless ``allow_swing``: sim_node must then run
the 3D model), its payload events and triggered payload changes on
``payload_mass``, and evaluates its state triggers on the ``joint_states`` it receives
(plus ``tipover/front_margin`` / ``tipover/rear_margin`` for the ``moment_front`` /
``moment_rear`` signals). The scenario file is read and the triggers are evaluated by
:mod:`loglo_ros.model.scenario` (via :mod:`loglo_ros.nodes.player.core`).

Time. With ``use_sim_time`` the player follows ``/clock``: scenario time is the simulated
time since the first ``/clock`` message, times ``speed``, and the commands are published on
every ``/clock`` message (so a simulator started with ``start_on_command`` begins exactly at
scenario time 0). Otherwise scenario time is wall time since the start times ``speed``
and commands go out at ``publish_rate_hz``; the player first waits (up to ``wait_for_sim``
seconds) for a subscriber on the command topics. Commands are re-published continuously,
which keeps the simulator's command watchdog fed. At the end it sends neutral commands and
exits (``exit_at_end``, default) or idles.
"""

from __future__ import annotations

import sys
import time
from typing import Any

from ... import ros
from ...model.scenario import load_scenario
from ...paths import scenario_file
from ..common import topics as tp
from ..common.schema import Values
from ..common.support import run_node
from ..monitor.inputs import JointSample, JointStateValidator, stamp_seconds
from .clock import TimeBase, joint_signals, margin_signal
from .core import PlayerCore, Step
from .params import SCENARIO_PLAYER

std_msgs = ros.std_msgs
sensor_msgs = ros.sensor_msgs
rosgraph_msgs = ros.rosgraph_msgs


class ScenarioPlayer(ros.Node):
    """The scenario player (parameters: :data:`loglo_ros.nodes.player.params.SCENARIO_PLAYER`)."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__("scenario_player", **kwargs)
        self.params = v = SCENARIO_PLAYER.declare(self)
        self.exit_at_end = v.exit_at_end
        self.use_sim_time = bool(v.use_sim_time)
        self.time = TimeBase(v.speed, sim_time=self.use_sim_time)
        self.scenario = load_scenario(scenario_file(v.scenario))
        self.core = PlayerCore(self.scenario, allow_swing=bool(v.allow_swing))
        self.finished = False
        self._playing = False
        self._wait_since = time.monotonic()
        self._signals: dict[str, float] = {}
        self._progress = -1
        self.validator = JointStateValidator(max_future=float("inf"))

        def pub(topic: str) -> Any:
            return self.create_publisher(std_msgs.msg.Float64, topic, tp.qos_for(ros, topic))

        def sub(msg_type: Any, topic: str, callback: Any) -> None:
            self.create_subscription(msg_type, topic, callback, tp.qos_for(ros, topic))

        self.pub_boom = pub(tp.BOOM_COMMAND)
        self.pub_stick = pub(tp.STICK_COMMAND)
        self.pub_swing = pub(tp.SWING_COMMAND)
        self.pub_payload = pub(tp.PAYLOAD_MASS)
        sub(sensor_msgs.msg.JointState, tp.JOINT_STATES, self._on_joint_state)
        sub(std_msgs.msg.Float64, tp.FRONT_MARGIN, self._on_front)
        sub(std_msgs.msg.Float64, tp.REAR_MARGIN, self._on_rear)
        if self.use_sim_time:
            sub(rosgraph_msgs.msg.Clock, tp.CLOCK, self._on_clock)
        else:
            self.create_timer(1.0 / v.publish_rate_hz, self._on_timer)
        self.add_on_set_parameters_callback(SCENARIO_PLAYER.callback(self, self._apply_params))
        self.get_logger().info(
            f"scenario {self.scenario.name!r} ({self.scenario.duration:g} s, "
            f"{len(self.scenario.triggers)} triggers, {len(self.scenario.payload_events)} "
            f"payload events) at speed {v.speed:g} on "
            f"{'/clock' if self.use_sim_time else 'the wall clock'}")

    @property
    def speed(self) -> float:
        """Scenario seconds per second of the followed clock."""
        return self.time.speed

    @property
    def wait_for_sim(self) -> float:
        """Wall-clock mode: how long (s) to wait for a subscriber on the command topics."""
        return float(self.params.wait_for_sim)

    def _apply_params(self, v: Values, changed: set[str]) -> None:
        if "speed" in changed:
            self.time.set_speed(v.speed, time.monotonic())
        self.get_logger().info(SCENARIO_PLAYER.change_note(changed))

    # -- inputs ---------------------------------------------------------------------------
    def _on_joint_state(self, msg: Any) -> None:
        s = self.validator.check(msg, None)
        if not isinstance(s, JointSample):
            return
        self._signals.update(joint_signals(s, msg))
        t = self.time.at(stamp_seconds(msg.header) if self.use_sim_time
                         else time.monotonic())
        if t is None or self.finished:
            return
        missing = set(self.core.missing)
        fired = self.core.observe(t, self._signals)
        if self.core.missing - missing:
            self.get_logger().info(
                f"triggers wait for signals {sorted(self.core.missing)} (moment_front/rear "
                f"come from monitor_node's tipover margins)")
        if fired:
            for n in fired:
                self.get_logger().info(f"trigger {n!r} fired at t = {t:.3f} s")
            self._send(self.core.step(max(t, self.time.last_t)))

    def _on_front(self, msg: Any) -> None:
        self._signals.update(margin_signal("front", msg.data))

    def _on_rear(self, msg: Any) -> None:
        self._signals.update(margin_signal("rear", msg.data))

    def _on_clock(self, msg: Any) -> None:
        c = msg.clock
        now = float(c.sec) + 1e-9 * float(c.nanosec)
        t, first = self.time.on_clock(now)
        if first:
            self.get_logger().info(f"following /clock from {now:.3f} s")
        self._play(t)

    def _on_timer(self) -> None:
        if not self.time.started:
            matched = min(self.pub_boom.get_subscription_count(),
                          self.pub_stick.get_subscription_count())
            waited = time.monotonic() - self._wait_since
            if matched == 0 and waited < self.wait_for_sim:
                return
            if matched == 0:
                self.get_logger().warn(f"no subscriber on the command topics after "
                                       f"{self.wait_for_sim:g} s; playing anyway")
            self.time.start(time.monotonic())
        self._play(self.time.at(time.monotonic()) or 0.0)

    # -- playing --------------------------------------------------------------------------
    def _play(self, t: float) -> None:
        if self.finished:
            return
        t = self.time.play_time(t)
        if not self._playing:
            self._playing = True
            self.pub_payload.publish(std_msgs.msg.Float64(data=self.scenario.payload_mass))
        step = self.core.step(t)
        for n in step.fired:
            self.get_logger().info(f"{n} fired at t = {t:.3f} s")
        self._send(step)
        pct = int(10.0 * t / self.scenario.duration)
        if pct != self._progress:
            self._progress = pct
            self.get_logger().debug(f"t = {t:.2f} s of {self.scenario.duration:g} s")
        if step.done:
            self.finished = True
            self.get_logger().info(
                f"scenario {self.scenario.name!r} done at t = {t:.3f} s; triggers fired: "
                f"{[n for _, n in self.core.fired_triggers]}; neutral commands sent")

    def _send(self, step: Step) -> None:
        f64 = std_msgs.msg.Float64
        self.pub_boom.publish(f64(data=step.commands["boom"]))
        self.pub_stick.publish(f64(data=step.commands["stick"]))
        self.pub_swing.publish(f64(data=step.commands["swing"]))
        if step.payload_mass is not None:
            self.pub_payload.publish(f64(data=step.payload_mass))
            self.get_logger().info(f"payload {step.payload_mass:g} kg at t = {step.t:.3f} s")


def _play_until_done(node: ScenarioPlayer) -> None:
    """Spin until the scenario is over (``exit_at_end``), then let the last commands out.

    ``ros.spin_while`` keeps one executor for the whole run: rclpy's ``spin_once(node)`` adds
    the node to its global executor and takes it out again at every call, which cost the
    player 23 % of a core on rclpy (5 % on the embedded runtime).
    """
    ros.spin_while(node, lambda: not (node.finished and node.exit_at_end))
    if node.finished:
        deadline = time.monotonic() + 0.2
        ros.spin_while(node, lambda: time.monotonic() < deadline, timeout_sec=0.05)


def main(args: list[str] | None = None) -> int:
    """Run the scenario player; returns when the scenario is over (``exit_at_end``)."""
    return run_node("scenario_player", ScenarioPlayer, args, loop=_play_until_done)


if __name__ == "__main__":
    sys.exit(main())
