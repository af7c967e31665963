"""scenario_player: plays a scenario file on the command topics.

Publishes the scenario's valve command schedule on ``boom/valve_command`` and
``stick/valve_command``, its payload events and triggered payload changes on
``payload_mass``, and evaluates its state triggers on the ``joint_states`` it receives
(plus ``tipover/front_margin`` / ``tipover/rear_margin`` for the ``moment_front`` /
``moment_rear`` signals). The scenario file is read and the triggers are evaluated by
:mod:`loglo_ros.model.scenario` (via :mod:`loglo_ros.nodes.player_core`).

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

import math
import sys
import time
from typing import Any

from .. import ros
from ..model.errors import ConfigError
from ..model.scenario import load_scenario
from ..paths import scenario_file
from . import topics as tp
from .monitor_core import JointSample, JointStateValidator, stamp_seconds
from .node_support import positive, rules_callback, run_node
from .player_core import PlayerCore, Step

std_msgs = ros.std_msgs
sensor_msgs = ros.sensor_msgs
rosgraph_msgs = ros.rosgraph_msgs


class ScenarioPlayer(ros.Node):
    """The scenario player (parameters in ``msg_config/scenario_player.yaml``)."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__("scenario_player", **kwargs)
        p = self.declare_parameter
        name = str(p("scenario", "paper_case1_horizontal").value)
        self.speed = float(p("speed", 1.0).value)
        rate = float(p("publish_rate_hz", 100.0).value)
        self.exit_at_end = bool(p("exit_at_end", True).value)
        self.wait_for_sim = float(p("wait_for_sim", 10.0).value)
        for key, v in (("speed", self.speed), ("publish_rate_hz", rate)):
            if not (math.isfinite(v) and v > 0.0):
                raise ConfigError(f"must be a finite number > 0, got {v}", key=key)
        self.use_sim_time = bool(self._sim_time_param())
        self.scenario = load_scenario(scenario_file(name))
        self.core = PlayerCore(self.scenario)
        self.finished = False
        self._playing = False
        self._t0_clock: float | None = None
        self._t0_wall: float | None = None
        self._last_clock: float | None = None
        self._wait_since = time.monotonic()
        self._signals: dict[str, float] = {}
        self._last_t = 0.0
        self._progress = -1
        self.validator = JointStateValidator(max_future=math.inf)

        qos = tp.qos_for
        f64 = std_msgs.msg.Float64
        self.pub_boom = self.create_publisher(f64, tp.BOOM_COMMAND, qos(ros, tp.BOOM_COMMAND))
        self.pub_stick = self.create_publisher(f64, tp.STICK_COMMAND,
                                               qos(ros, tp.STICK_COMMAND))
        self.pub_payload = self.create_publisher(f64, tp.PAYLOAD_MASS,
                                                 qos(ros, tp.PAYLOAD_MASS))
        self.create_subscription(sensor_msgs.msg.JointState, tp.JOINT_STATES,
                                 self._on_joint_state, qos(ros, tp.JOINT_STATES))
        self.create_subscription(f64, tp.FRONT_MARGIN, self._on_front,
                                 qos(ros, tp.FRONT_MARGIN))
        self.create_subscription(f64, tp.REAR_MARGIN, self._on_rear, qos(ros, tp.REAR_MARGIN))
        if self.use_sim_time:
            self.create_subscription(rosgraph_msgs.msg.Clock, tp.CLOCK, self._on_clock,
                                     qos(ros, tp.CLOCK))
        else:
            self.create_timer(1.0 / rate, self._on_timer)
        self.add_on_set_parameters_callback(rules_callback(
            {"speed": positive, "publish_rate_hz": positive, "wait_for_sim": positive},
            apply=self._apply_params))
        self.get_logger().info(
            f"scenario {self.scenario.name!r} ({self.scenario.duration:g} s, "
            f"{len(self.scenario.triggers)} triggers, {len(self.scenario.payload_events)} "
            f"payload events) at speed {self.speed:g} on "
            f"{'/clock' if self.use_sim_time else 'the wall clock'}")

    def _apply_params(self, new: dict[str, Any]) -> None:
        if "speed" in new:
            # keep scenario time continuous: re-anchor the start at the current time
            old, speed = self.speed, float(new["speed"])
            if self._t0_wall is not None:
                now = time.monotonic()
                self._t0_wall = now - (now - self._t0_wall) * old / speed
            if self._t0_clock is not None and self._last_clock is not None:
                c = self._last_clock
                self._t0_clock = c - (c - self._t0_clock) * old / speed
            self.speed = speed
        if "wait_for_sim" in new:
            self.wait_for_sim = float(new["wait_for_sim"])
        rest = sorted(set(new) - {"speed", "wait_for_sim"})
        if rest:
            self.get_logger().warn(f"parameters {rest} take effect when the node restarts")

    def _sim_time_param(self) -> bool:
        if self.has_parameter("use_sim_time"):
            return bool(self.get_parameter("use_sim_time").value)
        return bool(self.declare_parameter("use_sim_time", False).value)

    # -- inputs ---------------------------------------------------------------------------
    def _on_joint_state(self, msg: Any) -> None:
        s = self.validator.check(msg, None)
        if not isinstance(s, JointSample):
            return
        self._signals.update(boom_angle=s.boom_angle, stick_angle=s.stick_angle)
        if s.base_tilt is not None:
            self._signals["base_tilt"] = s.base_tilt
        if s.boom_rate is not None and s.stick_rate is not None:
            self._signals.update(boom_rate=s.boom_rate, stick_rate=s.stick_rate)
            i = list(msg.name).index("base_tilt") if "base_tilt" in msg.name else None
            if i is not None:
                self._signals["base_tilt_rate"] = float(msg.velocity[i])
        t = self._scenario_time_of_stamp(stamp_seconds(msg.header))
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
            self._send(self.core.step(max(t, self._last_t)))

    def _on_front(self, msg: Any) -> None:
        if math.isfinite(msg.data):
            self._signals["moment_front"] = float(msg.data)

    def _on_rear(self, msg: Any) -> None:
        if math.isfinite(msg.data):
            self._signals["moment_rear"] = -float(msg.data)

    def _scenario_time_of_stamp(self, stamp: float) -> float | None:
        if self.use_sim_time:
            if self._t0_clock is None:
                return None
            return (stamp - self._t0_clock) * self.speed
        if self._t0_wall is None:
            return None
        return (time.monotonic() - self._t0_wall) * self.speed

    def _on_clock(self, msg: Any) -> None:
        c = msg.clock
        now = float(c.sec) + 1e-9 * float(c.nanosec)
        self._last_clock = now
        if self._t0_clock is None:
            self._t0_clock = now
            self.get_logger().info(f"following /clock from {now:.3f} s")
        self._play((now - self._t0_clock) * self.speed)

    def _on_timer(self) -> None:
        if self._t0_wall is None:
            matched = min(self.pub_boom.get_subscription_count(),
                          self.pub_stick.get_subscription_count())
            waited = time.monotonic() - self._wait_since
            if matched == 0 and waited < self.wait_for_sim:
                return
            if matched == 0:
                self.get_logger().warn(f"no subscriber on the command topics after "
                                       f"{self.wait_for_sim:g} s; playing anyway")
            self._t0_wall = time.monotonic()
        self._play((time.monotonic() - self._t0_wall) * self.speed)

    # -- playing --------------------------------------------------------------------------
    def _play(self, t: float) -> None:
        if self.finished:
            return
        t = max(t, self._last_t)
        if not self._playing:
            self._playing = True
            self.pub_payload.publish(std_msgs.msg.Float64(data=self.scenario.payload_mass))
        self._last_t = t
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
        if step.payload_mass is not None:
            self.pub_payload.publish(f64(data=step.payload_mass))
            self.get_logger().info(f"payload {step.payload_mass:g} kg at t = {step.t:.3f} s")


def _play_until_done(node: ScenarioPlayer) -> None:
    """Spin until the scenario is over (``exit_at_end``), then let the last commands out."""
    while ros.ok() and not (node.finished and node.exit_at_end):
        ros.spin_once(node, timeout_sec=0.1)
    if node.finished:
        deadline = time.monotonic() + 0.2
        while ros.ok() and time.monotonic() < deadline:
            ros.spin_once(node, timeout_sec=0.05)


def main(args: list[str] | None = None) -> int:
    """Run the scenario player; returns when the scenario is over (``exit_at_end``)."""
    return run_node("scenario_player", ScenarioPlayer, args, loop=_play_until_done)


if __name__ == "__main__":
    sys.exit(main())
